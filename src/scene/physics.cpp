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
    dem::PairCoeffs c = dem::make_pair(k, gamma, m_eff, dmin);
    // Without friction nothing tangential is set, so the World stores and runs none of it.
    if (s.has_friction()) {
      c.friction = s.friction_of(t);
      c.tangential_stiffness = s.tangential_stiffness_ratio * k;
      c.tangential_damping = s.tangential_damping_ratio * gamma;
    }
    return c;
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
  p.hold_pair = s.held_separation.has_value();
  return p;
}

// The step counts the run makes (steps per slice, settling, the whole run) are int64: each is bounded here in
// floating point before any conversion, naming the key that sets it. Returns false when one is out of range.
bool check_step_counts(const SceneDef& s, double steps_per_slice, CheckReport& r) {
  const std::string key = s.dt ? "run.dt = " + format_number(*s.dt, 4) + " s" : "run.tc_over_dt";
  const std::string fix = s.dt ? "raise run.dt" : "lower run.tc_over_dt";
  if (!(steps_per_slice <= kMaxStepsPerSlice)) {
    r.errors.push_back(key + " makes " + format_number(steps_per_slice, 3) +
                       " steps per phase slice, more than vibrobed runs (" +
                       format_number(kMaxStepsPerSlice, 3) + "): " + fix);
    return false;
  }
  const double dt = 1.0 / s.frequency / 20 / std::ceil(steps_per_slice);
  const double total = s.settle_seconds / dt +
                       static_cast<double>(s.settle_cycles + s.cycles) * 20.0 * std::ceil(steps_per_slice);
  if (!(total <= kMaxSteps)) {
    r.errors.push_back(
        "the run would take " + format_number(total, 3) + " steps at dt = " + format_number(dt, 3) +
        " s, more than vibrobed counts (" + format_number(kMaxSteps, 3) +
        "): shorten run.cycles (or run.seconds, run.settle_seconds, run.settle_cycles) or " + fix);
    return false;
  }
  return true;
}

// A frictional pair type: the tangential contact time (the tangential oscillator of effective mass m_eff/3,
// dem/contact.hpp), which the step must resolve as it does t_c; refused when overdamped.
void check_tangential(const dem::PairCoeffs& c, PairReport& pr, double& tc_min, CheckReport& r) {
  pr.friction = c.friction;
  const double mt = dem::tangential_mass(c.m_eff), kt = c.tangential_stiffness, gt = c.tangential_damping;
  if (dem::overdamped(gt, mt, kt)) {
    r.errors.push_back(pr.name +
                       " contacts' tangential dashpot is overdamped: γ_t = " + format_number(gt, 4) +
                       " kg/s ≥ 2√(k_t m_eff/3) = " + format_number(dem::critical_damping(mt, kt), 4) +
                       " kg/s; lower contact.tangential_damping_ratio (1/3 gives the normal damping ratio)");
    pr.tangential_time = INFINITY;
    return;
  }
  pr.tangential_time = dem::contact_time(gt, mt, kt);
  tc_min = std::min(tc_min, dem::step_time_scale(gt, mt, kt));
}

// The five pair types' reports into r.pairs, their errors into r; returns the shortest step time scale.
double pair_reports(const SceneDef& s, const dem::WorldParams& p, CheckReport& r) {
  const int nh = s.host_count(), ni = s.intruder_count();
  const bool present[5] = {nh >= 2, nh >= 1 && ni >= 1, ni >= 2, nh >= 1, ni >= 1};
  const dem::PairCoeffs* c[5] = {&p.pair_of(0, 0), &p.pair_of(0, 1), &p.pair_of(1, 1), &p.floor[0],
                                 &p.floor[1]};
  double tc_min = INFINITY;
  bool underflow_said = false;
  for (int t = 0; t < 5; ++t) {
    PairReport pr;
    pr.name = kPairNames[t];
    pr.present = present[t];
    pr.m_eff = c[t]->m_eff;
    pr.damping = c[t]->damping;
    pr.critical = dem::critical_damping(c[t]->m_eff, c[t]->stiffness);
    pr.restitution = c[t]->restitution;
    pr.contact_time = c[t]->contact_time;
    // Products and ratios of k and m_eff that leave the normal doubles (k = m = 1e-300 gives k m_eff = 0, so
    // γ = 0 "≥" a critical damping of 0): the contact law is not computable; said once, not per pair type.
    const double km = c[t]->stiffness * pr.m_eff, k_over_m = c[t]->stiffness / pr.m_eff;
    if (present[t] && !(std::isnormal(km) && std::isnormal(k_over_m) && std::isfinite(1 / km))) {
      if (!underflow_said)
        r.errors.push_back("contact.stiffness = " + format_number(s.stiffness, 4) +
                           " N/m with bed.host_mass = " + format_number(s.host_mass, 4) +
                           " kg puts k·m_eff = " + format_number(km, 4) +
                           " and k/m_eff = " + format_number(k_over_m, 4) +
                           " outside the range of doubles, so the contact law cannot be computed: use SI "
                           "values (the paper's k = 1e6 N/m, m = 0.003 kg)");
      underflow_said = true;
    } else if (present[t]) {
      if (dem::overdamped(pr.damping, pr.m_eff, c[t]->stiffness))
        r.errors.push_back(pr.name + " contacts are overdamped: γ = " + format_number(pr.damping, 4) +
                           " kg/s ≥ 2√(k m_eff) = " + format_number(pr.critical, 4) +
                           " kg/s, so a pair never separates by itself; lower contact.damping_" + pr.name +
                           " or set contact.restitution_" + pr.name + " instead");
      else
        tc_min = std::min(tc_min, dem::step_time_scale(pr.damping, pr.m_eff, c[t]->stiffness));
      if (s.has_friction()) check_tangential(*c[t], pr, tc_min, r);
    }
    r.pairs.push_back(pr);
  }
  return tc_min;
}

