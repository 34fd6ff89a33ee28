// Published nonlinear viscous Rayleigh–Taylor benchmark: van Keken, King, Schmeling, Christensen,
// Neumeister & Doin (1997), "A comparison of methods for the modeling of thermochemical convection",
// JGR 102(B10), 22477–22495, case 1a (isoviscous).
//
// Setup (benchmarks/vankeken1997_isoviscous_rt/case.toml): box lambda x 1 with lambda = 0.9142,
// light layer (C = 0) below z = 0.2 + 0.02 cos(pi x / lambda), heavy (C = 1) above, no slip on top and
// bottom, reflecting (free-slip) side walls. Reflecting walls are mirror planes, so the solver runs the
// periodic box [0, 2 lambda] with the mirror-symmetric initial condition (the cosine has period
// 2 lambda); by symmetry v_rms over the doubled box equals v_rms over the paper's box.
//
// Units. The paper writes -grad p + div(eta (grad u + grad u^T)) = Rb C e_z (heavy on top sinks),
// lengths in H, velocities in kappa/H, time in H^2/kappa, with Rb = drho g H^3 / (kappa eta) = 1.
// The solver is dimensional: with H = 1 m, g = 1 m/s^2, drho = density_large - density_small =
// 1 kg/m^3 and eta = 1 Pa s the only velocity scale is drho g H^2 / eta = 1 m/s, the time scale
// eta / (drho g H) = 1 s, and Rb = 1 means kappa = drho g H^3 / eta = 1 m^2/s, so one paper time
// unit H^2/kappa = 1 s and one paper velocity unit kappa/H = 1 m/s: t and v_rms of the run are the
// paper's numbers directly. v_rms is the paper's sqrt(int |u|^2 dA / A) over the box; the driver's
// timeseries column vrms is the rms over the cells of the cell-centre velocity (equal area weights,
// the same quantity to O(h^2)).
// Published best estimates (their Table 2, case 1a): first v_rms maximum 3.0916e-3 at t = 208.99.
//
// Measured (docs/verification.md), rtol 1e-4 unless noted: 58x32 cells: t_peak +0.98%, v_peak +0.39%;
// 74x40 (rtol 1e-5): +0.52%, +0.14%; 92x50 (rtol 1e-5): +0.40%, +0.18% — converging towards the
// published values. The CTest runs 58x32 (about 10 s CPU): the peak time is held to the 2% of the
// brief's 1–2% band (0.98% measured), the peak value to 1% (0.39% measured).
// The peak is located by a parabola through the largest sample and its neighbours (output every 1 s;
// the interpolation error of a smooth peak of width ~100 s is < 1e-4).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "driver/series_measures.hpp"
#include "granrt/timeseries.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::run_granrt;
using continuum_cli::read_series;

namespace {



TEST(RtVanKeken1997, FirstVrmsPeakMatchesPublishedIsoviscousBenchmark) {
  const fs::path run = continuum_cli::scratch("granrt_test_rt_vankeken");
  fs::remove_all(run);
  const std::string case_file =
      std::string(GRANRT_SOURCE_DIR) + "/benchmarks/vankeken1997_isoviscous_rt/case.toml";
  ASSERT_EQ(run_granrt("'" + case_file + "' --out '" + run.string() + "'"), 0);
  const granrt::TimeSeries s = read_series(run);
  const auto t = s.column("t"), v = s.column("vrms");
  ASSERT_GT(t.size(), 200u);
  const granrt::benchmarks::Peak peak = granrt::benchmarks::first_peak(t, v);
  const size_t i = peak.index;
  ASSERT_GT(i, 0u) << "no v_rms maximum before t_end";
  const double t_peak = peak.t, v_peak = peak.value;
  const double t_pub = 208.99, v_pub = 3.0916e-3;
  std::printf("van Keken 1997 case 1a: first v_rms peak %.6e at t = %.3f (published %.4e at %.2f): "
              "value %+.3f%%, time %+.3f%%\n",
              v_peak, t_peak, v_pub, t_pub, 100 * (v_peak / v_pub - 1), 100 * (t_peak / t_pub - 1));
  EXPECT_NEAR(t_peak / t_pub, 1.0, 0.02);
  EXPECT_NEAR(v_peak / v_pub, 1.0, 0.01);
  // growth before the peak is monotone (a single overturn, no spurious oscillation)
  for (size_t j = 1; j < i; ++j) EXPECT_GE(v[j], v[j - 1]) << "t = " << t[j];
  fs::remove_all(run);
}

}  // namespace
