// Contact force pass (see contact_forces.hpp for the law and the summation order).
// Units: positions m, velocities m/s, forces N, torques N m.
#include "granrt/dem/contact_forces.hpp"
#include "granrt/dem/thread_count.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "avx512.hpp"
#if GRANRT_DEM_AVX512 && defined(GRANRT_DEM_PROFILE)
#include <x86intrin.h>

#include <cstdio>
#endif

#include "granrt/dem/contact/contact_law.hpp"
#include "granrt/dem/integrator.hpp"
#include "granrt/dem/species.hpp"

namespace granrt::dem {

namespace {

// Near-list margin s_near over the smallest particle diameter (see avx512_thread).
constexpr double kNearOverD = 0.1;
// fr: 1 where the second particle of the pair is frozen (base or lid: m_eff = m_first).
struct CoefTable {
  double kn[kNumSpecies * kNumSpecies], gn[kNumSpecies * kNumSpecies], kt[kNumSpecies * kNumSpecies],
      ikt[kNumSpecies * kNumSpecies], gt[kNumSpecies * kNumSpecies], mu[kNumSpecies * kNumSpecies],
      fr[kNumSpecies * kNumSpecies];
  explicit CoefTable(const PairCoefficients& c) {
    for (int k = 0; k < kNumSpecies * kNumSpecies; ++k) {
      const PairCoefficient& q = c.data()[k];
      fr[k] = k % kNumSpecies == kBase ? 1.0 : 0.0;
      kn[k] = q.k_n;
      gn[k] = q.gamma_n;
      kt[k] = q.k_t;
      ikt[k] = q.k_t > 0 ? 1.0 / q.k_t : 0.0;
      gt[k] = q.gamma_t;
      mu[k] = q.mu;
    }
  }
};

bool better(double d, std::int64_t k, double best, std::int64_t best_k) {
  return d > best || (d == best && k < best_k);
}

// The contact law's coefficients of species pair c.
contact::ContactCoefficients<double> coefficients(const CoefTable& C, int c) {
  return {C.kn[c], C.gn[c], C.kt[c], C.ikt[c], C.gt[c], C.mu[c]};
}

// r_eff and m_eff of a sphere pair (contact/contact_partners.hpp); `frozen`: the second
// particle is base or lid. Only for models whose normal law reads them.
template <class Model>
contact::ContactPartners<double> sphere_partners(double r_first, double r_second, double rsum, double m_first,
                                                 double m_second, bool frozen) {
  if constexpr (contact::NormalLaw<Model::normal>::kUsesPartners)
    return {r_first * r_second / rsum, frozen ? m_first : m_first * m_second / (m_first + m_second)};
  else
    return {0.0, 0.0};
}
// The floor (and lid): a frozen flat partner.
template <class Model>
contact::ContactPartners<double> wall_partners(double radius, double mass) {
  if constexpr (contact::NormalLaw<Model::normal>::kUsesPartners)
    return {radius, mass};
  else
    return {0.0, 0.0};
}

// One pair seen from particle i (separation dx = r_i - r_j + shift, r2 = |dx|^2 <
// rsum^2). A pair is normally evaluated once, from its first particle; pairs whose
// first particle belongs to an earlier thread's range are evaluated again from the
// second particle's side. Every quantity from that side is the exact negation of the
// first side's (IEEE negation and commutative + and * are exact), so the force is
// exactly -F and the torque term n x F_t is the same bit for bit.
using PairOut = contact::SphereContact<double>;

// Everything the per-thread force pass reads or writes.
struct Pass {
  const double *X, *Y, *Z, *VX, *VY, *VZ, *WX, *WY, *WZ, *R, *M;
  const std::int8_t* S;
  const std::int32_t *F, *J;  // first and second particle of each pair
  const std::uint8_t *CODE, *SP;  // image code, species pair code
  const std::int64_t *OFF, *TOFF, *TP;
  const std::int32_t* TF;
  const std::uint8_t* TCODE;
  double *HX, *HY, *HZ;  // springs (read; written in place by the vector pass)
  double *NX, *NY, *NZ, *PFX, *PFY, *PFZ;  // advanced springs, pair forces (portable pass)
  double *SX, *SY, *SZ, *UX, *UY, *UZ;
  double *FX, *FY, *FZ, *TX, *TY, *TZ;
  double *FLX, *FLY, *FLZ, *HWX, *HWY, *HWZ;
  const double* shx;  // 9 entries
  const double* shy;
  const CoefTable* C;
  double dt, g[3];
  bool floor;
  std::size_t nm, n_all;     // moving, all particles
  double* NRX;  // positions when the near lists were made (vector pass; written by the
  double* NRY;  // owner of each range when it records, base and lid by thread 0)
  double* NRZ;
  double s_near;  // m, near-list margin
  const std::size_t* B;  // thread ranges: thread u owns [B[u], B[u + 1]) (team + 1 entries)
  int team;
  bool ghosts_used;    // the near lists point to ghost slots: owners pack, near-list passes read them
  bool ghosts_record;  // a pass that makes near lists makes ghosts with them
};

// Thread t's slot for the sums of partners it does not own, in the S*, U* arrays after
// the nm moving particles: eight doubles (64 bytes) apart from them and from each other,
// so no two threads' slots share a cache line. Thread 0 writes its slot for every base
// and boundary contact; a shared line made every other thread's sums wait for it.
constexpr std::size_t dummy_slot(std::size_t nm, int t) { return nm + 8 + 8 * static_cast<std::size_t>(t); }

// One thread's running state: its range [lo, hi), the first-particle sums of the
// particle being swept, and the statistics.
struct Sweep {
  std::size_t lo = 0, hi = 0;
  std::size_t dummy = 0;  // this thread's slot after the moving particles in S*, U* (dummy_slot)
  std::size_t cur = 0;  // next particle to finish
  double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
  ForceStats st;
  double floor_max = 0;
  std::int64_t floor_arg = -1;
  // Springs of pairs shared with a later thread's range: in a full sweep that thread reads
  // them (the old value) while this one advances them, so the new values wait in the scratch
  // until after the pass (ThreadScratch::dk, dh); in a near-list pass it reads its private
  // copies instead (near_bnd), so they are written in place, by this thread, at once.
  bool defer_shared_springs = true;
};

// Particle i's pairs as first particle are summed in (s.fx ...), its pairs as second
// particle in SX[i] ...: add them, the floor and gravity, store the force and torque.
template <bool update, class Model>
inline void finish_particle(const Pass& P, Sweep& s, std::size_t i) {
  const CoefTable& C = *P.C;
  const double zi = P.Z[i], ri = P.R[i];
  double fx = s.fx + P.SX[i], fy = s.fy + P.SY[i], fz = s.fz + P.SZ[i];
  double tx = s.tx + P.UX[i], ty = s.ty + P.UY[i], tz = s.tz + P.UZ[i];
  s.fx = s.fy = s.fz = s.tx = s.ty = s.tz = 0;
  if (P.floor && zi < ri) {
    const double delta = ri - zi;
    const int c = P.S[i] * kNumSpecies + kBase;
    const double v[3] = {P.VX[i], P.VY[i], P.VZ[i]};
    double h[3] = {P.HWX[i], P.HWY[i], P.HWZ[i]};
    contact::FloorContact<double> o;
    contact::floor_contact<update, Model>(ri, delta, v, P.WX[i], P.WY[i], h, P.dt, coefficients(C, c),
                                          wall_partners<Model>(ri, P.M[i]), o);
    if constexpr (update) {
      P.HWX[i] = h[0];
      P.HWY[i] = h[1];
      P.HWZ[i] = h[2];
    }
    fx += o.f_t[0];
    fy += o.f_t[1];
    fz += o.f_n + o.f_t[2];
    P.FLX[i] = o.f_t[0];
    P.FLY[i] = o.f_t[1];
    P.FLZ[i] = o.f_n + o.f_t[2];
    tx += o.t[0];
    ty += o.t[1];
    ++s.st.floor_contacts;
    if (better(delta, static_cast<std::int64_t>(i), s.floor_max, s.floor_arg)) {
      s.floor_max = delta;
      s.floor_arg = static_cast<std::int64_t>(i);
    }
  } else {
    P.FLX[i] = P.FLY[i] = P.FLZ[i] = 0.0;
    if constexpr (update) P.HWX[i] = P.HWY[i] = P.HWZ[i] = 0.0;
  }
  const double m = P.M[i];
  P.FX[i] = fx + m * P.g[0];
  P.FY[i] = fy + m * P.g[1];
  P.FZ[i] = fz + m * P.g[2];
  P.TX[i] = tx;
  P.TY[i] = ty;
  P.TZ[i] = tz;
}

// The portable pass (any x86-64 / other CPU): pair by pair, the reference order.
template <bool update, class Model>
void scalar_thread(const Pass& P, Sweep& sw) {
  const CoefTable& C = *P.C;
  const std::size_t lo = sw.lo, hi = sw.hi;
  const double *X = P.X, *Y = P.Y, *Z = P.Z, *VX = P.VX, *VY = P.VY, *VZ = P.VZ, *WX = P.WX, *WY = P.WY,
               *WZ = P.WZ, *R = P.R, *HX = P.HX, *HY = P.HY, *HZ = P.HZ;
  const std::int8_t* S = P.S;
  const double *shx = P.shx, *shy = P.shy;
  const double dt = P.dt;
  // (1) Second-particle sums start at zero; for each owned j they first receive the
  // pairs whose first particle lies below lo (an earlier thread's range), evaluated
  // here from j's side. These are the first entries of j's transposed index, so the
  // chain order is the single-thread order.
  for (std::size_t j = lo; j < hi; ++j) {
    double sx = 0, sy = 0, sz = 0, ux = 0, uy = 0, uz = 0;
    const double xj = X[j], yj = Y[j], zj = Z[j], rj = R[j];
    for (std::int64_t q = P.TOFF[j]; q < P.TOFF[j + 1]; ++q) {
      const std::int32_t a = P.TF[q];
      if (static_cast<std::size_t>(a) >= lo) break;
      const double dx = xj - X[a] + shx[P.TCODE[q]];
      const double dy = yj - Y[a] + shy[P.TCODE[q]];
      const double dz = zj - Z[a];
      const double ra = R[a];
      const double rsum = ra + rj;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= rsum * rsum) continue;
      const std::int64_t k = P.TP[q];
      const double vr[3] = {VX[j] - VX[a], VY[j] - VY[a], VZ[j] - VZ[a]};
      const double rw_a[3] = {ra * WX[a], ra * WY[a], ra * WZ[a]};
      const double rw_j[3] = {rj * WX[j], rj * WY[j], rj * WZ[j]};
      double h[3] = {-HX[k], -HY[k], -HZ[k]};  // stored as seen from the first particle
      PairOut o;
      const int c = S[a] * kNumSpecies + S[j];
      contact::sphere_contact<update, Model>(dx, dy, dz, r2, rsum, vr, rw_a, rw_j, h, dt, coefficients(C, c),
                                             sphere_partners<Model>(rj, ra, rsum, P.M[j], P.M[a], C.fr[c] > 0), o);
      // o.f = -F_first exactly: adding it is the chain's "minus F_first".
      const double lj = contact::lever_arm(rj, o.delta);
      sx += o.f[0];
      sy += o.f[1];
      sz += o.f[2];
      ux += lj * o.c[0];
      uy += lj * o.c[1];
      uz += lj * o.c[2];
    }
    P.SX[j] = sx;
    P.SY[j] = sy;
    P.SZ[j] = sz;
    P.UX[j] = ux;
    P.UY[j] = uy;
    P.UZ[j] = uz;
  }
  // (2) Owned particles in index order: pairs with i first, in list order, summed on
  // i and pushed onto the partner's chain (if owned; a later thread evaluates the
  // pair itself in its step (1)). Since first < second, i's chain is complete when
  // its turn comes: F_i = (pairs as first) + (pairs as second), floor, gravity.
  for (std::size_t i = lo; i < hi; ++i) {
    const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i];
    const double vxi = VX[i], vyi = VY[i], vzi = VZ[i];
    const double rw_i[3] = {ri * WX[i], ri * WY[i], ri * WZ[i]};
    const int si = S[i] * kNumSpecies;
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::int64_t k = P.OFF[i]; k < P.OFF[i + 1]; ++k) {
      const std::int32_t j = P.J[k];
      const double dx = xi - X[j] + shx[P.CODE[k]];
      const double dy = yi - Y[j] + shy[P.CODE[k]];
      const double dz = zi - Z[j];
      const double rj = R[j];
      const double rsum = ri + rj;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= rsum * rsum) {
        if constexpr (update) P.NX[k] = P.NY[k] = P.NZ[k] = 0.0;
        P.PFX[k] = P.PFY[k] = P.PFZ[k] = 0.0;
        continue;
      }
      const double vr[3] = {vxi - VX[j], vyi - VY[j], vzi - VZ[j]};
      const double rw_j[3] = {rj * WX[j], rj * WY[j], rj * WZ[j]};
      double h[3] = {HX[k], HY[k], HZ[k]};
      PairOut o;
      const int c = si + S[j];
      contact::sphere_contact<update, Model>(dx, dy, dz, r2, rsum, vr, rw_i, rw_j, h, dt, coefficients(C, c),
                                             sphere_partners<Model>(ri, rj, rsum, P.M[i], P.M[j], C.fr[c] > 0), o);
      if constexpr (update) {
        P.NX[k] = h[0];
        P.NY[k] = h[1];
        P.NZ[k] = h[2];
      }
      const double li = contact::lever_arm(ri, o.delta);
      fxi += o.f[0];
      fyi += o.f[1];
      fzi += o.f[2];
      txi += li * o.c[0];
      tyi += li * o.c[1];
      tzi += li * o.c[2];
      P.PFX[k] = o.f[0];
      P.PFY[k] = o.f[1];
      P.PFZ[k] = o.f[2];
      if (static_cast<std::size_t>(j) < hi) {  // base particles (j >= n_moving) are never owned
        const double lj = contact::lever_arm(rj, o.delta);
        P.SX[j] -= o.f[0];
        P.SY[j] -= o.f[1];
        P.SZ[j] -= o.f[2];
        P.UX[j] += lj * o.c[0];
        P.UY[j] += lj * o.c[1];
        P.UZ[j] += lj * o.c[2];
      }
      ++sw.st.contacts;
      if (better(o.delta, k, sw.st.max_overlap, sw.st.max_pair)) {
        sw.st.max_overlap = o.delta;
        sw.st.max_pair = k;
      }
    }
    sw.fx = fxi;
    sw.fy = fyi;
    sw.fz = fzi;
    sw.tx = txi;
    sw.ty = tyi;
    sw.tz = tzi;
    finish_particle<update, Model>(P, sw, i);
  }
}

