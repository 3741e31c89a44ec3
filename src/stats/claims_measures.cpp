// The numbers the claims derive from the fields (claims_measures.hpp).
#include "stats/claims_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace vb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = 1e-9;  // m: pixel edges that coincide with a boundary count as inside

bool has_error(double e) {
  return std::isfinite(e) && e > 0;
}

// The column of x = 0 (the intruder's) on the last axis.
std::size_t centre_column(const Field& f) {
  const auto& x = f.axes.back().coords;
  std::size_t best = 0;
  for (std::size_t i = 1; i < x.size(); ++i)
    if (std::fabs(x[i]) < std::fabs(x[best])) best = i;
  return best;
}

// The profile at offset j columns from the intruder, both sides averaged.
double both_sides(const Series& s, std::size_t centre, std::size_t j) {
  const std::size_t n = s.size();
  return 0.5 * (s.value[(centre + j) % n] + s.value[(centre + n - j % n) % n]);
}

// The first column index (offset from the intruder) wholly beyond `contact`.
std::size_t first_beyond(double contact, double pixel) {
  return static_cast<std::size_t>(std::ceil((contact + 0.5 * pixel) / pixel - kEps));
}

double range_of(const Series& s, std::size_t centre, double pixel, double contact,
                const std::vector<std::size_t>& far) {
  const double base = mean_of(s, far).value;
  const std::size_t j0 = first_beyond(contact, pixel), half = s.size() / 2;
  double prev = kNaN;
  for (std::size_t j = j0; j < half; ++j) {
    const double v = both_sides(s, centre, j) - base;
    if (j == j0 && !(v < 0)) return kNaN;  // nothing below the far field next to the intruder
    if (prev < 0 && v >= 0) return pixel * (static_cast<double>(j) - 1 + -prev / (v - prev));
    prev = v;
  }
  return kNaN;
}

// Cyclic cross-correlation Σ_k a(k) b(k − L).
double correlate(const std::vector<double>& a, const std::vector<double>& b, int lag) {
  const int n = static_cast<int>(a.size());
  double c = 0;
  for (int k = 0; k < n; ++k) c += a[k] * b[((k - lag) % n + n) % n];
  return c;
}

std::vector<double> mean_removed(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x / static_cast<double>(v.size());
  std::vector<double> out;
  for (double x : v) out.push_back(x - m);
  return out;
}

struct MatchedValues {
  double lag = kNaN, strength = kNaN;
  int shift = 0;
};

MatchedValues matched_values(const Series& f, const Series& t) {
  MatchedValues m;
  const int n = static_cast<int>(f.size());
  if (n < 3 || t.size() != f.size()) return m;
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(f.value[k]) || !std::isfinite(t.value[k])) return m;
  const std::vector<double> fm = mean_removed(f.value), tm = mean_removed(t.value);
  int best = 0;
  for (int l = 1; l < n; ++l)
    if (correlate(fm, tm, l) > correlate(fm, tm, best)) best = l;
  const double cm = correlate(fm, tm, best - 1), c0 = correlate(fm, tm, best),
               cp = correlate(fm, tm, best + 1);
  const double den = cm - 2 * c0 + cp;
  double lag = best + (den < 0 ? 0.5 * (cm - cp) / den : 0.0);
  if (lag > 0.5 * n) lag -= n;
  m.lag = lag;
  m.shift = best > n / 2 ? best - n : best;
  double num = 0, norm = 0;
  for (int k = 0; k < n; ++k) {
    const double e = has_error(t.error[k]) ? t.error[k] : 0.0;
    num += f.value[k] * t.value[((k - best) % n + n) % n];
    norm += t.value[k] * t.value[k] - e * e;
  }
  m.strength = norm > 0 ? num / norm : kNaN;
  return m;
}

}  // namespace

Series row_of(const Field& f, std::size_t r) {
  Series s;
  if (f.axes.size() == 1 && r == 0) {
    s.value = f.value;
    s.error = f.error.empty() ? std::vector<double>(f.value.size(), kNaN) : f.error;
  } else if (f.axes.size() == 2 && r < f.axes[0].size()) {
    const std::size_t n = f.axes[1].size();
    for (std::size_t i = 0; i < n; ++i) {
      s.value.push_back(f.value[r * n + i]);
      s.error.push_back(f.error.empty() ? kNaN : f.error[r * n + i]);
    }
  }
  return s;
}

