#include "synthetic/synthetic.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "core/rng.hpp"

namespace vb::synthetic {
namespace {

constexpr double kD = 6e-3;   // m, intruder diameter
constexpr double kd = 2e-3;   // m, host diameter
constexpr double kPx = 2e-3;  // m, pixel
constexpr int kSlices = 20, kNz = 30, kNx = 100, kBins = 16, kBin = 3;
constexpr double kTwoPi = 2 * M_PI;

Axis axis(const std::string& name, const std::string& unit, int n, double first, double step) {
  Axis a{name, unit, {}, ""};
  for (int i = 0; i < n; ++i) a.coords.push_back(first + i * step);
  return a;
}

double phase(int k) {
  return kTwoPi * k / kSlices;
}
double bed_n0(double z, int k) {  // hosts per pixel in the reference bed
  const double top = 0.017 + 0.005 * std::sin(phase(k) - 1.0);
  return z < -1e-3 ? 0.0 : 0.92 * 0.5 * (1 - std::tanh((z - top) / 0.003));
}
double shock_height(int k) {
  return k <= 10 ? 0.002 + 0.0032 * k : NAN;
}
double intruder_height(int k) {
  return 0.010 + 0.003 * std::sin(phase(k) + 0.5);
}
double k0_value(double z, int k) {  // µJ per pixel
  const double s = shock_height(k);
  const double band = std::isfinite(s) ? 14.0 * std::exp(-std::pow((z - s) / 0.004, 2)) : 0.0;
  return bed_n0(z, k) * (6.0 + band + 4.0 * std::cos(phase(k)));
}
// Halo: a ~5 % deficit within a few D of an intruder at (0, zi), a slight excess further out.
double halo(double x, double z, double zi) {
  const double r = std::hypot(x, z - zi);
  return -0.05 * std::exp(-r * r / (2 * std::pow(1.3 * kD, 2))) +
         0.012 * std::exp(-std::pow((r - 3.2 * kD) / (0.8 * kD), 2));
}
double dk_band(double x, double z, int k) {
  const double s = shock_height(k);
  const double amp = std::isfinite(s) ? -2.5 : -0.6;
  const double zc = std::isfinite(s) ? s + 0.002 : 0.02;
  return amp * std::exp(-std::pow((z - zc) / 0.004, 2)) * std::exp(-x * x / (2 * std::pow(2.0 * kD, 2))) +
         1.2 * std::exp(-std::pow((z - zc + 0.008) / 0.003, 2)) *
             std::exp(-x * x / (2 * std::pow(1.5 * kD, 2)));
}

Field map(const std::string& name, const std::string& label, const std::string& units,
          const std::function<double(double x, double z, int k)>& v, double err) {
  Field f;
  f.name = name;
  f.label = label;
  f.units = units;
  f.axes = {axis("slice", "", kSlices, 0, 1), axis("z", "m", kNz, 0.0, kPx),
            axis("x", "m", kNx, -0.099, kPx)};
  for (int k = 0; k < kSlices; ++k)
    for (int iz = 0; iz < kNz; ++iz)
      for (int ix = 0; ix < kNx; ++ix) f.value.push_back(v(f.axes[2].coords[ix], f.axes[1].coords[iz], k));
  f.error.assign(f.value.size(), err);
  f.samples = 4000;
  f.n_effective = 400;
  f.attrs = {{"intruder_diameter_m", kD}, {"host_diameter_m", kd}};
  return f;
}

Field slice_series(const std::string& name, const std::string& label, const std::function<double(int)>& v) {
  static const std::string metre = "m";
  Field f;
  f.name = name;
  f.label = label;
  f.units = metre;
  f.axes = {axis("slice", "", kSlices, 0, 1)};
  for (int k = 0; k < kSlices; ++k) f.value.push_back(v(k));
  f.error.assign(kSlices, 2e-4);
  return f;
}

// The paper's bed as the statistics label it (pipeline/stats_io.hpp, physics_attributes), host–intruder and
// intruder–intruder restitution `e`.
std::map<std::string, double> paper_physics(double e) {
  return {{"restitution_host_host", 0.9},
          {"restitution_host_intruder", e},
          {"restitution_intruder_intruder", e},
          {"restitution_host_floor", 0.9},
          {"restitution_intruder_floor", 0.9},
          {"gamma", 3.6},
          {"frequency_hz", 30},
          {"hosts", 1000},
          {"width_m", 0.2},
          {"layers", 10}};
}

}  // namespace

render::ParticleView SyntheticBed::view(double time, double ph) const {
  render::ParticleView v;
  v.x = x;
  v.z = z;
  v.radius = radius;
  v.species = species;
  v.scalar = speed;
  v.width = width;
  v.time = time;
  v.phase = ph;
  v.floor_z = -0.994e-3 * std::cos(kTwoPi * ph);
  v.cycle = static_cast<std::int64_t>(std::floor(time * 30));
  return v;
}

SyntheticBed synthetic_bed(int hosts, int intruders, std::uint64_t seed) {
  SyntheticBed b;
  Rng rng(seed);
  const int per_row = static_cast<int>(b.width / kd);
  // Intruders first, side by side 4 D apart in the middle of the bed.
  for (int i = 0; i < intruders; ++i) {
    b.x.push_back(0.06 + 4 * kD * i);
    b.z.push_back(0.013);
    b.radius.push_back(0.5 * kD);
    b.species.push_back(1);
    b.speed.push_back(0.05);
  }
  // Hosts in rows that spread out with height, as in a fluidised bed, skipping places an intruder occupies.
  int placed = 0;
  for (int row = 0; placed < hosts; ++row) {
    const double zr = 0.001 + row * kd * (0.87 + 0.06 * row);
    for (int c = 0; c < per_row && placed < hosts; ++c) {
      const double x =
          std::fmod((c + 0.5 * (row & 1)) * kd + rng.uniform(-0.3e-3, 0.3e-3) + b.width, b.width);
      const double z = zr + rng.uniform(-0.2e-3, 0.2e-3) * (1 + row);
      bool free = true;
      for (int i = 0; i < intruders; ++i) free = free && std::hypot(x - b.x[i], z - b.z[i]) > 0.5 * (kD + kd);
      if (!free) continue;
      b.x.push_back(x);
      b.z.push_back(z);
      b.radius.push_back(0.5 * kd);
      b.species.push_back(0);
      b.speed.push_back(std::fabs(rng.uniform(0, 0.25) + rng.uniform(0, 0.25)));
      ++placed;
    }
  }
  return b;
}

namespace {

// The one- and two-intruder maps of Figs 1–4 (n̄₀, K̄₀, n̄₁, Δn₁, ΔK₁, P₀, and Δn₂, ΔK₂ of bin kBin).
void add_maps(std::vector<Field>& out) {
  const double nc = 2 / std::sqrt(3.0);  // hexagonal close packing, hosts per pixel
  const double sep = (kBin + 0.5) * kD;
  // Inside the intruder hardly any host centre lands: the map is near zero there, as in real runs.
  auto n1 = [](double x, double z, int k) {
    const double zi = intruder_height(k);
    return bed_n0(z, k) * (std::hypot(x, z - zi) < 0.5 * kD ? 0.15 : 1 + halo(x, z, zi) / 0.92);
  };
  auto dn1 = [&](double x, double z, int k) { return n1(x, z, k) - bed_n0(z, k); };
  auto dk1 = [](double x, double z, int k) { return bed_n0(z, k) * dk_band(x, z, k); };
  auto dn2 = [&](double x, double z, int k) {
    const double zi = intruder_height(k);
    return bed_n0(z, k) * (halo(x, z, zi) + halo(x - sep, z, zi)) * 1.15;
  };
  auto dk2 = [&](double x, double z, int k) {
    const double between = x > 0 && x < sep ? 1.4 : 1.0;  // stronger between the intruders
    return bed_n0(z, k) * (dk_band(x, z, k) + dk_band(x - sep, z, k)) * 0.6 * between *
           std::cos(phase(k) - 0.6);
  };
  auto pressure = [nc](double n, double kk) { return n < 0.99 * nc ? 2 * kk * (nc + n) / (nc - n) : NAN; };
  out.push_back(map(
      "n0", "n̄₀", "hosts per pixel", [](double, double z, int k) { return bed_n0(z, k); }, 0.004));
  out.push_back(map(
      "k0", "K̄₀", "µJ per pixel", [](double, double z, int k) { return k0_value(z, k); }, 0.05));
  out.push_back(map("n1", "n̄₁", "hosts per pixel", n1, 0.005));
  out.push_back(map("dn1", "Δn₁", "hosts per pixel", dn1, 0.006));
  out.push_back(map("dk1", "ΔK₁", "µJ per pixel", dk1, 0.08));
  out.push_back(map(
      "p0", "P₀", "µJ per pixel",
      [&](double, double z, int k) { return pressure(bed_n0(z, k), k0_value(z, k)); }, 0.1));
  const std::string b = "_b" + std::to_string(kBin);
  for (const char* q : {"dn2", "dk2"}) {
    Field f = std::string(q) == "dn2" ? map(q + b, "Δn₂", "hosts per pixel", dn2, 0.008)
                                      : map(q + b, "ΔK₂", "µJ per pixel", dk2, 0.1);
    f.attrs["bin_lo_m"] = kBin * kD;
    f.attrs["bin_hi_m"] = (kBin + 1) * kD;
    out.push_back(std::move(f));
  }
}

// The slice series (shock front and its significance, intruder heights) and the reference's n̄₀(z).
void add_series(std::vector<Field>& out) {
  const std::string b = "_b" + std::to_string(kBin);
  out.push_back(slice_series("shock_z", "shock front", shock_height));
  // Significant where the front exists (the statistics' rule needs a peak inside the bed; here: k ≤ 10).
  Field sig = slice_series("shock_significance", "shock significance",
                           [](int k) { return std::isfinite(shock_height(k)) ? 10.0 : 0.0; });
  sig.units.clear();
  sig.error.clear();
  sig.attrs["significance_threshold"] = 3;
  out.push_back(sig);
  out.push_back(slice_series("intruder_z", "intruder height", intruder_height));
  out.push_back(slice_series("intruder_z" + b, "left intruder height", intruder_height));
  // The reference profile and the two-intruder density: the figures mask the pixels the intruders occupy.
  Field n0z;
  n0z.name = "n0_z";
  n0z.label = "n̄₀(z)";
  n0z.units = "hosts per pixel";
  n0z.axes = {axis("slice", "", kSlices, 0, 1), axis("z", "m", kNz, 0.0, kPx)};
  for (int k = 0; k < kSlices; ++k)
    for (int iz = 0; iz < kNz; ++iz) n0z.value.push_back(bed_n0(n0z.axes[1].coords[iz], k));
  n0z.error.assign(n0z.value.size(), 0.004);
  out.push_back(n0z);
}

// The two-intruder density n̄₂ of bin kBin.
void add_pair_density(std::vector<Field>& out) {
  const double sep = (kBin + 0.5) * kD;
  const std::string b = "_b" + std::to_string(kBin);
  auto n2 = [&](double x, double z, int k) {
    const double zi = intruder_height(k);
    // The right intruder is blurred over its bin: covered a third of the time across it.
    const bool left = std::hypot(x, z - zi) < 0.5 * kD;
    const bool right = x > kBin * kD && x < (kBin + 1) * kD && std::fabs(z - zi) < 0.5 * kD;
    return bed_n0(z, k) * (left ? 0.15 : (right ? 0.65 : 1 + (halo(x, z, zi) + halo(x - sep, z, zi)) / 0.92));
  };
  out.push_back(map("n2" + b, "n̄₂", "hosts per pixel", n2, 0.005));
}

void add_forces(std::vector<Field>& out, double restitution) {
  // Forces in intruder weights: attraction early in the cycle, repulsion later, weaker with separation;
  // the host–intruder restitution shifts the balance (net repulsion at 0.7).
  const double shift = restitution < 0.8 ? -0.012 : 0.0;
  auto force = [&](int bin, int k, double lag) {
    return std::exp(-bin / 4.0) * (0.06 * std::sin(phase(k) + 0.4 + lag) + 0.01) +
           shift * std::exp(-bin / 5.0);
  };
  Axis bins = axis("bin", "", kBins, 0, 1);  // bin numbers of width bin_width_m, as the statistics write them
  for (const char* name : {"force_md", "force_eos"}) {
    Field f;
    f.name = name;
    f.label = std::string(name) == "force_md" ? "F_MD" : "F_EOS";
    f.units = "intruder weights";
    f.axes = {bins, axis("slice", "", kSlices, 0, 1)};
    const double lag = std::string(name) == "force_md" ? 0.0 : 0.25;
    for (int bn = 0; bn < kBins; ++bn)
      for (int k = 0; k < kSlices; ++k) f.value.push_back(force(bn, k, lag) * (lag > 0 ? 0.85 : 1.0));
    f.error.assign(f.value.size(), 0.008);
    f.attrs = {{"intruder_diameter_m", kD}, {"bin_width_m", kD}};
    // MD: the mean over the window (k−1, k]; the EOS snapshot at k.
    if (lag == 0) f.attrs["window_phase_offset_slices"] = -0.5;
    out.push_back(f);
    if (lag > 0) {
      // The EOS force averaged over the MD window (the trapezoid), and the rows variant (less noisy).
      Field w = f, rows = f;
      w.name = "force_eos_window";
      rows.name = "force_eos_rows_window";
      for (int bn = 0; bn < kBins; ++bn)
        for (int k = 0; k < kSlices; ++k) {
          const int i = bn * kSlices + k, j = bn * kSlices + (k + kSlices - 1) % kSlices;
          w.value[i] = 0.5 * (f.value[i] + f.value[j]);
          rows.value[i] = 0.9 * w.value[i];
        }
      w.error.assign(w.value.size(), 0.006);
      rows.error.assign(rows.value.size(), 0.004);
      w.attrs["window_phase_offset_slices"] = rows.attrs["window_phase_offset_slices"] = -0.5;
      out.push_back(w);
      out.push_back(rows);
      Field clip;
      clip.name = "eos_clip_fired";
      clip.axes = {bins};
      clip.value.assign(kBins, 0.0);
      clip.attrs = {{"force_pixel_values_per_bin", 2.0 * kSlices}, {"eos_clip", 0.95}};
      out.push_back(clip);
    }
    Field m;
    m.name = std::string(name) + "_mean";
    m.label = "cycle-averaged " + f.label;
    m.units = f.units;
    m.axes = {bins};
    for (int bn = 0; bn < kBins; ++bn) {
      double s = 0;
      for (int k = 0; k < kSlices; ++k) s += f.value[bn * kSlices + k];
      m.value.push_back(s / kSlices);
    }
    m.error.assign(kBins, 0.002);
    m.attrs = f.attrs;
    out.push_back(m);
  }
}

}  // namespace

std::vector<Field> synthetic_fields(double restitution) {
  std::vector<Field> out;
  add_maps(out);
  add_series(out);
  add_pair_density(out);
  add_forces(out, restitution);
  // The run's physics on every field, as the statistics write it (pipeline/stats_io.hpp, physics_attributes).
  const std::map<std::string, double> physics = paper_physics(restitution);
  for (Field& f : out) f.attrs.insert(physics.begin(), physics.end());
  return out;
}

namespace {

void add_physics(std::vector<Field>& out, int intruders) {
  std::map<std::string, double> physics = paper_physics(0.9);
  physics.insert({{"intruders", intruders},
                  {"intruder_diameter_m", kD},
                  {"host_diameter_m", kd},
                  {"pixel_m", kPx},
                  {"slices", kSlices},
                  {"period_s", 1.0 / 30}});
  for (Field& f : out) f.attrs.insert(physics.begin(), physics.end());
}

}  // namespace

std::vector<Field> synthetic_halo_fields() {
  Field f;
  f.name = "dband1_rel_mean";
  f.label = "Δn₁ / n̄₀ in the intruder's rows, cycle-averaged";
  // Relative columns, the intruder's centred on x = 0 exactly (stats::Config::rel_x_centre).
  f.axes = {Axis{"x", "m", {}, "horizontal distance from the intruder's centre, periodic"}};
  for (int i = 0; i < kNx; ++i) f.axes[0].coords.push_back((i - kNx / 2) * kPx);
  for (double x : f.axes[0].coords) {
    const double r = std::fabs(x), side = x < 0 ? 0.9 : 1.0;
    const double inside = r < 0.5 * (kD + kd) ? -0.6 * (1 - r / (0.5 * (kD + kd))) : 0.0;
    f.value.push_back(inside + side * (-0.05 * std::exp(-std::pow((r - 0.6 * kD) / (1.1 * kD), 2)) +
                                       0.012 * std::exp(-std::pow((r - 4.0 * kD) / (1.2 * kD), 2))));
    f.error.push_back(0.002 + 0.0002 * r / kD);
  }
  f.samples = 750;  // per slice: the measured cycles
  f.n_effective = 75;
  f.attrs["band_half_height_m"] = 0.5 * kD;
  std::vector<Field> out{f};
  add_physics(out, 1);
  return out;
}

std::vector<Field> synthetic_pair_fields() {
  const double half = 0.1;  // W/2
  const int bins = static_cast<int>(std::ceil(half / kD - 1e-9)), fine = static_cast<int>(half / kPx + 0.5);
  // A made-up preference for 2–5 D over a uniform density 1/(W/2), normalised over [0, W/2].
  auto density = [&](double s) {
    return (s < kD ? 0.3 * s / kD : 1.0) * (1 + 0.8 * std::exp(-std::pow((s - 3.5 * kD) / (1.5 * kD), 2)));
  };
  auto share = [&](double lo, double hi) {
    double a = 0;
    for (int i = 0; i < 400; ++i) a += density(lo + (i + 0.5) * (hi - lo) / 400) * (hi - lo) / 400;
    return a;
  };
  const double norm = share(0, half);
  Field t;
  t.name = "separation_time";
  t.label = "fraction of time in separation bin";
  t.axes = {axis("bin", "", bins, 0, 1)};
  for (int k = 0; k < bins; ++k) {
    const double p = share(k * kD, std::min((k + 1) * kD, half)) / norm;
    t.value.push_back(p);
    t.error.push_back(0.15 * std::sqrt(p / 750));
  }
  t.samples = 750.0 * kSlices;  // every sample of every slice
  t.attrs["bin_width_m"] = kD;
  Field h;
  h.name = "separation_hist";
  h.label = "separation histogram (fraction per pixel-wide bin)";
  h.axes = {axis("separation", "m", fine, 0.5 * kPx, kPx)};
  for (int i = 0; i < fine; ++i) {
    const double p = share(i * kPx, (i + 1) * kPx) / norm;
    h.value.push_back(p);
    h.error.push_back(0.15 * std::sqrt(p / 750));
  }
  h.samples = t.samples;
  std::vector<Field> out{t, h};
  add_physics(out, 2);
  return out;
}

render::Underlay synthetic_underlay(const render::FieldSet& fields) {
  render::Underlay under;
  under.field = &fields.require("n0", "the underlay");
  under.style.colormap = render::ColormapId::viridis;
  under.style.limits = {0, 1};
  under.style.alpha = 0.85f;
  under.style.fade_below = 0.05f;
  under.label = "n̄₀ [hosts per pixel]";
  return under;
}

}  // namespace vb::synthetic
