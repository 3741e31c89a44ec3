#include "bench/bench_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "core/error.hpp"
#include "pipeline/run.hpp"
#include "pipeline/stats_io.hpp"

namespace vb::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// σ of a quantity from its replicas q_j in [j0, j0 + B): (B − 1)/B · Σ (q_j − q̄)² (Field::jack), NaN where a
// replica cannot form it.
double jack_group_error(const std::vector<double>& q, std::size_t j0, std::size_t b) {
  if (b < 2 || j0 + b > q.size()) return kNaN;
  double mean = 0;
  for (std::size_t j = j0; j < j0 + b; ++j) mean += q[j];
  mean /= static_cast<double>(b);
  double ss = 0;
  for (std::size_t j = j0; j < j0 + b; ++j) ss += (q[j] - mean) * (q[j] - mean);
  return std::sqrt((static_cast<double>(b) - 1) / static_cast<double>(b) * ss);
}

// A number derived from a field's values (a contrast, a cycle mean): its value and its jackknife over the
// run's blocks (the first group).
std::pair<double, double> derived(const Field& f, const std::function<double(const double*)>& q) {
  const double v = q(f.value.data());
  if (f.jack_groups.empty()) return {v, kNaN};
  std::vector<double> r(static_cast<std::size_t>(f.jack_groups[0]));
  for (std::size_t j = 0; j < r.size(); ++j) r[j] = q(f.jack.data() + j * f.size());
  return {v, jack_group_error(r, 0, r.size())};
}

// Entry i of a field with the error of `source`.
std::pair<double, double> entry(const Field& f, std::size_t i, ErrorSource source) {
  const double v = f.value[i];
  if (f.jack_groups.empty()) return {v, f.error.empty() ? kNaN : f.error[i]};
  std::vector<double> q(f.replicas());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = f.jack[j * f.size() + i];
  const auto b0 = static_cast<std::size_t>(f.jack_groups[0]);
  if (source == ErrorSource::kJackknife) return {v, jack_group_error(q, 0, b0)};
  double e = f.error.empty() ? kNaN : f.error[i];
  if (f.jack_groups.size() > 1) {
    const double er = jack_group_error(q, b0, static_cast<std::size_t>(f.jack_groups[1]));
    if (std::isfinite(er)) e = std::sqrt(std::max(0.0, e * e - er * er));
  }
  return {v, e};
}

// A scalar with the error of `source` (as entry()).
std::pair<double, double> scalar(const stats::Scalar& s, ErrorSource source) {
  if (s.jack_groups.empty()) return {s.value, s.error};
  const auto b0 = static_cast<std::size_t>(s.jack_groups[0]);
  if (source == ErrorSource::kJackknife) return {s.value, jack_group_error(s.jack, 0, b0)};
  const double er = s.jack_groups.size() > 1
                        ? jack_group_error(s.jack, b0, static_cast<std::size_t>(s.jack_groups[1]))
                        : kNaN;
  return {s.value, std::isfinite(er) ? std::sqrt(std::max(0.0, s.error * s.error - er * er)) : s.error};
}

// The columns of a relative x axis with lo ≤ |x| ≤ hi.
std::vector<std::size_t> columns(const Field& f, double lo, double hi) {
  std::vector<std::size_t> out;
  const Axis& x = f.axes.back();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x.coords[i]) >= lo && std::abs(x.coords[i]) <= hi) out.push_back(i);
  return out;
}

double mean_of(const double* v, const std::vector<std::size_t>& cols) {
  double s = 0;
  for (std::size_t i : cols) s += v[i];
  return cols.empty() ? kNaN : s / static_cast<double>(cols.size());
}

class Collector {
 public:
  explicit Collector(std::size_t n) : n_(n) {}
  // Statistic `name`, replica r, entry i: (value, error).
  void put(const std::string& name, std::size_t r, std::size_t i, std::pair<double, double> ve) {
    ReplicaStatistic& s = find(name);
    for (auto* m : {&s.value, &s.error})
      if ((*m)[r].size() <= i) (*m)[r].resize(i + 1, kNaN);
    s.value[r][i] = ve.first;
    s.error[r][i] = ve.second;
  }
  void field(const std::string& name, const Field* f, std::size_t r, ErrorSource source) {
    if (!f) return;
    for (std::size_t i = 0; i < f->size(); ++i) put(name, r, i, entry(*f, i, source));
  }
  std::vector<ReplicaStatistic> out;

 private:
  ReplicaStatistic& find(const std::string& name) {
    for (auto& s : out)
      if (s.name == name) return s;
    out.push_back({name, std::vector<std::vector<double>>(n_), std::vector<std::vector<double>>(n_)});
    return out.back();
  }
  std::size_t n_;
};

