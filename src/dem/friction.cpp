// Friction and rotation (issue 25): what the step does when some pair type or the floor has μ > 0. The
// tangential law is dem/contact.hpp's; each pair contact's spring is kept in history_
// (dem/contact_history.hpp), each floor contact's in Particles::xi_floor.
//
// Lever arms: a pair's contact point is the middle of the overlap, l_i = r_i − δ/2 and l_j = r_j − δ/2 from
// the centres, so l_i + l_j = r and the contact's torques cancel the orbital torque of its tangential force:
// the total angular momentum changes only by round-off in a collision without gravity or floor. A floor
// contact is at the floor's surface, l = r − δ.
//
// Energy: the tangential force's power on the pair is F_t v_t and the spring's power k_t ξ ξ', so the contact
// dissipates −F_t v_t − k_t ξ Δξ/dt (Δξ this step's change of the spring, truncation included): γ_t v_t²
// while it sticks, as the normal dashpot's (k δ − F_n) v_n = γ v_n², and about μ |F_n| |v_t| while it slides.
// (The difference quotient of ½ k_t ξ² instead would add ½ k_t v_t² dt per sticking step, an O(dt) term as
// large as the dashpot's at t_c/dt = 50.)
#include <cmath>

#include "dem/world.hpp"

namespace vb::dem {

void World::init_rotation(const std::vector<ParticleInit>& init) {
  if (!params_.friction()) return;
  if (params_.integrator == Integrator::Gear5)
    throw Error(
        "world: friction needs run.integrator = velocity_verlet (Gear's predictor–corrector here has no "
        "rotation)");
  const std::size_t n = init.size();
  for (auto* v : {&p_.omega, &p_.alpha, &p_.theta, &p_.inv_inertia, &p_.xi_floor}) v->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    p_.omega[i] = init[i].omega;
    p_.inv_inertia[i] = 2.0 / (p_.mass[i] * p_.radius[i] * p_.radius[i]);  // I = ½ m r²
  }
}

// Stage 1's rotation: [the previous step's second half kick,] half kick, turn, torques reset; the two
// additions of the translational sweep in the same order.
void World::rotation_drift(bool pending_kick) {
  const double h = half_dt_, dt = params_.dt;
  double* __restrict om = p_.omega.data();
  double* __restrict al = p_.alpha.data();
  double* __restrict th = p_.theta.data();
  const Index n = p_.size();
  for (Index i = 0; i < n; ++i) {
    double w = om[i];
    if (pending_kick) w += h * al[i];
    w += h * al[i];
    om[i] = w;
    th[i] += dt * w;
    al[i] = 0.0;
  }
}

void World::rotation_kick() {
  const double h = half_dt_;
  for (Index i = 0; i < p_.size(); ++i) p_.omega[i] += h * p_.alpha[i];
}

// Stages 3 and 4 with friction, the positions at step at_step: the floor, then the touching pairs of both
// lists in list order.
void World::friction_forces(std::int64_t at_step) {
  history_.begin_pass();
  floor_at(at_step, floor_z_, floor_vz_);
  FloorSums s{.worst = step_worst_.ratio, .wi = step_worst_.i, .wj = step_worst_.j};
  const auto& cand = nl_.floor_candidates();
  if (effects_.ledger)
    friction_floor<true>(cand.data(), cand.size(), s);
  else
    friction_floor<false>(cand.data(), cand.size(), s);
  if (effects_.ledger)
    commit_floor<true>(s);
  else
    commit_floor<false>(s);
  find_pairs();
  kernels::Worst worst = step_worst_;
  double diss = 0;
  if (effects_.ledger)
    friction_pair_lists<true>(worst, diss);
  else
    friction_pair_lists<false>(worst, diss);
  step_worst_ = worst;
  if (effects_.ledger) ledger_.dissipated += params_.dt * diss;
}

template <bool kLedger>
void World::friction_pair_lists(kernels::Worst& worst, double& diss) {
  if (uniform_small_)
    friction_host_pairs<kLedger>(worst, diss);
  else
    friction_pairs<kLedger, false>(0, worst, diss);
  if (effects_.intruder_impulse)
    friction_pairs<kLedger, true>(1, worst, diss);
  else
    friction_pairs<kLedger, false>(1, worst, diss);
}

