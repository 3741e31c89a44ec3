#include "dem/kernels.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#include "dem/contact.hpp"

#define VB_INLINE inline __attribute__((always_inline))
#if defined(__x86_64__) && defined(__GNUC__) && !defined(VB_NO_DISPATCH)
#define VB_X86_DISPATCH 1
#else
#define VB_X86_DISPATCH 0
#endif

namespace vb::dem::kernels {
namespace {

// Selects rather than branches throughout: with -fno-trapping-math GCC if-converts them and vectorises the
// loops. The 'any' flags are kept as doubles set by a select (a reduction GCC vectorises even for SSE2; a
// count would be a serial floating-point sum). The arrays are restrict parameters: GCC honours restrict there
// (also once inlined), not on locals copied from a struct.
template <bool kPending, bool kMoved, bool kSpeed>
VB_INLINE SweepOut sweep_impl(double* __restrict x, double* __restrict z, double* __restrict vx,
                              double* __restrict vz, double* __restrict ax, double* __restrict az,
                              const double* __restrict x0, const double* __restrict z0, const Index n,
                              const double dt, const double h, const double w, const double g,
                              const double moved2, const double fast2) {
  double moved = 0, fast = 0;
  // The largest v² as the bits of |v²| (an integer maximum vectorises, a floating-point one would need
  // -ffinite-math-only): non-negative doubles order as their bit patterns, and a NaN comes out largest.
  std::int64_t speed2 = 0;
  for (Index i = 0; i < n; ++i) {
    const double axi = ax[i], azi = az[i];
    double vxi = vx[i], vzi = vz[i];
    if constexpr (kPending) {
      vxi = vxi + h * axi;
      vzi = vzi + h * azi;
    }
    vxi = vxi + h * axi;
    vzi = vzi + h * azi;
    double xi = x[i] + dt * vxi;
    const double zi = z[i] + dt * vzi;
    xi = xi >= w ? xi - w : xi;
    xi = xi < 0.0 ? xi + w : xi;
    x[i] = xi;
    z[i] = zi;
    vx[i] = vxi;
    vz[i] = vzi;
    ax[i] = 0.0;
    az[i] = -g;
    if constexpr (kMoved) {
      const double dx = min_image(xi - x0[i], w);
      const double dz = zi - z0[i];
      moved = !(dx * dx + dz * dz <= moved2) ? 1.0 : moved;  // NaN counts: the rebuild's guard stops the run
    }
    const double v2 = vxi * vxi + vzi * vzi;
    fast = !(v2 <= fast2) ? 1.0 : fast;
    if constexpr (kSpeed) {
      const std::int64_t b = std::bit_cast<std::int64_t>(v2) & 0x7fffffffffffffff;
      speed2 = b > speed2 ? b : speed2;
    }
  }
  return {moved != 0.0, fast != 0.0, std::bit_cast<double>(speed2)};
}

// Minimum-image squared distance of pair k and its radius sum. |dx| of the minimum image is min(|dx|, W −
// |dx|): the force loop's dx − W and dx + W have exactly that magnitude (W − |dx| rounds alike), and the min
// picks W − |dx| exactly when |dx| > W/2, so dx² has the force loop's bits with half the work.
template <bool kUniform>
VB_INLINE double gap2(const Index* __restrict pi, const Index* __restrict pj, const double* __restrict x,
                      const double* __restrict z, const double* __restrict radius, double rs, double w,
                      std::size_t k, double& sum) {
  const Index a = pi[k], b = pj[k];
  const double adx = std::fabs(x[a] - x[b]);
  const double wdx = w - adx;
  const double dx = wdx < adx ? wdx : adx;
  const double dz = z[a] - z[b];
  sum = kUniform ? rs : radius[a] + radius[b];
  return dx * dx + dz * dz;
}

template <bool kUniform>
VB_INLINE std::size_t touching_impl(const Index* __restrict pi, const Index* __restrict pj,
                                    const std::size_t n, const double* __restrict x,
                                    const double* __restrict z, const double* __restrict radius,
                                    const double rs, const double w, std::uint32_t* __restrict touch) {
  std::size_t m = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double sum;
    const double r2 = gap2<kUniform>(pi, pj, x, z, radius, rs, w, k, sum);
    touch[m] = static_cast<std::uint32_t>(k);
    m += r2 < sum * sum;
  }
  return m;
}

template <bool kUniform>
VB_INLINE std::size_t near_impl(const Index* __restrict pi, const Index* __restrict pj, const std::size_t n,
                                const double* __restrict x, const double* __restrict z,
                                const double* __restrict radius, const double rs, const double w,
                                const double margin, Index* __restrict near_i, Index* __restrict near_j,
                                std::uint32_t* __restrict near_q, std::uint32_t* __restrict touch,
                                std::size_t* touching) {
  std::size_t m = 0, t = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double sum;
    const double r2 = gap2<kUniform>(pi, pj, x, z, radius, rs, w, k, sum);
    const double cut = sum + margin;
    near_i[m] = pi[k];
    near_j[m] = pj[k];
    near_q[m] = static_cast<std::uint32_t>(k);
    touch[t] = static_cast<std::uint32_t>(m);
    t += r2 < sum * sum;
    m += r2 < cut * cut;
  }
  *touching = t;
  return m;
}

