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
  nl_.configure(params_, p_);
  if (p_.size() >= kSortedFrom) {
    id_.resize(n);
    for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<Index>(i);
  }
  impulse_x_.assign(nl_.large().size(), 0.0);
  init_hold();
  // The small–small list needs no per-pair coefficients when every small particle is a host (species 0).
  rad_small_ = params_.species[0].radius;
  uniform_small_ = true;
  for (Index i = 0; i < p_.size(); ++i)
    if (p_.radius[i] <= rad_small_ && p_.species[i] != 0) uniform_small_ = false;
  near_fraction_ = std::min(kNearFraction, kNearMarginMax * 2.0 * rad_small_ / params_.skin);
  prime();
}

void World::prime() {
  if (!id_.empty()) sort_by_cell();
  nl_.build(p_);
  index_list_tiles();
  drift_bound_ = 0;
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
  step_worst_ = 0;
  if (params_.integrator == Integrator::Gear5) gear_start();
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
        near_left_ = 0;  // the predictor has no speed check: the near lists are made afresh every step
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
  return !(drift_bound_ + params_.dt * near_speed_ < 0.999 * 0.5 * params_.skin);
}

bool World::settle_drift(bool checked, const kernels::SweepOut& out) {
  bool moved = out.moved;
  if (!checked && out.fast) moved = moved_past_skin();
  drift_bound_ = out.fast ? INFINITY : drift_bound_ + params_.dt * near_speed_;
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
          .fast2 = near_speed_ * near_speed_,
          .pending_kick = pending_kick};
}

bool World::kick_drift(bool pending_kick) {
  const bool check = moved_possible();
  const kernels::SweepOut out = kernels::sweep(sweep_in(0, p_.size(), pending_kick, check));
  if (out.fast) near_left_ = 0;  // the near lists' bound no longer holds
  return settle_drift(check, out);
}

void World::kick() {
  kernels::kick(p_.vx.data(), p_.vz.data(), p_.ax.data(), p_.az.data(), p_.size(), half_dt_);
}

// The floor at the new time, only for the particles that can reach it before the next rebuild (listed at the
// build, so this runs after maybe_rebuild).
template <bool kLedger>
void World::floor_forces() {
  double zb, vb;
  floor_at(step_ + 1, zb, vb);
  floor_z_ = zb;
  floor_vz_ = vb;
  FloorSums s{.worst = step_worst_, .wi = worst_i_, .wj = worst_j_};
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
    const double ratio = ov * c.inv_dmin;
    if (ratio > s.worst) {
      s.worst = ratio;
      s.wi = i;
      s.wj = -1;
    }
    if constexpr (kLedger) {
      s.impulse += f;
      s.work += f * vb;
      s.diss += (c.stiffness * ov - f) * vrel;
    }
  }
}

template <bool kLedger>
void World::commit_floor(const FloorSums& s) {
  step_worst_ = s.worst;
  worst_i_ = s.wi;
  worst_j_ = s.wj;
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
  // Between rebuilds no particle moves more than skin/2, so the order stays nearly sorted: every fourth
  // rebuild re-sorts (the count is part of the saved state, so a resumed run re-sorts where this one does).
  if (!id_.empty() && nl_.builds() % kSortEvery == 0) sort_by_cell();
  nl_.build(p_);
  index_list_tiles();
  drift_bound_ = 0;
  near_left_ = 0;
}

