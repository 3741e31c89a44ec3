// `vibrobed bench accuracy`, third axis, reported: the statistics curve as JSON (the plan's data file), read
// back, as markdown with what target errors cost, and plotted (bench_accuracy_stats.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "bench/bench_accuracy_stats.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "render/canvas.hpp"
#include "render/plot.hpp"

namespace vb::bench {

std::string printf_number(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kForceBin = 3;  // separation bin [3 D, 4 D)
// Target errors whose cost the bench states (docs/ACCURACY.md): the ~−3 % halo to ±0.005 (a 6σ detection),
// the force at 3–4 D (a few 0.01 W_I in the paper's Fig 5 inset) to ±0.01 W_I.
constexpr double kHaloTarget = 0.005, kForceTarget = 0.01;

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
// σ₁ with its error, and the free exponent when there are points enough.
std::string fit_line(const char* name, const char* unit, const ErrorFit& f) {
  std::ostringstream o;
  o << name << ": σ₁ = " << printf_number("%.4g", f.sigma1) << " ± "
    << printf_number("%.2g", f.sigma1 * f.sigma1_rel_error) << " " << unit << (*unit ? " " : "")
    << "√s (σ(T) = σ₁/√T, " << f.points << " points)";
  if (std::isfinite(f.exponent))
    o << "; free fit σ ∝ T^p: p = " << printf_number("%.3f", f.exponent) << " ± "
      << printf_number("%.3f", f.exponent_error) << "; χ²/dof of the 1/√T law "
      << printf_number("%.2f", f.chi2_per_dof);
  else
    o << "; too few points for the exponent";
  return o.str();
}

std::string cell(const char* fmt, double v) {
  return std::isfinite(v) ? printf_number(fmt, v) : "–";
}

nlohmann::json fit_json(const ErrorFit& f, const char* unit, double max_seconds) {
  return {{"sigma1", num(f.sigma1)},
          {"max_sim_seconds", max_seconds},
          {"sigma1_rel_error", num(f.sigma1_rel_error)},
          {"sigma1_error", num(f.sigma1 * f.sigma1_rel_error)},
          {"exponent", num(f.exponent)},
          {"exponent_error", num(f.exponent_error)},
          {"chi2_per_dof", num(f.chi2_per_dof)},
          {"points", f.points},
          {"unit", std::string(unit) + " * s^0.5"}};
}

double longest(const StatsCurve& c, const char* q) {
  double t = 0;
  for (const auto& r : c.rows)
    if (r.quantity == q) t = std::max(t, r.sim_seconds);
  return t;
}

// The σ₁ the plan uses: the 1/√T fit, unless the longest run's σ·√T lies above it by more than the fit's own
// error — then the error still falls more slowly than 1/√T at the longest T (blocks or run not yet long
// against the correlation time), and a longer run is better predicted by that longest point than by a fit
// that the shorter points pull down.
struct PlanSigma {
  double sigma1 = kNaN;
  std::string rule;
};
PlanSigma plan_sigma1(const StatsCurve& c, const char* q, const ErrorFit& f) {
  const StatsCurveRow* last = nullptr;
  for (const auto& r : c.rows)
    if (r.quantity == q && std::isfinite(r.standard_error) && (!last || r.sim_seconds > last->sim_seconds))
      last = &r;
  const double tail = last ? last->standard_error * std::sqrt(last->sim_seconds) : kNaN;
  if (std::isfinite(tail) && !(tail <= f.sigma1 * (1 + f.sigma1_rel_error)))
    return {tail, "sigma*sqrt(T) of the longest run (T = " + printf_number("%.0f", last->sim_seconds) +
                      " s), above the 1/sqrt(T) fit beyond its error: there the error still falls more "
                      "slowly than 1/sqrt(T)"};
  return {f.sigma1, "the 1/sqrt(T) fit"};
}

}  // namespace

nlohmann::json statistics_json(const StatsCurve& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : c.rows) {
    nlohmann::json errs = nlohmann::json::array();
    for (double e : r.errors) errs.push_back(num(e));
    rows.push_back({{"quantity", r.quantity},
                    {"sim_seconds", r.sim_seconds},
                    {"cycles", r.cycles},
                    {"value", num(r.value)},
                    {"standard_error", num(r.standard_error)},
                    {"block_cycles", r.block_cycles},
                    {"blocks", r.blocks},
                    {"plateau", r.plateau},
                    {"standard_error_by_block_level", errs},
                    {"samples", r.samples},
                    {"n_effective", num(r.n_effective)},
                    {"bin_share", num(r.bin_share)},
                    {"error_from_run", num(r.error_from_run)}});
  }
  nlohmann::json j = {{"bed", c.bed},
                      {"block_cycles", c.block_cycles.empty() ? 0 : c.block_cycles[0]},
                      {"block_cycles_by_level", c.block_cycles},
                      {"max_sim_seconds", c.max_seconds},
                      {"rows", rows}};
  j["fits"] = nlohmann::json::object();
  j["targets"] = nlohmann::json::array();
  auto cost = [](const StatsCurveCost& k) {
    return nlohmann::json{{"sim_seconds", k.sim_seconds},
                          {"cpu_seconds", k.cpu_seconds},
                          {"cpu_seconds_per_sim_second", k.cpu_per_sim_second()},
                          {"ns_per_particle_step", k.ns_per_particle_step}};
  };
  auto target = [&](const char* q, double eps, const ErrorFit& f, const StatsCurveCost& k) {
    const PlanSigma ps = plan_sigma1(c, q, f);
    j["fits"][q]["sigma1_plan"] = num(ps.sigma1);
    j["fits"][q]["sigma1_plan_rule"] = ps.rule;
    const double t = std::pow(ps.sigma1 / eps, 2);
    j["targets"].push_back({{"quantity", q},
                            {"standard_error", eps},
                            {"sim_seconds", num(t)},
                            {"cpu_hours", num(t * k.cpu_per_sim_second() / 3600)}});
  };
  if (c.halo.points > 0) {
    j["fits"][kHaloQuantity] = fit_json(c.halo, "fraction of the density", longest(c, kHaloQuantity));
    j["fits"][kHaloQuantity]["lower_bound"] = c.halo_lower_bound;
    j["cost"][kHaloQuantity] = cost(c.halo_cost);
    j["cost"][kHaloQuantity]["includes"] = "the no-intruder reference run of the same length";
    target(kHaloQuantity, kHaloTarget, c.halo, c.halo_cost);
  }
  if (c.force.points > 0) {
    j["fits"][kForceQuantity] = fit_json(c.force, "W_I", longest(c, kForceQuantity));
    j["fits"][kForceQuantity]["lower_bound"] = c.force_lower_bound;
    // Per √(second spent in the bin): what carries over to a run whose intruders spend another share there.
    j["fits"][kForceQuantity]["bin_share"] = num(c.force_bin_share);
    j["fits"][kForceQuantity]["sigma1_in_bin"] = num(c.force.sigma1 * std::sqrt(c.force_bin_share));
    j["cost"][kForceQuantity] = cost(c.force_cost);
    target(kForceQuantity, kForceTarget, c.force, c.force_cost);
  }
  return j;
}

