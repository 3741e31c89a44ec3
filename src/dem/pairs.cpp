// Stage 4 of the step, pair_forces: which listed pairs touch (from the near lists, dem/near_list.hpp), then
// their forces, summed in the order of the Verlet list.
#include <Eigen/Core>
#include <cmath>

#include "dem/kernels.hpp"
#include "dem/world.hpp"

namespace vb::dem {

void World::pair_forces() {
  find_pairs();
  if (effects_.ledger) {
    if (effects_.intruder_impulse)
      pair_forces<true, true>();
    else
      pair_forces<true, false>();
  } else {
    if (effects_.intruder_impulse)
      pair_forces<false, true>();
    else
      pair_forces<false, false>();
  }
}

// The touching pairs of this step, into near_.list[·].touch: from the near lists while their bound holds,
// else from the Verlet lists (which also makes new near lists and a new bound).
void World::find_pairs() {
  if (near_.left > 0 && tuning_.near_lists && !near_.seg.on) {
    --near_.left;
    for (int l = 0; l < 2; ++l) near_.list[l].find_touching(pairs_in(l, nullptr, nullptr, 0));
    return;
  }
  ++counters_.near_refreshes;
  for (int l = 0; l < 2; ++l) refresh_near(l);
  near_.seg.on = false;
  set_near_bound(max_speed2(0, p_.size()));
}

// The positions and radii a pass over list l reads (the small–small list of one species needs no radii).
kernels::PairsIn World::pairs_in(int l, const Index* i, const Index* j, std::size_t n) const {
  const bool uniform = l == 0 && uniform_small_;
  return {.i = i,
          .j = j,
          .n = n,
          .x = p_.x.data(),
          .z = p_.z.data(),
          .radius = uniform ? nullptr : p_.radius.data(),
          .rs = 2.0 * rad_small_,
          .width = params_.width};
}

// Verlet list l (small–small, then the pairs with a large particle) as a pass's input.
kernels::PairsIn World::verlet_in(int l) const {
  const PairList& pl = l == 0 ? nl_.small_pairs() : nl_.large_pairs();
  return pairs_in(l, pl.i.data(), pl.j.data(), pl.size());
}

// Near list l made afresh from its Verlet list, with the pairs touching now.
void World::refresh_near(int l) {
  near_.list[l].refresh(verlet_in(l), near_margin());
  counters_.near_pairs = near_.pairs();
}

double World::max_speed2(Index b, Index e) const {
  return e <= b ? 0.0
                : (Eigen::Map<const Eigen::ArrayXd>(p_.vx.data() + b, e - b).square() +
                   Eigen::Map<const Eigen::ArrayXd>(p_.vz.data() + b, e - b).square())
                      .maxCoeff();
}

// The near lists of the staged step (and the large particles' list of the tiled one) share one bound, from
// the fastest particle now (v2, its squared half-step speed), which is also the sweep's speed check.
void World::set_near_bound(double v2) {
  near_.set_bound(near_bound(v2, near_margin(), params_.dt));
}

// The contact of each touching pair: the law of dem/contact.hpp along the minimum-image normal, with the
// coefficients of the pair's type.
template <bool kLedger, bool kImpulse>
void World::pair_loop(const PairList& l, const NearList& near, kernels::Worst& worst, double& diss) {
  const double w = params_.width, dt = params_.dt;
  const bool clip = params_.clip_tensile;
  const double* __restrict x = p_.x.data();
  const double* __restrict z = p_.z.data();
  const double* __restrict vx = p_.vx.data();
  const double* __restrict vz = p_.vz.data();
  double* __restrict ax = p_.ax.data();
  double* __restrict az = p_.az.data();
  const double* __restrict rad = p_.radius.data();
  const double* __restrict im = p_.inv_mass.data();
  const PairCoeffs* __restrict coeffs = params_.pair.data();
  const Index* __restrict ni = near.i.data();
  const Index* __restrict nj = near.j.data();
  const std::uint32_t* __restrict nq = near.q.data();
  const std::uint32_t* __restrict touch = near.touch.data();
  const std::uint8_t* __restrict pt = l.type.data();
  const std::int32_t* __restrict slot = l.slot.data();
  double worst_l = worst.ratio, diss_l = 0;
  Index wi_l = worst.i, wj_l = worst.j;
  for (std::size_t t = 0; t < near.touching; ++t) {
    const std::uint32_t k = touch[t];
    const Index i = ni[k], j = nj[k];
    const ContactGeometry g = contact_geometry(min_image(x[i] - x[j], w), z[i] - z[j], rad[i] + rad[j]);
    const double nx = g.nx, nz = g.nz, ov = g.overlap;
    const double vn = (vx[i] - vx[j]) * nx + (vz[i] - vz[j]) * nz;
    const PairCoeffs& c = coeffs[pt[nq[k]]];
    const double f = normal_force(ov, vn, c.stiffness, c.damping, clip);
    const double fx = f * nx, fz = f * nz;
    ax[i] += fx * im[i];
    az[i] += fz * im[i];
    ax[j] -= fx * im[j];
    az[j] -= fz * im[j];
    const double ratio = ov * c.inv_dmin;
    if (ratio > worst_l) {
      worst_l = ratio;
      wi_l = i;
      wj_l = j;
    }
    if constexpr (kLedger) diss_l += (c.stiffness * ov - f) * vn;
    if constexpr (kImpulse) {
      // The force on the large particle j is −fx; slot ≥ 0 only for host–intruder pairs.
      const std::int32_t s = slot[nq[k]];
      if (s >= 0) impulse_x_[s] -= dt * fx;
    }
  }
  worst = {worst_l, wi_l, wj_l};
  diss += diss_l;
}

// Host–host contacts of one species in two passes: their forces computed element-wise over the touching pairs
// (a loop that vectorises, kernels::host_contacts), then added to the accelerations in list order — the
// additions of the scalar loop in the same order, so the same bits.
template <bool kLedger>
void World::host_pair_loop(kernels::Worst& worst, double& diss) {
  const NearList& near = near_.list[0];
  const std::size_t n = near.touching;
  if (contact_dv_[0].size() < n)
    for (auto& v : contact_dv_) v.resize(n + n / 2);
  kernels::HostContactsIn in = host_contacts_in();
  in.touch = near.touch.data();
  in.n = n;
  kernels::host_contacts(in, contact_dv_[0].data(), contact_dv_[1].data(), contact_dv_[2].data(),
                         kLedger ? contact_dv_[3].data() : nullptr);
  kernels::add_host_contacts(near.touch.data(), n, near.i.data(), near.j.data(), contact_dv_[0].data(),
                             contact_dv_[1].data(), contact_dv_[2].data(),
                             kLedger ? contact_dv_[3].data() : nullptr, p_.ax.data(), p_.az.data(), worst,
                             &diss);
}

// The host contacts' input over the small–small near list (touch and n left for the caller).
kernels::HostContactsIn World::host_contacts_in() const {
  const PairCoeffs& c = params_.pair[0];
  return {.touch = nullptr,
          .n = 0,
          .ni = near_.list[0].i.data(),
          .nj = near_.list[0].j.data(),
          .x = p_.x.data(),
          .z = p_.z.data(),
          .vx = p_.vx.data(),
          .vz = p_.vz.data(),
          .rs = 2.0 * rad_small_,
          .width = params_.width,
          .stiffness = c.stiffness,
          .damping = c.damping,
          .inv_mass = 1.0 / params_.species[0].mass,
          .inv_dmin = c.inv_dmin,
          .clip = params_.clip_tensile};
}

void World::large_pair_forces(kernels::Worst& worst, double& diss) {
  const PairList& l = nl_.large_pairs();
  if (effects_.ledger) {
    if (effects_.intruder_impulse)
      pair_loop<true, true>(l, near_.list[1], worst, diss);
    else
      pair_loop<true, false>(l, near_.list[1], worst, diss);
  } else {
    if (effects_.intruder_impulse)
      pair_loop<false, true>(l, near_.list[1], worst, diss);
    else
      pair_loop<false, false>(l, near_.list[1], worst, diss);
  }
}

template <bool kLedger, bool kImpulse>
void World::pair_forces() {
  kernels::Worst worst = step_worst_;
  double diss = 0;
  if (uniform_small_)
    host_pair_loop<kLedger>(worst, diss);
  else
    pair_loop<kLedger, false>(nl_.small_pairs(), near_.list[0], worst, diss);
  pair_loop<kLedger, kImpulse>(nl_.large_pairs(), near_.list[1], worst, diss);
  step_worst_ = worst;
  if constexpr (kLedger) ledger_.dissipated += params_.dt * diss;
}

}  // namespace vb::dem
