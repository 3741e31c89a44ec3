// Student's t and the normal quantile for the claims' significance (claims.hpp): the t CDF from the
// regularized incomplete beta function, and t converted to the normal-equivalent z of the same tail.
#include <cmath>
#include <limits>
#include <numbers>

#include "stats/claims.hpp"

namespace vb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Beyond this many degrees of freedom t is normal to better than 1e-6 in the tail probabilities used here,
// and the continued fraction would need O(√ν) terms.
constexpr double kNormalDof = 1e6;

// The continued fraction of the incomplete beta function (modified Lentz; Numerical Recipes §6.4), which
// converges quickly for x < (a + 1)/(a + b + 2).
double beta_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  auto guard = [](double v) { return std::fabs(v) < kTiny ? kTiny : v; };
  double c = 1, d = 1 / guard(1 - qab * x / qap), h = d;
  for (int m = 1; m <= 2000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 / guard(1 + aa * d);
    c = guard(1 + aa / c);
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 / guard(1 + aa * d);
    c = guard(1 + aa / c);
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEps) break;
  }
  return h;
}

// P(T > |t|) for Student's t with ν degrees of freedom: ½ I_{ν/(ν+t²)}(ν/2, ½).
double t_tail(double t, double nu) {
  return 0.5 * regularized_beta(nu / 2, 0.5, nu / (nu + t * t));
}

}  // namespace

double regularized_beta(double a, double b, double x) {
  if (std::isnan(x) || !(a > 0) || !(b > 0)) return kNaN;
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(a, b, x) / a;
  return 1 - front * beta_fraction(b, a, 1 - x) / b;
}

double student_t_cdf(double t, double nu) {
  if (std::isnan(t) || !(nu > 0)) return kNaN;
  if (nu > kNormalDof) return 0.5 * std::erfc(-t / std::numbers::sqrt2);
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double tail = t_tail(t, nu);
  return t > 0 ? 1 - tail : tail;
}

double normal_quantile(double p) {
  if (!(p > 0) || !(p < 1)) return p == 0 ? -kInf : (p == 1 ? kInf : kNaN);
  // Acklam's rational approximation (relative error 1.15e-9), then one Halley step on erfc to full precision.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1 - kLow) {
    const double q = std::sqrt(-2 * std::log(p < kLow ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > kLow) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double t_to_z(double t, double nu) {
  if (std::isnan(t) || std::isnan(nu) || !(nu > 0)) return kNaN;
  if (nu > kNormalDof || std::isinf(t)) return t;
  // From the tail, not the CDF, so a large t keeps its precision.
  const double tail = t_tail(t, nu);
  if (tail <= 0) return t > 0 ? 37.5 : -37.5;  // below the smallest double's quantile
  const double z = -normal_quantile(tail);
  return t >= 0 ? z : -z;
}

}  // namespace vb::stats