template <bool kDiss>
VB_INLINE void host_contacts_impl(const std::uint32_t* __restrict touch, const std::size_t n,
                                  const Index* __restrict ni, const Index* __restrict nj,
                                  const double* __restrict x, const double* __restrict z,
                                  const double* __restrict vx, const double* __restrict vz, const double rs,
                                  const double w, const double k, const double gamma, const double im,
                                  const double inv_dmin, const bool clip, double* __restrict dvx,
                                  double* __restrict dvz, double* __restrict ratio, double* __restrict diss) {
  for (std::size_t t = 0; t < n; ++t) {
    const std::uint32_t q = touch[t];
    const Index i = ni[q], j = nj[q];
    const ContactGeometry g = contact_geometry(min_image(x[i] - x[j], w), z[i] - z[j], rs);
    const double vn = (vx[i] - vx[j]) * g.nx + (vz[i] - vz[j]) * g.nz;
    const double f = normal_force(g.overlap, vn, k, gamma, clip);
    dvx[t] = f * g.nx * im;
    dvz[t] = f * g.nz * im;
    ratio[t] = g.overlap * inv_dmin;
    if constexpr (kDiss) diss[t] = (k * g.overlap - f) * vn;
  }
}

template <bool kDiss>
VB_INLINE void host_friction_impl(const HostFrictionIn& in, double* __restrict dvx, double* __restrict dvz,
                                  double* __restrict dw, double* __restrict ratio, double* __restrict diss,
                                  double* __restrict xs) {
  const HostContactsIn& c = in.c;
  const std::uint32_t* __restrict touch = c.touch;
  const Index* __restrict ni = c.ni, * __restrict nj = c.nj;
  const double* __restrict x = c.x, * __restrict z = c.z, * __restrict vx = c.vx, * __restrict vz = c.vz;
  const double* __restrict om = in.omega, * __restrict xi_in = in.xi0;
  const double k = c.stiffness, gamma = c.damping, im = c.inv_mass, kt = in.kt, gt = in.gt, dt = in.dt;
  for (std::size_t t = 0; t < c.n; ++t) {
    const std::uint32_t p = touch[t];
    const Index i = ni[p], j = nj[p];
    const ContactGeometry g = contact_geometry(min_image(x[i] - x[j], c.width), z[i] - z[j], c.rs);
    const double ddx = vx[i] - vx[j], ddz = vz[i] - vz[j];
    const double vn = ddx * g.nx + ddz * g.nz;
    const double f = normal_force(g.overlap, vn, k, gamma, c.clip);
    const double l = in.radius - 0.5 * g.overlap;
    const double vt = -ddx * g.nz + ddz * g.nx - (om[i] * l + om[j] * l);
    const double xi0 = xi_in[t];
    const TangentialForce tf = tangential_force(xi0, vt, f, kt, gt, in.mu, dt);
    xs[t] = tf.xi;
    dvx[t] = (f * g.nx - tf.f * g.nz) * im;
    dvz[t] = (f * g.nz + tf.f * g.nx) * im;
    dw[t] = -(l * tf.f) * in.inv_inertia;
    ratio[t] = g.overlap * c.inv_dmin;
    if constexpr (kDiss) diss[t] = (k * g.overlap - f) * vn - tf.f * vt - kt * tf.xi * (tf.xi - xi0) / dt;
  }
}

}  // namespace

namespace {
template <bool kDiss, bool kSpin = false>
VB_INLINE void add_impl(const std::uint32_t* __restrict touch, const std::size_t n,
                        const Index* __restrict ni, const Index* __restrict nj, const double* __restrict dvx,
                        const double* __restrict dvz, const double* __restrict ratio,
                        const double* __restrict diss, double* __restrict ax, double* __restrict az,
                        Worst& worst, double* diss_sum, const double* __restrict dw = nullptr,
                        double* __restrict alpha = nullptr) {
  Worst w = worst;
  // The terms continue the caller's running sum, so that a list added in pieces sums in the same order.
  double d = kDiss ? *diss_sum : 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    const std::uint32_t k = touch[t];
    const Index i = ni[k], j = nj[k];
    ax[i] += dvx[t];
    az[i] += dvz[t];
    ax[j] -= dvx[t];
    az[j] -= dvz[t];
    if constexpr (kSpin) {
      alpha[i] += dw[t];
      alpha[j] += dw[t];
    }
    if (ratio[t] > w.ratio) w = {ratio[t], i, j};
    if constexpr (kDiss) d += diss[t];
  }
  worst = w;
  if constexpr (kDiss) *diss_sum = d;
}
}  // namespace

