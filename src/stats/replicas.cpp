// The jackknife replicas of an analysis (analysis.hpp, add_replicas): the whole analysis again with one block
// of the run, then of its reference, left out.
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "stats/analysis.hpp"

namespace vb::stats {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Where each replica's values go: the fields and scalars of the full analysis that take replicas.
struct ReplicaTable {
  std::vector<Field*> fields;
  std::vector<Scalar*> scalars;
  std::size_t total = 0;  // replicas
  void fill(std::size_t j, const Analysis& r) {
    for (Field* f : fields) {
      const Field* g = r.find(f->name);
      double* out = f->jack.data() + j * f->size();
      for (std::size_t i = 0; i < f->size(); ++i) out[i] = g && g->size() == f->size() ? g->value[i] : kNaN;
    }
    for (Scalar* s : scalars) {
      const Scalar* t = r.scalar(s->name);
      s->jack[j] = t ? t->value : kNaN;
    }
  }
};

// A field keeps its replicas when, in every group, some entry is formed in a replica where the full analysis
// formed it: a field of the stale maps is NaN in every replica of the run's own blocks.
bool formed(const Field& f) {
  std::size_t j0 = 0;
  for (int g : f.jack_groups) {
    bool any = false;
    for (std::size_t i = j0 * f.size(); i < (j0 + g) * f.size() && !any; ++i)
      any = std::isfinite(f.jack[i]) && std::isfinite(f.value[i % f.size()]);
    if (!any) return false;
    j0 += static_cast<std::size_t>(g);
  }
  return true;
}

// The jackknife error of entry i of values with `stride` entries per replica: σ² = Σ_g (B_g − 1)/B_g Σ_{j∈g}
// (q_j − q̄_g)² over the groups g (the run's blocks, then its reference's); NaN where a replica is.
double jackknife_error(const std::vector<double>& jack, const std::vector<int>& groups, std::size_t stride,
                       std::size_t i) {
  double var = 0;
  std::size_t j0 = 0;
  for (int g : groups) {
    const auto b = static_cast<std::size_t>(g);
    double mean = 0;
    for (std::size_t j = j0; j < j0 + b; ++j) mean += jack[j * stride + i];
    mean /= static_cast<double>(b);
    double ss = 0;
    for (std::size_t j = j0; j < j0 + b; ++j)
      ss += (jack[j * stride + i] - mean) * (jack[j * stride + i] - mean);
    var += (static_cast<double>(b) - 1) / static_cast<double>(b) * ss;
    j0 += b;
  }
  return std::sqrt(var);
}

}  // namespace

// Issue 23: every derived number's error is its own spread over blocks. The analysis propagates errors
// through sums of entries (a band's columns, a cycle's slices, a window's two slices) as if they were
// independent; the intruder's slow wandering moves them together (a frictional one-intruder run: the band's
// quadrature 0.0018 against its replicas' 0.0032). So each field's and scalar's error becomes its replicas'
// where every replica of the entry is formed; a mean over blocks has the same error either way.
//
// A value that no replica moves (every one equal to it) while its propagated error is positive is pinned: the
// shock front at the lowest row it can resolve, whose error is the grid's (pixel/√12). Its replicas say
// nothing about its error, so the propagated one stays. (A value that depends on the blocks moves in some
// replica: a bin visited in only a few of them moves in those, and takes their spread.)
double adopted_error(const std::vector<double>& jack, const std::vector<int>& groups, std::size_t stride,
                     std::size_t i, double value, double propagated) {
  const double e = jackknife_error(jack, groups, stride, i);
  if (!std::isfinite(e)) return propagated;
  bool moves = false;
  for (std::size_t j = i; j < jack.size() && !moves; j += stride) moves = jack[j] != value;
  return moves || !(propagated > 0) ? e : propagated;
}

namespace {

void adopt_replica_errors(Field& f) {
  if (f.jack.empty()) return;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (std::isfinite(f.value[i]))
      f.error[i] = adopted_error(f.jack, f.jack_groups, f.size(), i, f.value[i], f.error[i]);
}

void adopt_replica_errors(Scalar& s) {
  if (s.jack.empty() || !std::isfinite(s.value)) return;
  s.error = adopted_error(s.jack, s.jack_groups, 1, 0, s.value, s.error);
}

}  // namespace

void add_replicas(Analysis& a, const StatsSet& run_in, const StatsSet* reference) {
  StatsSet run = run_in;
  run.close_block();
  std::optional<StatsSet> ref;
  if (reference) {
    ref = *reference;
    ref->close_block();
  }
  auto usable = [](const StatsSet& s) { return s.keeps_blocks() && s.blocks() >= 2; };
  if (!usable(run)) {
    a.notes.push_back(
        run.keeps_blocks()
            ? "fewer than two blocks: no jackknife replicas (errors of derived numbers are "
              "propagated)"
            : "statistics written before layout 4 keep no blocks: no jackknife replicas (errors "
              "of derived numbers are propagated); rerun to have them");
    return;
  }
  std::vector<int> groups{static_cast<int>(run.blocks())};
  if (ref && usable(*ref))
    groups.push_back(static_cast<int>(ref->blocks()));
  else if (ref)
    a.notes.push_back("the reference keeps no blocks: its error is left out of the jackknife replicas");
  ReplicaTable t;
  for (int g : groups) t.total += static_cast<std::size_t>(g);
  // Estimates only (a field with errors): counts such as the EOS clip's are not judged.
  for (Field& f : a.fields)
    if (f.size() <= kReplicaMaxEntries && !f.error.empty()) {
      f.jack.assign(t.total * f.size(), kNaN);
      f.jack_groups = groups;
      t.fields.push_back(&f);
    }
  for (Scalar& s : a.scalars)
    if (s.error > 0 || std::isnan(s.error)) {
      s.jack.assign(t.total, kNaN);
      s.jack_groups = groups;
      t.scalars.push_back(&s);
    }
  std::size_t j = 0;
  for (std::int64_t b = 0; b < run.blocks(); ++b)
    t.fill(j++, analyse(run.without_block(b), ref ? &*ref : nullptr));
  if (groups.size() > 1)
    for (std::int64_t b = 0; b < ref->blocks(); ++b) {
      const StatsSet rb = ref->without_block(b);
      t.fill(j++, analyse(run, &rb));
    }
  for (Field* f : t.fields)
    if (!formed(*f)) {
      f->jack.clear();
      f->jack_groups.clear();
    }
  for (Field* f : t.fields) adopt_replica_errors(*f);
  for (Scalar* s : t.scalars) adopt_replica_errors(*s);
}

}  // namespace vb::stats
