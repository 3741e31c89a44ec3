// Issue 25 §2: a static heap's frictional repose, a number per μ recorded as a regression value
// (tests/data/repose.txt; VB_REGENERATE=1 rewrites its stored part). docs/PHYSICS.md §2b, "Repose".
//
// The protocol, and why (the exploratory numbers below are at μ = 0.5, 3 seeds each):
// - Bidisperse disks (hosts of 2 mm, "intruders" of 1.4 × 2 mm at equal areal density, about 50/50 at
//   random): a monodisperse heap crystallises and spreads over the whole bed without standing at a slope.
// - A rough base: one row of the same mix on the floor filling the periodic width. It cannot spread (it is
//   closed on itself), so it is a bumpy ground. On the flat floor a disk without rolling resistance that
//   leaves the heap rolls on for ever: a third of the disks did, the toe kept eroding and no heap came to
//   rest within 3 s. Earlier heap simulations of round grains used rough grounds too (Gallas & Sokolowski
//   1993, Pöschel & Buchholtz 1993, as the chapter doi:10.1201/NOE0415383486-288 summarises them).
// - A low, wide column (30 × 10 lattice sites of 1.05 intruder diameters, aspect 1/3) of jittered loose
//   disks, released at once: its sides fail and flow onto the base, its middle stays a plateau, and the
//   flanks come to rest where the flow stops. The angle falls as the column's aspect ratio grows (more of its
//   height turns into the flow's kinetic energy): 6.0° at aspect 2.5, 9.6° at 0.75, 14.0° at 1/3. Lower
//   than 1/3 the plateau reaches down to 0.2 H and one flank fit of a pair gave 3° against 17–23° for the
//   other. (A 45° triangle of random sequential addition at packing 0.45 falls and compacts so hard that it
//   throws disks over the whole bed.)
// - e = 0.3 for every pair: a bouncy collapse throws disks far and takes long to calm. The angle at rest is
//   set by friction and geometry: e = 0.6 gave 9.4° against 9.6° at e = 0.3 (aspect 0.75, the same seeds).
// - k = 1e5 N/m (10 × softer than the paper's): 3.2 × longer contacts, so 3.2 × fewer steps. The deepest
//   contact of the 20 mm heap carries about 15 m g, an overlap of 15 m g / k = 4.4 µm = 0.2 % of d; the
//   paper's k = 1e6 N/m gave 10.5° against 9.6° (aspect 0.75, the same seeds), within the seeds' spread.
//
// At rest (every disk's speed and rim speed |ω| r below 1e-3 m/s at 10 consecutive checks 10 ms apart) the
// surface h(x) is the top of the highest disk per 4 mm bin (two host diameters); H is the peak's height above
// the base row, and a least-squares line is fitted to each flank over the bins from the peak outward while
// 0.2 H ≤ h ≤ 0.8 H. The angle is the mean of the two flanks' |atan(slope)|.
//
// Literature: Zhou, Xu, Yu & Zulli, Phys. Rev. E 64, 021301 (2001) (spheres, 3D) find that sliding and
// rolling friction are what makes a sandpile form and that more of either steepens it; our disks have no
// rolling resistance, so only μ and the interlocking of the two sizes hold the slope. The angles here
// (3.3° at μ = 0.1, 10–13° at μ = 0.3–0.5, 17° at μ = 1) lie at or below the 15–25° often quoted for
// frictional disks: a collapse leaves its flanks where a flow stops, below the angle at which a static
// slope fails, and the aspect ratio moves them (above). At μ = 0 the pile flattens to two layers over the
// base (a frictionless heap does not stand); its "angle", 0.7°, is the roughness of that layer.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "helpers.hpp"
#include "regenerate.hpp"

using namespace vb;

namespace {

constexpr double kHost = 0.002;            // m: bed.host_diameter's default
constexpr double kIntruder = 1.4 * kHost;  // m
constexpr double kWidth = 0.5;             // m: the deposit at μ ≥ 0.1 spans at most 0.23 m (measured)
constexpr double kBin = 2 * kHost;         // m
constexpr int kBins = static_cast<int>(kWidth / kBin + 0.5);
constexpr int kCols = 30, kRows = 10;
constexpr double kRest = 1e-3;     // m/s
constexpr double kCheck = 0.01;    // s between rest checks
constexpr std::size_t kHold = 10;  // consecutive checks below kRest that make a heap at rest
constexpr double kLimit = 6;       // s: the slowest heap (μ = 0, spreading) rests after 3.7 s
constexpr int kSeeds = 5;
constexpr double kMus[] = {0, 0.1, 0.3, 0.5, 1.0};

const std::string kMarker =
    "# ---- stored reference: VB_REGENERATE=1 rewrites everything below this line ----";

struct Disk {
  double x, z;  // m
  bool intruder;
};

double radius(bool intruder) {
  return 0.5 * (intruder ? kIntruder : kHost);
}

// The column: kCols × kRows sites of pitch 1.05 D centred on the bed, standing on the base row, each holding
// a host or an intruder at random, jittered within its site (loose and non-overlapping).
void add_column(std::vector<Disk>& d, Rng& rng) {
  const double pitch = 1.05 * kIntruder;
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kCols; ++i) {
      const bool big = rng.uniform() < 0.5;
      const double room = 0.5 * pitch - radius(big);
      d.push_back({0.5 * kWidth + (i - 0.5 * (kCols - 1)) * pitch + rng.uniform(-room, room),
                   kIntruder + (j + 0.5) * pitch + rng.uniform(-room, room), big});
    }
}

