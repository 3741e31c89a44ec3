#include "dem/neighbor.hpp"

#include <algorithm>
#include <cmath>

namespace vb::dem {
namespace {
inline double min_image(double dx, double w) {
  if (dx > 0.5 * w) return dx - w;
  if (dx < -0.5 * w) return dx + w;
  return dx;
}
}  // namespace

void NeighborList::configure(const WorldParams& p, const Particles& s) {
  width_ = p.width;
  skin_ = p.skin;
  floor_top_ = std::fabs(p.amplitude);
  species_count_ = p.species_count();
  r_small_ = p.species[0].radius;
  cell_ = 2.0 * r_small_ + skin_;
  small_idx_.clear();
  large_idx_.clear();
  slot_of_.assign(s.size(), -1);
  for (Index i = 0; i < s.size(); ++i) {
    if (s.radius[i] <= r_small_) {
      small_idx_.push_back(i);
    } else {
      slot_of_[i] = static_cast<std::int32_t>(large_idx_.size());
      large_idx_.push_back(i);
    }
  }
  ncx_ = std::max(1, static_cast<int>(std::floor(width_ / cell_)));
}

void NeighborList::build(const Particles& s) {
  small_.clear();
  large_.clear();
  // Cell grid over the current height range; a particle far above the bed only adds empty rows.
  zmin_ = INFINITY;
  double zmax = -INFINITY;
  for (Index i : small_idx_) {
    zmin_ = std::min(zmin_, s.z[i]);
    zmax = std::max(zmax, s.z[i]);
  }
  if (small_idx_.empty()) zmin_ = zmax = 0;
  ncz_ = static_cast<int>(std::floor((zmax - zmin_) / cell_)) + 1;
  const double cw = width_ / ncx_;  // ≥ cell_
  const std::size_t ncells = static_cast<std::size_t>(ncx_) * ncz_;
  cell_start_.assign(ncells + 1, 0);
  cell_items_.resize(small_idx_.size());
  auto cell_of = [&](Index i) {
    int cx = std::min(ncx_ - 1, std::max(0, static_cast<int>(s.x[i] / cw)));
    int cz = std::min(ncz_ - 1, static_cast<int>((s.z[i] - zmin_) / cell_));
    return static_cast<std::size_t>(cz) * ncx_ + cx;
  };
  for (Index i : small_idx_) ++cell_start_[cell_of(i) + 1];
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  {
    std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (Index i : small_idx_) cell_items_[fill[cell_of(i)]++] = i;
  }
  add_small_pairs(s);
  add_large_pairs(s);
  x0_ = s.x;
  z0_ = s.z;
  find_floor_candidates(s);
  ++builds_;
}

void NeighborList::find_floor_candidates(const Particles& s) {
  // Until the next build no particle moves more than skin/2, and the floor never rises above +A.
  floor_idx_.clear();
  for (Index i = 0; i < s.size(); ++i)
    if (!(z0_[i] - s.radius[i] > floor_top_ + 0.5 * skin_)) floor_idx_.push_back(i);
}

void NeighborList::add_small_pairs(const Particles& s) {
  const int S = species_count_;
  auto try_pair = [&](Index a, Index b) {
    const double dx = min_image(s.x[a] - s.x[b], width_);
    const double dz = s.z[a] - s.z[b];
    const double cut = s.radius[a] + s.radius[b] + skin_;
    if (dx * dx + dz * dz < cut * cut) {
      small_.i.push_back(a);
      small_.j.push_back(b);
      small_.type.push_back(static_cast<std::uint8_t>(s.species[a] * S + s.species[b]));
      small_.slot.push_back(-1);
    }
  };
  if (ncx_ < 3) {
    // Too narrow for a periodic stencil without double counting: all pairs (only tiny test boxes get here).
    for (std::size_t u = 0; u < small_idx_.size(); ++u)
      for (std::size_t v = u + 1; v < small_idx_.size(); ++v) try_pair(small_idx_[u], small_idx_[v]);
    return;
  }
  // Half stencil: same cell (later items), then the four forward neighbours.
  static constexpr int kStencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (int cz = 0; cz < ncz_; ++cz) {
    for (int cx = 0; cx < ncx_; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cz) * ncx_ + cx;
      for (Index u = cell_start_[c]; u < cell_start_[c + 1]; ++u) {
        const Index a = cell_items_[u];
        for (Index v = u + 1; v < cell_start_[c + 1]; ++v) try_pair(a, cell_items_[v]);
        for (const auto& st : kStencil) {
          const int nz = cz + st[1];
          if (nz >= ncz_) continue;
          const int nx = (cx + st[0] + ncx_) % ncx_;
          const std::size_t n = static_cast<std::size_t>(nz) * ncx_ + nx;
          for (Index v = cell_start_[n]; v < cell_start_[n + 1]; ++v) try_pair(a, cell_items_[v]);
        }
      }
    }
  }
}

void NeighborList::add_large_pairs(const Particles& s) {
  const int S = species_count_;
  auto push = [&](Index a, Index big) {
    large_.i.push_back(a);
    large_.j.push_back(big);
    large_.type.push_back(static_cast<std::uint8_t>(s.species[a] * S + s.species[big]));
    large_.slot.push_back(s.species[a] == 0 && slot_of_[a] < 0 ? slot_of_[big] : -1);
  };
  const double cw = width_ / ncx_;
  for (Index big : large_idx_) {
    const double reach = s.radius[big] + r_small_ + skin_;
    const int span_x = std::min(ncx_, static_cast<int>(std::ceil(reach / cw)) * 2 + 1);
    const int cx0 = static_cast<int>(std::floor((s.x[big] - reach) / cw));
    const int cz_lo = std::max(0, static_cast<int>(std::floor((s.z[big] - reach - zmin_) / cell_)));
    const int cz_hi = std::min(ncz_ - 1, static_cast<int>(std::floor((s.z[big] + reach - zmin_) / cell_)));
    for (int cz = cz_lo; cz <= cz_hi; ++cz) {
      for (int k = 0; k < span_x; ++k) {
        const int cx = ((cx0 + k) % ncx_ + ncx_) % ncx_;
        const std::size_t c = static_cast<std::size_t>(cz) * ncx_ + cx;
        for (Index u = cell_start_[c]; u < cell_start_[c + 1]; ++u) {
          const Index a = cell_items_[u];
          const double dx = min_image(s.x[a] - s.x[big], width_);
          const double dz = s.z[a] - s.z[big];
          const double cut = s.radius[a] + s.radius[big] + skin_;
          if (dx * dx + dz * dz < cut * cut) push(a, big);
        }
      }
    }
  }
  // Large–large: few, so all pairs.
  for (std::size_t u = 0; u < large_idx_.size(); ++u) {
    for (std::size_t v = u + 1; v < large_idx_.size(); ++v) {
      const Index a = large_idx_[u], b = large_idx_[v];
      const double dx = min_image(s.x[a] - s.x[b], width_);
      const double dz = s.z[a] - s.z[b];
      const double cut = s.radius[a] + s.radius[b] + skin_;
      if (dx * dx + dz * dz < cut * cut) push(a, b);
    }
  }
}

}  // namespace vb::dem