void add_host_contacts(const std::uint32_t* touch, std::size_t n, const Index* ni, const Index* nj,
                       const double* dvx, const double* dvz, const double* ratio, const double* diss,
                       double* ax, double* az, Worst& worst, double* diss_sum) {
  if (diss)
    add_impl<true>(touch, n, ni, nj, dvx, dvz, ratio, diss, ax, az, worst, diss_sum);
  else
    add_impl<false>(touch, n, ni, nj, dvx, dvz, ratio, diss, ax, az, worst, diss_sum);
}

void add_host_friction(const std::uint32_t* touch, std::size_t n, const Index* ni, const Index* nj,
                       const double* dvx, const double* dvz, const double* dw, const double* ratio,
                       const double* diss, double* ax, double* az, double* alpha, Worst& worst,
                       double* diss_sum) {
  if (diss)
    add_impl<true, true>(touch, n, ni, nj, dvx, dvz, ratio, diss, ax, az, worst, diss_sum, dw, alpha);
  else
    add_impl<false, true>(touch, n, ni, nj, dvx, dvz, ratio, diss, ax, az, worst, diss_sum, dw, alpha);
}

namespace {
// The entry points' bodies, compiled once per instruction set below.
VB_INLINE SweepOut sweep_entry(const SweepIn& in) {
#define VB_SWEEP(P, M, S)                                                                            \
  sweep_impl<P, M, S>(in.x, in.z, in.vx, in.vz, in.ax, in.az, in.x0, in.z0, in.n, in.dt, in.half_dt, \
                      in.width, in.gravity, in.moved2, in.fast2)
  if (in.speed) {
    if (in.x0) return in.pending_kick ? VB_SWEEP(true, true, true) : VB_SWEEP(false, true, true);
    return in.pending_kick ? VB_SWEEP(true, false, true) : VB_SWEEP(false, false, true);
  }
  if (in.x0) return in.pending_kick ? VB_SWEEP(true, true, false) : VB_SWEEP(false, true, false);
  return in.pending_kick ? VB_SWEEP(true, false, false) : VB_SWEEP(false, false, false);
#undef VB_SWEEP
}

VB_INLINE void kick_entry(double* __restrict vx, double* __restrict vz, const double* __restrict ax,
                          const double* __restrict az, const Index n, const double half_dt) {
  for (Index i = 0; i < n; ++i) {
    vx[i] = vx[i] + half_dt * ax[i];
    vz[i] = vz[i] + half_dt * az[i];
  }
}

VB_INLINE std::size_t touching_entry(const PairsIn& in, std::uint32_t* touch) {
  return in.radius ? touching_impl<false>(in.i, in.j, in.n, in.x, in.z, in.radius, in.rs, in.width, touch)
                   : touching_impl<true>(in.i, in.j, in.n, in.x, in.z, in.radius, in.rs, in.width, touch);
}

VB_INLINE std::size_t near_entry(const PairsIn& in, double margin, Index* near_i, Index* near_j,
                                 std::uint32_t* near_q, std::uint32_t* touch, std::size_t* touching) {
  return in.radius ? near_impl<false>(in.i, in.j, in.n, in.x, in.z, in.radius, in.rs, in.width, margin,
                                      near_i, near_j, near_q, touch, touching)
                   : near_impl<true>(in.i, in.j, in.n, in.x, in.z, in.radius, in.rs, in.width, margin, near_i,
                                     near_j, near_q, touch, touching);
}

VB_INLINE void contacts_entry(const HostContactsIn& in, double* dvx, double* dvz, double* ratio,
                              double* diss) {
  if (diss)
    host_contacts_impl<true>(in.touch, in.n, in.ni, in.nj, in.x, in.z, in.vx, in.vz, in.rs, in.width,
                             in.stiffness, in.damping, in.inv_mass, in.inv_dmin, in.clip, dvx, dvz, ratio,
                             diss);
  else
    host_contacts_impl<false>(in.touch, in.n, in.ni, in.nj, in.x, in.z, in.vx, in.vz, in.rs, in.width,
                              in.stiffness, in.damping, in.inv_mass, in.inv_dmin, in.clip, dvx, dvz, ratio,
                              diss);
}

VB_INLINE void friction_entry(const HostFrictionIn& in, double* dvx, double* dvz, double* dw, double* ratio,
                              double* diss, double* xi) {
  if (diss)
    host_friction_impl<true>(in, dvx, dvz, dw, ratio, diss, xi);
  else
    host_friction_impl<false>(in, dvx, dvz, dw, ratio, diss, xi);
}

// One set of entry points per instruction set: the same inline bodies, compiled for each target.
#define VB_KERNEL_SET(NS, TARGET)                                                                       \
  namespace NS {                                                                                        \
  TARGET SweepOut sweep(const SweepIn& in) {                                                            \
    return sweep_entry(in);                                                                             \
  }                                                                                                     \
  TARGET void kick(double* vx, double* vz, const double* ax, const double* az, Index n, double h) {     \
    kick_entry(vx, vz, ax, az, n, h);                                                                   \
  }                                                                                                     \
  TARGET std::size_t touching(const PairsIn& in, std::uint32_t* t) {                                    \
    return touching_entry(in, t);                                                                       \
  }                                                                                                     \
  TARGET std::size_t near(const PairsIn& in, double m, Index* ni, Index* nj, std::uint32_t* nq,         \
                          std::uint32_t* t, std::size_t* nt) {                                          \
    return near_entry(in, m, ni, nj, nq, t, nt);                                                        \
  }                                                                                                     \
  TARGET void contacts(const HostContactsIn& in, double* a, double* b, double* c, double* d) {          \
    contacts_entry(in, a, b, c, d);                                                                     \
  }                                                                                                     \
  TARGET void friction(const HostFrictionIn& in, double* a, double* b, double* c, double* d, double* e, \
                       double* f) {                                                                     \
    friction_entry(in, a, b, c, d, e, f);                                                               \
  }                                                                                                     \
  }

VB_KERNEL_SET(base, )
#if VB_X86_DISPATCH
VB_KERNEL_SET(avx2, __attribute__((target("avx2"))))
VB_KERNEL_SET(avx512, __attribute__((target("avx512f"))))
#endif
#undef VB_KERNEL_SET

struct Table {
  decltype(&base::sweep) sweep;
  decltype(&base::kick) kick;
  decltype(&base::touching) touching;
  decltype(&base::near) near;
  decltype(&base::contacts) contacts;
  decltype(&base::friction) friction;
};

Table table_for(Isa isa) {
#if VB_X86_DISPATCH
  if (isa == Isa::Avx512)
    return {avx512::sweep, avx512::kick, avx512::touching, avx512::near, avx512::contacts, avx512::friction};
  if (isa == Isa::Avx2)
    return {avx2::sweep, avx2::kick, avx2::touching, avx2::near, avx2::contacts, avx2::friction};
#endif
  return {base::sweep, base::kick, base::touching, base::near, base::contacts, base::friction};
}

struct Dispatch {
  Isa isa = best_isa();
  Table table = table_for(isa);
};
Dispatch& dispatch() {
  static Dispatch d;
  return d;
}

}  // namespace