#if GRANRT_DEM_AVX512
// ---------------------------------------------------------------------------------------
// AVX-512 pass: the same arithmetic, eight pairs at a time, bit for bit: the contact law
// is the one of the portable pass (contact/sphere_contact.hpp) instantiated with the
// eight-contact lane (contact/avx512_lane.hpp); only the loads, the near lists and the
// order of the sums (scalar, the portable order) are this pass's own.
// (A) the listed pairs, eight per step: load both positions and radii, apply the image
//     shift, test r^2 < (R_i + R_j)^2; separated pairs with a non-zero spring get it
//     zeroed (masked store), touching ones are compacted into a small batch with their
//     geometry and spring;
// (B) when the batch holds >= 128 contacts: the contact law on it, eight per step;
// (C) the sums in list order (scalar; the reference order of scalar_thread).
// Springs are updated in place, except those of touching pairs whose second particle
// belongs to a later thread (that thread evaluates the pair too, from the old spring):
// they are written after the parallel region. (The later thread reads a shared spring
// only for a touching pair, and only in a full sweep; in near-list passes it advances its
// own copy, PairSet::h*.) Pair forces are kept as a compact per-thread list (pair index,
// force), expanded to the dense per-pair arrays only when read.
// Small load helpers are GRANRT_AVX512_INLINE (contact/avx512_lane.hpp): GCC stopped
// inlining gather8 once the ghost paths grew the callers; as a call it cost ~9 % of the run.

// Optional cycle profile of the pass (build with -DGRANRT_DEM_PROFILE; printed at exit;
// per thread, TSC cycles, i.e. wall-clock, and the kernel's thread CPU time). "law" and
// "sums" are parts of "boundary" and "sweep".
#ifdef GRANRT_DEM_PROFILE
// Per thread (one cache line apart): TSC cycles of each phase and the contacts batched.
struct alignas(64) KernelProfile {
  unsigned long long drift = 0, pack = 0, wait = 0, collect = 0, boundary = 0, sweep = 0, finish = 0, law = 0, sums = 0,
                     contacts = 0, calls = 0, rebuilds = 0, ghost_slots = 0;
  unsigned long long cpu_ns = 0;  // thread CPU time in the kernel (unaffected by preemption)
};
struct KernelProfiles {
  KernelProfile t[8];
  ~KernelProfiles() {
    for (int u = 0; u < 8; ++u) {
      const KernelProfile& k = t[u];
      if (k.calls == 0) continue;
      const double c = 1e3 * static_cast<double>(k.calls);
      std::fprintf(stderr,
                   "kernel profile thread %d, kcycles per call (%llu calls, %llu near-list builds): drift %.1f, pack %.1f,"
                   " wait %.1f, collect %.1f, boundary %.1f, sweep %.1f, finish %.1f; of boundary + sweep: law %.1f,"
                   " sums %.1f, pair test %.1f; contacts %.0f; ghost slots read %.0f; kernel CPU %.1f us\n",
                   u, k.calls, k.rebuilds, k.drift / c, k.pack / c, k.wait / c, k.collect / c, k.boundary / c,
                   k.sweep / c, k.finish / c, k.law / c, k.sums / c, (k.boundary + k.sweep - k.law - k.sums) / c,
                   1e3 * static_cast<double>(k.contacts) / c,
                   k.rebuilds ? static_cast<double>(k.ghost_slots) / static_cast<double>(k.rebuilds) : 0.0,
                   static_cast<double>(k.cpu_ns) / c);
    }
  }
};
KernelProfiles kprofs;
thread_local KernelProfile* kprof = nullptr;
#define GRANRT_PROF_START(t) unsigned long long t = __rdtsc()
#define GRANRT_PROF_ADD(field, t)                \
  do {                                           \
    const unsigned long long now_ = __rdtsc();   \
    if (kprof) kprof->field += now_ - t;         \
    t = now_;                                    \
  } while (0)
#else
#define GRANRT_PROF_START(t) (void)0
#define GRANRT_PROF_ADD(field, t) (void)0
#endif

struct alignas(64) Batch {
  static constexpr int kFlush = 128, kCap = kFlush + 8;
  // inputs (from A)
  double dx[kCap], dy[kCap], dz[kCap], r2[kCap], ri[kCap], rj[kCap], h0[kCap], h1[kCap], h2[kCap];
  // outputs (from B): force on the first particle, the torques on both, overlap, spring (h*)
  double f0[kCap], f1[kCap], f2[kCap], ti0[kCap], ti1[kCap], ti2[kCap], tj0[kCap], tj1[kCap], tj2[kCap], del[kCap];
  std::int32_t i[kCap], j[kCap], k[kCap], c[kCap];
  std::int32_t q[kCap];  // boundary contacts: position in the boundary near list (private spring)
  int n = 0;
};

using Scratch = ContactForces::ThreadScratch;

// 9-entry tables (image shifts, coefficients) as two registers for permutex2var.
struct Table9 {
  __m512d lo, hi;
};
GRANRT_AVX512_INLINE Table9 table9(const double* v) {
  return {_mm512_loadu_pd(v), _mm512_set_pd(0, 0, 0, 0, 0, 0, 0, v[8])};
}
GRANRT_AVX512_INLINE __m512d lookup(const Table9& t, __m512i idx) { return _mm512_permutex2var_pd(t.lo, idx, t.hi); }

struct VecCoef {
  Table9 kn, gn, kt, ikt, gt, mu, fr;
};

// Eight doubles base[idx[0..7]]: scalar loads and inserts, three times faster than
// vgatherdpd on the CPU measured (AMD Zen 5: 16 ns for four 8-lane gathers, 5 ns so).
GRANRT_AVX512_INLINE __m512d gather8(const double* base, const std::int32_t* idx) {
  const __m128d a = _mm_loadh_pd(_mm_load_sd(base + idx[0]), base + idx[1]);
  const __m128d b = _mm_loadh_pd(_mm_load_sd(base + idx[2]), base + idx[3]);
  const __m128d c = _mm_loadh_pd(_mm_load_sd(base + idx[4]), base + idx[5]);
  const __m128d d = _mm_loadh_pd(_mm_load_sd(base + idx[6]), base + idx[7]);
  const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(a), b, 1);
  const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(c), d, 1);
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

// base[idx[l]] for the lanes in m, zero elsewhere (the other addresses are not read).
GRANRT_AVX512_INLINE __m512d gather8_masked(const double* base, const std::int32_t* idx, __mmask8 m) {
  alignas(64) double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (unsigned f = m; f != 0; f &= f - 1) {
    const int l = __builtin_ctz(f);
    v[l] = base[idx[l]];
  }
  return _mm512_load_pd(v);
}

