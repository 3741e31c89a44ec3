#pragma once
// Normal linear spring-dashpot contact law as small pure functions (PHYSICS.md §2).
//
// Derivation: for the relative coordinate of a pair, m_eff δ'' = −k δ − γ δ' while in contact (force
// unclipped). With ω0² = k/m_eff and β = γ/(2 m_eff) the solution is a damped oscillation of frequency ω_d =
// √(ω0² − β²); contact ends after half a period, t_c = π/ω_d, and the outgoing speed is the incoming one
// times e = exp(−β t_c). Solving for γ given e:  γ = −2 ln(e) √(m_eff k) / √(π² + ln² e).
// Because γ depends on m_eff, each pair type needs its own γ to have the same e.
#include <cmath>
#include <numbers>

namespace vb::dem {

struct PairCoeffs {
  double stiffness = 0;     // N/m
  double damping = 0;       // kg/s (γ)
  double m_eff = 0;         // kg
  double restitution = 0;   // e implied by (k, γ, m_eff); 0 if overdamped
  double contact_time = 0;  // s, t_c; infinite if overdamped
  double inv_dmin = 0;      // 1/m, 1 / (smaller diameter of the pair), for overlap ratios
  // Tangential law (tangential_force below); friction = 0: frictionless, the tangential path is not run.
  double friction = 0;              // μ, Coulomb limit |F_t| ≤ μ |F_n|
  double tangential_stiffness = 0;  // N/m, k_t
  double tangential_damping = 0;    // kg/s, γ_t
};

// γ giving restitution e for a pair of effective mass m_eff (kg) and stiffness k (N/m).
inline double damping_for_restitution(double e, double m_eff, double k) {
  const double le = std::log(e);
  return -2.0 * le * std::sqrt(m_eff * k) / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
}

// Critical damping 2√(k m_eff): at or above it a pair never separates by itself (overdamped).
inline double critical_damping(double m_eff, double k) {
  return 2.0 * std::sqrt(k * m_eff);
}

inline bool overdamped(double gamma, double m_eff, double k) {
  return gamma >= critical_damping(m_eff, k);
}

// t_c = π / √(k/m_eff − (γ/2m_eff)²); +inf when overdamped.
inline double contact_time(double gamma, double m_eff, double k) {
  const double beta = gamma / (2.0 * m_eff);
  const double wd2 = k / m_eff - beta * beta;
  return wd2 > 0 ? std::numbers::pi / std::sqrt(wd2) : INFINITY;
}

// The time scale the step must resolve for a pair: t_c, but at most 1.2 π/ω0 (ω0 = √(k/m_eff)). Why: as γ
// approaches critical damping (e → 0) t_c = π/ω_d diverges while velocity Verlet still integrates the spring
// at ω0 (stable only for ω0 dt < 2) and the dashpot at γ/m_eff ≤ 2 ω0; bounding dt by t_c alone lets e =
// 1e-300 take a step of 10/ω0, which blows up in three steps. The factor 1.2 leaves every pair with e ≥ 0.13
// at its t_c (t_c/(π/ω0) = 1/√(1 − ζ²), ζ = −ln e/√(π² + ln² e)), so those scenes keep their dt bit for bit,
// and at the stability floor t_c/dt = 3 it still gives ω0 dt ≤ 1.26.
inline double step_time_scale(double gamma, double m_eff, double k) {
  return std::fmin(contact_time(gamma, m_eff, k), 1.2 * std::numbers::pi * std::sqrt(m_eff / k));
}

inline double restitution_for_damping(double gamma, double m_eff, double k) {
  const double tc = contact_time(gamma, m_eff, k);
  return std::isfinite(tc) ? std::exp(-gamma * tc / (2.0 * m_eff)) : 0.0;
}

// Largest overlap of a head-on impact at relative speed v (m/s), from the damped oscillator solution:
// δ(t) = (v/ω_d) e^{−βt} sin(ω_d t), maximal where tan(ω_d t) = ω_d/β.
inline double impact_max_overlap(double v, double gamma, double m_eff, double k) {
  const double beta = gamma / (2.0 * m_eff);
  const double wd = std::sqrt(k / m_eff - beta * beta);
  const double t = std::atan2(wd, beta) / wd;
  return v / wd * std::exp(-beta * t) * std::sin(wd * t);
}

inline PairCoeffs make_pair(double k, double gamma, double m_eff, double d_min) {
  PairCoeffs c;
  c.stiffness = k;
  c.damping = gamma;
  c.m_eff = m_eff;
  c.contact_time = contact_time(gamma, m_eff, k);
  c.restitution = restitution_for_damping(gamma, m_eff, k);
  c.inv_dmin = 1.0 / d_min;
  return c;
}

// Separation dx along the periodic x (width w) made minimum-image, for |dx| < w: selects, exact and
// branch-free.
inline double min_image(double dx, double w) {
  const double hw = 0.5 * w;
  dx = dx > hw ? dx - w : dx;
  return dx < -hw ? dx + w : dx;
}

// Contact geometry of a pair touching at centre separation (dx, dz), radius sum rs: distance r, unit normal
// n = (dx, dz)/r (from j to i; 1/r once, as the force loops have always computed it) and overlap rs − r.
struct ContactGeometry {
  double r, nx, nz, overlap;
};
inline ContactGeometry contact_geometry(double dx, double dz, double rs) {
  const double r = std::sqrt(dx * dx + dz * dz);
  const double inv_r = 1.0 / r;
  return {r, dx * inv_r, dz * inv_r, rs - r};
}

// Normal force magnitude along n (positive = repulsive) for overlap δ (m) and normal approach
// v_n = (v_i − v_j)·n (m/s, negative when approaching). Unclipped by default: the closed form above assumes
// it.
inline double normal_force(double overlap, double vn, double k, double gamma, bool clip_tensile) {
  const double f = k * overlap - gamma * vn;
  return (clip_tensile && f < 0.0) ? 0.0 : f;
}

// Tangential law of the Cundall–Strack kind (PHYSICS.md §2b), for disks that rotate (I = ½ m r²).
//
// A contact keeps ξ, the tangential displacement accumulated over its life (m), along the contact's tangent
// t = (−n_z, n_x). Each step ξ ← ξ + v_t dt, with v_t the tangential velocity of i's contact point relative
// to j's; the trial force on i along t is F_t = −k_t ξ − γ_t v_t. Past the Coulomb limit, |F_t| > μ |F_n|,
// the contact slides: F_t = ±μ |F_n| and the spring is truncated to the length that gives it, ξ = −(F_t + γ_t
// v_t)/k_t (LAMMPS gran/hooke/history's rule). Being a scalar in the tangent frame, ξ turns with the contact.
//
// Why the defaults k_t = k/3, γ_t = γ/3: the tangential motion of a contact point has the effective mass m_t
// with 1/m_t = 1/m_i + 1/m_j + l_i²/I_i + l_j²/I_j = 3/m_eff for disks (l = r, I = ½ m r²), and m/3 on the
// floor. With k_t/m_t = k/m_eff and γ_t/m_t = γ/m_eff the tangential oscillator has the normal one's
// frequency and damping: the step that resolves t_c resolves it, and while a contact sticks ξ = (v_t0/v_n0) δ
// exactly, so F_t/F_n = −(v_t0/v_n0)/3 is constant: an impact sticks throughout when |v_t0/v_n0| ≤ 3μ and
// leaves with v_t = −e v_t0 (tangential restitution e), and slides throughout when it is larger. (LAMMPS's
// 2/7 and 1/2 are the sphere's version of the same argument for k_t, with I = 2/5 m r².)
struct TangentialForce {
  double f;      // N, along t on i (−f on j)
  double xi;     // m, the spring's length after this step
  bool sliding;  // the Coulomb limit was reached
};
inline TangentialForce tangential_force(double xi, double vt, double fn, double kt, double gt, double mu,
                                        double dt) {
  xi += vt * dt;
  const double f = -kt * xi - gt * vt;
  const double limit = mu * std::fabs(fn);
  const double fs = std::copysign(limit, f);
  // Selects, not branches: the host kernel (dem/kernels.cpp) runs this element-wise over many contacts.
  const bool sliding = std::fabs(f) > limit;
  return {sliding ? fs : f, sliding ? -(fs + gt * vt) / kt : xi, sliding};
}

// The effective mass of a contact point's tangential motion: m_eff/3 for two disks, m/3 against the floor.
inline double tangential_mass(double m_eff) {
  return m_eff / 3.0;
}

}  // namespace vb::dem
