#include "dem/bed.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace vb::dem {

double rest_height(const WorldParams& p, int hosts) {
  const double d = 2.0 * p.species[0].radius;
  // Hexagonal packing: a row holds W/d disks and rows are √3/2 d apart.
  const double per_row = std::max(1.0, std::floor(p.width / d));
  return std::ceil(hosts / per_row) * d * std::sqrt(3.0) / 2.0 + d * (1.0 - std::sqrt(3.0) / 2.0);
}

std::vector<ParticleInit> generate_bed(const WorldParams& p, const BedSpec& spec, Rng& rng) {
  std::vector<ParticleInit> out;
  const double r = p.species[0].radius, d = 2 * r;
  const double floor_z = -p.amplitude;
  const double s = d * (1.0 + spec.gap);
  const double jitter = 0.5 * (s - d) * 0.999;
  const int per_row = static_cast<int>(std::floor(p.width / s));
  if (per_row < 1) throw Error("bed.width is narrower than one host lattice spacing");
  const double sx = p.width / per_row;
  // Intruders.
  std::vector<ParticleInit> intruders;
  if (spec.intruders > 0) {
    const double ri = p.species.at(1).radius;
    const double mid = floor_z + std::max(rest_height(p, spec.hosts) * 0.5, ri + d);
    const double spacing = p.width / spec.intruders;
    for (int k = 0; k < spec.intruders; ++k) {
      ParticleInit q;
      q.species = 1;
      if (k < static_cast<int>(spec.intruder_positions.size())) {
        q.x = spec.intruder_positions[k].x();
        q.z = spec.intruder_positions[k].y();
      } else {
        q.x = spacing * (k + 0.5);
        q.z = mid + (k % 2) * (2 * ri + s) * (spacing < 2 * ri + s ? 1 : 0);
      }
      intruders.push_back(q);
    }
  }
  auto clear_of_intruders = [&](double x, double z) {
    for (const auto& q : intruders) {
      double dx = std::fabs(x - q.x);
      dx = std::min(dx, p.width - dx);
      const double ri = p.species[1].radius;
      const double lim = ri + r + jitter * 1.5 + 1e-9;
      if (dx * dx + (z - q.z) * (z - q.z) < lim * lim) return false;
    }
    return true;
  };
  int placed = 0;
  for (int row = 0; placed < spec.hosts; ++row) {
    if (row > 100000)
      throw Error("bed.hosts = " + std::to_string(spec.hosts) + " do not fit in 100000 rows of " +
                  std::to_string(per_row) + " (bed.width holds " + std::to_string(per_row) +
                  " hosts per row" +
                  (intruders.empty() ? std::string() : ", fewer in the rows the intruders take") +
                  "): widen bed.width or lower bed.hosts");
    const double z = floor_z + r + jitter + row * s + 1e-6;
    for (int c = 0; c < per_row && placed < spec.hosts; ++c) {
      const double x = sx * (c + 0.5);
      if (!clear_of_intruders(x, z)) continue;
      ParticleInit q;
      q.species = 0;
      q.x = x + rng.uniform(-jitter, jitter) * (sx - d) / (s - d);
      q.z = z + rng.uniform(-jitter, jitter);
      q.vx = rng.uniform(-spec.speed, spec.speed);
      q.vz = rng.uniform(-spec.speed, spec.speed);
      out.push_back(q);
      ++placed;
    }
  }
  for (auto& q : intruders) {
    q.vx = rng.uniform(-spec.speed, spec.speed) / 3;
    q.vz = rng.uniform(-spec.speed, spec.speed) / 3;
    out.push_back(q);
  }
  return out;
}

std::optional<OverlapReport> worst_overlap(const WorldParams& p, const std::vector<ParticleInit>& ps,
                                           double floor_z) {
  std::optional<OverlapReport> best;
  auto consider = [&](Index i, Index j, double ov, double dmin) {
    if (ov <= 0) return;
    const double ratio = ov / dmin;
    if (!best || ratio > best->ratio) best = OverlapReport{i, j, ov, ratio};
  };
  const auto n = static_cast<Index>(ps.size());
  // O(N²) once at start-up: explicit lists are small, generated beds are overlap-free by construction.
  for (Index i = 0; i < n; ++i) {
    const double ri = p.species[ps[i].species].radius;
    consider(i, -1, ri - (ps[i].z - floor_z), 2 * ri);
    for (Index j = i + 1; j < n; ++j) {
      const double rj = p.species[ps[j].species].radius;
      double dx = std::fmod(std::fabs(ps[i].x - ps[j].x), p.width);
      dx = std::min(dx, p.width - dx);
      const double dz = ps[i].z - ps[j].z;
      consider(i, j, ri + rj - std::sqrt(dx * dx + dz * dz), 2 * std::min(ri, rj));
    }
  }
  return best;
}

}  // namespace vb::dem