StatsCurve statistics_from_json(const nlohmann::json& j) {
  auto d = [](const nlohmann::json& o, const char* k) {
    return o.is_object() && o.contains(k) && o[k].is_number() ? o[k].get<double>() : kNaN;
  };
  if (!j.is_object() || !j.contains("rows") || !j["rows"].is_array() || !j.contains("fits"))
    throw Error("not a bench accuracy statistics object (rows and fits)");
  StatsCurve c;
  c.bed = j.value("bed", nlohmann::json::object());
  c.block_cycles = j.value("block_cycles_by_level", std::vector<std::int64_t>{});
  for (const auto& r : j["rows"]) {
    StatsCurveRow x;
    x.quantity = r.value("quantity", std::string());
    x.sim_seconds = d(r, "sim_seconds");
    x.cycles = r.value("cycles", std::int64_t{0});
    x.value = d(r, "value");
    x.standard_error = d(r, "standard_error");
    x.block_cycles = r.value("block_cycles", std::int64_t{0});
    x.blocks = d(r, "blocks");
    x.plateau = r.value("plateau", false);
    for (const auto& e : r.value("standard_error_by_block_level", nlohmann::json::array()))
      x.errors.push_back(e.is_number() ? e.get<double>() : kNaN);
    x.samples = d(r, "samples");
    x.n_effective = d(r, "n_effective");
    x.bin_share = d(r, "bin_share");
    x.error_from_run = d(r, "error_from_run");
    c.rows.push_back(x);
  }
  // The fits are derived from the rows: refitted here, so that a file written by an older bench reads the
  // same as a fresh measurement.
  auto fit = [&](const char* q, ErrorFit& f, bool& lower, StatsCurveCost& k) {
    if (!j["fits"].contains(q)) return;
    std::vector<ErrorPoint> all, confirmed;
    for (const auto& r : c.rows) {
      if (r.quantity != q) continue;
      all.push_back({r.sim_seconds, r.standard_error, r.blocks});
      if (r.plateau) confirmed.push_back(all.back());
      c.max_seconds = std::max(c.max_seconds, r.sim_seconds);
    }
    lower = confirmed.empty() && !all.empty();
    f = fit_error_curve(confirmed.empty() ? all : confirmed);
    if (j.contains("cost") && j["cost"].contains(q)) {
      const auto& m = j["cost"][q];
      k = {d(m, "sim_seconds"), d(m, "cpu_seconds"), d(m, "ns_per_particle_step")};
    }
  };
  fit(kHaloQuantity, c.halo, c.halo_lower_bound, c.halo_cost);
  fit(kForceQuantity, c.force, c.force_lower_bound, c.force_cost);
  if (j["fits"].contains(kForceQuantity)) c.force_bin_share = d(j["fits"][kForceQuantity], "bin_share");
  return c;
}