// Each present pair's steps per contact and largest impact overlap at the step r.dt.
void per_pair_steps(const dem::WorldParams& p, CheckReport& r) {
  const dem::PairCoeffs* c[5] = {&p.pair_of(0, 0), &p.pair_of(0, 1), &p.pair_of(1, 1), &p.floor[0],
                                 &p.floor[1]};
  for (int t = 0; t < 5; ++t) {
    auto& pr = r.pairs[t];
    if (!pr.present || !std::isfinite(pr.contact_time)) continue;
    pr.tc_over_dt = pr.contact_time / r.dt;
    pr.tangential_over_dt = pr.tangential_time / r.dt;
    pr.impact_overlap =
        dem::impact_max_overlap(r.impact_speed, pr.damping, pr.m_eff, c[t]->stiffness) * c[t]->inv_dmin;
  }
}

// The step against the shortest contact: refused below t_c/3, warned below t_c/20.
void step_against_contact(const SceneDef& s, double tc_min, CheckReport& r) {
  if (!std::isfinite(tc_min) || !(r.dt > 0)) return;
  // tc_min is the shortest step time scale: t_c, or 1.2 π/ω0 for a nearly critically damped pair.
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

// Overlaps past the guard stop the run at its first impact or under the bed's own weight: the static one is
// refused; an impact's past the whole diameter is refused, past (or near) the guard warned.
void overlap_checks(const SceneDef& s, const dem::WorldParams& p, CheckReport& r) {
  const int nh = s.host_count();
  const double layers = nh > 0 ? dem::rest_height(p, nh) / s.host_diameter : 0;
  r.static_overlap = s.host_mass * s.gravity * layers / s.stiffness / s.host_diameter;
  if (nh > 0 && r.static_overlap > s.max_overlap)
    r.errors.push_back("the weight of bed.hosts = " + std::to_string(nh) + " (" + format_number(layers, 4) +
                       " layers) compresses the bottom contacts by " + format_number(r.static_overlap, 4) +
                       " of d (m g × layers / k with contact.stiffness = " + format_number(s.stiffness, 4) +
                       " N/m), beyond the guard run.max_overlap = " + format_number(s.max_overlap, 4) +
                       ": raise contact.stiffness (the paper's is 1e6 N/m) or lower bed.hosts");
  for (const auto& pr : r.pairs) {
    if (!pr.present || !(pr.impact_overlap > 0.5 * s.max_overlap)) continue;
    const std::string what = pr.name + " impacts at " + format_number(r.impact_speed, 4) +
                             " m/s overlap by " + format_number(pr.impact_overlap, 4) + " of the diameter, ";
    // The reference speed is a bound, not a prediction (most beds never reach it), so an overlap past the
    // guard is a warning; one past the whole diameter means the disks pass through each other: refused.
    if (pr.impact_overlap > 1)
      r.errors.push_back(what + "so the disks would pass through each other: raise contact.stiffness");
    else
      r.warnings.push_back(what + (pr.impact_overlap > s.max_overlap ? "beyond" : "near") +
                           " the guard run.max_overlap = " + format_number(s.max_overlap, 4) +
                           ": raise contact.stiffness");
  }
}

}  // namespace

CheckReport check_scene(const SceneDef& s) {
  CheckReport r;
  dem::WorldParams p = base_params(s);
  const double tc_min = pair_reports(s, p, r);
  if (s.has_friction() && s.integrator == "gear5")
    r.errors.push_back(
        "contact.friction with run.integrator = \"gear5\": Gear's predictor–corrector here has "
        "no rotation; use run.integrator = \"velocity_verlet\" or contact.friction = 0");
  const double period = 1.0 / s.frequency;
  const double dt_max = s.dt ? *s.dt : tc_min / s.tc_over_dt;
  if (std::isfinite(dt_max) && !check_step_counts(s, period / 20 / dt_max, r)) return r;
  if (std::isfinite(dt_max)) {
    r.steps_per_slice = dem::steps_per_slice_for(period, 20, dt_max);
    r.dt = period / (20.0 * static_cast<double>(r.steps_per_slice));
  }
  r.impact_speed = std::max(2.0 * (p.amplitude * p.omega), 0.1);
  per_pair_steps(p, r);
  step_against_contact(s, tc_min, r);
  overlap_checks(s, p, r);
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
    for (const auto& q : s.particles)
      ps.push_back({q.x, q.z, q.vx, q.vz, q.species == "host" ? 0 : 1, q.omega});
  } else {
    Rng rng(s.seed);
    dem::BedSpec spec;
    spec.hosts = s.hosts;
    spec.intruders = s.intruders;
    spec.intruder_positions = s.intruder_positions;
    spec.held_separation = s.held_separation.value_or(0.0);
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
    const std::string what = who(w->i) + " and " + who(w->j) + " start overlapping by " +
                             format_number(w->overlap, 4) + " m (" + format_number(w->ratio, 4) +
                             " of the smaller diameter)";
    // Both placed by the generator: nothing of theirs the user can move; the bed is too small for them.
    if (!s.explicit_particles() && what.find("generated") == 0 && who(w->j).find("generated") == 0)
      throw Error("the generator cannot place " + std::to_string(s.hosts) + " hosts and " +
                  std::to_string(s.intruders) + " intruders of " + format_number(s.intruder_diameter, 4) +
                  " m in bed.width = " + format_number(s.width, 4) + " m without overlaps (" + what +
                  "): lower intruders.count, widen bed.width, or place them with intruders.positions");
    throw Error(what + ": move them apart; initial overlaps above 0.1 % are refused");
  }
  return ps;
}

}  // namespace vb::scene