// Boundary ghosts (near-list passes with several threads). A thread reads the other
// ranges' particles from its own ghost arrays (Scratch::ghost_field), which their owners
// fill right after their drift (pack_ghosts). So the owner's state arrays stay in its core,
// and what crosses is the ~250 particles actually read, packed into whole lines, instead
// of the ~500 indices they are spread over in each of 9 arrays. The owner writes them with
// non-temporal stores: the lines go out to memory without being first taken back from the
// reader, which still holds them from the previous step (docs/performance-dem.md, boundary ghosts).
// The values read are the same, so are the bits. In the near lists, a boundary pair's
// first particle is its ghost slot; an owned pair's remote second particle is
// kGhostBit | slot. When the cores pass lines fast the ghosts are pure overhead (-5 %), so
// each set of near lists is made with or without them by measurement (choose_ghosts).
constexpr std::int32_t kGhostBit = std::numeric_limits<std::int32_t>::min();
struct GhostView {
  const double *X, *Y, *Z, *VX, *VY, *VZ, *WX, *WY, *WZ, *R, *M;
};

// base[idx[l]], or ghost[idx[l] & ~kGhostBit] for the lanes whose index has kGhostBit:
// gather8 with a per-lane source (no round trip through memory, which stalls on the
// store-to-load forwarding of eight scalar stores into one vector load).
GRANRT_AVX512_INLINE const double* lane_source(const double* base, const double* ghost, std::int32_t s) {
  return (s < 0 ? ghost : base) + (s & ~kGhostBit);
}
GRANRT_AVX512_INLINE __m512d gather8_split(const double* base, const double* ghost, const std::int32_t* idx) {
  const __m128d a = _mm_loadh_pd(_mm_load_sd(lane_source(base, ghost, idx[0])), lane_source(base, ghost, idx[1]));
  const __m128d b = _mm_loadh_pd(_mm_load_sd(lane_source(base, ghost, idx[2])), lane_source(base, ghost, idx[3]));
  const __m128d c = _mm_loadh_pd(_mm_load_sd(lane_source(base, ghost, idx[4])), lane_source(base, ghost, idx[5]));
  const __m128d d = _mm_loadh_pd(_mm_load_sd(lane_source(base, ghost, idx[6])), lane_source(base, ghost, idx[7]));
  const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(a), b, 1);
  const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(c), d, 1);
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

// A second particle's field: plain gather unless some lane (bits rm) reads a ghost.
GRANRT_AVX512_INLINE __m512d load_second(const double* base, const double* ghost, const std::int32_t* idx,
                                            __mmask8 rm) {
  return rm ? gather8_split(base, ghost, idx) : gather8(base, idx);
}

// The lanes of idx that read a ghost (kGhostBit set).
GRANRT_AVX512_INLINE __mmask8 ghost_lanes(const std::int32_t* idx) {
  return _mm256_cmplt_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)), _mm256_setzero_si256());
}

// Loads of base[idx[l]] for nondecreasing idx (a first-particle run): when the eight
// indices span fewer than 8 (16) entries, one (two) contiguous loads and a permute.
struct RunLoad {
  int mode;  // 0: one load, 1: two loads, 2: gather8
  std::int32_t i0;
  __m512i rel;
  const std::int32_t* idx;
};
GRANRT_AVX512_INLINE RunLoad run_load(const std::int32_t* idx, std::size_t n_all) {
  RunLoad r;
  r.idx = idx;
  r.i0 = idx[0];
  const std::int32_t span = idx[7] - idx[0];
  const std::size_t i0 = static_cast<std::size_t>(r.i0);
  r.mode = (span >= 0 && span < 8 && i0 + 8 <= n_all) ? 0 : (span >= 0 && span < 16 && i0 + 16 <= n_all) ? 1 : 2;
  r.rel = r.mode == 2 ? _mm512_setzero_si512()
                      : _mm512_cvtepi32_epi64(_mm256_sub_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)),
                                                               _mm256_set1_epi32(r.i0)));
  return r;
}
GRANRT_AVX512_INLINE __m512d load_run(const RunLoad& r, const double* base) {
  if (r.mode == 0) return _mm512_permutexvar_pd(r.rel, _mm512_loadu_pd(base + r.i0));
  if (r.mode == 1) return _mm512_permutex2var_pd(_mm512_loadu_pd(base + r.i0), r.rel, _mm512_loadu_pd(base + r.i0 + 8));
  return gather8(base, r.idx);
}
// A first particle's field: from the ghosts (boundary pairs in a near-list pass) or a run.
GRANRT_AVX512_INLINE __m512d load_first(const RunLoad& r, const double* base, const double* ghost) {
  return ghost ? gather8(ghost, r.idx) : load_run(r, base);
}

// (B) The contact law on b[0, n) (contact::sphere_contact), eight contacts per step. `sorted`: b.i nondecreasing
// (owned pairs). The springs come in b.h* (read by (A)) and leave there advanced.
// `ghosts`: a near-list pass with the thread's ghosts gh (b.i of boundary pairs are ghost
// slots, b.j of owned pairs may carry kGhostBit).
template <bool update, bool sorted, bool ghosts, class Model>
GRANRT_AVX512_FN void batch_law(const Pass& P, const VecCoef& T, Batch& b, const GhostView* gh) {
  const int n = b.n;
  for (int q = n; q < ((n + 7) & ~7); ++q) {  // pad the last group with copies of the last contact
    b.i[q] = b.i[n - 1];
    b.j[q] = b.j[n - 1];
    b.k[q] = b.k[n - 1];
    b.c[q] = b.c[n - 1];
    b.dx[q] = b.dx[n - 1];
    b.dy[q] = b.dy[n - 1];
    b.dz[q] = b.dz[n - 1];
    b.r2[q] = b.r2[n - 1];
    b.ri[q] = b.ri[n - 1];
    b.rj[q] = b.rj[n - 1];
    b.h0[q] = b.h0[n - 1];
    b.h1[q] = b.h1[n - 1];
    b.h2[q] = b.h2[n - 1];
  }
  using V = contact::Avx512Lane;
  const V vdt(P.dt);
  for (int g = 0; g < n; g += 8) {
    const __m512i vc = _mm512_cvtepi32_epi64(_mm256_load_si256(reinterpret_cast<const __m256i*>(b.c + g)));
    const V dx(_mm512_load_pd(b.dx + g)), dy(_mm512_load_pd(b.dy + g)), dz(_mm512_load_pd(b.dz + g));
    const V r2(_mm512_load_pd(b.r2 + g)), ri(_mm512_load_pd(b.ri + g)), rj(_mm512_load_pd(b.rj + g));
    RunLoad li;
    if constexpr (sorted) li = run_load(b.i + g, P.n_all);
    else {
      li.mode = 2;
      li.idx = b.i + g;
    }
    const std::int32_t* jx = b.j + g;
    const GhostView* gi = !sorted && ghosts ? gh : nullptr;  // first particles from the ghosts
    const __mmask8 rm = sorted && ghosts ? ghost_lanes(jx) : 0;  // second particles from the ghosts
#define GRANRT_FIRST(F) V(load_first(li, P.F, gi ? gi->F : nullptr))
#define GRANRT_SECOND(F) V(load_second(P.F, gh ? gh->F : nullptr, jx, rm))
    const V vr[3] = {GRANRT_FIRST(VX) - GRANRT_SECOND(VX), GRANRT_FIRST(VY) - GRANRT_SECOND(VY),
                     GRANRT_FIRST(VZ) - GRANRT_SECOND(VZ)};
    const V rw_first[3] = {ri * GRANRT_FIRST(WX), ri * GRANRT_FIRST(WY), ri * GRANRT_FIRST(WZ)};
    const V rw_second[3] = {rj * GRANRT_SECOND(WX), rj * GRANRT_SECOND(WY), rj * GRANRT_SECOND(WZ)};
    const V rsum = ri + rj;
    contact::ContactPartners<V> partners;  // as sphere_partners (the portable pass)
    if constexpr (contact::avx512::NormalLaw<Model::normal>::kUsesPartners) {
      const V mi = GRANRT_FIRST(M), mj = GRANRT_SECOND(M);
      partners.r_eff = ri * rj / rsum;
      partners.m_eff = select(V(lookup(T.fr, vc)) > V(0.0), mi, mi * mj / (mi + mj));
    }
#undef GRANRT_FIRST
#undef GRANRT_SECOND
    V h[3] = {V(_mm512_load_pd(b.h0 + g)), V(_mm512_load_pd(b.h1 + g)), V(_mm512_load_pd(b.h2 + g))};
    const contact::ContactCoefficients<V> k{V(lookup(T.kn, vc)), V(lookup(T.gn, vc)), V(lookup(T.kt, vc)),
                                            V(lookup(T.ikt, vc)), V(lookup(T.gt, vc)), V(lookup(T.mu, vc))};
    contact::avx512::SphereContact<V> o;
    contact::avx512::sphere_contact<update, Model>(dx, dy, dz, r2, rsum, vr, rw_first, rw_second, h, vdt, k, partners, o);
    _mm512_store_pd(b.f0 + g, o.f[0].v);
    _mm512_store_pd(b.f1 + g, o.f[1].v);
    _mm512_store_pd(b.f2 + g, o.f[2].v);
    // torques lever_arm(R, delta) c on both particles
    const V lai = contact::avx512::lever_arm(ri, o.delta), laj = contact::avx512::lever_arm(rj, o.delta);
    _mm512_store_pd(b.ti0 + g, (lai * o.c[0]).v);
    _mm512_store_pd(b.ti1 + g, (lai * o.c[1]).v);
    _mm512_store_pd(b.ti2 + g, (lai * o.c[2]).v);
    _mm512_store_pd(b.tj0 + g, (laj * o.c[0]).v);
    _mm512_store_pd(b.tj1 + g, (laj * o.c[1]).v);
    _mm512_store_pd(b.tj2 + g, (laj * o.c[2]).v);
    _mm512_store_pd(b.del + g, o.delta.v);
    if constexpr (update) {
      _mm512_store_pd(b.h0 + g, h[0].v);
      _mm512_store_pd(b.h1 + g, h[1].v);
      _mm512_store_pd(b.h2 + g, h[2].v);
    }
  }
}