// The small particles' slots get them in the order of the neighbour list's cells (the order its pairs are
// listed in), so that the two particles of a pair, and the pairs of a stretch of the list, lie close in
// memory; the large particles keep their slots. Only an order of storage: the pairs are then listed in a
// different order, which changes the order forces are summed in, not the physics.
void World::sort_by_cell() {
  const std::vector<Index>& small = nl_.small();
  sort_cells_.bin(p_.x.data(), p_.z.data(), small, params_.width, nl_.cell());
  const std::vector<Index>& order = sort_cells_.items();
  const Index n = p_.size();
  sort_src_.resize(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) sort_src_[k] = k;
  for (std::size_t u = 0; u < small.size(); ++u) sort_src_[small[u]] = order[u];
  sort_tmp_.resize(static_cast<std::size_t>(n));
  auto gather = [&](std::vector<double>& v) {
    if (v.size() != static_cast<std::size_t>(n)) return;
    for (Index k = 0; k < n; ++k) sort_tmp_[k] = v[sort_src_[k]];
    v.swap(sort_tmp_);
  };
  for (auto* v : {&p_.x, &p_.z, &p_.vx, &p_.vz, &p_.ax, &p_.az, &p_.radius, &p_.inv_mass, &p_.mass})
    gather(*v);
  for (auto& g : gear_) gather(g);
  std::vector<std::uint8_t> species(p_.species.size());
  for (Index k = 0; k < n; ++k) species[k] = p_.species[sort_src_[k]];
  p_.species.swap(species);
  std::vector<Index> ids(id_.size());
  for (Index k = 0; k < n; ++k) ids[k] = id_[sort_src_[k]];
  id_.swap(ids);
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
  if (step_worst_ > worst_.ratio) worst_ = {step_worst_, id(worst_i_), id(worst_j_), step_};
  if (step_worst_ > params_.max_overlap_ratio) overlap_guard_failed();
  step_worst_ = 0;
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
  const Index i = worst_i_;
  std::string what;
  if (worst_j_ < 0 && p_.z[i] < floor_z_)
    what = "particle " + std::to_string(id(i)) + " is below the floor (z=" + fmt(p_.z[i]) + " m, floor at " +
           fmt(floor_z_) + " m)";
  else if (worst_j_ < 0)
    what = "particle " + std::to_string(id(i)) + " overlaps the floor by " + fmt(step_worst_) +
           " of its diameter";
  else
    what = "particles " + std::to_string(id(i)) + " and " + std::to_string(id(worst_j_)) + " overlap by " +
           fmt(step_worst_) + " of the smaller diameter";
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
  if (id_.empty()) {
    s.x = p_.x;
    s.z = p_.z;
    s.vx = p_.vx;
    s.vz = p_.vz;
    s.radius = p_.radius;
    s.mass = p_.mass;
    s.species = p_.species;
  } else {
    // In the given order (gathered once per step however many observers ask).
    if (export_step_ != step_) {
      const auto n = static_cast<std::size_t>(p_.size());
      for (auto* v : {&export_.x, &export_.z, &export_.vx, &export_.vz, &export_.radius, &export_.mass})
        v->resize(n);
      export_.species.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(id_[k]);
        export_.x[i] = p_.x[k];
        export_.z[i] = p_.z[k];
        export_.vx[i] = p_.vx[k];
        export_.vz[i] = p_.vz[k];
        export_.radius[i] = p_.radius[k];
        export_.mass[i] = p_.mass[k];
        export_.species[i] = p_.species[k];
      }
      export_step_ = step_;
    }
    s.x = export_.x;
    s.z = export_.z;
    s.vx = export_.vx;
    s.vz = export_.vz;
    s.radius = export_.radius;
    s.mass = export_.mass;
    s.species = export_.species;
  }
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
  return e;
}

std::size_t World::bytes() const {
  std::size_t b = nl_.bytes() + p_.species.capacity() + impulse_x_.capacity() * sizeof(double) +
                  (id_.capacity() + sort_src_.capacity()) * sizeof(Index) +
                  sort_tmp_.capacity() * sizeof(double) + sort_cells_.bytes() + export_.species.capacity();
  const std::initializer_list<const std::vector<double>*> arrays = {
      &p_.x,    &p_.z,      &p_.vx,     &p_.vz,      &p_.ax,      &p_.az,          &p_.radius,   &p_.inv_mass,
      &p_.mass, &export_.x, &export_.z, &export_.vx, &export_.vz, &export_.radius, &export_.mass};
  for (const std::vector<double>* v : arrays) b += v->capacity() * sizeof(double);
  for (const NearList& l : near_)
    b += (l.i.capacity() + l.j.capacity()) * sizeof(Index) + (l.q.capacity() + l.touch.capacity()) * 4;
  for (const auto& v : contact_dv_) b += v.capacity() * sizeof(double);
  b += list_ready_.capacity() * sizeof(std::size_t) + seg_.low.capacity() * 4 +
       seg_.count.capacity() * sizeof(std::size_t) + seg_.left.capacity() * 8 +
       (seg_.bound2.capacity() + tile_speed2_.capacity()) * sizeof(double);
  for (const auto& v : gear_) b += v.capacity() * sizeof(double);
  return b;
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
  if (!id_.empty()) h.bytes(id_.data(), id_.size() * sizeof(Index));  // the storage order steers the sums
  return h.digest();
}

