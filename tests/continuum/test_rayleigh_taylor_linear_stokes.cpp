// Instantaneous Stokes response to a small sinusoidal perturbation of the interface between two
// equal-viscosity layers (heavy on top), against the analytic layered solution of benchmarks/rt_linear_equal_viscosity/rt_analytic.hpp.
//
// Setup: layers of thickness b = 1 each (H = 2), eta = 1, densities 0 (bottom) and 1 (top), g = 1
// (buoyancy = (rho - rho_ref) g_z, g_z = -1), interface z = b + A cos(kx), A = 1e-3 b, domain W = one
// wavelength. The density enters exactly as the nonlinear solver sees it: the cell average of the
// heavy fraction (volume of fluid), turned into buoyancy at cell centres and averaged to z-faces.
// The interface lies on a z-face row; for |A| < dz the fundamental of the cell-averaged density is
// split evenly between the two cells next to the interface (max(zeta, 0) and min(zeta, 0) have the
// same fundamental), a symmetric smoothing of the interface force over +-dz, so the discrete growth
// rate differs from the analytic one by O(dz^2) (plus the O(dx^2) of the MAC scheme).
// sigma_numerical = (cos(kx)-projection of w on the interface face row) / A.
// Requirement from the brief: within 2% at a modest resolution (16 cells per layer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>

#include "granrt/continuum/stokes/dynamic_topography.hpp"
#include "rt_linear_equal_viscosity/rt_analytic.hpp"
#include "granrt/continuum/stokes/stokes_solver.hpp"

namespace {

using namespace granrt::continuum;
constexpr double kPi = std::numbers::pi;

struct RtResult {
  double sigma_num, sigma_exact;
  double surface_stress_num, surface_stress_exact;  // cos(kx) amplitude of sigma_zz at z = H
  double w_at_crest, h_at_crest;                    // at x ~ 0, where the interface is highest
};

/// cos(kx)-amplitude of samples f_i at x_i = (i + 1/2) dx over one wavelength.
double cos_amplitude(const std::vector<double>& f, double k, double dx) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double c = std::cos(k * (i + 0.5) * dx);
    num += f[i] * c;
    den += c * c;
  }
  return num / den;
}

RtResult run(WallBc bottom, WallBc top, double wavelength, int cells_per_layer) {
  const double b = 1.0, A = 1e-3 * b, k = 2 * kPi / wavelength;
  const int nz = 2 * cells_per_layer;
  const int nx = std::max(16, static_cast<int>(std::lround(wavelength / b * cells_per_layer)));
  const StaggeredGrid g{nx, nz, wavelength, 2 * b};
  const double rho_bottom = 0.0, rho_top = 1.0, rho_ref = 0.5, gz = -1.0;
  std::vector<double> eta(g.cells(), 1.0), buoyancy(g.cells());
  const int sub = 64;  // x sub-samples for the cell average of the heavy fraction
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double z0 = j * g.dz(), z1 = z0 + g.dz();
      double heavy = 0;
      for (int s = 0; s < sub; ++s) {
        const double x = (i + (s + 0.5) / sub) * g.dx();
        const double zi = b + A * std::cos(k * x);
        heavy += std::clamp((z1 - std::max(z0, zi)) / g.dz(), 0.0, 1.0);
      }
      heavy /= sub;
      const double rho = rho_bottom + (rho_top - rho_bottom) * heavy;
      buoyancy[g.cell(i, j)] = (rho - rho_ref) * gz;
    }
  StokesSolverOptions opt;
  opt.bottom = bottom;
  opt.top = top;
  opt.type = StokesSolverType::direct;
  StokesSolver solver(g, opt);
  const StokesFlow flow = solver.solve(eta, buoyancy);

  std::vector<double> w_interface(nx);
  for (int i = 0; i < nx; ++i) w_interface[i] = flow.w[g.z_face(i, cells_per_layer)];
  RtResult r;
  r.sigma_num = cos_amplitude(w_interface, k, g.dx()) / A;
  rt::TwoLayerSetup s;
  s.thickness_bottom = s.thickness_top = b;
  s.density_bottom = rho_bottom;
  s.density_top = rho_top;
  s.gravity = -gz;
  s.bottom = bottom;
  s.top = top;
  r.sigma_exact = rt::growth_rate(s, k);
  const rt::LayeredStokesMode mode({{b, 1.0}, {b, 1.0}}, bottom, top, k, {(rho_top - rho_bottom) * (-gz) * A});
  r.surface_stress_exact = mode.normal_stress(2 * b);
  r.surface_stress_num = cos_amplitude(top_normal_stress(flow, eta), k, g.dx());
  r.w_at_crest = w_interface[0];
  r.h_at_crest = dynamic_topography(flow, eta, rho_top, -gz)[0];
  return r;
}