// (C) for the owned pairs: the sums of scalar_thread's step (2), in list order, into the
// first-particle sums (F*, T*, zeroed) and the second-particle sums (S*, U*; a second
// particle not owned is redirected to this thread's dummy slot). Springs in place, or
// deferred; the pair forces appended to the thread's compact list.
template <bool update>
GRANRT_AVX512_FN void batch_sums(const Pass& P, Batch& b, Sweep& sw, Scratch& sc) {
  const std::size_t hi = sw.hi, nm = P.nm;
  const std::int32_t dummy = static_cast<std::int32_t>(sw.dummy);
  const __m256i vhi = _mm256_set1_epi32(static_cast<std::int32_t>(hi));
  const int n = b.n;
  // Redirect the second particles not owned (vector compare and blend).
  for (int g = 0; g < n; g += 8) {
    const __m256i vj = _mm256_load_si256(reinterpret_cast<const __m256i*>(b.j + g));
    const __mmask8 own = _mm256_cmplt_epu32_mask(vj, vhi);  // unsigned: a ghost index (kGhostBit) is not owned
    _mm256_store_si256(reinterpret_cast<__m256i*>(b.j + g), _mm256_mask_blend_epi32(own, _mm256_set1_epi32(dummy), vj));
  }
  for (int q = 0; q < n; ++q) {
    const std::size_t i = static_cast<std::size_t>(b.i[q]);
    const std::size_t j = static_cast<std::size_t>(b.j[q]);
    const double f0 = b.f0[q], f1 = b.f1[q], f2 = b.f2[q];
    P.FX[i] += f0;
    P.FY[i] += f1;
    P.FZ[i] += f2;
    P.TX[i] += b.ti0[q];
    P.TY[i] += b.ti1[q];
    P.TZ[i] += b.ti2[q];
    P.SX[j] -= f0;
    P.SY[j] -= f1;
    P.SZ[j] -= f2;
    P.UX[j] += b.tj0[q];
    P.UY[j] += b.tj1[q];
    P.UZ[j] += b.tj2[q];
  }
  if constexpr (update) {
    for (int q = 0; q < n; ++q) {
      const std::int64_t k = b.k[q];
      if (b.j[q] == dummy) {
        const std::size_t j = static_cast<std::size_t>(P.J[k]);
        if (j < nm && sw.defer_shared_springs) {  // owned by a later thread, which reads the old spring: write it later
          sc.dk.push_back(static_cast<std::int32_t>(k));
          sc.dh.push_back(b.h0[q]);
          sc.dh.push_back(b.h1[q]);
          sc.dh.push_back(b.h2[q]);
          continue;
        }
      }
      P.HX[k] = b.h0[q];
      P.HY[k] = b.h1[q];
      P.HZ[k] = b.h2[q];
    }
  }
  // Pair forces: append the batch to the compact list (whole groups; the count is exact).
  const std::size_t at = sc.np;
  if (sc.pk.size() < at + Batch::kCap) {
    sc.pk.resize(2 * (at + Batch::kCap));
    sc.pf0.resize(sc.pk.size());
    sc.pf1.resize(sc.pk.size());
    sc.pf2.resize(sc.pk.size());
  }
  for (int g = 0; g < n; g += 8) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(sc.pk.data() + at + g),
                        _mm256_load_si256(reinterpret_cast<const __m256i*>(b.k + g)));
    _mm512_storeu_pd(sc.pf0.data() + at + g, _mm512_load_pd(b.f0 + g));
    _mm512_storeu_pd(sc.pf1.data() + at + g, _mm512_load_pd(b.f1 + g));
    _mm512_storeu_pd(sc.pf2.data() + at + g, _mm512_load_pd(b.f2 + g));
  }
  sc.np = at + static_cast<std::size_t>(n);
  // Statistics: the count, and the largest overlap (ties: lowest pair index).
  ForceStats& st = sw.st;
  st.contacts += n;
  for (int q = 0; q < n; ++q)
    if (better(b.del[q], b.k[q], st.max_overlap, st.max_pair)) {
      st.max_overlap = b.del[q];
      st.max_pair = b.k[q];
    }
}

// (C) for the pairs whose first particle belongs to an earlier thread: only the second
// particle's sums (minus the first particle's force; the second particle's torque), in
// the order of j's transposed index.
template <bool update>
inline void batch_second_sums(const Pass& P, const Batch& b, Scratch::PairSet& bnd) {
  if constexpr (update)
    for (int q = 0; q < b.n; ++q) {
      const std::size_t at = static_cast<std::size_t>(b.q[q]);
      bnd.h0[at] = b.h0[q];
      bnd.h1[at] = b.h1[q];
      bnd.h2[at] = b.h2[q];
    }
  for (int q = 0; q < b.n; ++q) {
    const std::size_t j = static_cast<std::size_t>(b.j[q]);
    P.SX[j] -= b.f0[q];
    P.SY[j] -= b.f1[q];
    P.SZ[j] -= b.f2[q];
    P.UX[j] += b.tj0[q];
    P.UY[j] += b.tj1[q];
    P.UZ[j] += b.tj2[q];
  }
}

// After the sweep: F* T* hold the first-particle sums of [lo, hi). Add the second-
// particle sums, and gravity, eight particles at a time; particles touching the floor
// are finished by finish_particle (same order: first, second, floor, gravity).
template <bool update, class Model>
GRANRT_AVX512_FN void finish_range(const Pass& P, Sweep& sw) {
  const __m512d g0 = _mm512_set1_pd(P.g[0]), g1 = _mm512_set1_pd(P.g[1]), g2 = _mm512_set1_pd(P.g[2]);
  const __m512d zero = _mm512_setzero_pd();
  for (std::size_t i = sw.lo; i < sw.hi; i += 8) {
    const std::size_t left = sw.hi - i;
    const __mmask8 lm = left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    __mmask8 fl = 0;
    if (P.floor)
      fl = _mm512_mask_cmp_pd_mask(lm, _mm512_maskz_loadu_pd(lm, P.Z + i), _mm512_maskz_loadu_pd(lm, P.R + i),
                                   _CMP_LT_OQ);
    const __mmask8 free = static_cast<__mmask8>(lm & ~fl);
    const __m512d m = _mm512_maskz_loadu_pd(lm, P.M + i);
#define GRANRT_FINISH(F, S, G)                                                                                     \
  _mm512_mask_storeu_pd(                                                                                          \
      P.F + i, free,                                                                                              \
      _mm512_add_pd(_mm512_add_pd(_mm512_maskz_loadu_pd(lm, P.F + i), _mm512_maskz_loadu_pd(lm, P.S + i)), _mm512_mul_pd(m, G)))
    GRANRT_FINISH(FX, SX, g0);
    GRANRT_FINISH(FY, SY, g1);
    GRANRT_FINISH(FZ, SZ, g2);
#undef GRANRT_FINISH
#define GRANRT_FINISH(T, U) \
  _mm512_mask_storeu_pd(P.T + i, free, _mm512_add_pd(_mm512_maskz_loadu_pd(lm, P.T + i), _mm512_maskz_loadu_pd(lm, P.U + i)))
    GRANRT_FINISH(TX, UX);
    GRANRT_FINISH(TY, UY);
    GRANRT_FINISH(TZ, UZ);
#undef GRANRT_FINISH
    _mm512_mask_storeu_pd(P.FLX + i, free, zero);
    _mm512_mask_storeu_pd(P.FLY + i, free, zero);
    _mm512_mask_storeu_pd(P.FLZ + i, free, zero);
    if constexpr (update) {
      _mm512_mask_storeu_pd(P.HWX + i, free, zero);
      _mm512_mask_storeu_pd(P.HWY + i, free, zero);
      _mm512_mask_storeu_pd(P.HWZ + i, free, zero);
    }
    for (unsigned f = fl; f != 0; f &= f - 1) {
      const std::size_t u = i + static_cast<std::size_t>(__builtin_ctz(f));
      sw.fx = P.FX[u];
      sw.fy = P.FY[u];
      sw.fz = P.FZ[u];
      sw.tx = P.TX[u];
      sw.ty = P.TY[u];
      sw.tz = P.TZ[u];
      finish_particle<update, Model>(P, sw, u);
    }
  }
}

// (B) and (C) on the batch, then empty it.
template <bool update, bool owned, bool ghosts, class Model>
GRANRT_AVX512_FN void flush(const Pass& P, const VecCoef& T, Batch& b, Sweep& sw, Scratch& sc, const GhostView* gh) {
  GRANRT_PROF_START(t0);
#ifdef GRANRT_DEM_PROFILE
  if (kprof) kprof->contacts += static_cast<unsigned long long>(b.n);
#endif
  batch_law<update, owned, ghosts, Model>(P, T, b, gh);
  GRANRT_PROF_ADD(law, t0);
  if constexpr (owned) batch_sums<update>(P, b, sw, sc);
  else batch_second_sums<update>(P, b, sc.near_bnd);
  GRANRT_PROF_ADD(sums, t0);
  b.n = 0;
}