// The base: a row on the floor filling the periodic width, the slack spread evenly between the disks.
void add_base(std::vector<Disk>& d, Rng& rng) {
  std::vector<bool> big;
  double used = 0;  // m
  for (;;) {
    const bool b = rng.uniform() < 0.5;
    if (used + 2 * radius(b) > kWidth) break;
    big.push_back(b);
    used += 2 * radius(b);
  }
  const double gap = (kWidth - used) / static_cast<double>(big.size());
  double x = 0;
  for (const bool b : big) {
    d.push_back({x + radius(b) + 0.5 * gap, radius(b), b});
    x += 2 * radius(b) + gap;
  }
}

std::string heap_scene(double mu, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Disk> disks;
  add_column(disks, rng);
  add_base(disks, rng);
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\n[bed]\nwidth = " << kWidth << "\n[intruders]\ndiameter = " << kIntruder
    << "\n[contact]\nstiffness = 1e5\nrestitution = 0.3\nfriction = " << mu << "\n";
  for (const Disk& d : disks)
    t << "[[particle]]\nspecies = \"" << (d.intruder ? "intruder" : "host") << "\"\nx = " << d.x
      << "\nz = " << d.z << "\n";
  return t.str();
}

// The largest speed of any disk, or of any disk's rim relative to its centre (m/s).
double max_speed(const dem::World& w) {
  const auto& p = w.particles();
  double v2 = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double rim = p.omega.empty() ? 0 : p.omega[i] * p.radius[i];
    v2 = std::max({v2, p.vx[i] * p.vx[i] + p.vz[i] * p.vz[i], rim * rim});
  }
  return std::sqrt(v2);
}

// h per bin, above the base row's top (m).
std::vector<double> surface(const dem::World& w) {
  const auto& p = w.particles();
  std::vector<double> h(kBins, 0.0);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const int b = std::clamp(static_cast<int>(p.x[i] / kBin), 0, kBins - 1);
    h[b] = std::max(h[b], p.z[i] + p.radius[i] - kIntruder);
  }
  return h;
}

double slope(const std::vector<double>& x, const std::vector<double>& h) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sh = 0, sxx = 0, sxh = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sh += h[i], sxx += x[i] * x[i], sxh += x[i] * h[i];
  return (n * sxh - sx * sh) / (n * sxx - sx * sx);
}

struct Heap {
  double angle = 0;    // degrees: mean of the two flanks
  double height = 0;   // m above the base row
  double seconds = 0;  // s simulated until at rest
  double speed = 0;    // m/s: the largest speed over the last kHold checks
  int lo = 0, hi = 0;  // the outermost bins holding a disk on top of the base row, from the peak
};

void measure(const dem::World& w, Heap& r) {
  const std::vector<double> h = surface(w);
  const int peak = static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
  r.height = h[peak];
  double sum = 0;
  for (const int dir : {-1, 1}) {
    std::vector<double> xs, hs;
    for (int b = peak; b >= 0 && b < kBins && h[b] >= 0.2 * r.height; b += dir)
      if (h[b] <= 0.8 * r.height) xs.push_back((b + 0.5) * kBin), hs.push_back(h[b]);
    sum += xs.size() >= 2 ? std::atan(std::fabs(slope(xs, hs))) * 180 / std::numbers::pi : 0.0;
  }
  r.angle = 0.5 * sum;
  for (r.lo = peak; r.lo > 0 && h[r.lo - 1] >= kHost;) --r.lo;
  for (r.hi = peak; r.hi < kBins - 1 && h[r.hi + 1] >= kHost;) ++r.hi;
}

// Collapses one heap and runs it until at rest: every disk below kRest at kHold consecutive checks (0.1 s).
Heap pile(double mu, std::uint64_t seed) {
  dem::World w = test::make_world(heap_scene(mu, seed));
  const auto per = static_cast<std::int64_t>(std::llround(kCheck / w.params().dt));
  Heap r;
  std::vector<double> recent;  // m/s: the largest speed at each check
  auto held = [&] {
    if (recent.size() < kHold) return false;
    r.speed = *std::max_element(recent.end() - kHold, recent.end());
    return r.speed < kRest;
  };
  while (!held() && r.seconds < kLimit) {
    for (std::int64_t s = 0; s < per; ++s) w.step();
    r.seconds += kCheck;
    recent.push_back(max_speed(w));
  }
  measure(w, r);
  return r;
}

