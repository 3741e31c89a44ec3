#pragma once
// The bed sizes at which the World changes how it stores and steps a bed (none changes the physics). Apart
// from world.hpp so that the scene's defaults (a wider skin for wide beds) can name them without the World.
#include <cstddef>
#include <cstdint>

#include "core/types.hpp"

namespace vb::dem {

// A bed of at least kSortedFrom particles is kept sorted by cell (dem/cell_order.hpp) and stepped a tile at a
// time (dem/tiles.cpp); smaller beds keep their given order, and every bit of their trajectories.
inline constexpr Index kSortedFrom = 8192;
// Verlet rebuilds between two sorts of such a bed.
inline constexpr std::int64_t kSortEvery = 4;
// Particles per tile of a tiled step: 2048 particles' sweep arrays (64 B each) and the two rows of cells a
// pair can reach ahead of them in a 20 m bed stay within a 1 MB L2 cache.
inline constexpr Index kTile = 2048;
static_assert(kSortedFrom >= 4 * kTile, "tiles pay only in beds of several tiles");
constexpr std::size_t tile_count(Index n) {
  return static_cast<std::size_t>((n + kTile - 1) / kTile);
}

}  // namespace vb::dem
