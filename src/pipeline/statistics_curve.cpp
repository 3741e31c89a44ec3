#include "pipeline/statistics_curve.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace vb::pipeline {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kAssetPath = "assets/accuracy/statistics.json";

}  // namespace

ErrorFit fit_error_curve(std::span<const ErrorPoint> points) {
  ErrorFit f;
  f.sigma1 = f.sigma1_rel_error = f.chi2_per_dof = f.exponent = f.exponent_error = kNaN;
  std::vector<double> x, y, w;
  for (const ErrorPoint& p : points) {
    if (!(p.seconds > 0) || !(p.error > 0) || !std::isfinite(p.error) || !(p.blocks >= 2)) continue;
    x.push_back(std::log(p.seconds));
    y.push_back(std::log(p.error));
    w.push_back(2.0 * (p.blocks - 1.0));
  }
  const std::size_t n = x.size();
  f.points = n;
  if (n == 0) return f;
  double sw = 0, sx = 0, sy = 0, s1 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sw += w[i];
    sx += w[i] * x[i];
    sy += w[i] * y[i];
    s1 += w[i] * (y[i] + 0.5 * x[i]);
  }
  // The 1/√T law: one parameter, ln σ₁.
  const double ln_s1 = s1 / sw;
  f.sigma1 = std::exp(ln_s1);
  f.sigma1_rel_error = 1.0 / std::sqrt(sw);
  if (n >= 2) {
    double chi2 = 0;
    for (std::size_t i = 0; i < n; ++i) chi2 += w[i] * std::pow(y[i] + 0.5 * x[i] - ln_s1, 2);
    f.chi2_per_dof = chi2 / static_cast<double>(n - 1);
    f.sigma1_rel_error *= std::sqrt(std::max(1.0, f.chi2_per_dof));
  }
  // The free power law: slope of ln σ against ln T.
  const double xm = sx / sw, ym = sy / sw;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += w[i] * (x[i] - xm) * (x[i] - xm);
    sxy += w[i] * (x[i] - xm) * (y[i] - ym);
  }
  if (n >= 2 && sxx > 0) {
    f.exponent = sxy / sxx;
    f.exponent_error = 1.0 / std::sqrt(sxx);
    if (n >= 3) {
      double chi2 = 0;
      for (std::size_t i = 0; i < n; ++i) chi2 += w[i] * std::pow(y[i] - ym - f.exponent * (x[i] - xm), 2);
      f.exponent_error *= std::sqrt(std::max(1.0, chi2 / static_cast<double>(n - 2)));
    }
  }
  return f;
}

PlateauChoice block_plateau(std::span<const BlockLevel> levels, double min_blocks) {
  PlateauChoice c;
  c.error = kNaN;
  std::size_t usable = 0;
  while (usable < levels.size() && levels[usable].blocks >= std::max(2.0, min_blocks) &&
         std::isfinite(levels[usable].error) && levels[usable].error > 0)
    ++usable;
  if (usable == 0) return c;
  auto noise = [&](std::size_t l) { return levels[l].error / std::sqrt(2.0 * (levels[l].blocks - 1)); };
  for (std::size_t l = 0; l + 1 < usable; ++l) {
    if (levels[l + 1].error - levels[l].error < 2.0 * noise(l + 1)) {
      const std::size_t pick = levels[l + 1].error > levels[l].error ? l + 1 : l;
      return {static_cast<int>(pick), levels[pick].error, true};
    }
  }
  return {static_cast<int>(usable - 1), levels[usable - 1].error, false};
}

StatisticsData read_statistics_data(const std::string& path) {
  const std::string what = "statistics curve " + path;
  const std::string again =
      "; write it again with `vibrobed bench accuracy --only stats --write-plan-data " + path + "`";
  if (!io::file_exists(path)) throw Error(what + " does not exist" + again);
  const auto bytes = io::read_file(path);
  const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw Error(what + " is not a JSON object" + again);
  StatisticsData d;
  d.path = path;
  const nlohmann::json fits = j.value("fits", nlohmann::json::object());
  auto sigma1 = [&](const char* q) -> std::optional<double> {
    if (!fits.is_object() || !fits.contains(q)) return std::nullopt;
    const auto& v = fits[q];
    // sigma1_plan (the bench's choice between the fit and the longest run) when present, else the fit.
    const char* key = v.is_object() && v.contains("sigma1_plan") ? "sigma1_plan" : "sigma1";
    if (!v.is_object() || !v.contains(key) || !v[key].is_number())
      throw Error(what + ": fits." + q + "." + key + " is missing or not a number" + again);
    const double s = v[key].get<double>();
    if (!(s > 0) || !std::isfinite(s))
      throw Error(what + ": fits." + q + "." + key + " = " + std::to_string(s) +
                  " is not a positive finite number" + again);
    return s;
  };
  d.halo_sigma1 = sigma1(kHaloQuantity);
  d.force_sigma1 = sigma1(kForceQuantity);
  if (!d.halo_sigma1 && !d.force_sigma1)
    throw Error(what + " has neither fits." + kHaloQuantity + " nor fits." + kForceQuantity + again);
  if (d.force_sigma1 && fits[kForceQuantity].contains("bin_share") &&
      fits[kForceQuantity]["bin_share"].is_number())
    d.force_bin_share = fits[kForceQuantity]["bin_share"].get<double>();
  d.max_seconds = j.value("max_sim_seconds", 0.0);
  for (const char* q : {kHaloQuantity, kForceQuantity})
    if (fits.is_object() && fits.contains(q) && fits[q].contains("max_sim_seconds") &&
        fits[q]["max_sim_seconds"].is_number()) {
      const double t = fits[q]["max_sim_seconds"].get<double>();
      (std::string(q) == kHaloQuantity ? d.halo_max_seconds : d.force_max_seconds) = t;
      d.max_seconds = std::max(d.max_seconds, t);
    }
  d.measured = j.value("measured", std::string());
  d.block_cycles = j.value("block_cycles", std::int64_t{0});
  if (j.contains("bed") && j["bed"].is_object()) {
    const auto& b = j["bed"];
    d.hosts = b.value("hosts", 0);
    d.width = b.value("width_m", 0.0);
    d.gamma = b.value("gamma", 0.0);
    d.frequency = b.value("frequency_hz", 0.0);
    d.restitution = b.value("restitution", 0.0);
    d.restitution_host_intruder = b.value("restitution_host_intruder", 0.0);
    d.tc_over_dt = b.value("tc_over_dt", 0.0);
    d.intruder_diameter = b.value("intruder_diameter_m", 0.0);
    d.integrator = b.value("integrator", std::string());
  }
  return d;
}

std::optional<std::string> find_statistics_data() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path dir = exe.parent_path();
    const fs::path share = dir / "../share/vibrobed/accuracy/statistics.json";
    for (int up = 0; up < 5 && !dir.empty(); ++up, dir = dir.parent_path()) {
      const fs::path p = dir / kAssetPath;
      if (fs::exists(p, ec)) return fs::weakly_canonical(p, ec).string();
      if (dir == dir.root_path()) break;
    }
    if (fs::exists(share, ec)) return fs::weakly_canonical(share, ec).string();
  }
#ifdef VB_SOURCE_DIR
  const fs::path src = fs::path(VB_SOURCE_DIR) / kAssetPath;
  if (fs::exists(src, ec)) return src.string();
#endif
  return std::nullopt;
}

}  // namespace vb::pipeline
