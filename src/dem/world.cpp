#include "dem/world.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>

#include "core/hash.hpp"
#include "dem/kernels.hpp"

namespace vb::dem {
namespace {
std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
}  // namespace

World::World(const WorldParams& params, const std::vector<ParticleInit>& init) : params_(params) {
  if (params_.species.empty()) throw Error("world: no species defined");
  if (!(params_.dt > 0) || !(params_.width > 0)) throw Error("world: dt and width must be positive");
  half_dt_ = 0.5 * params_.dt;
  const std::size_t n = init.size();
  p_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& q = init[i];
    if (q.species < 0 || q.species >= params_.species_count())
      throw Error("world: particle " + std::to_string(i) + " has unknown species " +
                  std::to_string(q.species));
    const Species& sp = params_.species[q.species];
    double x = std::fmod(q.x, params_.width);
    if (x < 0) x += params_.width;
    if (x >= params_.width) x = 0;  // fmod of a value just below −0 can round up to W
    p_.x[i] = x;
    p_.z[i] = q.z;
    p_.vx[i] = q.vx;
    p_.vz[i] = q.vz;
    p_.radius[i] = sp.radius;
    p_.mass[i] = sp.mass;
    p_.inv_mass[i] = 1.0 / sp.mass;
    p_.species[i] = static_cast<std::uint8_t>(q.species);
  }
  check_finite();
  init_rotation(init);
  nl_.configure(params_, p_);
  order_.start(p_.size());
  impulse_x_.assign(nl_.large().size(), 0.0);
  init_hold();
  rad_small_ = params_.species[0].radius;
  uniform_small_ = true;
  for (Index i = 0; i < p_.size(); ++i)
    if (p_.radius[i] <= rad_small_ && p_.species[i] != 0) uniform_small_ = false;
  tuning_.near_margin = default_near_fraction(2.0 * rad_small_, params_.skin);
  prime();
}

void World::prime() {
  if (order_.sorted()) sort_by_cell();
  nl_.build(p_);
  index_tiles();
  drift_bound_ = 0;
  if (p_.rotates()) {
    prime_friction();
    return;
  }
  // Accelerations at the initial positions: floor and gravity first, then pairs, no motion.
  double zb, vb;
  floor_at(step_, zb, vb);
  floor_z_ = zb;
  floor_vz_ = vb;
  for (Index i = 0; i < p_.size(); ++i) {
    p_.ax[i] = 0;
    p_.az[i] = -params_.gravity;
    const double ov = p_.radius[i] - (p_.z[i] - zb);
    if (ov > 0) {
      const PairCoeffs& c = params_.floor[p_.species[i]];
      p_.az[i] +=
          normal_force(ov, p_.vz[i] - vb, c.stiffness, c.damping, params_.clip_tensile) * p_.inv_mass[i];
    }
  }
  pair_forces();
  hold_forces();
  step_worst_.ratio = 0;
  if (params_.integrator == Integrator::Gear5) gear_start();
}

// prime() with friction: no spring yet, the floor and pair laws at the initial positions and velocities.
void World::prime_friction() {
  history_.restore(nl_, order_);
  for (Index i = 0; i < p_.size(); ++i) {
    p_.ax[i] = 0;
    p_.az[i] = -params_.gravity;
    p_.alpha[i] = 0;
  }
  friction_forces(step_);
  hold_forces();
  step_worst_.ratio = 0;
}

void World::floor_at(std::int64_t step, double& z, double& vz) const {
  if (!driving()) {
    z = -params_.amplitude;
    vz = 0;
    return;
  }
  const std::int64_t spc = params_.steps_per_cycle();
  const std::int64_t k = (step - drive_origin_) % spc;
  const double phase = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(spc);
  z = -params_.amplitude * std::cos(phase);
  vz = params_.amplitude * params_.omega * std::sin(phase);
}

void World::start_drive() {
  drive_origin_ = step_;
  slice_ = 0;
}

void World::set_tuning(const WorldTuning& t) {
  if (!(t.near_margin > 0 && t.near_margin <= 1))
    throw Error("near margin " + std::to_string(t.near_margin) + " of the skin: use a fraction in (0, 1]");
  tuning_ = t;
  near_.left = 0;
  near_.seg.on = false;  // the tiled pass then makes every segment afresh
}

void World::step() {
  steps(1);
}

