// Linear Rayleigh–Taylor growth in the full nonlinear continuum solver (docs/verification.md).
//
// `granrt continuum benchmarks/rt_linear_equal_viscosity/case.toml`: the plain two-fluid mode of
// the solver (viscosity constant, segregation and diffusion off, density linear, theta = 0,
// length_unit m): two layers of thickness b = H/2 = 0.5 m, eta = 1 Pa s, heavy (c = 1) above light
// (c = 0), drho g = 1 Pa/m, no-slip walls, one wavelength lambda = 2.567 b in the periodic box,
// interface z_i = b + A0 cos(kx), A0 = 1e-3 H (k A0 = 4.9e-3: linear).
//
// Measured quantity: the interface displacement from the column content of heavy fluid,
//   zeta(x, t) = H - z_i = int_0^H c dz  ->  A(t) = -(cos(kx) projection of int c dz),
// which the transport changes only through horizontal fluxes: d/dt int c dz = -d/dx int u c dz = -w(z_i)
// for a sharp interface (continuity, impermeable walls), i.e. exactly the kinematic condition of the
// linear theory, independent of how the step is smeared vertically (to O(smear^2)).
// Linear theory (benchmarks/rt_linear_equal_viscosity/rt_analytic.hpp, the 8x8 two-layer system): A(t) = A0 exp(sigma t) with
//   sigma = 0.07670 drho g b / eta = 0.03835 1/s (fastest-growing mode between no-slip walls,
//   Turcotte & Schubert: tau_min = 13.04 eta / (drho g b)).
// The solver's sigma is the least-squares slope of ln A(t) over t = 0..30 s (A grows by e^1.15, still
// linear: k A < 0.02). Tolerance 2% (the brief); the discretisation error expected from the Stokes
// part alone at 16 cells per layer is ~0.5% (test_rayleigh_taylor_linear_stokes), the time error at
// rtol 1e-6 is negligible.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "driver/interface_amplitude.hpp"
#include "driver/series_measures.hpp"
#include "granrt/case.hpp"
#include "granrt/field_snapshots.hpp"
#include "rt_linear_equal_viscosity/growth_rate_reference.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::run_granrt;

namespace {

struct Sample {
  double t, amplitude;
};

/// The interface amplitude A(t) of every field snapshot (benchmarks/driver/interface_amplitude.hpp).
std::vector<Sample> interface_amplitudes(const fs::path& run, double k) {
  std::vector<Sample> out;
  for (const granrt::FieldSnapshot& s : granrt::read_field_snapshots(run.string(), {"c"}))
    out.push_back({s.t_s, granrt::benchmarks::interface_amplitude(s.fields.at("c"), k)});
  return out;
}

TEST(RtLinearGrowth, NonlinearSolverGrowsAtTheAnalyticStokesRate) {
  const fs::path run = continuum_cli::scratch("granrt_test_rt_linear_growth");
  fs::remove_all(run);
  const std::string case_file = std::string(GRANRT_SOURCE_DIR) + "/benchmarks/rt_linear_equal_viscosity/case.toml";
  ASSERT_EQ(run_granrt("'" + case_file + "' --out '" + run.string() + "'"), 0);

  const double H = 1.0, b = 0.5, lambda = 1.2835, k = 2 * std::numbers::pi / lambda;  // as in the case file
  const auto s = interface_amplitudes(run, k);
  ASSERT_GE(s.size(), 7u);
  EXPECT_NEAR(s.front().amplitude, 1e-3 * H, 2e-5);  // the initial condition's sinusoid (cell-averaged)

  // least-squares slope of ln A(t)
  std::vector<double> times, amplitudes;
  for (const auto& p : s) {
    ASSERT_GT(p.amplitude, 0.0);
    times.push_back(p.t);
    amplitudes.push_back(p.amplitude);
  }
  const double sigma_num = granrt::benchmarks::log_slope(times, amplitudes);
  // linearity of the growth: the first and last halves give the same rate
  const size_t h = s.size() / 2;
  const double sigma_early = std::log(s[h].amplitude / s[0].amplitude) / (s[h].t - s[0].t);
  const double sigma_late = std::log(s.back().amplitude / s[h].amplitude) / (s.back().t - s[h].t);

  // the benchmark's analytic reference: the dispersion relation at the case's layers and wavelength
  const double sigma_exact = granrt::benchmarks::rt_linear_growth_rate(granrt::load_case(case_file));
  std::printf("RT linear growth: sigma_exact %.6f 1/s (%.5f drho g b/eta), solver %.6f 1/s (%+.3f%%); "
              "early %.6f late %.6f; A(0) %.4e A(%g) %.4e\n",
              sigma_exact, sigma_exact / b, sigma_num,
              100 * (sigma_num / sigma_exact - 1), sigma_early, sigma_late, s.front().amplitude, s.back().t,
              s.back().amplitude);
  EXPECT_NEAR(sigma_exact / b, 1.0 / 13.04, 2e-4);  // Turcotte & Schubert's tau_min (drho g / eta = 1)
  EXPECT_NEAR(sigma_num / sigma_exact, 1.0, 0.02);
  EXPECT_NEAR(sigma_early / sigma_late, 1.0, 0.01);  // exponential, not yet nonlinear
  fs::remove_all(run);
}

}  // namespace