struct Row {
  double mu = 0, mean = 0, error = 0;  // degrees: mean over seeds and its standard error
  int seeds = 0;
};

std::filesystem::path stored_path() {
  return std::filesystem::path(VB_TEST_DATA) / "repose.txt";
}

std::vector<Row> load_stored() {
  std::ifstream in(stored_path());
  std::vector<Row> rows;
  bool below = false;
  for (std::string line; std::getline(in, line);) {
    if (line == kMarker) below = true;
    if (!below || line.empty() || line[0] == '#') continue;
    Row r;
    std::istringstream(line) >> r.mu >> r.mean >> r.error >> r.seeds;
    rows.push_back(r);
  }
  return rows;
}

void write_stored(const std::vector<Row>& rows) {
  std::ostringstream t;
  t << "# The flank angle of a heap at rest per μ (tests/physics/test_repose.cpp): the mean over seeds and\n"
       "# its standard error, in degrees. The test fails when a mean leaves 3 combined standard errors.\n"
    << kMarker << "\n# mu angle_deg error_deg seeds\n";
  char line[128];
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "%g %.4f %.4f %d\n", r.mu, r.mean, r.error, r.seeds);
    t << line;
  }
  std::ofstream(stored_path()) << t.str();
  std::printf("regenerated %s\n", stored_path().string().c_str());
}

}  // namespace

// A heap of bidisperse frictional disks collapsed onto a rough base comes to rest with flanks that steepen
// with μ; each μ's mean angle over kSeeds seeds is stored, and compared within 3 combined standard errors (a
// change of the float order makes a new, independent sample of the same seeds' ensemble). With 5 seeds the
// errors are themselves uncertain (Student's t with about 8 degrees of freedom): such a change fails a μ
// with a chance near 2 %, and is then regenerated as CONVENTIONS.md asks; a shift of the angle well beyond
// 3 combined errors (2.5° at μ = 0.5, 0.4° at μ = 0.1) fails.
TEST(Repose, AHeapStandsSteeperWithMoreFriction) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Row> rows;
  for (const double mu : kMus) {
    Row row{mu, 0, 0, kSeeds};
    std::vector<double> a;
    for (int s = 0; s < kSeeds; ++s) {
      const Heap h = pile(mu, 1000 + static_cast<std::uint64_t>(s));
      std::printf(
          "μ = %.1f seed %d: %5.2f° (H %4.1f mm, bins %d–%d of %d), at rest after %.2f s "
          "(largest speed over its last 0.1 s %.1e m/s)\n",
          mu, s, h.angle, h.height * 1e3, h.lo, h.hi, kBins, h.seconds, h.speed);
      EXPECT_LT(h.speed, kRest) << "μ = " << mu << " seed " << s << " not at rest after " << kLimit << " s";
      // The heap (disks on top of the base row) must not reach across the periodic seam; at μ = 0 it
      // spreads over the whole base, which is its result (a frictionless heap does not stand).
      if (mu > 0) {
        EXPECT_TRUE(h.lo > 0 && h.hi < kBins - 1) << "μ = " << mu << " seed " << s;
      }
      a.push_back(h.angle);
    }
    for (const double x : a) row.mean += x / kSeeds;
    double ss = 0;
    for (const double x : a) ss += (x - row.mean) * (x - row.mean);
    row.error = std::sqrt(ss / (kSeeds - 1) / kSeeds);
    rows.push_back(row);
  }
  std::printf("\n  μ     angle (°)      seeds\n");
  for (const Row& r : rows) std::printf("  %.1f  %6.2f ± %4.2f   %d\n", r.mu, r.mean, r.error, r.seeds);
  std::printf("(%.1f s)\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  // The angle grows with μ at every step by more than twice the combined error: over 0 … 1 the Coulomb limit
  // binds at the contacts that hold the flank, so more μ holds a steeper one (measured: each step ≥ 3 σ).
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_GT(rows[i].mean - rows[i - 1].mean, 2 * std::hypot(rows[i].error, rows[i - 1].error))
        << "μ " << rows[i - 1].mu << " → " << rows[i].mu;

  if (test::regenerate()) write_stored(rows);
  const std::vector<Row> ref = load_stored();
  ASSERT_EQ(ref.size(), rows.size()) << stored_path() << ": regenerate with VB_REGENERATE=1";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(ref[i].mu, rows[i].mu);
    EXPECT_EQ(ref[i].seeds, rows[i].seeds);
    EXPECT_NEAR(rows[i].mean, ref[i].mean, 3 * std::hypot(rows[i].error, ref[i].error))
        << "μ = " << rows[i].mu << ": the stored angle; if the change is on purpose, regenerate with "
        << "VB_REGENERATE=1";
  }
}