Isa best_isa() {
#if VB_X86_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Isa::Avx512;
  if (__builtin_cpu_supports("avx2")) return Isa::Avx2;
#endif
  return Isa::Baseline;
}

bool isa_supported(Isa isa) {
  return static_cast<int>(isa) <= static_cast<int>(best_isa());
}

void use_isa(Isa isa) {
  if (!isa_supported(isa))
    throw Error(std::string("kernels: this CPU cannot run the ") + isa_name(isa) + " path");
  dispatch() = {isa, table_for(isa)};
}

Isa current_isa() {
  return dispatch().isa;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::Avx512:
      return "avx512";
    case Isa::Avx2:
      return "avx2";
    default:
      return "baseline";
  }
}

SweepOut sweep(const SweepIn& in) {
  return dispatch().table.sweep(in);
}

void kick(double* vx, double* vz, const double* ax, const double* az, Index n, double half_dt) {
  dispatch().table.kick(vx, vz, ax, az, n, half_dt);
}

std::size_t find_touching(const PairsIn& in, std::uint32_t* touch) {
  return dispatch().table.touching(in, touch);
}

std::size_t find_near(const PairsIn& in, double margin, Index* near_i, Index* near_j, std::uint32_t* near_q,
                      std::uint32_t* touch, std::size_t* touching) {
  return dispatch().table.near(in, margin, near_i, near_j, near_q, touch, touching);
}

void host_contacts(const HostContactsIn& in, double* dvx, double* dvz, double* ratio, double* diss) {
  dispatch().table.contacts(in, dvx, dvz, ratio, diss);
}

void host_friction_contacts(const HostFrictionIn& in, double* dvx, double* dvz, double* dw, double* ratio,
                            double* diss, double* xi) {
  dispatch().table.friction(in, dvx, dvz, dw, ratio, diss, xi);
}

}  // namespace vb::dem::kernels