// Between two steps of one call the second half kick (stage 5) is not a pass of its own: the next sweep does
// it, v ← (v + ½dt a) + ½dt a, the same two additions in the same order, so the state after steps(n) is that
// after n calls of step(), bit for bit. The last step's kick is done before returning (and before a guard's
// error leaves), so the state is always complete between calls.
void World::steps(std::int64_t n) {
  bool pending = false;  // the velocities owe the previous step's second half kick
  try {
    for (std::int64_t s = 0; s < n; ++s) {
      if (reset_impulse_) {
        std::fill(impulse_x_.begin(), impulse_x_.end(), 0.0);
        reset_impulse_ = false;
      }
      if (params_.integrator == Integrator::Gear5) {
        maybe_rebuild(gear_predict());
        near_.left = 0;  // the predictor has no speed check: the near lists are made afresh every step
        compute_forces();
        hold_forces();
        gear_correct();
      } else {
        const bool owed = pending;  // the sweep does it
        pending = false;
        if (tiled_usable()) {
          if (effects_.ledger)
            tiled_step<true>(owed);
          else
            tiled_step<false>(owed);
        } else {
          maybe_rebuild(kick_drift(owed));
          compute_forces();
        }
        hold_forces();
        if (s + 1 < n)
          pending = true;
        else
          kick();
      }
      clock();
    }
  } catch (...) {
    if (pending) kick();
    throw;
  }
}

void World::compute_forces() {
  if (p_.rotates()) {
    friction_forces(step_ + 1);
    return;
  }
  if (effects_.ledger)
    floor_forces<true>();
  else
    floor_forces<false>();
  pair_forces();
}

// The displacement check reads the positions of the last build, a sixth of what the sweep reads; it is
// skipped while no particle can have moved skin/2: the sweep's speed check bounds every step's drift by dt
// times the near lists' speed bound, and drift_bound_ sums those since the build (0.999: room for the
// rounding). When the speed check fires the bound is lost and the exact check is made after all, so the
// step's decision is always the exact one.
bool World::moved_possible() const {
  return !(drift_bound_ + params_.dt * near_.speed < 0.999 * 0.5 * params_.skin);
}

bool World::settle_drift(bool checked, const kernels::SweepOut& out) {
  bool moved = out.moved;
  if (!checked && out.fast) moved = moved_past_skin();
  drift_bound_ = out.fast ? INFINITY : drift_bound_ + params_.dt * near_.speed;
  return moved;
}

bool World::moved_past_skin() const {
  const double w = params_.width, moved2 = 0.25 * params_.skin * params_.skin;
  const std::vector<double>&x0 = nl_.x0(), &z0 = nl_.z0();
  for (Index i = 0; i < p_.size(); ++i) {
    const double dx = min_image(p_.x[i] - x0[i], w), dz = p_.z[i] - z0[i];
    if (!(dx * dx + dz * dz <= moved2)) return true;
  }
  return false;
}

// The sweep's input for the particles [b, e); check: with the displacement check.
kernels::SweepIn World::sweep_in(Index b, Index e, bool pending_kick, bool check) {
  return {.x = p_.x.data() + b,
          .z = p_.z.data() + b,
          .vx = p_.vx.data() + b,
          .vz = p_.vz.data() + b,
          .ax = p_.ax.data() + b,
          .az = p_.az.data() + b,
          .x0 = check ? nl_.x0().data() + b : nullptr,
          .z0 = check ? nl_.z0().data() + b : nullptr,
          .n = e - b,
          .dt = params_.dt,
          .half_dt = half_dt_,
          .width = params_.width,
          .gravity = params_.gravity,
          .moved2 = 0.25 * params_.skin * params_.skin,
          .fast2 = near_.speed * near_.speed,
          .pending_kick = pending_kick};
}

bool World::kick_drift(bool pending_kick) {
  const bool check = moved_possible();
  const kernels::SweepOut out = kernels::sweep(sweep_in(0, p_.size(), pending_kick, check));
  if (p_.rotates()) rotation_drift(pending_kick);
  if (out.fast) near_.left = 0;  // the near lists' bound no longer holds
  return settle_drift(check, out);
}

void World::kick() {
  kernels::kick(p_.vx.data(), p_.vz.data(), p_.ax.data(), p_.az.data(), p_.size(), half_dt_);
  if (p_.rotates()) rotation_kick();
}

// The floor at the new time, only for the particles that can reach it before the next rebuild (listed at the
// build, so this runs after maybe_rebuild).
template <bool kLedger>
void World::floor_forces() {
  double zb, vb;
  floor_at(step_ + 1, zb, vb);
  floor_z_ = zb;
  floor_vz_ = vb;
  FloorSums s{.worst = step_worst_.ratio, .wi = step_worst_.i, .wj = step_worst_.j};
  const auto& cand = nl_.floor_candidates();
  floor_range<kLedger>(cand.data(), cand.size(), zb, vb, s);
  commit_floor<kLedger>(s);
}

