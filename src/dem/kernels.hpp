#pragma once
// The data-parallel passes of a step as free functions: the per-particle sweep and kick, the distance passes
// over pair lists, the host contact forces. On x86-64 each is compiled for AVX-512, AVX2 and the baseline
// (SSE2) and the best the CPU has is picked at run time, so a portable build still uses the wide registers.
// They use element-wise IEEE operations only (no reassociated floating-point sums, no contraction:
// -ffp-contract=off), so every path gives the same bits (tests/unit/test_kernels.cpp runs each).
#include <cstddef>
#include <cstdint>

#include "core/types.hpp"

namespace vb::dem::kernels {

enum class Isa { Baseline, Avx2, Avx512 };
Isa best_isa();  // the widest path this CPU runs
bool isa_supported(Isa isa);
// Selects the path for every following call (tests and bench throughput compare them). Not thread-safe: call
// before any World steps.
void use_isa(Isa isa);
Isa current_isa();
const char* isa_name(Isa isa);

struct SweepIn {
  double* x;
  double* z;
  double* vx;
  double* vz;
  double* ax;
  double* az;
  const double* x0;  // positions at the last Verlet build; null: skip that check (moved = false)
  const double* z0;
  Index n;
  double dt, half_dt, width, gravity;
  double moved2;  // m², (skin/2)²: a particle farther than this from its build position needs a rebuild
  double fast2;   // m²/s², a particle faster than this ends the near list's bound
  bool pending_kick = false;  // first the previous step's second half kick, v += ½ dt a
  bool speed = false;         // also the largest half-step speed (SweepOut::speed2)
};

struct SweepOut {
  bool moved = false;  // some particle moved more than skin/2 since the build (or is not finite)
  bool fast = false;   // some particle's half-step speed exceeds √fast2 (or is not finite)
  double speed2 = 0;   // m²/s², with SweepIn::speed: the largest half-step v² (NaN when one is not finite)
};

// Every particle: [the previous step's second half kick,] half kick, drift, periodic wrap, forces reset to
// gravity, and the two checks.
SweepOut sweep(const SweepIn& in);

// v += ½ dt a: the second half kick.
void kick(double* vx, double* vz, const double* ax, const double* az, Index n, double half_dt);

struct PairsIn {
  const Index* i;
  const Index* j;
  std::size_t n;
  const double* x;
  const double* z;
  const double* radius;  // null: every pair has the radius sum rs
  double rs;             // m, radius sum when radius is null
  double width;
};

// Positions k of the pairs that touch (r < r_i + r_j, minimum image), ascending, into touch[0 … return).
// Branch-free: touch needs room for n entries.
std::size_t find_touching(const PairsIn& in, std::uint32_t* touch);

// The pairs within r_i + r_j + margin (the near list: i, j and their position q in the input list), and among
// them those touching now (positions in the near list). Branch-free: each output needs room for n entries.
// Returns the near count; *touching receives the touching count.
std::size_t find_near(const PairsIn& in, double margin, Index* near_i, Index* near_j, std::uint32_t* near_q,
                      std::uint32_t* touch, std::size_t* touching);

}  // namespace vb::dem::kernels

namespace vb::dem::kernels {

// The contacts of touching pairs of hosts (one species: radius sum rs, coefficients k and γ, inverse mass
// im), pass one of two: per touching pair t (positions touch[t] in the near list ni, nj) the velocity changes
// dv = f n im (applied +dv to i, −dv to j by the caller, in order), the overlap ratio ov / d and, when diss
// is given, the dissipation rate (k ov − f) v_n. The same expressions as World's scalar loop, element-wise.
struct HostContactsIn {
  const std::uint32_t* touch;
  std::size_t n;
  const Index* ni;
  const Index* nj;
  const double *x, *z, *vx, *vz;
  double rs, width, stiffness, damping, inv_mass, inv_dmin;
  bool clip;
};
void host_contacts(const HostContactsIn& in, double* dvx, double* dvz, double* ratio, double* diss);

// Pass two: ax[i] += dvx, az[i] += dvz, ax[j] −= dvx, az[j] −= dvz in list order; the largest ratio above
// `worst` (the first one on ties) with its pair; when diss is given, its terms added one by one onto
// *diss_sum (so a list added in pieces gives the sum of one call).
struct Worst {
  double ratio;
  Index i, j;
};
void add_host_contacts(const std::uint32_t* touch, std::size_t n, const Index* ni, const Index* nj,
                       const double* dvx, const double* dvz, const double* ratio, const double* diss,
                       double* ax, double* az, Worst& worst, double* diss_sum);

// The same with friction (World::friction_pairs' law for hosts of one species, dem/friction.cpp), pass one:
// dv now includes the tangential force, dw = −l F_t / I is the angular velocity change of each of the two
// disks (the same for both: equal radii), diss adds the tangential dissipation; each contact's spring comes
// in as xi0[t] and goes out as xi[t] (the caller gathers and scatters them, which keeps this loop
// vectorisable).
struct HostFrictionIn {
  HostContactsIn c;
  const double* omega;
  const double* xi0;
  double radius, kt, gt, mu, inv_inertia, dt;
};
void host_friction_contacts(const HostFrictionIn& in, double* dvx, double* dvz, double* dw, double* ratio,
                            double* diss, double* xi);
// Pass two: add_host_contacts and alpha[i] += dw, alpha[j] += dw, in list order.
void add_host_friction(const std::uint32_t* touch, std::size_t n, const Index* ni, const Index* nj,
                       const double* dvx, const double* dvz, const double* dw, const double* ratio,
                       const double* diss, double* ax, double* az, double* alpha, Worst& worst,
                       double* diss_sum);

}  // namespace vb::dem::kernels