// The floor's normal law and tangential law for the candidates touching it; a candidate not touching it
// loses its spring (every particle that touched the floor at the last pass is a candidate).
template <bool kLedger>
void World::friction_floor(const Index* cand, std::size_t count, FloorSums& s) {
  const bool clip = params_.clip_tensile;
  const double zb = floor_z_, vb = floor_vz_, dt = params_.dt;
  const double* __restrict z = p_.z.data();
  const double* __restrict vx = p_.vx.data();
  const double* __restrict vz = p_.vz.data();
  double* __restrict ax = p_.ax.data();
  double* __restrict az = p_.az.data();
  const double* __restrict om = p_.omega.data();
  double* __restrict al = p_.alpha.data();
  double* __restrict xf = p_.xi_floor.data();
  const double* __restrict rad = p_.radius.data();
  const double* __restrict im = p_.inv_mass.data();
  const double* __restrict ii = p_.inv_inertia.data();
  const std::uint8_t* __restrict species = p_.species.data();
  for (std::size_t u = 0; u < count; ++u) {
    const Index i = cand[u];
    const double ov = rad[i] - (z[i] - zb);
    if (ov <= 0.0) {
      xf[i] = 0.0;
      continue;
    }
    const PairCoeffs& c = params_.floor[species[i]];
    const double vrel = vz[i] - vb;
    const double f = normal_force(ov, vrel, c.stiffness, c.damping, clip);
    // n = (0, 1) from the floor to the particle, t = (−1, 0); the floor moves only along z.
    const double l = rad[i] - ov, vt = -vx[i] - om[i] * l, xi0 = xf[i];
    const TangentialForce tf =
        tangential_force(xi0, vt, f, c.tangential_stiffness, c.tangential_damping, c.friction, dt);
    xf[i] = tf.xi;
    ax[i] -= tf.f * im[i];
    az[i] += f * im[i];
    al[i] -= l * tf.f * ii[i];
    s.note(ov * c.inv_dmin, i);
    if constexpr (kLedger) {
      s.impulse += f;
      s.work += f * vb;
      s.diss +=
          (c.stiffness * ov - f) * vrel - tf.f * vt - c.tangential_stiffness * tf.xi * (tf.xi - xi0) / dt;
    }
  }
}

// The touching pairs of list l: the normal law along n (from j to i) and the tangential law along
// t = (−n_z, n_x), each contact's spring from history_.
template <bool kLedger, bool kImpulse>
void World::friction_pairs(int l, kernels::Worst& worst, double& diss) {
  const PairList& pl = l == 0 ? nl_.small_pairs() : nl_.large_pairs();
  const NearList& near = near_.list[l];
  const double w = params_.width, dt = params_.dt;
  const bool clip = params_.clip_tensile;
  const double* __restrict x = p_.x.data(), * __restrict z = p_.z.data();
  const double* __restrict vx = p_.vx.data(), * __restrict vz = p_.vz.data();
  double* __restrict ax = p_.ax.data(), * __restrict az = p_.az.data();
  const double* __restrict om = p_.omega.data();
  double* __restrict al = p_.alpha.data();
  const double* __restrict rad = p_.radius.data(), * __restrict im = p_.inv_mass.data();
  const double* __restrict ii = p_.inv_inertia.data();
  const PairCoeffs* __restrict coeffs = params_.pair.data();
  double* __restrict xs = history_.xi(l);
  std::uint64_t* __restrict st = history_.stamp(l);
  const std::uint64_t now = history_.pass();
  double worst_l = worst.ratio, diss_l = 0;
  Index wi_l = worst.i, wj_l = worst.j;
  for (std::size_t t = 0; t < near.touching; ++t) {
    const std::uint32_t k = near.touch[t], q = near.q[k];
    const Index i = near.i[k], j = near.j[k];
    const ContactGeometry g = contact_geometry(min_image(x[i] - x[j], w), z[i] - z[j], rad[i] + rad[j]);
    const double nx = g.nx, nz = g.nz, ov = g.overlap;
    const double dvx = vx[i] - vx[j], dvz = vz[i] - vz[j];
    const double vn = dvx * nx + dvz * nz;
    const PairCoeffs& c = coeffs[pl.type[q]];
    const double f = normal_force(ov, vn, c.stiffness, c.damping, clip);
    const double li = rad[i] - 0.5 * ov, lj = rad[j] - 0.5 * ov;
    const double vt = -dvx * nz + dvz * nx - (om[i] * li + om[j] * lj);
    const double xi0 = st[q] + 1 == now ? xs[q] : 0.0;
    const TangentialForce tf =
        tangential_force(xi0, vt, f, c.tangential_stiffness, c.tangential_damping, c.friction, dt);
    xs[q] = tf.xi;
    st[q] = now;
    const double fx = f * nx - tf.f * nz, fz = f * nz + tf.f * nx;
    ax[i] += fx * im[i];
    az[i] += fz * im[i];
    ax[j] -= fx * im[j];
    az[j] -= fz * im[j];
    al[i] -= li * tf.f * ii[i];
    al[j] -= lj * tf.f * ii[j];
    const double ratio = ov * c.inv_dmin;
    if (ratio > worst_l) {
      worst_l = ratio;
      wi_l = i;
      wj_l = j;
    }
    if constexpr (kLedger)
      diss_l += (c.stiffness * ov - f) * vn - tf.f * vt - c.tangential_stiffness * tf.xi * (tf.xi - xi0) / dt;
    if constexpr (kImpulse) {
      const std::int32_t s = pl.slot[q];  // the force on the large particle j is −fx
      if (s >= 0) impulse_x_[s] -= dt * fx;
    }
  }
  worst = {worst_l, wi_l, wj_l};
  diss += diss_l;
}