// (A) over `count` pairs given by contiguous arrays (I, Jp: particles, CD: image code,
// SPp: species pair; K: pair index, or nullptr for pair index k0 + t). `owned`: the
// thread's own pairs (nondecreasing I; springs read here and zeroed when separated).
// With `rec`, the pairs closer than R_i + R_j + s_near are also appended to *rec (the
// near list that later steps sweep instead, see avx512_thread). `ghosts`: the other ranges'
// particles are read from gh (near-list passes with several threads).
template <bool update, bool owned, bool ghosts, class Model>
GRANRT_AVX512_FN void sweep_pairs(const Pass& P, const VecCoef& T, const std::int32_t* I, const std::int32_t* Jp,
                                  const std::uint8_t* CD, const std::uint8_t* SPp, const std::int32_t* K,
                                  std::int64_t k0, std::int64_t count, Batch& b, Sweep& sw, Scratch& sc,
                                  Scratch::PairSet* rec, double s_near, bool private_springs = false,
                                  const GhostView* gh = nullptr) {
  const Table9 tsx = table9(P.shx), tsy = table9(P.shy);
  const __m512d zero = _mm512_setzero_pd(), vnear = _mm512_set1_pd(s_near);
  const __m256i iota = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
  alignas(32) std::int32_t ti[8], tj[8], tk[8];
  if (rec) rec->reserve(rec->n + static_cast<std::size_t>(count) + 8, !owned);
  for (std::int64_t t = 0; t < count; t += 8) {
    const std::int64_t left = count - t;
    const __mmask8 lm = left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    const std::int32_t *ii = I + t, *jj = Jp + t, *kk = K ? K + t : nullptr;
    if (left < 8) {  // the last group: pad the indices with the last pair's
      for (int l = 0; l < 8; ++l) {
        ti[l] = ii[l < left ? l : left - 1];
        tj[l] = jj[l < left ? l : left - 1];
        if (K) tk[l] = kk[l < left ? l : left - 1];
      }
      ii = ti;
      jj = tj;
      if (K) kk = tk;
    }
    const __m512i code = _mm512_cvtepu8_epi64(_mm_maskz_loadu_epi8(lm, CD + t));
    RunLoad li;
    if constexpr (owned) li = run_load(ii, P.n_all);
    else {
      li.mode = 2;
      li.idx = ii;
    }
    const GhostView* gi = !owned && ghosts ? gh : nullptr;  // first particles from the ghosts
    const __mmask8 rm = owned && ghosts ? ghost_lanes(jj) : 0;  // second particles from the ghosts
#define GRANRT_FIRST(F) load_first(li, P.F, gi ? gi->F : nullptr)
#define GRANRT_SECOND(F) load_second(P.F, gh ? gh->F : nullptr, jj, rm)
    const __m512d xi = GRANRT_FIRST(X), xj = GRANRT_SECOND(X);
    const __m512d yi = GRANRT_FIRST(Y), yj = GRANRT_SECOND(Y);
    const __m512d zi = GRANRT_FIRST(Z), zj = GRANRT_SECOND(Z);
    const __m512d ri = GRANRT_FIRST(R), rj = GRANRT_SECOND(R);
#undef GRANRT_FIRST
#undef GRANRT_SECOND
    const __m512d dx = _mm512_add_pd(_mm512_sub_pd(xi, xj), lookup(tsx, code));
    const __m512d dy = _mm512_add_pd(_mm512_sub_pd(yi, yj), lookup(tsy, code));
    const __m512d dz = _mm512_sub_pd(zi, zj);
    const __m512d rsum = _mm512_add_pd(ri, rj);
    const __m512d r2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    // Touching: !(r2 >= rsum^2), as the scalar test.
    const __mmask8 m = _mm512_mask_cmp_pd_mask(lm, r2, _mm512_mul_pd(rsum, rsum), _CMP_NGE_UQ);
    const __m256i vk = K ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kk))
                         : _mm256_add_epi32(_mm256_set1_epi32(static_cast<std::int32_t>(k0 + t)), iota);
    alignas(32) std::int32_t qpos[8] = {};  // boundary: each lane's position in the boundary near list
    if (rec) {  // near pairs (touching ones included; NaN distances too)
      const __m512d rn = _mm512_add_pd(rsum, vnear);
      const __mmask8 near = static_cast<__mmask8>(m | _mm512_mask_cmp_pd_mask(lm, r2, _mm512_mul_pd(rn, rn), _CMP_NGE_UQ));
      const std::size_t at = rec->n;
      if constexpr (!owned) {  // the new entries' private springs: zero, the touching ones set after the law
        std::int32_t next = static_cast<std::int32_t>(at);
        for (int l = 0; l < 8; ++l) {
          qpos[l] = next;
          next += (near >> l) & 1;
        }
        const __mmask8 fresh = static_cast<__mmask8>((1u << __builtin_popcount(near)) - 1u);
        _mm512_mask_storeu_pd(rec->h0.data() + at, fresh, zero);
        _mm512_mask_storeu_pd(rec->h1.data() + at, fresh, zero);
        _mm512_mask_storeu_pd(rec->h2.data() + at, fresh, zero);
      }
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(rec->i.data() + at),
                          _mm256_maskz_compress_epi32(near, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ii))));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(rec->j.data() + at),
                          _mm256_maskz_compress_epi32(near, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(jj))));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(rec->k.data() + at), _mm256_maskz_compress_epi32(near, vk));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(rec->code.data() + at),
                       _mm256_cvtepi32_epi8(_mm256_maskz_compress_epi32(near, _mm512_cvtepi64_epi32(code))));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(rec->sp.data() + at),
                       _mm256_cvtepi32_epi8(_mm256_maskz_compress_epi32(
                           near, _mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(lm, SPp + t)))));
      rec->n = at + static_cast<std::size_t>(__builtin_popcount(near));
    }
    __m512d h0 = zero, h1 = zero, h2 = zero;
    if constexpr (!owned) {
      // The spring of a touching boundary pair: this thread's copy while it sweeps its
      // near list (positions t + lane), else the shared one (the owner defers writing it).
      Scratch::PairSet& bnd = sc.near_bnd;
      if (private_springs) {
        _mm256_store_si256(reinterpret_cast<__m256i*>(qpos),
                           _mm256_add_epi32(_mm256_set1_epi32(static_cast<std::int32_t>(t)), iota));
        h0 = _mm512_maskz_loadu_pd(m, bnd.h0.data() + t);
        h1 = _mm512_maskz_loadu_pd(m, bnd.h1.data() + t);
        h2 = _mm512_maskz_loadu_pd(m, bnd.h2.data() + t);
        if constexpr (update) {  // separated: the copy becomes +0, as the shared spring does
          const __mmask8 sep = static_cast<__mmask8>(lm & ~m);
          _mm512_mask_storeu_pd(bnd.h0.data() + t, sep, zero);
          _mm512_mask_storeu_pd(bnd.h1.data() + t, sep, zero);
          _mm512_mask_storeu_pd(bnd.h2.data() + t, sep, zero);
        }
      } else if (m) {  // only the touching lanes: the owner zeroes the others' springs meanwhile
        h0 = gather8_masked(P.HX, kk, m);
        h1 = gather8_masked(P.HY, kk, m);
        h2 = gather8_masked(P.HZ, kk, m);
      }
    }
    if constexpr (owned) {
      if (K) {
        h0 = gather8(P.HX, kk);
        h1 = gather8(P.HY, kk);
        h2 = gather8(P.HZ, kk);
      } else {
        const std::int64_t k = k0 + t;
        h0 = _mm512_maskz_loadu_pd(lm, P.HX + k);
        h1 = _mm512_maskz_loadu_pd(lm, P.HY + k);
        h2 = _mm512_maskz_loadu_pd(lm, P.HZ + k);
      }
      if constexpr (update) {  // separated: the spring becomes +0 (only stored where it is not)
        const __m512i bits = _mm512_or_si512(_mm512_or_si512(_mm512_castpd_si512(h0), _mm512_castpd_si512(h1)),
                                             _mm512_castpd_si512(h2));
        const __mmask8 clear = static_cast<__mmask8>(_mm512_test_epi64_mask(bits, bits) & lm & ~m);
        if (clear) {
          if (K) {
            for (unsigned f = clear; f != 0; f &= f - 1) {
              const std::int32_t k = kk[__builtin_ctz(f)];
              P.HX[k] = P.HY[k] = P.HZ[k] = 0.0;
            }
          } else {
            const std::int64_t k = k0 + t;
            _mm512_mask_storeu_pd(P.HX + k, clear, zero);
            _mm512_mask_storeu_pd(P.HY + k, clear, zero);
            _mm512_mask_storeu_pd(P.HZ + k, clear, zero);
          }
        }
      }
    }
    if (m == 0) continue;
    const int at = b.n;
    _mm512_storeu_pd(b.dx + at, _mm512_maskz_compress_pd(m, dx));
    _mm512_storeu_pd(b.dy + at, _mm512_maskz_compress_pd(m, dy));
    _mm512_storeu_pd(b.dz + at, _mm512_maskz_compress_pd(m, dz));
    _mm512_storeu_pd(b.r2 + at, _mm512_maskz_compress_pd(m, r2));
    _mm512_storeu_pd(b.ri + at, _mm512_maskz_compress_pd(m, ri));
    _mm512_storeu_pd(b.rj + at, _mm512_maskz_compress_pd(m, rj));
    _mm512_storeu_pd(b.h0 + at, _mm512_maskz_compress_pd(m, h0));
    _mm512_storeu_pd(b.h1 + at, _mm512_maskz_compress_pd(m, h1));
    _mm512_storeu_pd(b.h2 + at, _mm512_maskz_compress_pd(m, h2));
    if constexpr (!owned)
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.q + at),
                          _mm256_maskz_compress_epi32(m, _mm256_load_si256(reinterpret_cast<const __m256i*>(qpos))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + at),
                        _mm256_maskz_compress_epi32(m, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ii))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + at),
                        _mm256_maskz_compress_epi32(m, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(jj))));
    const __m256i sp = _mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(lm, SPp + t));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.c + at), _mm256_maskz_compress_epi32(m, sp));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.k + at), _mm256_maskz_compress_epi32(m, vk));
    b.n = at + __builtin_popcount(m);
    if (b.n >= Batch::kFlush) flush<update, owned, ghosts, Model>(P, T, b, sw, sc, gh);
  }
  if (b.n > 0) flush<update, owned, ghosts, Model>(P, T, b, sw, sc, gh);
}

// Largest squared displacement of the particles [lo, hi) since the near lists were made
// (a NaN counts as infinite). Each thread checks its own range, thread 0 also the base
// (and lid), so no core reads positions another core has just written.
GRANRT_AVX512_FN double near_shift2(const Pass& P, std::size_t lo, std::size_t hi) {
  __m512d mx = _mm512_setzero_pd();
  for (std::size_t i = lo; i < hi; i += 8) {
    const std::size_t left = hi - i;
    const __mmask8 lm = left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    const __m512d ex = _mm512_sub_pd(_mm512_maskz_loadu_pd(lm, P.X + i), _mm512_maskz_loadu_pd(lm, P.NRX + i));
    const __m512d ey = _mm512_sub_pd(_mm512_maskz_loadu_pd(lm, P.Y + i), _mm512_maskz_loadu_pd(lm, P.NRY + i));
    const __m512d ez = _mm512_sub_pd(_mm512_maskz_loadu_pd(lm, P.Z + i), _mm512_maskz_loadu_pd(lm, P.NRZ + i));
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey)), _mm512_mul_pd(ez, ez));
    mx = _mm512_max_pd(mx, _mm512_mask_blend_pd(_mm512_cmp_pd_mask(d2, d2, _CMP_UNORD_Q), d2,
                                                _mm512_set1_pd(__builtin_inf())));
  }
  return _mm512_reduce_max_pd(mx);
}

// Boundary ghosts, made with the near lists: the other ranges' particles this thread's
// near lists read (the remote second particles of near_own, the first particles of
// near_bnd), one block per owner, ascending; the radius is copied now, the state by the
// owner in each later pass (pack_ghosts). The near lists then point to the slots.
void build_ghosts(const Pass& P, const Sweep& sw, Scratch& sc) {
  const int team = P.team;
  const std::size_t* B = P.B;
  auto owner = [&](std::int32_t a) {
    return static_cast<int>(std::upper_bound(B, B + team + 1, static_cast<std::size_t>(a)) - B) - 1;
  };
  Scratch::PairSet &own = sc.near_own, &bnd = sc.near_bnd;
  // (In a pass with an unplanned, smaller team, B is not the split used; those near lists
  // and ghosts are never used: near_valid_ stays false.)
  auto remote = [&](std::int32_t j) {
    return static_cast<std::size_t>(j) >= sw.hi && static_cast<std::size_t>(j) < P.nm;
  };
  std::vector<std::vector<std::int32_t>> in(static_cast<std::size_t>(team));
  for (std::size_t q = 0; q < own.n; ++q)
    if (remote(own.j[q])) in[static_cast<std::size_t>(owner(own.j[q]))].push_back(own.j[q]);
  for (std::size_t q = 0; q < bnd.n; ++q) in[static_cast<std::size_t>(owner(bnd.i[q]))].push_back(bnd.i[q]);
  sc.gin_off.assign(static_cast<std::size_t>(team) + 1, 0);
  sc.gin_cnt.assign(static_cast<std::size_t>(team), 0);
  std::size_t slots = 0;
  for (int u = 0; u < team; ++u) {  // blocks start on a cache line: two owners never write one line
    auto& v = in[static_cast<std::size_t>(u)];
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    sc.gin_off[static_cast<std::size_t>(u)] = static_cast<std::int32_t>(slots);
    sc.gin_cnt[static_cast<std::size_t>(u)] = static_cast<std::int32_t>(v.size());
    slots += (v.size() + 7) & ~std::size_t{7};
  }
  sc.gin_off[static_cast<std::size_t>(team)] = static_cast<std::int32_t>(slots);
  sc.gcap = std::max<std::size_t>(slots, 8);
  sc.ghost.assign(Scratch::kGhostFields * sc.gcap + 8, 0.0);
  sc.gin_src.assign(sc.gcap, 0);
  double* gr = sc.ghost_field(9);
  double* gm = sc.ghost_field(10);  // masses: read only by laws with partners (hertz)
  for (int u = 0; u < team; ++u) {
    const auto& v = in[static_cast<std::size_t>(u)];
    const std::size_t o = static_cast<std::size_t>(sc.gin_off[static_cast<std::size_t>(u)]);
    for (std::size_t q = 0; q < v.size(); ++q) {
      sc.gin_src[o + q] = v[q];
      gr[o + q] = P.R[v[q]];
      gm[o + q] = P.M[v[q]];
    }
  }
  auto slot = [&](std::int32_t a) {
    const auto& v = in[static_cast<std::size_t>(owner(a))];
    return sc.gin_off[static_cast<std::size_t>(owner(a))] +
           static_cast<std::int32_t>(std::lower_bound(v.begin(), v.end(), a) - v.begin());
  };
  for (std::size_t q = 0; q < own.n; ++q)
    if (remote(own.j[q])) own.j[q] = kGhostBit | slot(own.j[q]);
  for (std::size_t q = 0; q < bnd.n; ++q) bnd.i[q] = slot(bnd.i[q]);
#ifdef GRANRT_DEM_PROFILE
  if (kprof)
    for (int u = 0; u < team; ++u) kprof->ghost_slots += static_cast<unsigned long long>(sc.gin_cnt[static_cast<std::size_t>(u)]);
#endif
}

