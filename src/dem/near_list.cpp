#include "dem/near_list.hpp"

#include <algorithm>
#include <cmath>

#include "dem/sizes.hpp"

namespace vb::dem {
namespace {
// Room for the fastest particle to speed up while a bound is used.
constexpr double kNearSpeedFactor = 1.25;
constexpr std::int64_t kNearMaxSteps = 1 << 20;
// The default margin (default_near_fraction): skin/8, at most d/80.
constexpr double kNearFraction = 1.0 / 8, kNearMarginMax = 1.0 / 80;

// Per tile c, how many pairs of the list (a prefix) refer only to particles of tiles ≤ c; and per segment c
// (the pairs between the prefixes of tiles c − 1 and c) the lowest tile its pairs refer to. The largest index
// seen so far only grows, so tile c's prefix ends at the first pair that reaches past it, and a pair is in
// the segment of the tile its prefix's reach has got to.
void segment_tiles(const Index* i, const Index* j, std::size_t pairs, Index n,
                   std::vector<std::size_t>& ready, std::vector<std::uint32_t>& low) {
  const std::size_t tiles = tile_count(n);
  ready.resize(tiles);
  low.resize(tiles);
  for (std::size_t c = 0; c < tiles; ++c) low[c] = static_cast<std::uint32_t>(c);
  Index reach = 0;
  std::size_t c = 0;
  for (std::size_t q = 0; q < pairs; ++q) {
    const Index a = std::min(i[q], j[q]), b = std::max(i[q], j[q]);
    reach = std::max(reach, b);
    const auto t = static_cast<std::size_t>(reach / kTile);
    while (c < t) ready[c++] = q;
    low[t] = std::min(low[t], static_cast<std::uint32_t>(a / kTile));
  }
  while (c < tiles) ready[c++] = pairs;
}
}  // namespace

double default_near_fraction(double host_diameter, double skin) {
  return std::min(kNearFraction, kNearMarginMax * host_diameter / skin);
}

void NearList::reserve(std::size_t n) {
  if (i.size() < n) {
    i.resize(n);
    j.resize(n);
    q.resize(n);
    touch.resize(n);
  }
}

std::size_t NearList::bytes() const {
  return (i.capacity() + j.capacity()) * sizeof(Index) + (q.capacity() + touch.capacity()) * 4;
}

void NearList::refresh(const kernels::PairsIn& verlet, double margin) {
  reserve(verlet.n);
  size = kernels::find_near(verlet, margin, i.data(), j.data(), q.data(), touch.data(), &touching);
}

void NearList::find_touching(const kernels::PairsIn& at) {
  kernels::PairsIn in = at;
  in.i = i.data();
  in.j = j.data();
  in.n = size;
  touching = kernels::find_touching(in, touch.data());
}

std::size_t NearList::refresh_segment(const kernels::PairsIn& verlet, std::size_t from, std::size_t to,
                                      double margin, std::size_t t, std::size_t* touching_out) {
  kernels::PairsIn in = verlet;
  in.i += from;
  in.j += from;
  in.n = to - from;
  const std::size_t count = kernels::find_near(in, margin, i.data() + from, j.data() + from, q.data() + from,
                                               touch.data() + t, touching_out);
  for (std::size_t u = from; u < from + count; ++u) q[u] += static_cast<std::uint32_t>(from);
  for (std::size_t u = t; u < t + *touching_out; ++u) touch[u] += static_cast<std::uint32_t>(from);
  return count;
}

std::size_t NearList::touch_segment(const kernels::PairsIn& at, std::size_t from, std::size_t count,
                                    std::size_t t) {
  kernels::PairsIn in = at;
  in.i = i.data() + from;
  in.j = j.data() + from;
  in.n = count;
  const std::size_t n = kernels::find_touching(in, touch.data() + t);
  for (std::size_t u = t; u < t + n; ++u) touch[u] += static_cast<std::uint32_t>(from);
  return n;
}

NearBound near_bound(double v2, double margin, double dt) {
  NearBound b;
  b.speed = kNearSpeedFactor * std::sqrt(v2);
  // Steps the lists stay valid (0.999: room for the rounding of the positions); an unbounded or non-finite
  // speed gives 0, a refresh at every step.
  const double steps = 0.999 * margin / (2.0 * b.speed * dt);
  b.steps = steps >= 1 ? static_cast<std::int64_t>(std::min(steps, static_cast<double>(kNearMaxSteps))) : 0;
  if (!(b.speed < INFINITY)) b.steps = 0;
  return b;
}

void NearSegments::index(const PairList& small, Index n, bool tiled) {
  ready.clear();
  if (tiled) segment_tiles(small.i.data(), small.j.data(), small.size(), n, ready, low);
  const std::size_t tiles = ready.size();
  count.assign(tiles, 0);
  left.assign(tiles, 0);
  bound2.assign(tiles, 0.0);
  speed2.assign(tiles, 0.0);
}

std::size_t NearSegments::bytes() const {
  return ready.capacity() * sizeof(std::size_t) + low.capacity() * 4 +
         count.capacity() * sizeof(std::size_t) + left.capacity() * 8 +
         (bound2.capacity() + speed2.capacity()) * sizeof(double);
}

std::size_t NearLists::bytes() const {
  return list[0].bytes() + list[1].bytes() + seg.bytes();
}

}  // namespace vb::dem
