// Stage 4 of the step, pair_forces: which listed pairs touch, then their forces.
//
// Of the Verlet list (every pair within r_i + r_j + skin at the last build) only ~5 % touch in the vibrated
// bed, so testing the whole list every step is most of a step's work. A near list keeps the pairs within r_i
// + r_j + margin (margin = skin/8) of the Verlet list, made by one pass over it; while no particle is faster
// than the bound v_b set at that refresh (the sweep checks every particle's speed), k steps move two
// particles at most 2 k v_b dt closer, so the near list holds every touching pair for k ≤ margin / (2 v_b dt)
// steps. Each step one branch-free pass over the near list compacts the touching pairs, and the force loop
// runs over those only. The near list is a subsequence of the Verlet list and the touching pairs a
// subsequence of it, so forces are summed in the same order as a test of the whole list would: the trajectory
// is bit-identical.
#include <Eigen/Core>
#include <cmath>

#include "core/error.hpp"
#include "dem/kernels.hpp"
#include "dem/world.hpp"

namespace vb::dem {
namespace {
constexpr double kNearSpeedFactor = 1.25;
constexpr std::int64_t kNearMaxSteps = 1 << 20;

}  // namespace

void World::NearList::reserve(std::size_t n) {
  if (i.size() < n) {
    i.resize(n);
    j.resize(n);
    q.resize(n);
    touch.resize(n);
  }
}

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

// The touching pairs of this step, into near_[·].touch: from the near lists while their bound holds, else
// from the Verlet lists (which also makes new near lists and a new bound).
void World::find_pairs() {
  if (near_left_ > 0 && near_on_ && !seg_.on) {
    --near_left_;
    for (int l = 0; l < 2; ++l) touch_near(l);
    return;
  }
  ++near_refreshes_;
  for (int l = 0; l < 2; ++l) refresh_near(l);
  seg_.on = false;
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

// Near list l: the pairs touching now.
void World::touch_near(int l) {
  NearList& nr = near_[l];
  nr.touching = kernels::find_touching(pairs_in(l, nr.i.data(), nr.j.data(), nr.size), nr.touch.data());
}

// Near list l made afresh from its Verlet list, with the pairs touching now.
void World::refresh_near(int l) {
  const PairList& pl = l == 0 ? nl_.small_pairs() : nl_.large_pairs();
  NearList& nr = near_[l];
  nr.reserve(pl.size());
  nr.size = kernels::find_near(pairs_in(l, pl.i.data(), pl.j.data(), pl.size()), near_margin(), nr.i.data(),
                               nr.j.data(), nr.q.data(), nr.touch.data(), &nr.touching);
}

double World::max_speed2(Index b, Index e) const {
  return e <= b ? 0.0
                : (Eigen::Map<const Eigen::ArrayXd>(p_.vx.data() + b, e - b).square() +
                   Eigen::Map<const Eigen::ArrayXd>(p_.vz.data() + b, e - b).square())
                      .maxCoeff();
}

// The bound: the fastest particle now (v2, its squared half-step speed, as the sweep checks it), with room to
// speed up.
World::NearBound World::near_bound(double v2) const {
  const double margin = near_margin();
  NearBound b;
  b.speed = kNearSpeedFactor * std::sqrt(v2);
  // Steps the lists stay valid (0.999: room for the rounding of the positions); an unbounded or non-finite
  // speed gives 0, a refresh at every step.
  const double steps = 0.999 * margin / (2.0 * b.speed * params_.dt);
  b.steps = steps >= 1 ? static_cast<std::int64_t>(std::min(steps, static_cast<double>(kNearMaxSteps))) : 0;
  if (!(b.speed < INFINITY)) b.steps = 0;
  return b;
}

// The near lists of the staged step (and the large particles' list of the tiled one) share one bound, which
// is also the sweep's speed check.
void World::set_near_bound(double v2) {
  const NearBound b = near_bound(v2);
  near_speed_ = b.speed;
  near_left_ = b.steps;
}

double World::near_margin() const {
  return near_fraction_ * params_.skin;
}

void World::set_near_margin(double fraction_of_skin) {
  if (!(fraction_of_skin > 0 && fraction_of_skin <= 1))
    throw Error("near margin " + std::to_string(fraction_of_skin) + " of the skin: use a fraction in (0, 1]");
  near_fraction_ = fraction_of_skin;
  near_left_ = 0;
  seg_.on = false;  // the tiled pass then makes every segment afresh
}

// The contact of each touching pair: the law of dem/contact.hpp along the minimum-image normal, with the
// coefficients of the pair's type.
template <bool kLedger, bool kImpulse>
void World::pair_loop(const PairList& l, const NearList& near, double& worst, Index& wi, Index& wj,
                      double& diss) {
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
  double worst_l = worst, diss_l = 0;
  Index wi_l = wi, wj_l = wj;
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
  worst = worst_l;
  wi = wi_l;
  wj = wj_l;
  diss += diss_l;
}

// Host–host contacts of one species in two passes: their forces computed element-wise over the touching pairs
// (a loop that vectorises, kernels::host_contacts), then added to the accelerations in list order — the
// additions of the scalar loop in the same order, so the same bits.
template <bool kLedger>
void World::host_pair_loop(double& worst, Index& wi, Index& wj, double& diss) {
  const NearList& near = near_[0];
  const std::size_t n = near.touching;
  if (contact_dv_[0].size() < n)
    for (auto& v : contact_dv_) v.resize(n + n / 2);
  kernels::HostContactsIn in = host_contacts_in();
  in.touch = near.touch.data();
  in.n = n;
  kernels::host_contacts(in, contact_dv_[0].data(), contact_dv_[1].data(), contact_dv_[2].data(),
                         kLedger ? contact_dv_[3].data() : nullptr);
  kernels::Worst w{worst, wi, wj};
  kernels::add_host_contacts(near.touch.data(), n, near.i.data(), near.j.data(), contact_dv_[0].data(),
                             contact_dv_[1].data(), contact_dv_[2].data(),
                             kLedger ? contact_dv_[3].data() : nullptr, p_.ax.data(), p_.az.data(), w, &diss);
  worst = w.ratio;
  wi = w.i;
  wj = w.j;
}

// The host contacts' input over the small–small near list (touch and n left for the caller).
kernels::HostContactsIn World::host_contacts_in() const {
  const PairCoeffs& c = params_.pair[0];
  return {.touch = nullptr,
          .n = 0,
          .ni = near_[0].i.data(),
          .nj = near_[0].j.data(),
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

void World::large_pair_forces(double& worst, Index& wi, Index& wj, double& diss) {
  const PairList& l = nl_.large_pairs();
  if (effects_.ledger) {
    if (effects_.intruder_impulse)
      pair_loop<true, true>(l, near_[1], worst, wi, wj, diss);
    else
      pair_loop<true, false>(l, near_[1], worst, wi, wj, diss);
  } else {
    if (effects_.intruder_impulse)
      pair_loop<false, true>(l, near_[1], worst, wi, wj, diss);
    else
      pair_loop<false, false>(l, near_[1], worst, wi, wj, diss);
  }
}

template <bool kLedger, bool kImpulse>
void World::pair_forces() {
  double worst = step_worst_, diss = 0;
  Index wi = worst_i_, wj = worst_j_;
  if (uniform_small_)
    host_pair_loop<kLedger>(worst, wi, wj, diss);
  else
    pair_loop<kLedger, false>(nl_.small_pairs(), near_[0], worst, wi, wj, diss);
  pair_loop<kLedger, kImpulse>(nl_.large_pairs(), near_[1], worst, wi, wj, diss);
  step_worst_ = worst;
  worst_i_ = wi;
  worst_j_ = wj;
  if constexpr (kLedger) ledger_.dissipated += params_.dt * diss;
}

}  // namespace vb::dem
