#include "scene/physics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "dem/bed.hpp"

namespace vb::scene {
namespace {

// Species table and per-pair coefficients without the time step.
dem::WorldParams base_params(const SceneDef& s) {
  dem::WorldParams p;
  p.species = {{"host", 0.5 * s.host_diameter, s.host_mass},
               {"intruder", 0.5 * s.intruder_diameter, s.intruder_mass_value()}};
  const double k = s.stiffness;
  auto coeffs = [&](PairType t, double m_eff, double dmin) {
    const int i = static_cast<int>(t);
    const double gamma =
        s.pair_damping[i] ? *s.pair_damping[i] : dem::damping_for_restitution(s.restitution_of(t), m_eff, k);
    return dem::make_pair(k, gamma, m_eff, dmin);
  };
  const double mh = p.species[0].mass, mi = p.species[1].mass;
  const double dh = s.host_diameter, di = s.intruder_diameter;
  const auto hh = coeffs(PairType::HostHost, mh * mh / (mh + mh), dh);
  const auto hi = coeffs(PairType::HostIntruder, mh * mi / (mh + mi), std::min(dh, di));
  const auto ii = coeffs(PairType::IntruderIntruder, mi * mi / (mi + mi), di);
  p.pair = {hh, hi, hi, ii};
  p.floor = {coeffs(PairType::HostFloor, mh, dh), coeffs(PairType::IntruderFloor, mi, di)};
  p.width = s.width;
  p.gravity = s.gravity;
  p.amplitude = s.amplitude_value();
  p.omega = 2.0 * std::numbers::pi * s.frequency;
  p.skin = s.skin_value() * s.host_diameter;
  p.max_overlap_ratio = s.max_overlap;
  p.clip_tensile = s.clip_tensile;
  p.integrator = s.integrator == "gear5" ? dem::Integrator::Gear5 : dem::Integrator::VelocityVerlet;
  return p;
}

}  // namespace

CheckReport check_scene(const SceneDef& s) {
  CheckReport r;
  dem::WorldParams p = base_params(s);
  const int nh = s.host_count(), ni = s.intruder_count();
  const bool present[5] = {nh >= 2, nh >= 1 && ni >= 1, ni >= 2, nh >= 1, ni >= 1};
  const dem::PairCoeffs* c[5] = {&p.pair_of(0, 0), &p.pair_of(0, 1), &p.pair_of(1, 1), &p.floor[0],
                                 &p.floor[1]};
  double tc_min = INFINITY;
  for (int t = 0; t < 5; ++t) {
    PairReport pr;
    pr.name = kPairNames[t];
    pr.present = present[t];
    pr.m_eff = c[t]->m_eff;
    pr.damping = c[t]->damping;
    pr.critical = dem::critical_damping(c[t]->m_eff, c[t]->stiffness);
    pr.restitution = c[t]->restitution;
    pr.contact_time = c[t]->contact_time;
    if (present[t]) {
      if (dem::overdamped(pr.damping, pr.m_eff, c[t]->stiffness))
        r.errors.push_back(pr.name + " contacts are overdamped: γ = " + format_number(pr.damping, 4) +
                           " kg/s ≥ 2√(k m_eff) = " + format_number(pr.critical, 4) +
                           " kg/s, so a pair never separates by itself; lower contact.damping_" + pr.name +
                           " or set contact.restitution_" + pr.name + " instead");
      else
        tc_min = std::min(tc_min, pr.contact_time);
    }
    r.pairs.push_back(pr);
  }
  const double period = 1.0 / s.frequency;
  const double dt_max = s.dt ? *s.dt : tc_min / s.tc_over_dt;
  if (std::isfinite(dt_max)) {
    r.steps_per_slice = dem::steps_per_slice_for(period, 20, dt_max);
    r.dt = period / (20.0 * static_cast<double>(r.steps_per_slice));
  }
  const double aw = p.amplitude * p.omega;
  r.impact_speed = std::max(2.0 * aw, 0.1);
  for (int t = 0; t < 5; ++t) {
    auto& pr = r.pairs[t];
    if (!pr.present || !std::isfinite(pr.contact_time)) continue;
    pr.tc_over_dt = pr.contact_time / r.dt;
    pr.impact_overlap =
        dem::impact_max_overlap(r.impact_speed, pr.damping, pr.m_eff, c[t]->stiffness) * c[t]->inv_dmin;
  }
  if (std::isfinite(tc_min) && r.dt > 0) {
    const double n = tc_min / r.dt;
    const std::string key = s.dt ? "run.dt" : "run.tc_over_dt";
    if (n < 3)
      r.errors.push_back(
          "dt = " + format_number(r.dt, 4) + " s is only t_c/" + format_number(n, 4) +
          " of the shortest contact: velocity Verlet is not stable there (it needs t_c/dt ≥ 3); " +
          (s.dt ? "lower run.dt" : "raise run.tc_over_dt") + " (50 is the default)");
    else if (n < 20)
      r.warnings.push_back("dt = t_c/" + format_number(n, 4) +
                           " of the shortest contact: restitution errors of several percent; " + key +
                           " giving t_c/dt ≥ 20 is advised (50 is the default)");
  }
  const double layers = nh > 0 ? dem::rest_height(p, nh) / s.host_diameter : 0;
  r.static_overlap = s.host_mass * s.gravity * layers / s.stiffness / s.host_diameter;
  for (const auto& pr : r.pairs)
    if (pr.present && pr.impact_overlap > 0.5 * s.max_overlap)
      r.warnings.push_back(pr.name + " impacts at " + format_number(r.impact_speed, 4) + " m/s overlap by " +
                           format_number(pr.impact_overlap, 4) +
                           " of the diameter, near the guard run.max_overlap = " +
                           format_number(s.max_overlap, 4) + ": raise contact.stiffness");
  return r;
}

dem::WorldParams make_world_params(const SceneDef& s) {
  const CheckReport r = check_scene(s);
  if (!r.ok()) {
    std::string msg = "the scene cannot be stable:";
    for (const auto& e : r.errors) msg += "\n  - " + e;
    throw Error(msg);
  }
  dem::WorldParams p = base_params(s);
  p.steps_per_slice = r.steps_per_slice;
  p.slices_per_cycle = 20;
  p.dt = r.dt;
  return p;
}

std::vector<dem::ParticleInit> initial_particles(const SceneDef& s, const dem::WorldParams& p) {
  std::vector<dem::ParticleInit> ps;
  if (s.explicit_particles()) {
    for (const auto& q : s.particles) ps.push_back({q.x, q.z, q.vx, q.vz, q.species == "host" ? 0 : 1});
  } else {
    Rng rng(s.seed);
    dem::BedSpec spec;
    spec.hosts = s.hosts;
    spec.intruders = s.intruders;
    spec.intruder_positions = s.intruder_positions;
    ps = dem::generate_bed(p, spec, rng);
  }
  // Names a particle as the scene gave it: a [[particle]] entry, an intruders.positions entry, or a generated
  // one.
  auto who = [&](std::int64_t i) {
    if (s.explicit_particles()) return "[[particle]] " + std::to_string(i);
    const std::int64_t k = i - s.hosts;
    if (k >= 0 && k < static_cast<std::int64_t>(s.intruder_positions.size()))
      return "intruders.positions[" + std::to_string(k) + "]";
    return k >= 0 ? "generated intruder " + std::to_string(k) : "generated host " + std::to_string(i);
  };
  if (auto w = dem::worst_overlap(p, ps, -p.amplitude); w && w->ratio > 1e-3) {
    if (w->j < 0)
      throw Error(who(w->i) + " starts " + format_number(w->overlap, 4) +
                  " m into the floor (the floor rests at z = " + format_number(-p.amplitude, 4) +
                  " m): raise its z");
    throw Error(who(w->i) + " and " + who(w->j) + " start overlapping by " + format_number(w->overlap, 4) +
                " m (" + format_number(w->ratio, 4) +
                " of the smaller diameter): move them apart; initial overlaps above 0.1 % are refused");
  }
  return ps;
}

}  // namespace vb::scene