double redrawn_error(const std::vector<Series>& in,
                     const std::function<double(const std::vector<Series>&)>& f, int draws) {
  std::mt19937_64 gen(0x5eedc1a1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Series> d = in;
  std::vector<double> q;
  for (int i = 0; i < draws; ++i) {
    for (std::size_t a = 0; a < in.size(); ++a)
      for (std::size_t k = 0; k < in[a].size(); ++k)
        d[a].value[k] = in[a].value[k] + (has_error(in[a].error[k]) ? in[a].error[k] * normal(gen) : 0.0);
    const double v = f(d);
    if (std::isfinite(v)) q.push_back(v);
  }
  if (static_cast<int>(q.size()) < std::max(2, draws / 2)) return kNaN;
  // Half the central 68 % of the draws: the standard deviation of a normal number, and not blown up by the
  // tails of a ratio or a crossing whose denominator can come near zero.
  std::sort(q.begin(), q.end());
  auto quantile = [&](double p) {
    const double x = p * static_cast<double>(q.size() - 1);
    const std::size_t i = static_cast<std::size_t>(x);
    return i + 1 < q.size() ? q[i] + (x - i) * (q[i + 1] - q[i]) : q[i];
  };
  return 0.5 * (quantile(0.8413447) - quantile(0.1586553));
}

Number mean_of(const Series& s, const std::vector<std::size_t>& idx) {
  Number n{"", kNaN, kNaN, ""};
  if (idx.empty()) return n;
  double sum = 0, var = 0;
  for (std::size_t i : idx) {
    if (i >= s.size() || !std::isfinite(s.value[i])) return n;
    sum += s.value[i];
    var += s.error[i] * s.error[i];
  }
  const double c = static_cast<double>(idx.size());
  n.value = sum / c;
  n.error = std::sqrt(var) / c;
  return n;
}

Number window_mean(const Series& s, int k0, int k1) {
  std::vector<std::size_t> idx;
  const int n = static_cast<int>(s.size());
  if (n == 0) return {"", kNaN, kNaN, ""};
  for (int k = k0; k <= k1; ++k) idx.push_back(static_cast<std::size_t>(((k % n) + n) % n));
  return mean_of(s, idx);
}

double pixel_of(const Field& f) {
  if (auto it = f.attrs.find("pixel_m"); it != f.attrs.end()) return it->second;
  const auto& x = f.axes.back().coords;
  return x.size() > 1 ? x[1] - x[0] : kNaN;
}

std::vector<std::size_t> columns_at(const Field& f, double lo, double hi) {
  std::vector<std::size_t> cols;
  const double p = pixel_of(f);
  const auto& x = f.axes.back().coords;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::fabs(x[i]) - 0.5 * p >= lo - kEps && std::fabs(x[i]) + 0.5 * p <= hi + kEps) cols.push_back(i);
  return cols;
}

std::vector<std::size_t> far_columns(const Field& f, double from) {
  return columns_at(f, from, std::numeric_limits<double>::infinity());
}

Number contrast(const Series& s, const std::vector<std::size_t>& cols, const std::vector<std::size_t>& ref) {
  const Number a = mean_of(s, cols), b = mean_of(s, ref);
  return {"", a.value - b.value, std::hypot(a.error, b.error), ""};
}

Number depletion_range(const Field& profile, double contact, double far_from) {
  const Series s = row_of(profile, 0);
  const std::size_t centre = centre_column(profile);
  const double p = pixel_of(profile);
  const std::vector<std::size_t> far = far_columns(profile, far_from);
  auto f = [&](const std::vector<Series>& in) { return range_of(in[0], centre, p, contact, far); };
  const double r = f({s});
  return {"", r, std::isfinite(r) ? redrawn_error({s}, f) : kNaN, "m"};
}

Number deepest_contrast(const Field& profile, double contact, double far_from) {
  const Series s = row_of(profile, 0);
  const std::size_t centre = centre_column(profile), n = s.size();
  const Number base = mean_of(s, far_columns(profile, far_from));
  Number best{"", kNaN, kNaN, ""};
  for (std::size_t j = first_beyond(contact, pixel_of(profile)); j < n / 2; ++j) {
    const double v = both_sides(s, centre, j) - base.value;
    if (!(v >= best.value)) {
      const double e = 0.5 * std::hypot(s.error[(centre + j) % n], s.error[(centre + n - j) % n]);
      best = {"", v, std::hypot(e, base.error), ""};
    }
  }
  return best;
}