template <bool kLedger>
void World::floor_range(const Index* cand, std::size_t count, double zb, double vb, FloorSums& s) {
  const bool clip = params_.clip_tensile;
  const double* __restrict z = p_.z.data();
  const double* __restrict vz = p_.vz.data();
  double* __restrict az = p_.az.data();
  const double* __restrict rad = p_.radius.data();
  const double* __restrict im = p_.inv_mass.data();
  const std::uint8_t* __restrict species = p_.species.data();
  const PairCoeffs* __restrict floor = params_.floor.data();
  for (std::size_t u = 0; u < count; ++u) {
    const Index i = cand[u];
    const double ov = rad[i] - (z[i] - zb);
    if (ov <= 0.0) continue;
    const PairCoeffs& c = floor[species[i]];
    const double vrel = vz[i] - vb;
    const double f = normal_force(ov, vrel, c.stiffness, c.damping, clip);
    az[i] += f * im[i];
    s.note(ov * c.inv_dmin, i);
    if constexpr (kLedger) {
      s.impulse += f;
      s.work += f * vb;
      s.diss += (c.stiffness * ov - f) * vrel;
    }
  }
}

template <bool kLedger>
void World::commit_floor(const FloorSums& s) {
  step_worst_ = {s.worst, s.wi, s.wj};
  if constexpr (kLedger) {
    const double dt = params_.dt;
    ledger_.floor_impulse_z += dt * s.impulse;
    ledger_.floor_work += dt * s.work;
    ledger_.dissipated += dt * s.diss;
    ledger_.time += dt;
  }
}

template void World::floor_range<false>(const Index*, std::size_t, double, double, FloorSums&);
template void World::floor_range<true>(const Index*, std::size_t, double, double, FloorSums&);
template void World::commit_floor<false>(const FloorSums&);
template void World::commit_floor<true>(const FloorSums&);

void World::maybe_rebuild(bool need) {
  if (!need) return;
  check_finite();
  if (p_.rotates()) history_.stash(nl_, order_);  // by the given indices, before a re-sort moves the slots
  if (order_.due(nl_.builds())) sort_by_cell();
  nl_.build(p_);
  if (p_.rotates()) history_.restore(nl_, order_);
  index_tiles();
  drift_bound_ = 0;
  near_.left = 0;
}

// The gear arrays, when there are any, follow the particles.
void World::sort_by_cell() {
  order_.sort(p_, gear_, nl_.small(), params_.width, nl_.cell());
}

void World::clock() {
  ++step_;
  slice_ = -1;
  if (driving()) {
    const std::int64_t ds = step_ - drive_origin_;
    if (ds % params_.steps_per_slice == 0) {
      slice_ = static_cast<int>((ds / params_.steps_per_slice) % params_.slices_per_cycle);
      reset_impulse_ = true;
    }
  }
  WorstOverlap& worst = counters_.worst_overlap;
  if (step_worst_.ratio > worst.ratio)
    worst = {step_worst_.ratio, id(step_worst_.i), id(step_worst_.j), step_};
  if (step_worst_.ratio > params_.max_overlap_ratio) overlap_guard_failed();
  step_worst_.ratio = 0;
}

void World::check_finite() const {
  for (Index i = 0; i < p_.size(); ++i) {
    if (!std::isfinite(p_.x[i]) || !std::isfinite(p_.z[i]) || !std::isfinite(p_.vx[i]) ||
        !std::isfinite(p_.vz[i]))
      throw GuardError("guard: particle " + std::to_string(id(i)) + " has a non-finite state at step " +
                       std::to_string(step_) + " (x=" + fmt(p_.x[i]) + " m, z=" + fmt(p_.z[i]) +
                       " m, vx=" + fmt(p_.vx[i]) + " m/s, vz=" + fmt(p_.vz[i]) +
                       " m/s): the integration blew up; reduce run.dt or raise run.tc_over_dt");
  }
}