std::string statistics_markdown(const StatsCurve& c) {
  const double f_hz = c.bed.value("frequency_hz", 30.0);
  std::ostringstream md;
  md << "| quantity | T (s) | value | standard error | of which the run alone | σ·√T (√s) | block (s) | "
        "blocks | "
        "error by block length (";
  for (std::size_t l = 0; l < c.block_cycles.size(); ++l)
    md << (l ? ", " : "") << printf_number("%.2g", c.block_cycles[l] / f_hz) << " s";
  md << ") | samples | time at 3–4 D |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : c.rows) {
    std::string levels;
    for (double e : r.errors) levels += (levels.empty() ? "" : ", ") + cell("%.4f", e);
    // ≥: no longer block confirmed the error, and it was still rising with the block length.
    const std::string lb = r.plateau || c.block_cycles.size() < 2 ? "" : "≥ ";
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %.1f | %s | %s%s | %s | %s | %s | %.0f | %s | %.0f | %s |\n",
                  r.quantity == kHaloQuantity ? "halo depth" : "MD force at 3–4 D (W_I)", r.sim_seconds,
                  cell("%+.4f", r.value).c_str(), lb.c_str(), cell("%.4f", r.standard_error).c_str(),
                  cell("%.4f", r.error_from_run).c_str(),
                  cell("%.4f", r.standard_error * std::sqrt(r.sim_seconds)).c_str(),
                  cell("%.3g", r.block_cycles / f_hz).c_str(), r.blocks, levels.c_str(), r.samples,
                  cell("%.3f", r.bin_share).c_str());
    md << line;
  }
  md << "\nFits to the points whose block length reached a plateau (log–log, weights 2(B − 1) for B blocks; "
        "one "
        "run per quantity, so the points are nested and the errors formal):\n";
  auto caveat = [](bool lower) {
    return lower ? " — no point reached a plateau: a lower bound, fitted to all points" : "";
  };
  if (c.halo.points > 0)
    md << "- " << fit_line("halo depth", "", c.halo) << caveat(c.halo_lower_bound) << "\n";
  if (c.force.points > 0)
    md << "- " << fit_line("MD force at 3–4 D", "W_I", c.force) << caveat(c.force_lower_bound)
       << "; the intruders (started 3.5 D apart) spent " << printf_number("%.3f", c.force_bin_share)
       << " of the time at 3–4 D, σ₁ per √(s in the bin) = "
       << printf_number("%.4g", c.force.sigma1 * std::sqrt(c.force_bin_share)) << " W_I √s\n";
  const PlanSigma ph = plan_sigma1(c, kHaloQuantity, c.halo), pf = plan_sigma1(c, kForceQuantity, c.force);
  md << "\nThe plan uses σ₁ = ";
  if (c.halo.points > 0)
    md << printf_number("%.4g", ph.sigma1) << " √s for the halo depth (" << ph.rule << ")";
  if (c.halo.points > 0 && c.force.points > 0) md << " and ";
  if (c.force.points > 0)
    md << printf_number("%.4g", pf.sigma1) << " W_I √s for the force (" << pf.rule << ")";
  md << ".\n\nWhat a target error costs with those (CPU time of one core, measured in these runs):\n";
  // One target's line: the simulated time σ₁ asks for, its CPU hours, and what it was priced at.
  auto cost_line = [&](const std::string& what, double sigma1, double target, const StatsCurveCost& cost,
                       const std::string& also) {
    const double t = std::pow(sigma1 / target, 2);
    md << "- " << what << ": " << printf_number("%.0f", t) << " simulated s, "
       << printf_number("%.2f", t * cost.cpu_per_sim_second() / 3600) << " h (" << also
       << printf_number("%.1f", cost.cpu_per_sim_second()) << " s per simulated s"
       << (also.empty() ? "" : " for both") << ", " << printf_number("%.1f", cost.ns_per_particle_step)
       << " ns per particle-step)\n";
  };
  if (c.halo.points > 0)
    cost_line("halo depth ±" + printf_number("%g", kHaloTarget), ph.sigma1, kHaloTarget, c.halo_cost,
              "with its reference run; ");
  if (c.force.points > 0)
    cost_line("MD force at 3–4 D ±" + printf_number("%g", kForceTarget) + " W_I", pf.sigma1, kForceTarget,
              c.force_cost, "");
  md << "\nBed: " << c.bed.value("hosts", 0) << " hosts, " << c.bed.value("width_m", 0.0)
     << " m, Γ = " << c.bed.value("gamma", 0.0) << ", e = " << c.bed.value("restitution", 0.0) << ", "
     << c.bed.value("integrator", std::string()) << " at t_c/dt = " << c.bed.value("tc_over_dt", 0.0)
     << ". The standard error is the block-average error at the block length where doubling it no longer "
        "raises "
        "the error beyond twice its noise (the rule of core/block_error.hpp), from accumulators with blocks "
        "of ";
  for (std::size_t l = 0; l < c.block_cycles.size(); ++l) md << (l ? ", " : "") << c.block_cycles[l];
  md << " cycles fed the same samples.\n";
  return md.str();
}