std::vector<std::size_t> visited_bins(const Field& force_mean) {
  std::vector<std::size_t> bins;
  for (std::size_t b = 1; b < force_mean.value.size(); ++b)
    if (!force_mean.error.empty() && has_error(force_mean.error[b])) bins.push_back(b);
  return bins;
}

Number curve_mean(const Field& force_mean, const Field* occupancy) {
  double sw = 0, swf = 0, var = 0;
  for (std::size_t b : visited_bins(force_mean)) {
    double w = 1;
    if (occupancy)
      w = b < occupancy->value.size() && std::isfinite(occupancy->value[b]) ? occupancy->value[b] : 0;
    sw += w;
    swf += w * force_mean.value[b];
    var += w * w * force_mean.error[b] * force_mean.error[b];
  }
  if (!(sw > 0)) return {"", kNaN, kNaN, force_mean.units};
  return {"", swf / sw, std::sqrt(var) / sw, force_mean.units};
}

Number bunching(const Field& occupancy, double width, double intruder_diameter, int bins) {
  const double uniform = bins * intruder_diameter / (0.5 * width);
  double s = 0, var = 0;
  for (int b = 1; b <= bins; ++b) {
    if (static_cast<std::size_t>(b) >= occupancy.value.size()) return {"", kNaN, kNaN, ""};
    s += occupancy.value[b];
    const double e = occupancy.error.empty() ? kNaN : occupancy.error[b];
    var += std::isfinite(e) ? e * e : 0.0;
  }
  return {"", s / uniform, std::sqrt(var) / uniform, "× a uniform pair"};
}

Matched matched_filter(const Series& f, const Series& t, bool errors) {
  const MatchedValues m = matched_values(f, t);
  Matched out;
  out.shift = m.shift;
  out.lag = {"", m.lag, kNaN, "windows"};
  out.strength = {"", m.strength, kNaN, ""};
  if (!errors || !std::isfinite(m.lag)) return out;
  out.lag.error =
      redrawn_error({f, t}, [](const std::vector<Series>& in) { return matched_values(in[0], in[1]).lag; });
  out.strength.error = redrawn_error(
      {f, t}, [](const std::vector<Series>& in) { return matched_values(in[0], in[1]).strength; });
  return out;
}

// The tables' numbers (force against phase and separation): slice means, harmonics, EOS against MD.
Number slice_mean(const Field& t, int bin, int k0, int k1) {
  Number n{"", kNaN, kNaN, t.units};
  if (t.axes.size() != 2 || bin < 0 || bin >= static_cast<int>(t.axes[0].size())) return n;
  const int slices = static_cast<int>(t.axes[1].size());
  double s = 0, v = 0;
  int count = 0;
  for (int k = k0; k <= k1; ++k) {
    const std::size_t i = t.offset({std::size_t(bin), std::size_t(((k % slices) + slices) % slices)});
    s += t.value[i];
    v += t.error.empty() ? kNaN : t.error[i] * t.error[i];
    ++count;
  }
  if (count) {
    n.value = s / count;
    n.error = std::sqrt(v) / count;
  }
  return n;
}

