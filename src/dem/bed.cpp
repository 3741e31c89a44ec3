#include "dem/bed.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "dem/cells.hpp"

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
      } else if (spec.held_separation > 0) {
        q.x = 0.5 * p.width + (k == 0 ? -0.5 : 0.5) * spec.held_separation;
        q.z = mid;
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
                                           double floor_z, std::int64_t* pairs_tested) {
  std::optional<OverlapReport> best;
  std::int64_t tested = 0;
  const auto n = static_cast<Index>(ps.size());
  const double w = p.width, r_small = p.species[0].radius;
  std::vector<double> x(n), z(n), rad(n);
  std::vector<Index> small, large;
  for (Index i = 0; i < n; ++i) {
    x[i] = std::fmod(ps[i].x, w);
    if (x[i] < 0) x[i] += w;
    if (x[i] >= w) x[i] = 0;
    z[i] = ps[i].z;
    rad[i] = p.species.at(ps[i].species).radius;
    (rad[i] <= r_small ? small : large).push_back(i);
  }
  auto consider = [&](Index i, Index j, double ov, double dmin) {
    if (ov <= 0) return;
    const double ratio = ov / dmin;
    if (!best || ratio > best->ratio) best = OverlapReport{i, j, ov, ratio};
  };
  auto pair = [&](Index a, Index b) {
    ++tested;
    double dx = std::fabs(x[a] - x[b]);
    dx = std::min(dx, w - dx);
    const double dz = z[a] - z[b];
    consider(std::min(a, b), std::max(a, b), rad[a] + rad[b] - std::sqrt(dx * dx + dz * dz),
             2 * std::min(rad[a], rad[b]));
  };
  // Cells as the neighbour list has them (linear in the particle count); all pairs only where the box is
  // narrower than three cells.
  auto pairs_in_cells = [&](const std::vector<Index>& v, double cell, CellGrid& cells) {
    cells.bin(x.data(), z.data(), v, w, cell);
    if (cells.columns() >= 3) return cells.for_each_pair(pair);
    for (std::size_t u = 0; u < v.size(); ++u)
      for (std::size_t k = u + 1; k < v.size(); ++k) pair(v[u], v[k]);
  };
  for (Index i = 0; i < n; ++i) consider(i, -1, rad[i] - (z[i] - floor_z), 2 * rad[i]);
  CellGrid cells, large_cells;
  pairs_in_cells(small, 2 * r_small, cells);
  double r_large = r_small;
  for (const Index b : large) {
    r_large = std::max(r_large, rad[b]);
    cells.for_each_near(x[b], z[b], rad[b] + r_small, [&](Index a) { pair(a, b); });
  }
  pairs_in_cells(large, 2 * r_large, large_cells);
  if (pairs_tested) *pairs_tested = tested;
  return best;
}

}  // namespace vb::dem