// Owner t, after its drift: the state of its particles into every other thread's ghosts,
// eight slots (one cache line of each field) at a time, with non-temporal stores (a plain
// store first takes the line back from the reader: 3-4x the cost in the slow VM state).
// The fence orders them before the barrier that lets the readers in.
GRANRT_AVX512_FN void pack_ghosts(const Pass& P, std::vector<Scratch>& all, int t) {
  const double* field[9] = {P.X, P.Y, P.Z, P.VX, P.VY, P.VZ, P.WX, P.WY, P.WZ};
  for (std::size_t r = 0; r < static_cast<std::size_t>(P.team); ++r) {
    Scratch& rd = all[r];
    if (static_cast<int>(r) == t || rd.gin_cnt.size() != static_cast<std::size_t>(P.team)) continue;
    const std::size_t o = static_cast<std::size_t>(rd.gin_off[static_cast<std::size_t>(t)]);
    const std::size_t n = static_cast<std::size_t>(rd.gin_cnt[static_cast<std::size_t>(t)]);
    const std::int32_t* src = rd.gin_src.data() + o;  // padded to whole lines (with particle 0)
    double* dst[9];
    for (std::size_t f = 0; f < 9; ++f) dst[f] = rd.ghost_field(f) + o;
    for (std::size_t q = 0; q < n; q += 8)
      for (std::size_t f = 0; f < 9; ++f) _mm512_stream_pd(dst[f] + q, gather8(field[f], src + q));
  }
  _mm_sfence();
}

// Near lists: each thread keeps the pairs of its sweep (owned and boundary) closer than
// R_i + R_j + s_near at some step, with the positions then. While no particle has moved
// by 0.45 s_near since, every other listed pair is separated by more than 0.1 s_near:
// it cannot touch, its spring is zero (zeroed at that step) and it contributes nothing,
// so sweeping the near lists gives the same contacts, in the same order, and the same
// bits as sweeping the whole list. s_near = 0.1 d_min (d_min: smallest particle
// diameter). Only a pass that advances the springs (and so zeroes the separated ones)
// makes near lists. All threads make them in the same pass and use them while no
// particle anywhere has moved too far (one decision, taken after the drift barrier).

template <bool update, class Model>
GRANRT_AVX512_FN void avx512_thread(const Pass& P, Sweep& sw, Scratch& sc, bool near_ok) {
  VecCoef T;
  T.fr = table9(P.C->fr);
  T.kn = table9(P.C->kn);
  T.gn = table9(P.C->gn);
  T.kt = table9(P.C->kt);
  T.ikt = table9(P.C->ikt);
  T.gt = table9(P.C->gt);
  T.mu = table9(P.C->mu);
  Batch b;
  const std::size_t lo = sw.lo, hi = sw.hi;
  GRANRT_PROF_START(t0);
  // The ghosts arrive from the other cores while this thread zeroes its sums (the boundary
  // pairs, which come first, read them at once).
  if (near_ok && P.ghosts_used && sc.gin_off.size() == static_cast<std::size_t>(P.team) + 1) {
    const std::size_t slots = static_cast<std::size_t>(sc.gin_off[static_cast<std::size_t>(P.team)]);
    for (std::size_t f = 0; f < 9; ++f) {
      const double* g = sc.ghost_field(f);
      for (std::size_t q = 0; q < slots; q += 8) _mm_prefetch(reinterpret_cast<const char*>(g + q), _MM_HINT_T0);
    }
  }
  // Sums start at zero: first-particle sums in F*, T*, second-particle sums in S*, U*
  // (and this thread's dummy slot).
  for (double* a : {P.FX, P.FY, P.FZ, P.TX, P.TY, P.TZ, P.SX, P.SY, P.SZ, P.UX, P.UY, P.UZ})
    std::fill(a + lo, a + hi, 0.0);
  for (double* a : {P.SX, P.SY, P.SZ, P.UX, P.UY, P.UZ}) a[sw.dummy] = 0.0;
  sc.np = 0;
  sc.dk.clear();
  sc.dh.clear();
  sw.defer_shared_springs = !near_ok;
  GRANRT_PROF_ADD(collect, t0);
  if (near_ok) {
    GhostView gv{};
    const GhostView* gh = nullptr;
    if (P.ghosts_used) {
      const double* f[Scratch::kGhostFields];
      for (std::size_t q = 0; q < Scratch::kGhostFields; ++q) f[q] = sc.ghost_field(q);
      gv = {f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9], f[10]};
      gh = &gv;
    }
    auto& nb = sc.near_bnd;
    if (nb.n > 0 && gh)
      sweep_pairs<update, false, true, Model>(P, T, nb.i.data(), nb.j.data(), nb.code.data(), nb.sp.data(), nb.k.data(), 0,
                                       static_cast<std::int64_t>(nb.n), b, sw, sc, nullptr, 0.0, true, gh);
    else if (nb.n > 0)
      sweep_pairs<update, false, false, Model>(P, T, nb.i.data(), nb.j.data(), nb.code.data(), nb.sp.data(), nb.k.data(), 0,
                                        static_cast<std::int64_t>(nb.n), b, sw, sc, nullptr, 0.0, true);
    GRANRT_PROF_ADD(boundary, t0);
    auto& no = sc.near_own;
    if (no.n > 0 && gh)
      sweep_pairs<update, true, true, Model>(P, T, no.i.data(), no.j.data(), no.code.data(), no.sp.data(), no.k.data(), 0,
                                      static_cast<std::int64_t>(no.n), b, sw, sc, nullptr, 0.0, false, gh);
    else if (no.n > 0)
      sweep_pairs<update, true, false, Model>(P, T, no.i.data(), no.j.data(), no.code.data(), no.sp.data(), no.k.data(), 0,
                                       static_cast<std::int64_t>(no.n), b, sw, sc, nullptr, 0.0);
    GRANRT_PROF_ADD(sweep, t0);
  } else {
    // The whole list (recording the near lists and the reference positions if update).
    const double s_near = P.s_near;
    sc.near_own.n = sc.near_bnd.n = 0;
    // (1) The pairs from earlier ranges (scalar_thread (1)): the first entries of each
    // owned j's transposed index.
    sc.i.clear();
    sc.j.clear();
    sc.k.clear();
    sc.code.clear();
    sc.sp.clear();
    if (lo > 0)
      for (std::size_t j = lo; j < hi; ++j)
        for (std::int64_t q = P.TOFF[j]; q < P.TOFF[j + 1]; ++q) {
          const std::int32_t a = P.TF[q];
          if (static_cast<std::size_t>(a) >= lo) break;
          const std::int64_t k = P.TP[q];
          sc.i.push_back(a);
          sc.j.push_back(static_cast<std::int32_t>(j));
          sc.k.push_back(static_cast<std::int32_t>(k));
          sc.code.push_back(P.CODE[k]);
          sc.sp.push_back(P.SP[k]);
        }
    GRANRT_PROF_ADD(collect, t0);
    if (!sc.i.empty())
      sweep_pairs<update, false, false, Model>(P, T, sc.i.data(), sc.j.data(), sc.code.data(), sc.sp.data(), sc.k.data(), 0,
                                 static_cast<std::int64_t>(sc.i.size()), b, sw, sc, update ? &sc.near_bnd : nullptr,
                                 s_near);
    GRANRT_PROF_ADD(boundary, t0);
    // (2) The owned pairs in list order.
    const std::int64_t k0 = P.OFF[lo], k1 = P.OFF[hi];
    sweep_pairs<update, true, false, Model>(P, T, P.F + k0, P.J + k0, P.CODE + k0, P.SP + k0, nullptr, k0, k1 - k0, b, sw, sc,
                              update ? &sc.near_own : nullptr, s_near);
    GRANRT_PROF_ADD(sweep, t0);
    if constexpr (update) {  // the reference positions of the owned range (and base, lid)
      auto keep = [&](std::size_t a, std::size_t e) {
        std::copy(P.X + a, P.X + e, P.NRX + a);
        std::copy(P.Y + a, P.Y + e, P.NRY + a);
        std::copy(P.Z + a, P.Z + e, P.NRZ + a);
      };
      keep(lo, hi);
      if (sw.dummy == dummy_slot(P.nm, 0)) keep(P.nm, P.n_all);  // thread 0
      if (P.ghosts_record) build_ghosts(P, sw, sc);
#ifdef GRANRT_DEM_PROFILE
      if (kprof) ++kprof->rebuilds;
#endif
    }
  }
  finish_range<update, Model>(P, sw);
  GRANRT_PROF_ADD(finish, t0);
}

bool avx512_usable() {
  static const bool ok = [] {
    const char* e = std::getenv("GRANRT_DEM_KERNEL");
    if (e && std::strcmp(e, "scalar") == 0) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }();
  return ok;
}
#endif  // GRANRT_DEM_AVX512
}  // namespace

