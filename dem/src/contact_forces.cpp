// Contact force pass (see contact_forces.hpp for the law and the summation order).
// Units: positions m, velocities m/s, forces N, torques N m.
#include "granrt/dem/contact_forces.hpp"

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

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
}  // namespace

ForceStats ContactForces::compute(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                                  const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                                  bool update_history, int threads) {
  return update_history ? run<true>(p, list, hist, box, coef, g, dt, floor, threads)
                        : run<false>(p, list, hist, box, coef, g, dt, floor, threads);
}

template <bool update>
ForceStats ContactForces::run(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                              const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                              int threads) {
  const CoefTable C(coef);
  const std::size_t nm = p.n_moving;
  const std::size_t np = list.pairs();
  pfx_.resize(np);
  pfy_.resize(np);
  pfz_.resize(np);
  ptx_.resize(np);
  pty_.resize(np);
  ptz_.resize(np);
  flx_.resize(nm);
  fly_.resize(nm);
  flz_.resize(nm);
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
  double *HX = hist.xi_x.data(), *HY = hist.xi_y.data(), *HZ = hist.xi_z.data();
  double *PFX = pfx_.data(), *PFY = pfy_.data(), *PFZ = pfz_.data();
  double *PTX = ptx_.data(), *PTY = pty_.data(), *PTZ = ptz_.data();
  double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  double *FLX = flx_.data(), *FLY = fly_.data(), *FLZ = flz_.data();

  const int nt = thread_count(threads);
  ForceStats total;
  std::vector<ForceStats> per(nt);

#pragma omp parallel num_threads(nt)
  {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#endif
    ForceStats st;
    // Pass 1: pairs, summed on the first particle; the second particle's share stored per pair.
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(nm); ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i];
      const double vxi = VX[i], vyi = VY[i], vzi = VZ[i];
      const double rwxi = ri * WX[i], rwyi = ri * WY[i], rwzi = ri * WZ[i];
      const int si = S[i] * kNumSpecies;
      double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
      for (std::int64_t k = OFF[i]; k < OFF[i + 1]; ++k) {
        const std::int32_t j = J[k];
        const double dx = xi - X[j] + shx[CODE[k]];
        const double dy = yi - Y[j] + shy[CODE[k]];
        const double dz = zi - Z[j];
        const double rsum = ri + R[j];
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 >= rsum * rsum) {
          if constexpr (update) HX[k] = HY[k] = HZ[k] = 0.0;
          PFX[k] = PFY[k] = PFZ[k] = PTX[k] = PTY[k] = PTZ[k] = 0.0;
          continue;
        }
        const double dist = std::sqrt(r2);
        const double inv = 1.0 / dist;
        const double n[3] = {dx * inv, dy * inv, dz * inv};
        const double delta = rsum - dist;
        const int c = si + S[j];
        const double vrx = vxi - VX[j], vry = vyi - VY[j], vrz = vzi - VZ[j];
        const double vn = vrx * n[0] + vry * n[1] + vrz * n[2];
        const double fn = NormalContactLaw::force(C.kn[c], C.gn[c], delta, vn);
        const double rj = R[j];
        const double wrx = rwxi + rj * WX[j], wry = rwyi + rj * WY[j], wrz = rwzi + rj * WZ[j];
        const double vt[3] = {vrx - vn * n[0] - (wry * n[2] - wrz * n[1]),
                              vry - vn * n[1] - (wrz * n[0] - wrx * n[2]),
                              vrz - vn * n[2] - (wrx * n[1] - wry * n[0])};
        double h[3] = {HX[k], HY[k], HZ[k]};
        double ft[3];
        TangentialContactLaw::apply<update>(n, vt, h, dt, C.kt[c], C.ikt[c], C.gt[c], C.mu[c] * std::fabs(fn), ft);
        if constexpr (update) {
          HX[k] = h[0];
          HY[k] = h[1];
          HZ[k] = h[2];
        }
        const double fx = fn * n[0] + ft[0], fy = fn * n[1] + ft[1], fz = fn * n[2] + ft[2];
        // -(n x F_t)
        const double cx = -(n[1] * ft[2] - n[2] * ft[1]);
        const double cy = -(n[2] * ft[0] - n[0] * ft[2]);
        const double cz = -(n[0] * ft[1] - n[1] * ft[0]);
        const double li = ri - 0.5 * delta, lj = rj - 0.5 * delta;
        fxi += fx;
        fyi += fy;
        fzi += fz;
        txi += li * cx;
        tyi += li * cy;
        tzi += li * cz;
        PFX[k] = fx;
        PFY[k] = fy;
        PFZ[k] = fz;
        PTX[k] = lj * cx;
        PTY[k] = lj * cy;
        PTZ[k] = lj * cz;
        ++st.contacts;
        if (better(delta, k, st.max_overlap, st.max_pair)) {
          st.max_overlap = delta;
          st.max_pair = k;
        }
      }
      FX[i] = fxi;
      FY[i] = fyi;
      FZ[i] = fzi;
      TX[i] = txi;
      TY[i] = tyi;
      TZ[i] = tzi;
    }
    // Pass 2: second-particle shares in pair order, then the floor, then gravity.
    double floor_max = 0;
    std::int64_t floor_arg = -1;