void check_growth(WallBc bottom, WallBc top) {
  for (double lambda : {1.0, 2.567, 5.0}) {
    const RtResult coarse = run(bottom, top, lambda, 16), fine = run(bottom, top, lambda, 32);
    const double e16 = coarse.sigma_num / coarse.sigma_exact - 1, e32 = fine.sigma_num / fine.sigma_exact - 1;
    std::printf("RT %s/%s lambda=%.3f b: sigma_exact %.6f  16/layer %.6f (%+.3f%%)  32/layer %.6f (%+.3f%%)\n",
                to_string(bottom), to_string(top), lambda, coarse.sigma_exact, coarse.sigma_num, 100 * e16,
                fine.sigma_num, 100 * e32);
    EXPECT_GT(coarse.sigma_exact, 0.0);  // heavy on top: unstable at every wavelength
    EXPECT_LT(std::abs(e16), 0.02) << "lambda = " << lambda;
    // the discretisation error must shrink under refinement (second order expected: factor 4)
    EXPECT_LT(std::abs(e32), 0.5 * std::abs(e16)) << "lambda = " << lambda;
  }
}

TEST(RayleighTaylorLinearStokes, GrowthRateMatchesAnalyticForEachWallPair) {
  for (auto [bottom, top] : {std::pair{WallBc::no_slip, WallBc::no_slip}, std::pair{WallBc::free_slip, WallBc::free_slip},
                             std::pair{WallBc::no_slip, WallBc::free_slip}}) {
    SCOPED_TRACE(std::string(to_string(bottom)) + "/" + to_string(top));
    check_growth(bottom, top);
  }
}

// Dispersion relation: equal layers between no-slip walls grow fastest at lambda = 2.567 b
// (k b = 2.4474). Scan k b in [0.5, 6] with 111 samples (step 0.05); the best sample must lie within
// one step of the published maximum, and the refined maximum within the 4 published digits.
TEST(RayleighTaylorLinearStokes, FastestGrowingWavelengthNoSlip) {
  rt::TwoLayerSetup s;  // b = 1, eta = 1, drho = 1, g = 1, no-slip walls
  const double k_published = 2 * kPi / 2.567;
  const auto scan = rt::fastest_growing_mode_scan(s, 0.5, 6.0, 111);
  EXPECT_NEAR(scan.wavenumber, k_published, scan.wavenumber_step);
  const auto best = rt::fastest_growing_mode(s, 0.5, 6.0);
  std::printf("fastest growing (no-slip/no-slip): lambda = %.5f b, k b = %.5f, sigma eta/(drho g b) = %.5f\n",
              best.wavelength, best.wavenumber, best.growth_rate);
  EXPECT_NEAR(best.wavelength, 2.567, 0.0005);
  // Turcotte & Schubert: minimum growth time 13.04 eta / (drho g b) -> sigma_max = 0.0767
  EXPECT_NEAR(best.growth_rate, 1.0 / 13.04, 0.0001);
}

// Independent check of the 8x8 solve: short waves do not feel the walls, and the growth rate tends to
// the viscous half-space result sigma = drho g / (2 k (eta_b + eta_t)) (Chandrasekhar), also for
// unequal viscosities (which exercises the stress-continuity rows).
TEST(RayleighTaylorLinearStokes, ShortWaveLimitIsHalfSpaceResult) {
  for (double eta_top : {1.0, 10.0, 0.1}) {
    rt::TwoLayerSetup s;
    s.viscosity_top = eta_top;
    s.top = WallBc::free_slip;
    for (double k : {20.0, 40.0}) {
      const double half_space = 1.0 / (2 * k * (1.0 + eta_top));
      EXPECT_NEAR(rt::growth_rate(s, k) / half_space, 1.0, 1e-6) << "eta_top " << eta_top << " k " << k;
    }
  }
}

// Dynamic topography of the same flow: the cos(kx) amplitude of sigma_zz on the lid against the
// analytic normal stress -P + 2 eta W' at z = H (2%, the growth-rate tolerance), and the sign: above
// the crest of the interface (light fluid rising, w > 0) the free surface bulges up (h > 0).
void check_surface(WallBc bottom, WallBc top) {
  const RtResult r = run(bottom, top, 2.567, 16), f = run(bottom, top, 2.567, 32);
  std::printf("surface sigma_zz %s/%s: exact %.6e  16/layer %.6e (%+.3f%%)  32/layer %.6e (%+.3f%%)\n",
              to_string(bottom), to_string(top), r.surface_stress_exact, r.surface_stress_num,
              100 * (r.surface_stress_num / r.surface_stress_exact - 1), f.surface_stress_num,
              100 * (f.surface_stress_num / f.surface_stress_exact - 1));
  EXPECT_NEAR(r.surface_stress_num / r.surface_stress_exact, 1.0, 0.02);
  EXPECT_LT(r.surface_stress_exact, 0.0);  // compressive above the upwelling
  EXPECT_GT(r.w_at_crest, 0.0);
  EXPECT_GT(r.h_at_crest, 0.0);
}

TEST(RayleighTaylorLinearStokes, SurfaceNormalStressAndTopographySign) {
  for (WallBc top : {WallBc::free_slip, WallBc::no_slip}) {
    SCOPED_TRACE(to_string(top));
    check_surface(WallBc::no_slip, top);
  }
}

}  // namespace
