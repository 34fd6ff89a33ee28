// Contact force pass (see contact_forces.hpp for the law and the summation order).
// Units: positions m, velocities m/s, forces N, torques N m.
#include "granrt/dem/contact_forces.hpp"

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granrt/dem/integrator.hpp"
#include "granrt/dem/normal_contact_law.hpp"
#include "granrt/dem/species.hpp"
#include "granrt/dem/tangential_contact_law.hpp"

namespace granrt::dem {

namespace {
struct CoefTable {
  double kn[kNumSpecies * kNumSpecies], gn[kNumSpecies * kNumSpecies], kt[kNumSpecies * kNumSpecies],
      ikt[kNumSpecies * kNumSpecies], gt[kNumSpecies * kNumSpecies], mu[kNumSpecies * kNumSpecies];
  explicit CoefTable(const PairCoefficients& c) {
    for (int k = 0; k < kNumSpecies * kNumSpecies; ++k) {
      const PairCoefficient& q = c.data()[k];
      kn[k] = q.k_n;
      gn[k] = q.gamma_n;
      kt[k] = q.k_t;
      ikt[k] = q.k_t > 0 ? 1.0 / q.k_t : 0.0;
      gt[k] = q.gamma_t;
      mu[k] = q.mu;
    }
  }
};

int thread_count(int threads) {
#ifdef _OPENMP
  return threads > 0 ? threads : omp_get_max_threads();
#else
  (void)threads;
  return 1;
#endif
}

bool better(double d, std::int64_t k, double best, std::int64_t best_k) {
  return d > best || (d == best && k < best_k);
}

// One pair seen from particle i (separation dx = r_i - r_j + shift, r2 = |dx|^2 <
// rsum^2). A pair is normally evaluated once, from its first particle; pairs whose
// first particle belongs to an earlier thread's range are evaluated again from the
// second particle's side. Every quantity from that side is the exact negation of the
// first side's (IEEE negation and commutative + and * are exact), so the force is
// exactly -F and the torque term n x F_t is the same bit for bit.
struct PairOut {
  double f[3];   // force on i (N)
  double c[3];   // -(n x F_t) (N): the torque on i is (R_i - delta/2) c
  double delta;  // overlap (m)
};

template <bool update>
inline void pair_kernel(double dx, double dy, double dz, double r2, double rsum, const double vr[3],
                        const double rw_first[3], const double rw_second[3], double h[3], double dt,
                        const CoefTable& C, int c, PairOut& o) {
  const double dist = std::sqrt(r2);
  const double inv = 1.0 / dist;
  const double n[3] = {dx * inv, dy * inv, dz * inv};
  const double delta = rsum - dist;
  const double vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
  const double fn = NormalContactLaw::force(C.kn[c], C.gn[c], delta, vn);
  const double wrx = rw_first[0] + rw_second[0], wry = rw_first[1] + rw_second[1],
               wrz = rw_first[2] + rw_second[2];
  const double vt[3] = {vr[0] - vn * n[0] - (wry * n[2] - wrz * n[1]), vr[1] - vn * n[1] - (wrz * n[0] - wrx * n[2]),
                        vr[2] - vn * n[2] - (wrx * n[1] - wry * n[0])};
  double ft[3];
  TangentialContactLaw::apply<update>(n, vt, h, dt, C.kt[c], C.ikt[c], C.gt[c], C.mu[c] * std::fabs(fn), ft);
  o.f[0] = fn * n[0] + ft[0];
  o.f[1] = fn * n[1] + ft[1];
  o.f[2] = fn * n[2] + ft[2];
  o.c[0] = -(n[1] * ft[2] - n[2] * ft[1]);
  o.c[1] = -(n[2] * ft[0] - n[0] * ft[2]);
  o.c[2] = -(n[0] * ft[1] - n[1] * ft[0]);
  o.delta = delta;
}
}  // namespace

ForceStats ContactForces::compute(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                                  const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                                  bool update_history, int threads) {
  ForceStats out;
  if (update_history) run<true>(p, list, hist, box, coef, g, dt, floor, threads, nullptr, out);
  else run<false>(p, list, hist, box, coef, g, dt, floor, threads, nullptr, out);
  return out;
}

bool ContactForces::step_after(const Prologue& prologue, ForceStats& out, Particles& p, const NeighborList& list,
                               ContactHistory& hist, const PeriodicBox& box, const PairCoefficients& coef,
                               const std::array<double, 3>& g, double dt, bool floor, int threads) {
  return run<true>(p, list, hist, box, coef, g, dt, floor, threads, &prologue, out);
}

template <bool update>
bool ContactForces::run(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                        const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                        int threads, const Prologue* prologue, ForceStats& total) {
  const CoefTable C(coef);
  const std::size_t nm = p.n_moving;
  const std::size_t np = list.pairs();
  pfx_.resize(np);
  pfy_.resize(np);
  pfz_.resize(np);
  flx_.resize(nm);
  fly_.resize(nm);
  flz_.resize(nm);
  for (std::vector<double>* v : {&sx_, &sy_, &sz_, &ux_, &uy_, &uz_}) v->resize(nm);
  if constexpr (update) {
    hnx_.resize(np);
    hny_.resize(np);
    hnz_.resize(np);
  }
  const auto shx = box.shift_x(), shy = box.shift_y();

  const double *X = p.x.data(), *Y = p.y.data(), *Z = p.z.data();
  const double *VX = p.vx.data(), *VY = p.vy.data(), *VZ = p.vz.data();
  const double *WX = p.wx.data(), *WY = p.wy.data(), *WZ = p.wz.data();
  const double* R = p.radius.data();
  const std::int8_t* S = p.species.data();
  const std::int32_t* J = list.second().data();
  const std::uint8_t* CODE = list.shift_code().data();
  const std::int64_t* OFF = list.offset().data();
  const std::int64_t* TOFF = list.t_offset().data();
  const std::int64_t* TP = list.t_pairs().data();
  const std::int32_t* TF = list.t_first().data();
  const std::uint8_t* TCODE = list.t_code().data();
  // Springs are read from hist and the advanced ones written to a second buffer that
  // replaces it at the end: a boundary pair is evaluated by two threads, both from the
  // old spring.
  const double *HX = hist.xi_x.data(), *HY = hist.xi_y.data(), *HZ = hist.xi_z.data();
  double *NX = update ? hnx_.data() : nullptr, *NY = update ? hny_.data() : nullptr,
         *NZ = update ? hnz_.data() : nullptr;
  double *PFX = pfx_.data(), *PFY = pfy_.data(), *PFZ = pfz_.data();
  // Second-particle sums (force, torque), one chain per particle in pair order.
  double *SX = sx_.data(), *SY = sy_.data(), *SZ = sz_.data();
  double *UX = ux_.data(), *UY = uy_.data(), *UZ = uz_.data();
  double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  double *FLX = flx_.data(), *FLY = fly_.data(), *FLZ = flz_.data();
  double *HWX = p.hwx.data(), *HWY = p.hwy.data(), *HWZ = p.hwz.data();

  const int nt = thread_count(threads);
  total = ForceStats{};
  std::vector<ForceStats> per(nt);
  bool go = true;

#pragma omp parallel num_threads(nt)
  {
    int t = 0, team = 1;
#ifdef _OPENMP
    t = omp_get_thread_num();
    team = omp_get_num_threads();
#endif
    // The prologue ends with a barrier and returns the same decision on every thread.
    const bool run_here = prologue == nullptr || (*prologue)(t, team);
    if (t == 0) go = run_here;
    if (run_here) {
      ForceStats st;
      double floor_max = 0;
      std::int64_t floor_arg = -1;
      // This thread owns the particles [lo, hi) and writes only their forces and sums.
      const std::size_t lo = nm * static_cast<std::size_t>(t) / team, hi = nm * static_cast<std::size_t>(t + 1) / team;
      // (1) Second-particle sums start at zero; for each owned j they first receive the
      // pairs whose first particle lies below lo (an earlier thread's range), evaluated
      // here from j's side. These are the first entries of j's transposed index, so the
      // chain order is the single-thread order.
      for (std::size_t j = lo; j < hi; ++j) {
        double sx = 0, sy = 0, sz = 0, ux = 0, uy = 0, uz = 0;
        const double xj = X[j], yj = Y[j], zj = Z[j], rj = R[j];
        for (std::int64_t q = TOFF[j]; q < TOFF[j + 1]; ++q) {
          const std::int32_t a = TF[q];
          if (static_cast<std::size_t>(a) >= lo) break;
          const double dx = xj - X[a] + shx[TCODE[q]];
          const double dy = yj - Y[a] + shy[TCODE[q]];
          const double dz = zj - Z[a];
          const double ra = R[a];
          const double rsum = ra + rj;
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= rsum * rsum) continue;
          const std::int64_t k = TP[q];
          const double vr[3] = {VX[j] - VX[a], VY[j] - VY[a], VZ[j] - VZ[a]};
          const double rw_a[3] = {ra * WX[a], ra * WY[a], ra * WZ[a]};
          const double rw_j[3] = {rj * WX[j], rj * WY[j], rj * WZ[j]};
          double h[3] = {-HX[k], -HY[k], -HZ[k]};  // stored as seen from the first particle
          PairOut o;
          pair_kernel<update>(dx, dy, dz, r2, rsum, vr, rw_a, rw_j, h, dt, C, S[a] * kNumSpecies + S[j], o);
          // o.f = -F_first exactly: adding it is the chain's "minus F_first".
          const double lj = rj - 0.5 * o.delta;
          sx += o.f[0];
          sy += o.f[1];
          sz += o.f[2];
          ux += lj * o.c[0];
          uy += lj * o.c[1];
          uz += lj * o.c[2];
        }
        SX[j] = sx;
        SY[j] = sy;
        SZ[j] = sz;
        UX[j] = ux;
        UY[j] = uy;
        UZ[j] = uz;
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
        for (std::int64_t k = OFF[i]; k < OFF[i + 1]; ++k) {
          const std::int32_t j = J[k];
          const double dx = xi - X[j] + shx[CODE[k]];
          const double dy = yi - Y[j] + shy[CODE[k]];
          const double dz = zi - Z[j];
          const double rj = R[j];
          const double rsum = ri + rj;
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= rsum * rsum) {
            if constexpr (update) NX[k] = NY[k] = NZ[k] = 0.0;
            PFX[k] = PFY[k] = PFZ[k] = 0.0;
            continue;
          }
          const double vr[3] = {vxi - VX[j], vyi - VY[j], vzi - VZ[j]};
          const double rw_j[3] = {rj * WX[j], rj * WY[j], rj * WZ[j]};
          double h[3] = {HX[k], HY[k], HZ[k]};
          PairOut o;
          pair_kernel<update>(dx, dy, dz, r2, rsum, vr, rw_i, rw_j, h, dt, C, si + S[j], o);
          if constexpr (update) {
            NX[k] = h[0];
            NY[k] = h[1];
            NZ[k] = h[2];
          }
          const double li = ri - 0.5 * o.delta;
          fxi += o.f[0];
          fyi += o.f[1];
          fzi += o.f[2];
          txi += li * o.c[0];
          tyi += li * o.c[1];
          tzi += li * o.c[2];
          PFX[k] = o.f[0];
          PFY[k] = o.f[1];
          PFZ[k] = o.f[2];
          if (static_cast<std::size_t>(j) < hi) {  // base particles (j >= n_moving) are never owned
            const double lj = rj - 0.5 * o.delta;
            SX[j] -= o.f[0];
            SY[j] -= o.f[1];
            SZ[j] -= o.f[2];
            UX[j] += lj * o.c[0];
            UY[j] += lj * o.c[1];
            UZ[j] += lj * o.c[2];
          }
          ++st.contacts;
          if (better(o.delta, k, st.max_overlap, st.max_pair)) {
            st.max_overlap = o.delta;
            st.max_pair = k;
          }
        }
        double fx = fxi + SX[i], fy = fyi + SY[i], fz = fzi + SZ[i];
        double tx = txi + UX[i], ty = tyi + UY[i], tz = tzi + UZ[i];
        if (floor && zi < ri) {
          const double delta = ri - zi;
          const int c = si + kBase;
          const double n[3] = {0.0, 0.0, 1.0};
          const double vn = vzi;
          const double fn = NormalContactLaw::force(C.kn[c], C.gn[c], delta, vn);
          const double wrx = rw_i[0], wry = rw_i[1];
          const double vt[3] = {vxi - wry, vyi + wrx, 0.0};
          double h[3] = {HWX[i], HWY[i], HWZ[i]};
          double ft[3];
          TangentialContactLaw::apply<update>(n, vt, h, dt, C.kt[c], C.ikt[c], C.gt[c], C.mu[c] * std::fabs(fn), ft);
          if constexpr (update) {
            HWX[i] = h[0];
            HWY[i] = h[1];
            HWZ[i] = h[2];
          }
          fx += ft[0];
          fy += ft[1];
          fz += fn + ft[2];
          FLX[i] = ft[0];
          FLY[i] = ft[1];
          FLZ[i] = fn + ft[2];
          const double l = ri;  // lever arm: the radius (as LAMMPS fix wall/gran)
          // T = -l n x F_t with n = z: n x F_t = (-F_ty, F_tx, 0)
          tx += l * ft[1];
          ty -= l * ft[0];
          ++st.floor_contacts;
          if (better(delta, static_cast<std::int64_t>(i), floor_max, floor_arg)) {
            floor_max = delta;
            floor_arg = static_cast<std::int64_t>(i);
          }
        } else {
          FLX[i] = FLY[i] = FLZ[i] = 0.0;
          if constexpr (update) HWX[i] = HWY[i] = HWZ[i] = 0.0;
        }
        const double m = p.mass[i];
        FX[i] = fx + m * g[0];
        FY[i] = fy + m * g[1];
        FZ[i] = fz + m * g[2];
        TX[i] = tx;
        TY[i] = ty;
        TZ[i] = tz;
      }
      if (floor_max > st.max_overlap) {
        st.max_overlap = floor_max;
        st.max_floor = floor_arg;
        st.max_pair = -1;
      }
      per[t] = st;
    }
  }
  if (!go) return false;
  if constexpr (update) {
    hist.xi_x.swap(hnx_);
    hist.xi_y.swap(hny_);
    hist.xi_z.swap(hnz_);
  }
  for (int t = 0; t < nt; ++t) {
    const ForceStats& s = per[t];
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
