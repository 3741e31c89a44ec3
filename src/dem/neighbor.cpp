#include "dem/neighbor.hpp"

#include <algorithm>
#include <cmath>

namespace vb::dem {
namespace {
// Up to this many large particles the large–large pairs are found by testing all of them (the order the
// trajectories of the presets were made with); above it through their own cells.
constexpr std::size_t kFewLarge = 64;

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
  double r_large = r_small_;
  for (const Index i : large_idx_) r_large = std::max(r_large, s.radius[i]);
  large_cell_ = 2.0 * r_large + skin_;
}

void NeighborList::build(const Particles& s) {
  // The small list is overwritten in place (add_small_pairs): clearing it would zero it first.
  large_.clear();
  cells_.bin(s.x.data(), s.z.data(), small_idx_, width_, cell_);
  add_small_pairs(s);
  add_large_pairs(s);
  x0_ = s.x;
  z0_ = s.z;
  find_floor_candidates(s);
  ++builds_;
}

std::size_t NeighborList::bytes() const {
  std::size_t b = cells_.bytes() + large_cells_.bytes();
  for (const PairList* l : {&small_, &large_})
    b += (l->i.capacity() + l->j.capacity()) * sizeof(Index) + l->type.capacity() +
         l->slot.capacity() * sizeof(std::int32_t);
  return b + (x0_.capacity() + z0_.capacity()) * sizeof(double) +
         (floor_idx_.capacity() + small_idx_.capacity() + large_idx_.capacity()) * sizeof(Index) +
         slot_of_.capacity() * sizeof(std::int32_t);
}

void NeighborList::find_floor_candidates(const Particles& s) {
  // Until the next build no particle moves more than skin/2, and the floor never rises above +A.
  floor_idx_.clear();
  for (Index i = 0; i < s.size(); ++i)
    if (!(z0_[i] - s.radius[i] > floor_top_ + 0.5 * skin_)) floor_idx_.push_back(i);
}

void NeighborList::add_small_pairs(const Particles& s) {
  const int S = species_count_;
  // Branch-free: every candidate is written at the end of the list, which advances only when it is a pair
  // (the arrays grow ahead of it; sized to the pairs at the end).
  std::size_t m = 0;
  const std::size_t room = std::max<std::size_t>(1024, small_.i.capacity());
  small_.i.resize(room);
  small_.j.resize(room);
  small_.type.resize(room);
  auto grow = [&] {
    const std::size_t cap = std::max<std::size_t>(1024, 2 * small_.i.size());
    small_.i.resize(cap);
    small_.j.resize(cap);
    small_.type.resize(cap);
  };
  auto try_pair = [&](Index a, Index b) {
    if (m == small_.i.size()) grow();
    const double dx = min_image(s.x[a] - s.x[b], width_);
    const double dz = s.z[a] - s.z[b];
    const double cut = s.radius[a] + s.radius[b] + skin_;
    small_.i[m] = a;
    small_.j[m] = b;
    small_.type[m] = static_cast<std::uint8_t>(s.species[a] * S + s.species[b]);
    m += dx * dx + dz * dz < cut * cut;
  };
  if (cells_.columns() < 3) {
    // Too narrow for a periodic stencil without double counting: all pairs (only tiny test boxes get here).
    for (std::size_t u = 0; u < small_idx_.size(); ++u)
      for (std::size_t v = u + 1; v < small_idx_.size(); ++v) try_pair(small_idx_[u], small_idx_[v]);
  } else {
    cells_.for_each_pair(try_pair);
  }
  small_.i.resize(m);
  small_.j.resize(m);
  small_.type.resize(m);
  small_.slot.assign(m, -1);
}

void NeighborList::add_large_pairs(const Particles& s) {
  const int S = species_count_;
  auto push = [&](Index a, Index big) {
    large_.i.push_back(a);
    large_.j.push_back(big);
    large_.type.push_back(static_cast<std::uint8_t>(s.species[a] * S + s.species[big]));
    large_.slot.push_back(s.species[a] == 0 && slot_of_[a] < 0 ? slot_of_[big] : -1);
  };
  for (const Index big : large_idx_) {
    const double reach = s.radius[big] + r_small_ + skin_;
    cells_.for_each_near(s.x[big], s.z[big], reach, [&](Index a) {
      const double dx = min_image(s.x[a] - s.x[big], width_);
      const double dz = s.z[a] - s.z[big];
      const double cut = s.radius[a] + s.radius[big] + skin_;
      if (dx * dx + dz * dz < cut * cut) push(a, big);
    });
  }
  auto try_large = [&](Index a, Index b) {
    const double dx = min_image(s.x[a] - s.x[b], width_);
    const double dz = s.z[a] - s.z[b];
    const double cut = s.radius[a] + s.radius[b] + skin_;
    if (dx * dx + dz * dz < cut * cut) push(a, b);
  };
  // Large–large: all pairs while they are few; many large particles get their own cells (large enough for the
  // largest), so that a bed of many intruders stays linear.
  if (large_idx_.size() <= kFewLarge) {
    for (std::size_t u = 0; u < large_idx_.size(); ++u)
      for (std::size_t v = u + 1; v < large_idx_.size(); ++v) try_large(large_idx_[u], large_idx_[v]);
    return;
  }
  large_cells_.bin(s.x.data(), s.z.data(), large_idx_, width_, large_cell_);
  if (large_cells_.columns() < 3) {
    for (std::size_t u = 0; u < large_idx_.size(); ++u)
      for (std::size_t v = u + 1; v < large_idx_.size(); ++v) try_large(large_idx_[u], large_idx_[v]);
    return;
  }
  large_cells_.for_each_pair(try_large);
}

}  // namespace vb::dem