void World::overlap_guard_failed() const {
  const Index i = step_worst_.i, j = step_worst_.j;
  const double ratio = step_worst_.ratio;
  std::string what;
  if (j < 0 && p_.z[i] < floor_z_)
    what = "particle " + std::to_string(id(i)) + " is below the floor (z=" + fmt(p_.z[i]) + " m, floor at " +
           fmt(floor_z_) + " m)";
  else if (j < 0)
    what = "particle " + std::to_string(id(i)) + " overlaps the floor by " + fmt(ratio) + " of its diameter";
  else
    what = "particles " + std::to_string(id(i)) + " and " + std::to_string(id(j)) + " overlap by " +
           fmt(ratio) + " of the smaller diameter";
  throw GuardError("guard: at step " + std::to_string(step_) + " " + what +
                   ", above the bound run.max_overlap = " + fmt(params_.max_overlap_ratio) +
                   ". The time step is too coarse or the stiffness too low for these speeds: raise "
                   "run.tc_over_dt or contact.stiffness");
}

Sample World::sample() const {
  Sample s;
  s.step = step_;
  s.drive_step = drive_step();
  s.time = driving() ? static_cast<double>(step_ - drive_origin_) * params_.dt : 0.0;
  s.cycle = driving() ? (step_ - drive_origin_) / params_.steps_per_cycle() : 0;
  s.slice = slice_;
  s.floor_z = floor_z_;
  s.floor_vz = floor_vz_;
  s.width = params_.width;
  // A sorted bed in the given order.
  const Particles& p = order_.sorted() ? order_.given(p_, step_) : p_;
  s.x = p.x;
  s.z = p.z;
  s.vx = p.vx;
  s.vz = p.vz;
  s.radius = p.radius;
  s.mass = p.mass;
  s.species = p.species;
  s.omega = p.omega;
  s.theta = p.theta;
  s.large = nl_.large();  // their slots are their indices: large particles are never moved
  if (effects_.intruder_impulse) s.impulse_x = impulse_x_;
  return s;
}

double World::energy() const {
  double e = 0;
  const double w = params_.width;
  for (Index i = 0; i < p_.size(); ++i) {
    e += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vz[i] * p_.vz[i]) +
         p_.mass[i] * params_.gravity * p_.z[i];
    const double ov = p_.radius[i] - (p_.z[i] - floor_z_);
    if (ov > 0) e += 0.5 * params_.floor[p_.species[i]].stiffness * ov * ov;
  }
  for (const PairList* l : {&nl_.small_pairs(), &nl_.large_pairs()}) {
    for (std::size_t q = 0; q < l->size(); ++q) {
      const Index i = l->i[q], j = l->j[q];
      const double dx = min_image(p_.x[i] - p_.x[j], w), dz = p_.z[i] - p_.z[j];
      const double ov = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dz * dz);
      if (ov > 0) e += 0.5 * params_.pair[l->type[q]].stiffness * ov * ov;
    }
  }
  return e + rotation_energy();
}

std::size_t World::bytes() const {
  std::size_t b = nl_.bytes() + order_.bytes() + near_.bytes() + p_.species.capacity() +
                  impulse_x_.capacity() * sizeof(double);
  for (const auto* v : {&p_.x, &p_.z, &p_.vx, &p_.vz, &p_.ax, &p_.az, &p_.radius, &p_.inv_mass, &p_.mass})
    b += v->capacity() * sizeof(double);
  for (const auto& v : contact_dv_) b += v.capacity() * sizeof(double);
  for (const auto& v : gear_) b += v.capacity() * sizeof(double);
  for (const auto* v : {&p_.omega, &p_.alpha, &p_.theta, &p_.inv_inertia, &p_.xi_floor})
    b += v->capacity() * sizeof(double);
  return b + history_.bytes();
}

Vec2 World::momentum() const {
  Vec2 m(0, 0);
  for (Index i = 0; i < p_.size(); ++i) m += p_.mass[i] * Vec2(p_.vx[i], p_.vz[i]);
  return m;
}

double World::total_mass() const {
  double m = 0;
  for (double v : p_.mass) m += v;
  return m;
}

std::uint64_t World::state_hash() const {
  Hasher h;
  for (const auto* v : {&p_.x, &p_.z, &p_.vx, &p_.vz, &p_.ax, &p_.az})
    h.bytes(v->data(), v->size() * sizeof(double));
  h.value(step_);
  h.value(drive_origin_);
  const std::vector<Index>& ids = order_.ids();
  if (!ids.empty()) h.bytes(ids.data(), ids.size() * sizeof(Index));  // the storage order steers the sums
  if (p_.rotates()) {
    ByteWriter w;
    save_rotation(w);
    h.bytes(w.data().data(), w.data().size());
  }
  return h.digest();
}