double ContactForces::second_particle_force_z(const NeighborList& list, std::int32_t begin, std::int32_t end) const {
  const auto& second = list.second();
  if (second.size() != pf_pairs_) return 0.0;  // not the list of the last pass
  double f = 0;
  if (!pf_sparse_) {
    if (pfz_.size() != second.size()) return 0.0;
    for (std::size_t k = 0; k < second.size(); ++k)
      if (second[k] >= begin && second[k] < end) f -= pfz_[k];
    return f;
  }
  // The threads' contact lists in thread order are in pair order (each thread's owned
  // pairs in list order, the ranges ascending); the pairs not listed have zero force.
  for (const ThreadScratch& sc : scratch_)
    for (std::size_t q = 0; q < sc.np; ++q) {
      const std::int32_t j = second[static_cast<std::size_t>(sc.pk[q])];
      if (j >= begin && j < end) f -= sc.pf2[q];
    }
  return f;
}

void ContactForces::dense_pair_forces() const {
  if (!pf_sparse_) return;
  pfx_.assign(pf_pairs_, 0.0);
  pfy_.assign(pf_pairs_, 0.0);
  pfz_.assign(pf_pairs_, 0.0);
  for (const ThreadScratch& sc : scratch_)
    for (std::size_t q = 0; q < sc.np; ++q) {
      pfx_[sc.pk[q]] = sc.pf0[q];
      pfy_[sc.pk[q]] = sc.pf1[q];
      pfz_[sc.pk[q]] = sc.pf2[q];
    }
  pf_sparse_ = false;
}

namespace {
std::atomic<bool> vector_allowed{true};
}

bool ContactForces::vector_kernel() {
#if GRANRT_DEM_AVX512
  return vector_allowed.load(std::memory_order_relaxed) && avx512_usable();
#else
  return false;
#endif
}

void ContactForces::set_vector_kernel(bool allowed) { vector_allowed.store(allowed, std::memory_order_relaxed); }

namespace {
std::atomic<int> ghost_mode{static_cast<int>(ContactForces::GhostMode::kAuto)};
constexpr long long kGhostProbeEvery = 16;
// A choice's pass time: the fastest pass of each of its epochs (preemption and other
// programs only ever add time), smoothed over its epochs. m = 0: not measured yet.
double smoothed_pass_time(double m, double epoch_min) { return m > 0 ? 0.75 * m + 0.25 * epoch_min : epoch_min; }
}  // namespace

void ContactForces::set_ghost_mode(GhostMode mode) { ghost_mode.store(static_cast<int>(mode), std::memory_order_relaxed); }

// Ghosts for the next near lists? Measured: with them first, then without, then the faster
// of the two, except every kGhostProbeEvery-th epoch (the VM may have changed).
// Ghosts gain ~11 % when a cache line takes ~0.4 us between the cores and lose ~5 % at
// ~0.1 us (docs/performance-dem.md, boundary ghosts: chosen by timing).
bool ContactForces::choose_ghosts(int team) const {
  if (team < 2) return false;
  // GRANRT_DEM_GHOSTS=on|off forces the choice (benchmarks); set_ghost_mode() overrides it.
  static const GhostMode env = [] {
    const char* e = std::getenv("GRANRT_DEM_GHOSTS");
    if (e && std::strcmp(e, "on") == 0) return GhostMode::kOn;
    if (e && std::strcmp(e, "off") == 0) return GhostMode::kOff;
    return GhostMode::kAuto;
  }();
  auto mode = static_cast<GhostMode>(ghost_mode.load(std::memory_order_relaxed));
  if (mode == GhostMode::kAuto) mode = env;
  if (mode != GhostMode::kAuto) return mode == GhostMode::kOn;
  // The smoothed times as they will be when the running epoch ends (if this pass ends it).
  double s[2] = {ghost_pass_s_[0], ghost_pass_s_[1]};
  long long epochs = epochs_;
  if (epoch_passes_ > 0) {
    double& m = s[near_ghosts_ ? 1 : 0];
    m = smoothed_pass_time(m, epoch_s_);
    ++epochs;
  }
  if (s[1] <= 0) return true;
  if (s[0] <= 0) return false;
  const bool faster = s[1] < s[0];
  return (epochs % kGhostProbeEvery == kGhostProbeEvery - 1) ? !faster : faster;
}

ForceStats ContactForces::compute(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                                  const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                                  bool update_history, int threads) {
  ForceStats out;
  if (update_history) run<true>(p, list, hist, box, coef, g, dt, floor, threads, nullptr, out);
  else run<false>(p, list, hist, box, coef, g, dt, floor, threads, nullptr, out);
  return out;
}

bool ContactForces::step_after(const StepHooks& hooks, ForceStats& out, Particles& p, const NeighborList& list,
                               ContactHistory& hist, const PeriodicBox& box, const PairCoefficients& coef,
                               const std::array<double, 3>& g, double dt, bool floor, int threads) {
  return run<true>(p, list, hist, box, coef, g, dt, floor, threads, &hooks, out);
}

// Cost model of one thread's pass, in units of one near-pair test (TSC cycles measured
// with GRANRT_DEM_PROFILE on the benchmark bed, AMD Zen 5, one thread: pair test 103k
// cycles for 17k near pairs, law and sums 126k for 4.7k contacts, drift, finish and set-up
// 57k for 5k particles). The vector kernel sweeps the near lists, so a particle costs
// kParticleCost plus its near pairs plus kContactCost per contact among them; the portable
// kernel tests every listed pair. Balancing listed pairs instead left thread 0 (the dense
// bottom of a chute) with 3/4 of the vector work; balancing near pairs alone, with 59 % of
// the contacts.
constexpr double kContactCost = 4.5, kParticleCost = 1.9;

void ContactForces::balance(const Particles& p, const NeighborList& list, const PeriodicBox& box, int team, bool vec) {
  const std::size_t nm = p.n_moving;
  const std::int64_t* off = list.offset().data();
  double rmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) rmin = std::min(rmin, p.radius[i]);
  s_near_ = kNearOverD * 2.0 * rmin;
  std::vector<double> cum(nm + 1, 0.0);  // cumulative work of the particles [0, i)
  if (vec) {
    const auto shx = box.shift_x(), shy = box.shift_y();
    const std::int32_t* J = list.second().data();
    const std::uint8_t* code = list.shift_code().data();
    for (std::size_t i = 0; i < nm; ++i) {
      std::size_t near = 0, touching = 0;
      for (std::int64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = static_cast<std::size_t>(J[k]);
        const double dx = p.x[i] - p.x[j] + shx[code[k]], dy = p.y[i] - p.y[j] + shy[code[k]], dz = p.z[i] - p.z[j];
        const double r2 = dx * dx + dy * dy + dz * dz, rsum = p.radius[i] + p.radius[j], reach = rsum + s_near_;
        near += r2 < reach * reach;
        touching += r2 < rsum * rsum;
      }
      cum[i + 1] = cum[i] + static_cast<double>(near) + kContactCost * static_cast<double>(touching) + kParticleCost;
    }
  } else {
    for (std::size_t i = 0; i < nm; ++i) cum[i + 1] = static_cast<double>(off[i + 1]);
  }
  const std::vector<double> unscaled = cum;
  // Feedback: where the model under- or over-estimated a range's cost in the passes since
  // the last balance (cache traffic with the neighbouring range, the floor and the base
  // at the bottom), scale the work of the same index range by the measured time per
  // model unit (clamped to a factor 2 either way against a noisy machine).
  if (busy_passes_ >= 50 && bounds_.size() == static_cast<std::size_t>(team) + 1 && bounds_vec_ == vec &&
      bounds_n_ == p.size()) {
    std::vector<double> rate(static_cast<std::size_t>(team), 0.0);
    double total_busy = 0, total_work = 0;
    for (int u = 0; u < team; ++u) {
      total_busy += busy_s_[8 * static_cast<std::size_t>(u)];
      total_work += model_work_[static_cast<std::size_t>(u)];
    }
    bool ok = total_busy > 0 && total_work > 0;
    for (int u = 0; u < team && ok; ++u) {
      const double w = model_work_[static_cast<std::size_t>(u)];
      rate[static_cast<std::size_t>(u)] =
          w > 0 ? std::clamp(busy_s_[8 * static_cast<std::size_t>(u)] / w / (total_busy / total_work), 0.5, 2.0) : 1.0;
    }
    if (ok) {
      std::vector<double> scaled(nm + 1, 0.0);
      for (int u = 0; u < team; ++u)
        for (std::size_t i = std::min(bounds_[static_cast<std::size_t>(u)], nm);
             i < std::min(bounds_[static_cast<std::size_t>(u) + 1], nm); ++i)
          scaled[i + 1] = (cum[i + 1] - cum[i]) * rate[static_cast<std::size_t>(u)];
      for (std::size_t i = 0; i < nm; ++i) scaled[i + 1] += scaled[i];
      cum.swap(scaled);
    }
  }
  bounds_.assign(static_cast<std::size_t>(team) + 1, nm);
  bounds_[0] = 0;
  for (int u = 1; u < team; ++u)
    bounds_[static_cast<std::size_t>(u)] = static_cast<std::size_t>(
        std::lower_bound(cum.begin(), cum.end(), cum[nm] * u / team) - cum.begin());
  for (int u = 1; u <= team; ++u)  // nondecreasing, and within [0, nm]
    bounds_[static_cast<std::size_t>(u)] = std::min(nm, std::max(bounds_[static_cast<std::size_t>(u)], bounds_[static_cast<std::size_t>(u - 1)]));
  bounds_[static_cast<std::size_t>(team)] = nm;
  // The unscaled model work of the new ranges, against which the next balance compares.
  model_work_.assign(static_cast<std::size_t>(team), 0.0);
  for (int u = 0; u < team; ++u)
    model_work_[static_cast<std::size_t>(u)] =
        unscaled[bounds_[static_cast<std::size_t>(u) + 1]] - unscaled[bounds_[static_cast<std::size_t>(u)]];
  busy_s_.assign(8 * static_cast<std::size_t>(team), 0.0);
  busy_passes_ = 0;
  bounds_generation_ = list.generation();
  bounds_n_ = p.size();
  bounds_vec_ = vec;
  near_valid_ = false;  // the near lists belong to the old ranges
}

