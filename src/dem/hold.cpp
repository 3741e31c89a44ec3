// Held pairs (issue 24): the two intruders at a fixed horizontal separation s, their pair free to move.
//
// The constraint x_b − x_a = s (minimum image) is linear, and the two intruders have equal masses, so its
// force is internal and exact in closed form: the constraint force on a is ½ m (a_b − a_a) along x, minus
// that on b, which replaces both x accelerations by their mean ā = ½ (a_a + a_b). With equal x velocities at
// the start, every kick adds the same ½ dt ā to both and every drift the same dt v: the separation stays s up
// to the rounding of the two positions (≈ 1e-16 m per step, a random walk), with no projection step that the
// Verlet skin, the near lists' speed bounds or the tiled sweep would have to know of. The pair's centre of
// mass feels the mean of the host forces on both, as a free pair's does, so the bed's horizontal momentum is
// conserved as without the constraint; only the relative motion is removed. z stays free for each.
// The host force on each intruder is the contacts' impulse (Effects::intruder_impulse), which the constraint
// force never enters: that is what a held pair measures.
#include <cmath>

#include "dem/world.hpp"

namespace vb::dem {

void World::init_hold() {
  if (!params_.hold_pair) return;
  const std::vector<Index>& l = nl_.large();
  if (l.size() != 2)
    throw Error("world: a held pair needs exactly two large particles, not " + std::to_string(l.size()));
  const Index a = l[0], b = l[1];
  if (p_.mass[a] != p_.mass[b])
    throw Error(
        "world: a held pair needs two large particles of equal mass (the constraint force is then "
        "the mean of their x accelerations)");
  // The constraint holds the relative x velocity at zero from the start.
  const double v = 0.5 * (p_.vx[a] + p_.vx[b]);
  p_.vx[a] = p_.vx[b] = v;
}

void World::hold_forces() {
  if (!params_.hold_pair) return;
  const Index a = nl_.large()[0], b = nl_.large()[1];
  const double mean = 0.5 * (p_.ax[a] + p_.ax[b]);
  p_.ax[a] = p_.ax[b] = mean;
}

}  // namespace vb::dem