void plot_statistics_curve(const std::string& path, const StatsCurve& c) {
  render::Canvas cv;
  const int w = 900, h = 600;
  cv.begin(w, h, render::Rgba::hex(0xffffff));
  std::vector<render::Curve> curves;
  double t_lo = 1e9, t_hi = 0;
  for (const auto& r : c.rows) t_lo = std::min(t_lo, r.sim_seconds), t_hi = std::max(t_hi, r.sim_seconds);
  auto add = [&](const char* q, const ErrorFit& f, unsigned colour, unsigned pale, const std::string& name) {
    if (f.points == 0) return;
    // Points whose block length reached a plateau, with the ±1σ band of the error estimate itself; the others
    // (lower bounds: the error still rose with the block length) apart, in a paler colour.
    render::Curve m, lb;
    m.colour = render::Rgba::hex(colour);
    lb.colour = render::Rgba::hex(pale);
    m.markers = lb.markers = true;
    m.label = name + ": measured";
    lb.label = name + ": lower bound (no plateau)";
    for (const auto& r : c.rows) {
      if (r.quantity != q || !(r.standard_error > 0)) continue;
      render::Curve& to = r.plateau || c.block_cycles.size() < 2 ? m : lb;
      to.x.push_back(std::log10(r.sim_seconds));
      to.y.push_back(std::log10(r.standard_error));
      to.err.push_back(1.0 / std::sqrt(2.0 * std::max(1.0, r.blocks - 1)) / std::log(10.0));  // of log10 σ
    }
    render::Curve fit;
    fit.colour = m.colour;
    fit.dashed = true;
    char label[160];
    // The overlay's font has no √: powers of ½ instead.
    std::snprintf(label, sizeof label, "fit σ₁ T^-½, σ₁ = %.3g s^½ (free exponent %.2f ± %.2f)", f.sigma1,
                  f.exponent, f.exponent_error);
    fit.label = label;
    for (double lt : {std::log10(t_lo) - 0.1, std::log10(t_hi) + 0.1}) {
      fit.x.push_back(lt);
      fit.y.push_back(std::log10(f.sigma1) - 0.5 * lt);
    }
    if (!m.x.empty()) curves.push_back(m);
    if (!lb.x.empty()) curves.push_back(lb);
    curves.push_back(fit);
    const PlanSigma ps = plan_sigma1(c, q, f);
    if (ps.sigma1 > 1.02 * f.sigma1) {
      render::Curve plan = fit;
      plan.colour = render::Rgba::hex(pale);
      std::snprintf(label, sizeof label, "plan: σ₁ = %.3g s^½ (longest run)", ps.sigma1);
      plan.label = label;
      for (std::size_t i = 0; i < plan.x.size(); ++i) plan.y[i] = std::log10(ps.sigma1) - 0.5 * plan.x[i];
      curves.push_back(plan);
    }
  };
  add(kHaloQuantity, c.halo, 0x1f77b4, 0x9ecae1, "halo depth (fraction)");
  add(kForceQuantity, c.force, 0xd62728, 0xfc9e9e, "MD force at 3–4 D (W_I)");
  render::AxesSpec ax;
  ax.px = {90, 50, w - 130.0f, h - 130.0f};
  ax.x0 = std::log10(t_lo) - 0.15;
  ax.x1 = std::log10(t_hi) + 0.15;
  const auto [y0, y1] = render::curves_y_range(curves, 0.1, false);
  ax.y0 = y0;
  ax.y1 = y1 + 0.25 * (y1 - y0);  // room for the legend above the points
  ax.xlabel = "log10 simulated time T [s] (paper bed, " + c.bed.value("integrator", std::string()) +
              ", t_c/dt = " + printf_number("%g", c.bed.value("tc_over_dt", 0.0)) + ")";
  ax.ylabel = "log10 standard error";
  ax.title = "vibrobed bench accuracy: statistical error against simulated time";
  ax.zero_line = false;
  render::draw_axes(cv.overlay(), ax, curves);
  io::write_png(path, cv.finish());
}

}  // namespace vb::bench