void World::save_state(ByteWriter& w) const {
  // State layout version: 3 adds the storage order of a sorted bed (particle arrays in storage order).
  w.put<std::uint32_t>(order_.sorted() ? 3 : 2);
  if (order_.sorted()) w.put_vec(order_.ids());
  w.put_vec(p_.species);
  for (const auto* v : {&p_.x, &p_.z, &p_.vx, &p_.vz, &p_.ax, &p_.az}) w.put_vec(*v);
  w.put(step_);
  w.put(drive_origin_);
  w.put(slice_);
  w.put(floor_z_);
  w.put(floor_vz_);
  w.put(ledger_);
  w.put_vec(impulse_x_);
  w.put<std::uint8_t>(reset_impulse_);
  w.put(counters_.worst_overlap);
  nl_.save(w);
  for (const auto& g : gear_) w.put_vec(g);
  if (p_.rotates()) save_rotation(w);  // the scene has friction, so its resume expects it
}

void World::load_state(ByteReader& r) {
  const auto version = r.get<std::uint32_t>();
  if (version != 2 && version != 3) r.fail("unknown world state version (made by another vibrobed version)");
  near_.left = 0;
  drift_bound_ = INFINITY;  // not saved: the exact check until the next build
  load_order(r, version);
  for (auto* v : {&p_.x, &p_.z, &p_.vx, &p_.vz, &p_.ax, &p_.az}) {
    *v = r.get_vec<double>();
    if (v->size() != p_.species.size()) r.fail("particle array of the wrong length");
  }
  step_ = r.get<std::int64_t>();
  drive_origin_ = r.get<std::int64_t>();
  slice_ = r.get<int>();
  floor_z_ = r.get<double>();
  floor_vz_ = r.get<double>();
  ledger_ = r.get<Ledger>();
  impulse_x_ = r.get_vec<double>();
  if (impulse_x_.size() != nl_.large().size()) r.fail("impulse log of the wrong length");
  reset_impulse_ = r.get<std::uint8_t>() != 0;
  counters_.worst_overlap = r.get<WorstOverlap>();
  load_lists(r);
  for (auto& g : gear_) {
    g = r.get_vec<double>();
    if (g.size() != (params_.integrator == Integrator::Gear5 ? p_.species.size() : 0u))
      r.fail("integrator state does not match run.integrator");
  }
  if (p_.rotates()) load_rotation(r);
  check_finite();
}

// The storage order and the species: the species in the given order, this World's and the state's, must
// match; a sorted bed then takes the state's order, its species and what follows from them.
void World::load_order(ByteReader& r, std::uint32_t version) {
  const auto n = static_cast<Index>(p_.species.size());
  std::vector<std::uint8_t> given(p_.species.size()), saved_given(p_.species.size());
  for (Index k = 0; k < n; ++k) given[id(k)] = p_.species[k];
  std::vector<Index> ids = order_.read(r, version, nl_.large());
  std::vector<std::uint8_t> species = r.get_vec<std::uint8_t>();
  if (species.size() != p_.species.size()) r.fail("the particles do not match this scene (count or species)");
  for (Index k = 0; k < n; ++k) saved_given[ids.empty() ? k : ids[k]] = species[k];
  if (saved_given != given) r.fail("the particles do not match this scene (count or species)");
  if (!order_.sorted()) return;
  order_.adopt(std::move(ids));
  p_.species = std::move(species);
  for (Index k = 0; k < n; ++k) {
    const Species& sp = params_.species[p_.species[k]];
    p_.radius[k] = sp.radius;
    p_.mass[k] = sp.mass;
    p_.inv_mass[k] = 1.0 / sp.mass;
  }
}

// The neighbour list, checked against this bed, and what follows from it.
void World::load_lists(ByteReader& r) {
  const auto n = static_cast<Index>(p_.species.size());
  nl_.load(r);
  for (const PairList* l : {&nl_.small_pairs(), &nl_.large_pairs()})
    for (std::size_t q = 0; q < l->size(); ++q)
      if (l->i[q] < 0 || l->i[q] >= n || l->j[q] < 0 || l->j[q] >= n || l->type[q] >= params_.pair.size() ||
          l->slot[q] >= static_cast<std::int32_t>(impulse_x_.size()))
        r.fail("pair list refers to particles that do not exist");
  if (nl_.x0().size() != p_.species.size() || nl_.z0().size() != p_.species.size())
    r.fail("neighbour reference positions of the wrong length");
  nl_.find_floor_candidates(p_);
  index_tiles();
}

}  // namespace vb::dem