// The one-intruder statistics of replica r.
void single_statistics(Collector& c, const stats::Analysis& a, std::size_t r, ErrorSource source) {
  const Field* rel = a.find("dband1_rel_mean");
  if (!rel) return;
  c.field("Δn₁/n̄₀ per pixel in the band (dband1_rel_mean)", rel, r, source);
  const double D = rel->attrs.at("intruder_diameter_m"), d = rel->attrs.at("host_diameter_m");
  const double contact = 0.5 * (D + d);
  const std::vector<std::size_t> next = columns(*rel, contact, contact + D),
                                 far = columns(*rel, 3 * D, 6 * D);
  if (!next.empty() && !far.empty())
    c.put("band contrast next to the intruder − far field", r, 0,
          derived(*rel, [&](const double* v) { return mean_of(v, next) - mean_of(v, far); }));
  c.field("halo_band_depletion per slice", a.find("halo_band_depletion"), r, source);
  for (const auto& [name, label] : {std::pair{"halo_band_depletion", "halo_band_depletion, cycle-averaged"},
                                    std::pair{"halo_depth", "halo_depth (the ring), cycle-averaged"}})
    if (const stats::Scalar* s = a.scalar(name)) c.put(label, r, 0, scalar(*s, source));
  if (const Field* z = a.find("intruder_z")) {
    c.field("intruder height per slice (intruder_z)", z, r, source);
    c.put("intruder height, cycle mean", r, 0, derived(*z, [&](const double* v) {
            double s = 0;
            for (std::size_t k = 0; k < z->size(); ++k) s += v[k];
            return s / static_cast<double>(z->size());
          }));
  }
}

// The two-intruder statistics of replica r: per separation bin except bin 0 (stacked or touching).
void pair_statistics(Collector& c, const stats::Analysis& a, std::size_t r, ErrorSource source) {
  for (const auto& [field, label] :
       {std::pair{"force_md_mean", "cycle-averaged MD force, bin "},
        std::pair{"gap_contrast_mean", "gap contrast between − outside, bin "},
        std::pair{"gap_k_contrast_mean", "gap ΔK₂ contrast between − outside, bin "}}) {
    const Field* f = a.find(field);
    if (!f) continue;
    // Entry K is the bin its axis names (a held pair has the one bin of its separation).
    for (std::size_t K = 0; K < f->size(); ++K) {
      const int bin = f->axes.empty() ? static_cast<int>(K) : static_cast<int>(f->axes[0].coords[K]);
      if (bin == 0) continue;
      c.put(label + std::to_string(bin) + " (" + field + ")", r, 0, entry(*f, K, source));
    }
  }
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<ReplicaStatistic> calibration_statistics(const std::vector<stats::Analysis>& runs,
                                                     ErrorSource source) {
  Collector c(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    single_statistics(c, runs[r], r, source);
    pair_statistics(c, runs[r], r, source);
  }
  // A statistic no replica formed (a separation bin the bed is too narrow for) is no row.
  std::erase_if(c.out, [](const ReplicaStatistic& s) {
    for (const auto& v : s.value)
      for (double x : v)
        if (std::isfinite(x)) return false;
    return true;
  });
  return std::move(c.out);
}

CalibrationRow calibrate(const ReplicaStatistic& s, double scale) {
  CalibrationRow row;
  row.name = s.name;
  row.replicas = s.value.size();
  std::size_t width = 0;
  for (const auto& v : s.value) width = std::max(width, v.size());
  std::vector<double> spreads, quoted, ratios;
  for (std::size_t i = 0; i < width; ++i) {
    std::vector<double> x, e;
    for (std::size_t r = 0; r < s.value.size(); ++r)
      if (i < s.value[r].size() && std::isfinite(s.value[r][i]) && std::isfinite(s.error[r][i]) &&
          s.error[r][i] > 0) {
        x.push_back(s.value[r][i]);
        e.push_back(s.error[r][i] * scale);
      }
    const auto n = static_cast<double>(x.size());
    if (x.size() < 3) continue;
    double mean = 0, ss = 0;
    for (double v : x) mean += v;
    mean /= n;
    for (double v : x) ss += (v - mean) * (v - mean);
    const double spread = std::sqrt(ss / (n - 1)), q = median(e);
    spreads.push_back(spread);
    quoted.push_back(q);
    ratios.push_back(q / spread);
    for (std::size_t r = 0; r < x.size(); ++r) {
      const double z = (x[r] - mean) / e[r];
      row.chi2 += z * z;
      row.covered += std::abs(z) * std::sqrt(n / (n - 1)) <= 1.0 ? 1 : 0;
      row.pairs += 1;
    }
    row.dof += n - 1;
    ++row.entries;
  }
  row.spread = median(spreads);
  row.quoted = median(quoted);
  row.ratio = median(ratios);
  row.chi2_dof = row.dof > 0 ? row.chi2 / row.dof : kNaN;
  row.coverage = row.pairs > 0 ? row.covered / row.pairs : kNaN;
  return row;
}

CalibrationRow pool(const std::vector<CalibrationRow>& rows, const std::string& name) {
  CalibrationRow p;
  p.name = name;
  std::vector<double> spreads, quoted, ratios;
  for (const auto& r : rows) {
    p.entries += r.entries;
    p.replicas = std::max(p.replicas, r.replicas);
    p.chi2 += r.chi2;
    p.dof += r.dof;
    p.covered += r.covered;
    p.pairs += r.pairs;
    spreads.push_back(r.spread);
    quoted.push_back(r.quoted);
    ratios.push_back(r.ratio);
  }
  p.spread = median(spreads);
  p.quoted = median(quoted);
  p.ratio = median(ratios);
  // Each statistic weighs alike: the 20 strongly correlated slices of one number must not outvote the rest.
  double chi2 = 0, cover = 0, n = 0;
  for (const auto& r : rows)
    if (std::isfinite(r.chi2_dof) && std::isfinite(r.coverage)) {
      chi2 += r.chi2_dof;
      cover += r.coverage;
      n += 1;
    }
  p.chi2_dof = n > 0 ? chi2 / n : kNaN;
  p.coverage = n > 0 ? cover / n : kNaN;
  return p;
}

std::string calibration_table(const std::vector<CalibrationRow>& rows) {
  std::string t =
      "| number | entries | spread of the replicas | median quoted error | quoted / spread | χ²/dof | 1σ "
      "coverage |\n|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "| %s | %zu | %.3g | %.3g | %.2f | %.2f | %.0f %% |\n", r.name.c_str(),
                  r.entries, r.spread, r.quoted, r.ratio, r.chi2_dof, 100 * r.coverage);
    t += buf;
  }
  return t;
}

