// The sinks every trajectory with statistics or a run folder carries besides the folder's own: the
// statistics' observers and the ledger's bookkeeping (RunBook, kept in the checkpoint's "run" section).
#include <limits>

#include "core/bytes.hpp"
#include "core/format.hpp"
#include "pipeline/trajectory.hpp"

namespace vb::pipeline {

void RunBook::save(ByteWriter& w) const {
  w.put<std::uint32_t>(2);
  w.put(wall_seconds);
  w.put(energy_at_measure);
  w.put_vec(cycle_floor_force);
  w.put(impulse_at_cycle);
  w.put_vec(cycle_time);
  w.put_vec(cycle_energy);
  w.put_vec(cycle_com_z);
}

void RunBook::load(ByteReader& r) {
  const auto version = r.get<std::uint32_t>();
  if (version != 1 && version != 2) r.fail("unknown run bookkeeping version");
  wall_seconds = r.get<double>();
  energy_at_measure = r.get<double>();
  cycle_floor_force = r.get_vec<double>();
  impulse_at_cycle = r.get<double>();
  if (version >= 2) {
    cycle_time = r.get_vec<double>();
    cycle_energy = r.get_vec<double>();
    cycle_com_z = r.get_vec<double>();
  }
  // A run checkpointed before version 2 has no rows for its earlier cycles: NaN there, so that rows stay
  // aligned with the cycles.
  const std::size_t n = cycle_floor_force.size();
  for (auto* v : {&cycle_time, &cycle_energy, &cycle_com_z})
    if (v->size() != n) v->resize(n, std::numeric_limits<double>::quiet_NaN());
}

std::string RunBook::log_csv(double weight) const {
  std::string t = "time_s,cycle,floor_force_over_weight,energy_J,com_height_m\n";
  t.reserve(t.size() + 96 * cycle_floor_force.size());
  for (std::size_t c = 0; c < cycle_floor_force.size(); ++c) {
    t += format_shortest(cycle_time[c]);
    t += ',' + std::to_string(c + 1) + ',';
    t += format_shortest(cycle_floor_force[c] / weight);
    t += ',' + format_shortest(cycle_energy[c]) + ',' + format_shortest(cycle_com_z[c]) + '\n';
  }
  return t;
}

double center_of_mass_height(const dem::World& w) {
  const auto& p = w.particles();
  double zc = 0;
  for (Index i = 0; i < p.size(); ++i) zc += p.z[i] * p.mass[i];
  return zc / w.total_mass();
}

void StatsSink::fire(const Schedule& s) {
  set_.observe(s.world().sample(), s.clock().measured_cycle());
}

void BalanceSink::begin_measurement(const Schedule& s) {
  book_.energy_at_measure = s.world().energy();
  book_.impulse_at_cycle = 0;
  book_.cycle_floor_force.clear();
  book_.cycle_time.clear();
  book_.cycle_energy.clear();
  book_.cycle_com_z.clear();
}

void BalanceSink::fire(const Schedule& s) {
  const dem::World& w = s.world();
  const double imp = w.ledger().floor_impulse_z;
  book_.cycle_floor_force.push_back((imp - book_.impulse_at_cycle) / w.params().period());
  book_.impulse_at_cycle = imp;
  book_.cycle_time.push_back(static_cast<double>(w.step_count()) * w.params().dt);
  book_.cycle_energy.push_back(w.energy());
  book_.cycle_com_z.push_back(center_of_mass_height(w));
}

void BalanceSink::fill(stats::Balance& b, const Schedule& s) const {
  const dem::World& w = s.world();
  b.cycle_floor_force = book_.cycle_floor_force;
  b.weight = w.total_mass() * w.params().gravity;
  if (s.measuring_started()) {
    const auto& l = w.ledger();
    b.injected = l.floor_work;
    b.dissipated = l.dissipated;
    b.energy_change = w.energy() - book_.energy_at_measure;
    b.seconds = l.time;
  }
}

}  // namespace vb::pipeline