// Host–host contacts of one species with friction in two passes, as host_pair_loop: the forces element-wise
// over the touching pairs (kernels::host_friction_contacts, which vectorises), then added in list order.
template <bool kLedger>
void World::friction_host_pairs(kernels::Worst& worst, double& diss) {
  const NearList& near = near_.list[0];
  const std::size_t n = near.touching;
  if (contact_dw_.size() < n) {
    for (auto& v : contact_dv_) v.resize(n + n / 2);
    for (auto& v : contact_xi_) v.resize(n + n / 2);
    contact_dw_.resize(n + n / 2);
  }
  // The springs gathered from the Verlet list's positions, and scattered back after the kernel.
  double* __restrict xs = history_.xi(0);
  std::uint64_t* __restrict st = history_.stamp(0);
  const std::uint64_t now = history_.pass();
  double* __restrict xi0 = contact_xi_[0].data();
  double* __restrict xi1 = contact_xi_[1].data();
  for (std::size_t t = 0; t < n; ++t) {
    const std::uint32_t q = near.q[near.touch[t]];
    xi0[t] = st[q] + 1 == now ? xs[q] : 0.0;
  }
  kernels::HostContactsIn c = host_contacts_in();
  c.touch = near.touch.data();
  c.n = n;
  const PairCoeffs& pc = params_.pair[0];
  const kernels::HostFrictionIn in{.c = c,
                                   .omega = p_.omega.data(),
                                   .xi0 = xi0,
                                   .radius = rad_small_,
                                   .kt = pc.tangential_stiffness,
                                   .gt = pc.tangential_damping,
                                   .mu = pc.friction,
                                   .inv_inertia = 2.0 / (params_.species[0].mass * rad_small_ * rad_small_),
                                   .dt = params_.dt};
  double* d = kLedger ? contact_dv_[3].data() : nullptr;
  kernels::host_friction_contacts(in, contact_dv_[0].data(), contact_dv_[1].data(), contact_dw_.data(),
                                  contact_dv_[2].data(), d, xi1);
  for (std::size_t t = 0; t < n; ++t) {
    const std::uint32_t q = near.q[near.touch[t]];
    xs[q] = xi1[t];
    st[q] = now;
  }
  kernels::add_host_friction(near.touch.data(), n, near.i.data(), near.j.data(), contact_dv_[0].data(),
                             contact_dv_[1].data(), contact_dw_.data(), contact_dv_[2].data(), d,
                             p_.ax.data(), p_.az.data(), p_.alpha.data(), worst, &diss);
}

// ½ I ω² of every disk and ½ k_t ξ² of every live spring (J).
double World::rotation_energy() const {
  if (!p_.rotates()) return 0.0;
  double e = 0;
  for (Index i = 0; i < p_.size(); ++i) {
    e += 0.5 * p_.omega[i] * p_.omega[i] / p_.inv_inertia[i];
    if (p_.xi_floor[i] != 0.0) {
      const double kt = params_.floor[p_.species[i]].tangential_stiffness;
      e += 0.5 * kt * p_.xi_floor[i] * p_.xi_floor[i];
    }
  }
  for (int l = 0; l < 2; ++l) {
    const PairList& pl = l == 0 ? nl_.small_pairs() : nl_.large_pairs();
    history_.for_each_live(l, [&](std::size_t q, double xi) {
      e += 0.5 * params_.pair[pl.type[q]].tangential_stiffness * xi * xi;
    });
  }
  return e;
}

double World::angular_momentum() const {
  double L = 0;
  for (Index i = 0; i < p_.size(); ++i) {
    L += p_.mass[i] * (p_.x[i] * p_.vz[i] - p_.z[i] * p_.vx[i]);
    if (p_.rotates()) L += p_.omega[i] / p_.inv_inertia[i];
  }
  return L;
}

void World::save_rotation(ByteWriter& w) const {
  for (const auto* v : {&p_.omega, &p_.alpha, &p_.theta, &p_.xi_floor}) w.put_vec(*v);
  history_.save(w);
}

void World::load_rotation(ByteReader& r) {
  for (auto* v : {&p_.omega, &p_.alpha, &p_.theta, &p_.xi_floor}) {
    *v = r.get_vec<double>();
    if (v->size() != p_.species.size()) r.fail("rotation array of the wrong length");
  }
  history_.load(r, nl_);
  for (Index k = 0; k < p_.size(); ++k) p_.inv_inertia[k] = 2.0 / (p_.mass[k] * p_.radius[k] * p_.radius[k]);
}

}  // namespace vb::dem
