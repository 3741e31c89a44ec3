// Reference cases (LAMMPS's unittest force-styles in spirit): one driver over the case files in
// tests/data/reference/, each a small system (a scene, the steps to store, the contact types it claims to
// cover) and its stored reference (per stored step, per particle: x, z, vx, vz, ax, az at full precision).
// Three checks per case, each naming the case, the step, the particle and the quantity when it fails:
//   - the state at every stored step equals the stored one bit for bit (the code is deterministic);
//   - every contact type the case claims is present at some stored step, with an elastic force k δ ≥ 10 m g
//     on the lighter particle, found from the positions alone (a reference that stores no contact fails);
//   - the stored accelerations are the contact law applied to the stored state: gravity plus k δ − γ v_n
//     along n over every overlapping pair and the floor, recomputed here by brute force in long double (a
//     regenerated reference cannot silently store a wrong force).
// VB_REGENERATE=1 rewrites the stored part of each file (below its marker line) and keeps the system part.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "regenerate.hpp"

using namespace vb;

namespace {

namespace fs = std::filesystem;

const std::string kMarker =
    "# ---- stored reference: VB_REGENERATE=1 rewrites everything below this line ----";
const char* const kQuantities[6] = {"x", "z", "vx", "vz", "ax", "az"};
// The contact types a case may claim. "seam": a pair whose minimum image crosses the periodic boundary;
// "driven-floor": a floor contact while the floor moves (v_floor ≠ 0).
const std::set<std::string> kTypes = {"host-host",      "host-intruder", "intruder-intruder", "host-floor",
                                      "intruder-floor", "seam",          "driven-floor"};
// A contact counts as covered when its elastic force alone gives the lighter particle ≥ 10 g: far above what
// gravity and a resting load give a small system, so a stored set without real contacts cannot pass.
constexpr double kContactG = 10;

fs::path case_dir() {
  return fs::path(VB_TEST_DATA) / "reference";
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(case_dir()))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Case {
  std::string name, scene, system_text;
  std::vector<std::int64_t> steps;
  std::vector<std::string> covers;
  std::map<std::int64_t, std::vector<std::array<double, 6>>> stored;  // step → per particle
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Case load_case(const std::string& name) {
  Case c;
  c.name = name;
  const fs::path path = case_dir() / (name + ".toml");
  const std::string text = read_text(path);
  const auto at = text.find(kMarker);
  c.system_text = at == std::string::npos ? text : text.substr(0, at);
  const toml::table t = toml::parse(text, path.string());
  const auto* sc = t["case"].as_table();
  if (!sc) throw std::runtime_error(path.string() + ": no [case] table");
  c.scene = (*sc)["scene"].value_or(std::string());
  if (const auto* a = (*sc)["steps"].as_array())
    for (const auto& v : *a) c.steps.push_back(v.value_or<std::int64_t>(-1));
  if (const auto* a = (*sc)["covers"].as_array())
    for (const auto& v : *a) c.covers.push_back(v.value_or(std::string()));
  if (const auto* refs = t["reference"].as_array())
    for (const auto& r : *refs) {
      const auto* rt = r.as_table();
      if (!rt) continue;
      auto& rows = c.stored[(*rt)["step"].value_or<std::int64_t>(-1)];
      if (const auto* ps = (*rt)["p"].as_array())
        for (const auto& row : *ps) {
          std::array<double, 6> q;
          q.fill(NAN);  // a short or malformed row differs from every state
          if (const auto* a = row.as_array())
            for (std::size_t k = 0; k < 6 && k < a->size(); ++k)
              q[k] = (*a)[k].value_or<double>(NAN);  // value_or(NAN) would read a float
          rows.push_back(q);
        }
    }
  return c;
}

// The state at one stored step, as exported by the World.
struct Snapshot {
  std::int64_t step = 0;
  double floor_z = 0, floor_vz = 0;  // m, m/s
  std::vector<std::array<double, 6>> q;
};

struct CaseRun {
  dem::WorldParams params;
  std::vector<double> radius, mass;  // m, kg
  std::vector<int> species;
  std::vector<Snapshot> at;
};

CaseRun run_case(const Case& c) {
  dem::World w = test::make_world(c.scene);
  w.start_drive();
  CaseRun r;
  r.params = w.params();
  const auto& p = w.particles();
  for (int i = 0; i < p.size(); ++i) {
    r.radius.push_back(p.radius[i]);
    r.mass.push_back(p.mass[i]);
    r.species.push_back(p.species[i]);
  }
  for (std::int64_t n : c.steps) {
    w.steps(n - w.step_count());
    Snapshot s;
    s.step = n;
    s.floor_z = w.floor_z();
    s.floor_vz = w.floor_vz();
    for (int i = 0; i < p.size(); ++i) s.q.push_back({p.x[i], p.z[i], p.vx[i], p.vz[i], p.ax[i], p.az[i]});
    r.at.push_back(std::move(s));
  }
  return r;
}

// Shortest text that is a TOML float and reads back as the same double (17 significant digits).
std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eni") == std::string::npos) s += ".0";
  return s;
}

std::string stored_text(const CaseRun& r) {
  std::string o = kMarker + "\n";
  for (const Snapshot& s : r.at) {
    o +=
        "\n[[reference]]\nstep = " + std::to_string(s.step) + "\n# particle: [x, z, vx, vz, ax, az]\np = [\n";
    for (std::size_t i = 0; i < s.q.size(); ++i) {
      o += "  [";
      for (int k = 0; k < 6; ++k) o += (k ? ", " : "") + number(s.q[i][k]);
      o += "],  # " + std::to_string(i) + "\n";
    }
    o += "]\n";
  }
  return o;
}

std::string who(const CaseRun& r, std::size_t i) {
  return "particle " + std::to_string(i) + " (" + r.params.species[r.species[i]].name + ")";
}

// One contact at a stored step, found by brute force over every pair and the floor.
struct Contact {
  std::size_t i = 0;
  long j = -1;  // −1: the floor
  std::vector<std::string> types;
  long double nx = 0, nz = 0, overlap = 0, vn = 0;  // n from j to i; v_n with the half-step velocities
  const dem::PairCoeffs* coeffs = nullptr;
};

std::string species_name(const CaseRun& r, std::size_t i) {
  return r.params.species[r.species[i]].name;
}

// The contacts of one snapshot. Velocities: the force was evaluated with the half-step velocity
// v(n − ½) + ½ dt a(n − 1) = v(n) − ½ dt a(n) (exact up to one rounding of the stored v), except at step 0,
// where the World evaluates it with the initial velocity.
std::vector<Contact> contacts(const CaseRun& r, const Snapshot& s) {
  const long double w = r.params.width, hdt = s.step == 0 ? 0.0L : 0.5L * r.params.dt;
  auto vel = [&](std::size_t i, int k) { return s.q[i][2 + k] - hdt * s.q[i][4 + k]; };
  std::vector<Contact> out;
  const std::size_t n = s.q.size();
  for (std::size_t i = 0; i < n; ++i) {
    const long double fo = r.radius[i] - ((long double)s.q[i][1] - s.floor_z);
    if (fo > 0) {
      Contact c;
      c.i = i;
      c.nz = 1;
      c.overlap = fo;
      c.vn = vel(i, 1) - (long double)s.floor_vz;
      c.coeffs = &r.params.floor[r.species[i]];
      c.types = {species_name(r, i) + "-floor"};
      if (s.floor_vz != 0) c.types.push_back("driven-floor");
      out.push_back(c);
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      long double dx = (long double)s.q[i][0] - s.q[j][0];
      const bool seam = std::fabs(dx) > w / 2;
      if (seam) dx -= dx > 0 ? w : -w;
      const long double dz = (long double)s.q[i][1] - s.q[j][1];
      const long double d = std::sqrt(dx * dx + dz * dz), rs = (long double)r.radius[i] + r.radius[j];
      if (d >= rs) continue;
      Contact c;
      c.i = i;
      c.j = static_cast<long>(j);
      c.nx = dx / d;
      c.nz = dz / d;
      c.overlap = rs - d;
      c.vn = (vel(i, 0) - vel(j, 0)) * c.nx + (vel(i, 1) - vel(j, 1)) * c.nz;
      c.coeffs = &r.params.pair_of(r.species[i], r.species[j]);
      std::string a = species_name(r, i), b = species_name(r, j);
      if (a > b) std::swap(a, b);
      c.types = {a + "-" + b};
      if (seam) c.types.push_back("seam");
      out.push_back(c);
    }
  }
  return out;
}

class ReferenceCase : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceCase, StateMatchesStoredReference) {
  const Case c = load_case(GetParam());
  ASSERT_FALSE(c.scene.empty()) << "case " << c.name << ": [case] has no scene";
  ASSERT_FALSE(c.steps.empty()) << "case " << c.name << ": [case] has no steps";
  ASSERT_TRUE(std::is_sorted(c.steps.begin(), c.steps.end()) && c.steps.front() >= 0)
      << "case " << c.name << ": steps must be ascending, from 0";
  const CaseRun r = run_case(c);
  const fs::path path = case_dir() / (c.name + ".toml");
  if (test::regenerate()) {
    std::ofstream(path) << c.system_text << stored_text(r);
    std::printf("regenerated %s\n", path.string().c_str());
  }
  const Case ref = test::regenerate() ? load_case(c.name) : c;
  int bad = 0;
  for (const Snapshot& s : r.at) {
    const auto it = ref.stored.find(s.step);
    if (it == ref.stored.end()) {
      ADD_FAILURE() << "case " << c.name << ": no stored reference for step " << s.step
                    << "; regenerate with VB_REGENERATE=1";
      continue;
    }
    ASSERT_EQ(it->second.size(), s.q.size())
        << "case " << c.name << ", step " << s.step << ": particle count";
    for (std::size_t i = 0; i < s.q.size(); ++i)
      for (int k = 0; k < 6; ++k) {
        const double e = it->second[i][k], g = s.q[i][k];
        if (std::bit_cast<std::uint64_t>(e) == std::bit_cast<std::uint64_t>(g)) continue;
        if (++bad > 20) continue;
        const auto ulp = std::bit_cast<std::int64_t>(g) - std::bit_cast<std::int64_t>(e);
        ADD_FAILURE() << "case " << c.name << ", step " << s.step << ", " << who(r, i) << ", "
                      << kQuantities[k] << ": expected " << number(e) << ", got " << number(g) << " (" << ulp
                      << " ulp)";
      }
  }
  EXPECT_EQ(bad, 0) << "case " << c.name << ": " << bad << " stored values differ bit for bit (first 20 "
                    << "named); if the change is on purpose, regenerate with VB_REGENERATE=1";
  EXPECT_EQ(ref.stored.size(), c.steps.size())
      << "case " << c.name << ": stored steps differ from [case] steps";
}