std::vector<std::string> replica_folders(const std::string& dir, int replicas) {
  std::vector<std::string> out;
  for (int k = 0; k < replicas; ++k) out.push_back(dir + "/replicas/r" + std::to_string(k));
  return out;
}

std::vector<stats::Analysis> analyse_replicas(const std::vector<std::string>& dirs,
                                              const std::string& ref_dir) {
  const pipeline::SavedStats ref = pipeline::load_stats(ref_dir);
  std::vector<stats::Analysis> out;
  for (const std::string& d : dirs) {
    const pipeline::SavedStats s = pipeline::load_stats(d);
    stats::Analysis a = stats::analyse(s.set, &ref.set);
    stats::add_replicas(a, s.set, &ref.set);
    out.push_back(std::move(a));
  }
  return out;
}

namespace {

// One run (or replica set) into `dir`, unless a finished one is there already.
void run_once(const std::string& dir, int intruders, double seconds, int replicas,
              const CalibrationOptions& o) {
  if (std::filesystem::exists(dir + "/summary.json")) return;
  pipeline::RunOptions r;
  r.out_dir = dir;
  r.seconds = std::to_string(seconds);
  r.quiet = true;
  r.replicas = replicas;
  r.sets = {"intruders.count=" + std::to_string(intruders), "stats.enabled=true",
            "stats.block_cycles=" + std::to_string(o.block_cycles)};
  r.sets.insert(r.sets.end(), o.sets.begin(), o.sets.end());
  if (intruders == 2 && o.held_separation > 0)
    r.sets.push_back("intruders.held_separation=" + std::to_string(o.held_separation));
  if (const int rc = pipeline::run(r); rc != 0)
    throw Error("bench calibration: the run in " + dir + " stopped (status " + std::to_string(rc) + ")");
}

}  // namespace

int bench_calibration(const CalibrationOptions& o) {
  if (o.replicas < 3) throw Error("bench calibration: --replicas must be at least 3 (a spread needs them)");
  if (!o.only.empty() && o.only != "one" && o.only != "two")
    throw Error("bench calibration: --only " + o.only +
                " is not a bed: give one (one intruder) or two (the pair)");
  if (o.held_separation < 0)
    throw Error("bench calibration: --held must be a separation in m above 0 (e.g. 0.021 for 3.5 D)");
  const bool one = o.one && o.only != "two", two = o.two && o.only != "one";
  const std::string ref = o.out + "/reference";
  run_once(ref, 0, o.reference_seconds, 1, o);
  std::string text;
  char head[256];
  for (const int intruders : {1, 2}) {
    if ((intruders == 1 && !one) || (intruders == 2 && !two)) continue;
    // A held pair's replicas are another bed than the free pair's: a folder of their own.
    const std::string dir = o.out + (intruders == 1 ? "/one" : o.held_separation > 0 ? "/two_held" : "/two");
    run_once(dir, intruders, o.seconds, o.replicas, o);
    const auto runs = analyse_replicas(replica_folders(dir, o.replicas), ref);
    for (const ErrorSource src : {ErrorSource::kQuoted, ErrorSource::kJackknife}) {
      std::vector<CalibrationRow> rows;
      for (const auto& s : calibration_statistics(runs, src)) rows.push_back(calibrate(s));
      std::snprintf(head, sizeof head,
                    "\n%d intruder(s)%s, %d replicas × %g s in blocks of %lld cycles, errors %s\n\n",
                    intruders, intruders == 2 && o.held_separation > 0 ? " held" : "", o.replicas, o.seconds,
                    static_cast<long long>(o.block_cycles),
                    src == ErrorSource::kQuoted ? "as quoted (less the shared reference's part)"
                                                : "from the jackknife over each replica's blocks");
      text += head + calibration_table(rows);
    }
  }
  std::printf("%s", text.c_str());
  if (!o.markdown.empty()) std::ofstream(o.markdown) << text;
  return 0;
}

}  // namespace vb::bench