template <bool update>
bool ContactForces::run(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                        const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                        int threads, const StepHooks* hooks, ForceStats& total) {
  const CoefTable C(coef);
  const std::size_t nm = p.n_moving;
  const std::size_t np = list.pairs();
  const int nt = thread_count(threads);
  const bool vec = vector_kernel() && np < (std::size_t{1} << 31) && p.size() < (std::size_t{1} << 31);
  if (!vec) {
    pfx_.resize(np);
    pfy_.resize(np);
    pfz_.resize(np);
    if constexpr (update) {
      hnx_.resize(np);
      hny_.resize(np);
      hnz_.resize(np);
    }
  }
  flx_.resize(nm);
  fly_.resize(nm);
  flz_.resize(nm);
  // Second-particle sums, plus one dummy slot per thread (vector pass).
  for (std::vector<double>* v : {&sx_, &sy_, &sz_, &ux_, &uy_, &uz_}) v->resize(dummy_slot(nm, nt));
  if (scratch_.size() < static_cast<std::size_t>(nt)) scratch_.resize(static_cast<std::size_t>(nt));
  const auto shx = box.shift_x(), shy = box.shift_y();
  Pass P;
  P.X = p.x.data();
  P.Y = p.y.data();
  P.Z = p.z.data();
  P.VX = p.vx.data();
  P.VY = p.vy.data();
  P.VZ = p.vz.data();
  P.WX = p.wx.data();
  P.WY = p.wy.data();
  P.WZ = p.wz.data();
  P.R = p.radius.data();
  P.M = p.mass.data();
  P.S = p.species.data();
  P.F = list.first().data();
  P.J = list.second().data();
  P.CODE = list.shift_code().data();
  P.SP = list.species_pair().data();
  P.OFF = list.offset().data();
  P.TOFF = list.t_offset().data();
  P.TP = list.t_pairs().data();
  P.TF = list.t_first().data();
  P.TCODE = list.t_code().data();
  // Springs are read from hist and the advanced ones written to a second buffer that
  // replaces it at the end: a boundary pair is evaluated by two threads, both from the
  // old spring.
  P.HX = hist.xi_x.data();
  P.HY = hist.xi_y.data();
  P.HZ = hist.xi_z.data();
  P.NX = update ? hnx_.data() : nullptr;
  P.NY = update ? hny_.data() : nullptr;
  P.NZ = update ? hnz_.data() : nullptr;
  P.PFX = pfx_.data();
  P.PFY = pfy_.data();
  P.PFZ = pfz_.data();
  // Second-particle sums (force, torque), one chain per particle in pair order.
  P.SX = sx_.data();
  P.SY = sy_.data();
  P.SZ = sz_.data();
  P.UX = ux_.data();
  P.UY = uy_.data();
  P.UZ = uz_.data();
  P.FX = p.fx.data();
  P.FY = p.fy.data();
  P.FZ = p.fz.data();
  P.TX = p.tx.data();
  P.TY = p.ty.data();
  P.TZ = p.tz.data();
  P.FLX = flx_.data();
  P.FLY = fly_.data();
  P.FLZ = flz_.data();
  P.HWX = p.hwx.data();
  P.HWY = p.hwy.data();
  P.HWZ = p.hwz.data();
  P.shx = shx.data();
  P.shy = shy.data();
  P.C = &C;
  P.dt = dt;
  P.g[0] = g[0];
  P.g[1] = g[1];
  P.g[2] = g[2];
  P.floor = floor;
  P.nm = nm;
  P.n_all = p.size();

  if (bounds_generation_ != list.generation() || bounds_.size() != static_cast<std::size_t>(nt) + 1 ||
      bounds_n_ != p.size() || bounds_vec_ != vec)
    balance(p, list, box, nt, vec);
  for (std::vector<double>* v : {&near_x_, &near_y_, &near_z_}) v->resize(p.size());
  P.NRX = near_x_.data();
  P.NRY = near_y_.data();
  P.NRZ = near_z_.data();
  P.s_near = s_near_;
  P.B = bounds_.data();
  P.team = nt;
  P.ghosts_used = vec && near_valid_ && near_ghosts_ && nt > 1;
  P.ghosts_record = vec && update && nt > 1 && choose_ghosts(nt);
  shift2_.assign(8 * static_cast<std::size_t>(nt), 0.0);
  // The near lists may serve this pass if nothing but the positions changed since they
  // were made; the displacements are checked inside the region, after the drift.
  const bool near_candidate = vec && near_valid_ && near_shx_ == shx[0] && near_shy_ == shy[0];

  total = ForceStats{};
  struct alignas(64) PerThread {  // one cache line per thread
    ForceStats s;
  };
  std::vector<PerThread> per(static_cast<std::size_t>(nt));
  bool go = true, near_used = false;
  const auto region_start = std::chrono::steady_clock::now();
  int team_used = nt;

#pragma omp parallel num_threads(nt)
  {
    int t = 0, team = 1;
#ifdef _OPENMP
    t = omp_get_thread_num();
    team = omp_get_num_threads();
#endif
    // This thread owns the particles [lo, hi): it drifts them, then writes only their
    // forces and sums. The split of an unexpectedly smaller team falls back to equal
    // numbers of listed pairs (any split gives the same bits).
    Sweep sw;
    const bool planned = team == nt;
    auto split = [&](int u) -> std::size_t {
      if (planned) return bounds_[static_cast<std::size_t>(u)];
      if (u <= 0) return 0;
      if (u >= team) return nm;
      const std::int64_t want = static_cast<std::int64_t>(np * static_cast<std::size_t>(u) / team);
      return static_cast<std::size_t>(std::lower_bound(P.OFF, P.OFF + nm, want) - P.OFF);
    };
    sw.lo = split(t);
    sw.hi = split(t + 1);
#ifdef GRANRT_DEM_PROFILE
    kprof = t < 8 ? &kprofs.t[t] : nullptr;
    GRANRT_PROF_START(tp);
#endif
    // The measured balance (busy_s_) times the force pass only: the drift ends at the
    // barrier below, so the step takes the slowest drift plus the slowest force pass, and
    // balancing their sum instead left the range with the faster drift the longer force pass.
    using BusyClock = std::chrono::steady_clock;
    if (hooks) hooks->drift(t, sw.lo, sw.hi);
#ifdef GRANRT_DEM_PROFILE
    GRANRT_PROF_ADD(drift, tp);
#endif
    if (near_candidate && planned) {
#if GRANRT_DEM_AVX512
      if (P.ghosts_used) pack_ghosts(P, scratch_, t);
#ifdef GRANRT_DEM_PROFILE
      GRANRT_PROF_ADD(pack, tp);
#endif
      double s2 = near_shift2(P, sw.lo, sw.hi);
      if (t == 0) s2 = std::max(s2, near_shift2(P, nm, P.n_all));
      shift2_[8 * static_cast<std::size_t>(t)] = s2;
#endif
    }
    if (hooks || (near_candidate && planned)) {
#pragma omp barrier
    }
#ifdef GRANRT_DEM_PROFILE
    GRANRT_PROF_ADD(wait, tp);
#endif
    const bool run_here = hooks == nullptr || hooks->proceed(t, team);
    bool near_ok = near_candidate && planned;
    for (int u = 0; u < team && near_ok; ++u) near_ok = shift2_[8 * static_cast<std::size_t>(u)] < near_limit2_;

    if (t == 0) {
      go = run_here;
      team_used = team;
      near_used = near_ok;
    }
    if (run_here) {
      const auto b1 = BusyClock::now();
      sw.dummy = dummy_slot(nm, t);
#if GRANRT_DEM_AVX512
#ifdef GRANRT_DEM_PROFILE
      if (kprof) ++kprof->calls;
      timespec tk0, tk1;  // thread CPU time: the balance without the preemption of a loaded machine
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &tk0);
#endif
      // The one choice of the contact law in the pass: each model is its own instantiation.
      contact::with_model(coef.model(), [&](auto model) {
        using Model = decltype(model);
        if (vec) avx512_thread<update, Model>(P, sw, scratch_[static_cast<std::size_t>(t)], near_ok);
        else scalar_thread<update, Model>(P, sw);
      });
#ifdef GRANRT_DEM_PROFILE
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &tk1);
      if (kprof) kprof->cpu_ns += static_cast<unsigned long long>((tk1.tv_sec - tk0.tv_sec) * 1000000000LL + (tk1.tv_nsec - tk0.tv_nsec));
#endif
#else
      contact::with_model(coef.model(), [&](auto model) { scalar_thread<update, decltype(model)>(P, sw); });
#endif
      ForceStats& st = sw.st;
      if (sw.floor_max > st.max_overlap) {
        st.max_overlap = sw.floor_max;
        st.max_floor = sw.floor_arg;
        st.max_pair = -1;
      }
      per[static_cast<std::size_t>(t)].s = st;
      if (planned) busy_s_[8 * static_cast<std::size_t>(t)] += std::chrono::duration<double>(BusyClock::now() - b1).count();
    }
  }
  if (!go) return false;
  if (team_used == nt) ++busy_passes_;
  if (vec && near_used) {
    const double d = std::chrono::duration<double>(std::chrono::steady_clock::now() - region_start).count();
    epoch_s_ = epoch_passes_ == 0 ? d : std::min(epoch_s_, d);
    ++epoch_passes_;
  }
  if (vec && !near_used) {  // every thread swept its whole list; it recorded near lists if update
    if (epoch_passes_ > 0) {  // the last near lists' epoch ends: its mean pass time
      double& m = ghost_pass_s_[near_ghosts_ ? 1 : 0];
      m = smoothed_pass_time(m, epoch_s_);
      ++epochs_;
    }
    epoch_s_ = 0;
    epoch_passes_ = 0;
    near_ghosts_ = P.ghosts_record;
    near_valid_ = update && team_used == nt && std::isfinite(s_near_) && s_near_ > 0;  // recorded for bounds_
    const double lim = 0.45 * s_near_;
    near_limit2_ = lim * lim;
    near_shx_ = shx[0];
    near_shy_ = shy[0];
  }
  // Pair forces of this pass: dense (portable) or in the first team_used thread lists.
  pf_sparse_ = vec;
  pf_pairs_ = np;
  if (vec)
    for (std::size_t t = static_cast<std::size_t>(team_used); t < scratch_.size(); ++t) {
      scratch_[t].np = 0;  // threads of an earlier, larger team: nothing from this pass
      scratch_[t].dk.clear();
      scratch_[t].dh.clear();
    }
  if constexpr (update) {
    if (vec) {  // the springs of pairs evaluated by two threads, deferred by the first
      for (int t = 0; t < nt; ++t) {
        const ThreadScratch& sc = scratch_[static_cast<std::size_t>(t)];
        for (std::size_t q = 0; q < sc.dk.size(); ++q) {
          hist.xi_x[sc.dk[q]] = sc.dh[3 * q];
          hist.xi_y[sc.dk[q]] = sc.dh[3 * q + 1];
          hist.xi_z[sc.dk[q]] = sc.dh[3 * q + 2];
        }
      }
    } else {
      hist.xi_x.swap(hnx_);
      hist.xi_y.swap(hny_);
      hist.xi_z.swap(hnz_);
    }
  }
  for (int t = 0; t < nt; ++t) {
    const ForceStats& s = per[static_cast<std::size_t>(t)].s;
    total.contacts += s.contacts;
    total.floor_contacts += s.floor_contacts;
    // Deterministic max: largest overlap; pairs before the floor; ties by index.
    if (s.max_overlap > total.max_overlap ||
        (s.max_overlap == total.max_overlap && s.max_overlap > 0 &&
         ((s.max_pair >= 0 && (total.max_pair < 0 || s.max_pair < total.max_pair)) ||
          (s.max_pair < 0 && total.max_pair < 0 && s.max_floor < total.max_floor)))) {
      total.max_overlap = s.max_overlap;
      total.max_pair = s.max_pair;
      total.max_floor = s.max_floor;
    }
  }
  return true;
}

}  // namespace granrt::dem