TEST_P(ReferenceCase, StoredStepsHoldEveryClaimedContact) {
  const Case c = load_case(GetParam());
  const CaseRun r = run_case(c);
  const double g = r.params.gravity;
  std::map<std::string, std::vector<std::string>> seen;  // type → "step N: i–j (a/g)"
  for (const Snapshot& s : r.at)
    for (const Contact& k : contacts(r, s)) {
      const double m = k.j < 0 ? r.mass[k.i] : std::min(r.mass[k.i], r.mass[k.j]);
      const double a = static_cast<double>(k.coeffs->stiffness * k.overlap / m);
      if (a < kContactG * g) continue;
      for (const auto& t : k.types)
        seen[t].push_back("step " + std::to_string(s.step) + ": " + std::to_string(k.i) + "–" +
                          (k.j < 0 ? std::string("floor") : std::to_string(k.j)) + " (" +
                          std::to_string(static_cast<int>(a / g)) + " g)");
    }
  for (const auto& t : c.covers) {
    EXPECT_TRUE(kTypes.count(t)) << "case " << c.name << ": unknown contact type '" << t << "'";
    EXPECT_TRUE(seen.count(t)) << "case " << c.name << " claims " << t
                               << " contacts, but at none of its stored "
                               << "steps does such a contact press k δ ≥ " << kContactG << " m g";
  }
  EXPECT_FALSE(c.covers.empty() && !seen.empty())
      << "case " << c.name << " stores contacts but claims none: list them in covers";
  if (HasFailure() || test::regenerate())
    for (const auto& [t, where] : seen)
      std::printf("case %s: %zu %s contacts ≥ %g g, first at %s, last at %s\n", c.name.c_str(), where.size(),
                  t.c_str(), kContactG, where.front().c_str(), where.back().c_str());
}