Harmonic first_harmonic(const Field& t, int bin, double offset) {
  Harmonic h;
  for (Number* n : {&h.mean, &h.amplitude, &h.phase, &h.peak}) *n = {"", kNaN, kNaN, t.units};
  h.phase.unit = "rad";
  if (t.axes.size() != 2 || bin < 0 || bin >= static_cast<int>(t.axes[0].size())) return h;
  const int n = static_cast<int>(t.axes[1].size());
  double c = 0, a = 0, b = 0, vc = 0, va = 0, vb = 0, cab = 0, cca = 0, ccb = 0;
  for (int k = 0; k < n; ++k) {
    const std::size_t i = t.offset({std::size_t(bin), std::size_t(k)});
    const double f = t.value[i], e2 = t.error.empty() ? kNaN : t.error[i] * t.error[i];
    const double phi = 2 * std::numbers::pi * (k + offset) / n, co = std::cos(phi), si = std::sin(phi);
    c += f / n;
    a += 2.0 / n * f * co;
    b += 2.0 / n * f * si;
    vc += e2 / (n * n);
    va += 4.0 / (n * n) * e2 * co * co;
    vb += 4.0 / (n * n) * e2 * si * si;
    cab += 4.0 / (n * n) * e2 * co * si;
    cca += 2.0 / (n * n) * e2 * co;
    ccb += 2.0 / (n * n) * e2 * si;
  }
  const double A = std::hypot(a, b);
  h.mean = {"", c, std::sqrt(vc), t.units};
  h.amplitude = {"", A, std::sqrt(std::max(0.0, (a * a * va + b * b * vb + 2 * a * b * cab))) / A, t.units};
  h.phase = {"", std::atan2(b, a),
             std::sqrt(std::max(0.0, b * b * va + a * a * vb - 2 * a * b * cab)) / (A * A), "rad"};
  const double cov_cA = (a * cca + b * ccb) / A;
  h.peak = {"", c + A, std::sqrt(std::max(0.0, vc + h.amplitude.error * h.amplitude.error + 2 * cov_cA)),
            t.units};
  return h;
}

Agreement eos_md_agreement(const Field& md, const Field& eos, int bin) {
  Agreement g;
  g.slope = {"", kNaN, kNaN, ""};
  g.correlation = {"", kNaN, kNaN, ""};
  g.chi2_per_slice = {"", kNaN, kNaN, ""};
  if (md.axes.size() != 2 || eos.axes.size() != 2 || md.value.size() != eos.value.size() || bin < 0 ||
      bin >= static_cast<int>(md.axes[0].size()))
    return g;
  std::vector<double> m, e, sm, se;
  for (std::size_t k = 0; k < md.axes[1].size(); ++k) {
    const std::size_t i = md.offset({std::size_t(bin), k});
    if (!std::isfinite(md.value[i]) || !std::isfinite(eos.value[i])) continue;
    m.push_back(md.value[i]);
    e.push_back(eos.value[i]);
    sm.push_back(md.error.empty() ? kNaN : md.error[i]);
    se.push_back(eos.error.empty() ? kNaN : eos.error[i]);
  }
  const std::size_t n = m.size();
  if (n < 3) return g;
  // Slope through the origin with errors in both: weights w = 1/(σ_E² + a² σ_M²), iterated, and the noise in
  // MD taken out of the denominator (Σ w (M² − σ_M²), regression calibration): without it a noisy MD force
  // biases the slope towards zero. A denominator ≤ 0 (MD consistent with zero) leaves the slope undefined.
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += m[k] * e[k];
    sxx += m[k] * m[k] - sm[k] * sm[k];
  }
  double a = sxx > 0 ? sxy / sxx : kNaN, wxx = 0, den = 0;
  for (int it = 0; it < 20 && std::isfinite(a); ++it) {
    double wy = 0;
    wxx = den = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double w = 1.0 / (se[k] * se[k] + a * a * sm[k] * sm[k]);
      wy += w * m[k] * e[k];
      wxx += w * m[k] * m[k];
      den += w * (m[k] * m[k] - sm[k] * sm[k]);
    }
    a = den > 0 ? wy / den : kNaN;
  }
  g.slope = {"", a, std::isfinite(a) ? std::sqrt(wxx) / den : kNaN, ""};
  double mm = 0, me = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mm += m[k] / n;
    me += e[k] / n;
  }
  double cxy = 0, cxx = 0, cyy = 0, chi2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    cxy += (m[k] - mm) * (e[k] - me);
    cxx += (m[k] - mm) * (m[k] - mm);
    cyy += (e[k] - me) * (e[k] - me);
    chi2 += std::pow(m[k] - e[k], 2) / (sm[k] * sm[k] + se[k] * se[k]);
  }
  const double r = cxy / std::sqrt(cxx * cyy);
  g.correlation = {"", r, n > 3 ? (1 - r * r) / std::sqrt(static_cast<double>(n) - 3) : kNaN, ""};
  g.chi2_per_slice = {"", chi2 / n, std::sqrt(2.0 / n), ""};
  return g;
}

}  // namespace vb::stats
