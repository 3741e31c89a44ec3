// Gear's sixth-value (fifth-order) predictor–corrector for x'' = a(x, x'), the classic integrator of granular
// DEM (Allen & Tildesley, Computer Simulation of Liquids, app. E; Pöschel & Schwager, Computational Granular
// Dynamics, ch. 2). State per coordinate: scaled derivatives r_k = dt^k/k! x^(k), k = 0..5 (r0 = x, r1 = v
// dt).
//   predict:  r_k ← Σ_{j≥k} C(j, k) r_j             (Taylor step, Pascal's triangle)
//   evaluate: a at the predicted x and v;  Δ = a dt²/2 − r2
//   correct:  r_k ← r_k + c_k Δ,  c = (3/20, 251/360, 1, 11/18, 1/6, 1/60)
// c0 = 3/20 rather than 3/16 because the force depends on the velocity (the dashpot).
#include <cmath>

#include "dem/world.hpp"

namespace vb::dem {
namespace {
constexpr double kC0 = 3.0 / 20, kC1 = 251.0 / 360, kC3 = 11.0 / 18, kC4 = 1.0 / 6, kC5 = 1.0 / 60;
}

void World::gear_start() {
  const auto n = static_cast<std::size_t>(p_.size());
  for (auto& g : gear_) g.assign(n, 0.0);
  const double s2 = 0.5 * params_.dt * params_.dt;
  for (std::size_t i = 0; i < n; ++i) {
    gear_[0][i] = s2 * p_.ax[i];
    gear_[4][i] = s2 * p_.az[i];
  }
}

bool World::gear_predict() {
  const double dt = params_.dt, w = params_.width, hw = 0.5 * w, g = params_.gravity;
  const double lim2 = 0.25 * params_.skin * params_.skin;
  const double* x0 = nl_.x0().data();
  const double* z0 = nl_.z0().data();
  bool moved = false;
  for (Index i = 0; i < p_.size(); ++i) {
    double* pos[2] = {&p_.x[i], &p_.z[i]};
    double* vel[2] = {&p_.vx[i], &p_.vz[i]};
    for (int d = 0; d < 2; ++d) {
      double& r2 = gear_[4 * d][i];
      double& r3 = gear_[4 * d + 1][i];
      double& r4 = gear_[4 * d + 2][i];
      const double r5 = gear_[4 * d + 3][i];
      const double r1 = *vel[d] * dt;
      *pos[d] += r1 + r2 + r3 + r4 + r5;
      *vel[d] = (r1 + 2 * r2 + 3 * r3 + 4 * r4 + 5 * r5) / dt;
      r2 += 3 * r3 + 6 * r4 + 10 * r5;
      r3 += 4 * r4 + 10 * r5;
      r4 += 5 * r5;
    }
    double& x = p_.x[i];
    x = x >= w ? x - w : (x < 0.0 ? x + w : x);
    p_.ax[i] = 0.0;
    p_.az[i] = -g;
    double dx = x - x0[i];
    dx = dx > hw ? dx - w : (dx < -hw ? dx + w : dx);
    const double dz = p_.z[i] - z0[i];
    moved |= !(dx * dx + dz * dz <= lim2);
  }
  return moved;
}

void World::gear_correct() {
  const double dt = params_.dt, s2 = 0.5 * dt * dt, w = params_.width;
  for (Index i = 0; i < p_.size(); ++i) {
    double* pos[2] = {&p_.x[i], &p_.z[i]};
    double* vel[2] = {&p_.vx[i], &p_.vz[i]};
    const double acc[2] = {p_.ax[i], p_.az[i]};
    for (int d = 0; d < 2; ++d) {
      double& r2 = gear_[4 * d][i];
      const double delta = s2 * acc[d] - r2;
      *pos[d] += kC0 * delta;
      *vel[d] += kC1 * delta / dt;
      r2 += delta;
      gear_[4 * d + 1][i] += kC3 * delta;
      gear_[4 * d + 2][i] += kC4 * delta;
      gear_[4 * d + 3][i] += kC5 * delta;
    }
    double& x = p_.x[i];
    x = x >= w ? x - w : (x < 0.0 ? x + w : x);
  }
}

}  // namespace vb::dem