// a_i = −g ẑ + Σ (k δ − γ v_n) n / m_i over its contacts (unclipped unless the scene clips). The code sums in
// double, this in long double: each pair's δ = r_i + r_j − |Δx| differs by the rounding of |Δx| (≤ 2⁻⁵³ × a
// few mm ≈ 1e-18 m, against overlaps of 1e-7 m and more: 1e-11 relative), each product and sum by 2⁻⁵³
// relative; 1e-9 of the magnitudes involved leaves a hundredfold margin and is still 1e-6 of the smallest
// force a case claims (10 g).
TEST_P(ReferenceCase, AccelerationsFollowTheContactLaw) {
  const Case c = load_case(GetParam());
  const CaseRun r = run_case(c);
  const long double g = r.params.gravity;
  int bad = 0;
  for (const Snapshot& s : r.at) {
    const std::size_t n = s.q.size();
    std::vector<long double> ax(n, 0), az(n, -g), scale(n, g);
    for (const Contact& k : contacts(r, s)) {
      long double f = k.coeffs->stiffness * k.overlap - k.coeffs->damping * k.vn;
      if (r.params.clip_tensile && f < 0) f = 0;
      ax[k.i] += f * k.nx / r.mass[k.i];
      az[k.i] += f * k.nz / r.mass[k.i];
      scale[k.i] += std::fabs(f) / r.mass[k.i];
      if (k.j >= 0) {
        ax[k.j] -= f * k.nx / r.mass[k.j];
        az[k.j] -= f * k.nz / r.mass[k.j];
        scale[k.j] += std::fabs(f) / r.mass[k.j];
      }
    }
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 4; k < 6; ++k) {
        const long double want = k == 4 ? ax[i] : az[i];
        if (std::fabs(s.q[i][k] - want) <= 1e-9L * scale[i] || ++bad > 20) continue;
        ADD_FAILURE() << "case " << c.name << ", step " << s.step << ", " << who(r, i) << ", "
                      << kQuantities[k] << ": the contact law gives " << number(static_cast<double>(want))
                      << ", the code " << number(s.q[i][k]);
      }
  }
  EXPECT_EQ(bad, 0) << "case " << c.name << ": accelerations that are not the contact law's (first 20 named)";
}