void World::save_state(ByteWriter& w) const {
  // State layout version: 3 adds the storage order of a sorted bed (particle arrays in storage order).
  w.put<std::uint32_t>(id_.empty() ? 2 : 3);
  if (!id_.empty()) w.put_vec(id_);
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
  w.put(worst_);
  nl_.save(w);
  for (const auto& g : gear_) w.put_vec(g);
}

void World::load_state(ByteReader& r) {
  const auto version = r.get<std::uint32_t>();
  if (version != 2 && version != 3) r.fail("unknown world state version (made by another vibrobed version)");
  near_left_ = 0;
  drift_bound_ = INFINITY;  // not saved: the exact check until the next build
  export_step_ = -1;
  const auto n = static_cast<Index>(p_.species.size());
  // The species in the given order, this World's and the state's: they must match.
  std::vector<std::uint8_t> given(p_.species.size()), saved_given(p_.species.size());
  for (Index k = 0; k < n; ++k) given[id(k)] = p_.species[k];
  std::vector<Index> ids;
  if (version == 3) {
    ids = r.get_vec<Index>();
    if (id_.empty() || ids.size() != id_.size()) r.fail("the particles do not match this scene (count)");
    // A permutation of the given order that leaves the large particles in their slots.
    std::vector<std::uint8_t> seen(ids.size(), 0);
    for (Index k = 0; k < n; ++k) {
      if (ids[k] < 0 || ids[k] >= n || seen[ids[k]]) r.fail("the storage order is not a permutation");
      seen[ids[k]] = 1;
    }
    for (const Index b : nl_.large())
      if (ids[b] != b) r.fail("the storage order moves a large particle");
  } else if (!id_.empty()) {
    ids.resize(id_.size());
    for (Index k = 0; k < n; ++k) ids[k] = k;  // an unsorted state: storage in the given order
  }
  std::vector<std::uint8_t> species = r.get_vec<std::uint8_t>();
  if (species.size() != p_.species.size()) r.fail("the particles do not match this scene (count or species)");
  for (Index k = 0; k < n; ++k) saved_given[ids.empty() ? k : ids[k]] = species[k];
  if (saved_given != given) r.fail("the particles do not match this scene (count or species)");
  if (!id_.empty()) {
    id_ = std::move(ids);
    p_.species = std::move(species);
    for (Index k = 0; k < n; ++k) {
      const Species& sp = params_.species[p_.species[k]];
      p_.radius[k] = sp.radius;
      p_.mass[k] = sp.mass;
      p_.inv_mass[k] = 1.0 / sp.mass;
    }
  }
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
  worst_ = r.get<WorstOverlap>();
  nl_.load(r);
  for (const PairList* l : {&nl_.small_pairs(), &nl_.large_pairs()})
    for (std::size_t q = 0; q < l->size(); ++q)
      if (l->i[q] < 0 || l->i[q] >= n || l->j[q] < 0 || l->j[q] >= n || l->type[q] >= params_.pair.size() ||
          l->slot[q] >= static_cast<std::int32_t>(impulse_x_.size()))
        r.fail("pair list refers to particles that do not exist");
  if (nl_.x0().size() != p_.species.size() || nl_.z0().size() != p_.species.size())
    r.fail("neighbour reference positions of the wrong length");
  nl_.find_floor_candidates(p_);
  index_list_tiles();
  for (auto& g : gear_) {
    g = r.get_vec<double>();
    if (g.size() != (params_.integrator == Integrator::Gear5 ? p_.species.size() : 0u))
      r.fail("integrator state does not match run.integrator");
  }
  check_finite();
}

}  // namespace vb::dem