#pragma omp for schedule(static)
    for (std::int64_t jj = 0; jj < static_cast<std::int64_t>(nm); ++jj) {
      const std::size_t j = static_cast<std::size_t>(jj);
      double sx = 0, sy = 0, sz = 0, ux = 0, uy = 0, uz = 0;
      for (std::int64_t q = TOFF[j]; q < TOFF[j + 1]; ++q) {
        const std::int64_t k = TP[q];
        sx -= PFX[k];
        sy -= PFY[k];
        sz -= PFZ[k];
        ux += PTX[k];
        uy += PTY[k];
        uz += PTZ[k];
      }
      double fx = FX[j] + sx, fy = FY[j] + sy, fz = FZ[j] + sz;
      double tx = TX[j] + ux, ty = TY[j] + uy, tz = TZ[j] + uz;
      const double rj = R[j];
      if (floor && Z[j] < rj) {
        const double delta = rj - Z[j];
        const int c = S[j] * kNumSpecies + kBase;
        const double n[3] = {0.0, 0.0, 1.0};
        const double vn = VZ[j];
        const double fn = NormalContactLaw::force(C.kn[c], C.gn[c], delta, vn);
        const double wrx = rj * WX[j], wry = rj * WY[j];
        const double vt[3] = {VX[j] - wry, VY[j] + wrx, 0.0};
        double h[3] = {p.hwx[j], p.hwy[j], p.hwz[j]};
        double ft[3];
        TangentialContactLaw::apply<update>(n, vt, h, dt, C.kt[c], C.ikt[c], C.gt[c], C.mu[c] * std::fabs(fn), ft);
        if constexpr (update) {
          p.hwx[j] = h[0];
          p.hwy[j] = h[1];
          p.hwz[j] = h[2];
        }
        fx += ft[0];
        fy += ft[1];
        fz += fn + ft[2];
        FLX[j] = ft[0];
        FLY[j] = ft[1];
        FLZ[j] = fn + ft[2];
        const double l = rj;  // lever arm: the radius (as LAMMPS fix wall/gran)
        // T = -l n x F_t with n = z: n x F_t = (-F_ty, F_tx, 0)
        tx += l * ft[1];
        ty -= l * ft[0];
        ++st.floor_contacts;
        if (better(delta, jj, floor_max, floor_arg)) {
          floor_max = delta;
          floor_arg = jj;
        }
      } else {
        FLX[j] = FLY[j] = FLZ[j] = 0.0;
        if constexpr (update) p.hwx[j] = p.hwy[j] = p.hwz[j] = 0.0;
      }
      const double m = p.mass[j];
      FX[j] = fx + m * g[0];
      FY[j] = fy + m * g[1];
      FZ[j] = fz + m * g[2];
      TX[j] = tx;
      TY[j] = ty;
      TZ[j] = tz;
    }
    if (floor_max > st.max_overlap) {
      st.max_overlap = floor_max;
      st.max_floor = floor_arg;
      st.max_pair = -1;
    }
    per[t] = st;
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
  return total;
}

}  // namespace granrt::dem