// The closed form on the stored numbers themselves, with the scene's defaults written out (k = 1e6 N/m, host
// m = 3 g, intruder M = m (D/d)² = 27 g, g = 9.81 m/s², floor at −A = −1 mm): at step 0 of static_overlaps
// every particle is at rest with one contact, so a = k δ / m along the normal (and −g vertically) exactly, up
// to the roundings bounded above (1e-9). Independent of the World and of WorldParams: a regenerated file that
// stored a wrong stiffness, mass or sign would fail here.
TEST(ReferenceCaseClosedForm, StaticOverlapsAtStepZero) {
  const Case c = load_case("static_overlaps");
  ASSERT_TRUE(c.stored.count(0)) << "case static_overlaps: no stored step 0";
  const auto& q = c.stored.at(0);
  ASSERT_EQ(q.size(), 10u);
  constexpr long double k = 1e6, m = 0.003, big = 0.027, g = 9.81, floor = -0.001, r = 0.001, big_r = 0.003;
  constexpr long double w = 0.03;
  auto gap = [&](int i, int j, long double rs) { return rs - (q[j][0] - (long double)q[i][0]); };
  struct Want {
    int i, k;
    long double a;
  };
  const long double d01 = gap(0, 1, 2 * r), d23 = gap(2, 3, r + big_r), d45 = gap(4, 5, 2 * big_r);
  const long double d67 = 2 * r - (q[7][0] + w - (long double)q[6][0]);
  const long double d8 = r - (q[8][1] - floor), d9 = big_r - (q[9][1] - floor);
  const Want want[] = {
      {0, 4, -k * d01 / m},    {1, 4, k * d01 / m},       {2, 4, -k * d23 / m}, {3, 4, k * d23 / big},
      {4, 4, -k * d45 / big},  {5, 4, k * d45 / big},     {6, 4, -k * d67 / m}, {7, 4, k * d67 / m},
      {8, 5, -g + k * d8 / m}, {9, 5, -g + k * d9 / big}, {0, 5, -g},           {8, 4, 0}};
  for (const Want& e : want)
    EXPECT_LE(std::fabs(q[e.i][e.k] - e.a), 1e-9L * (std::fabs(e.a) + g))
        << "case static_overlaps, step 0, particle " << e.i << ", " << kQuantities[e.k] << ": k δ / m gives "
        << number(static_cast<double>(e.a)) << ", stored " << number(q[e.i][e.k]);
  for (long double d : {d01, d23, d45, d67, d8, d9}) EXPECT_GT(d, 0) << "the static pairs must overlap";
}

INSTANTIATE_TEST_SUITE_P(Cases, ReferenceCase, ::testing::ValuesIn(case_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
