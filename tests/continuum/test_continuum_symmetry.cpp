// Symmetry of the continuum driver (docs/verification.md, Symmetry).
//
// 1. Mirror symmetry. benchmarks/symmetry_two_layer_R1.5/case.toml: the full granular model
//    (mu(I) viscosity, segregation, diffusion, calibrated density) from a two-layer start whose
//    interface is symmetric about x = 0 (cell i <-> cell nx-1-i). Every operator commutes with the
//    reflection, so the only asymmetric seeds are round-off (~1e-16) and the inexactness of the
//    Krylov solves: the Stokes solve is converged to ||r|| <= 1e-9 ||b|| (direct LU or LU-preconditioned
//    FGMRES), the implicit diffusion solve (GMRES, line preconditioner) only within ARKODE's Newton
//    tolerance but on a reflection-invariant Krylov space (operator, preconditioner and right-hand side
//    all symmetric), so it does not break the symmetry beyond round-off. A seed of relative size
//    eps <= 1e-9 per Stokes solve, added over N solves and amplified at most like the growing lateral
//    structure itself, bounds the asymmetry by N eps relative to the lateral deviation: with N < 400
//    solves the bound is 4e-7; the test requires asymmetry <= 1e-6 x the lateral deviation at every output.
// 2. No lateral structure without a density contrast to drive it: cases/self_induced_H20_R1.toml
//    (R_rho = 1, noise 1e-3) on 64 x 16 cells. The depth-averaged lateral rms of c starts at the noise
//    level; diffusion and vertical segregation can only damp or keep it (no buoyant instability), so it
//    must never exceed its initial value by more than 10% (and decays by the end). With the literature
//    closures (calibration/default.toml, packing mix_excess 0.01): the study calibration's measured
//    mix_excess = 0.05 makes a mixture ~9 % denser than its pure phases, a density contrast even at
//    R_rho = 1 (the lateral rms then ends 8 % above its initial value by t = 90 s; docs/calibration.md §6).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "driver/mirror_asymmetry.hpp"
#include "granrt/field_snapshots.hpp"
#include "granrt/timeseries.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::run_granrt;
using continuum_cli::read_series;

namespace {



TEST(ContinuumSymmetry, MirrorSymmetricStartStaysSymmetric) {
  const fs::path run = continuum_cli::scratch("granrt_test_continuum_mirror");
  fs::remove_all(run);
  const std::string case_file = std::string(GRANRT_SOURCE_DIR) + "/benchmarks/symmetry_two_layer_R1.5/case.toml";
  ASSERT_EQ(run_granrt("'" + case_file + "' --out '" + run.string() + "'"), 0);
  const int nx = 32, nz = 16;
  int files = 0;
  double worst = 0, last_dev = 0;
  for (const granrt::FieldSnapshot& snap : granrt::read_field_snapshots(run.string(), {"c"})) {
    const granrt::diag::Field& c = snap.fields.at("c");
    ASSERT_EQ(c.v.size(), static_cast<size_t>(nx * nz));
    const granrt::benchmarks::MirrorAsymmetry m = granrt::benchmarks::mirror_asymmetry(c);
    const double asym = m.asymmetry, dev = m.lateral_deviation, t = snap.t_s;
    std::printf("t = %5.1f s: max |c(x) - c(W - x)| = %.3e, max lateral deviation %.3e, ratio %.3e\n", t, asym, dev,
                asym / dev);
    ASSERT_GT(dev, 1e-3);  // there is lateral structure to keep symmetric
    EXPECT_LE(asym, 1e-6 * dev) << "t = " << t;
    worst = std::max(worst, asym / dev);
    last_dev = dev;
    ++files;
  }
  EXPECT_GE(files, 11);
  std::printf("worst asymmetry / lateral deviation %.3e (final deviation %.3e)\n", worst, last_dev);
  const auto s = read_series(run);
  EXPECT_GT(s.column("vrms").back(), 0.0);  // the interface does move (a real test of the coupling)
  fs::remove_all(run);
}

TEST(ContinuumSymmetry, NoLateralStructureWithoutDensityContrast) {
  const fs::path run = continuum_cli::scratch("granrt_test_continuum_R1");
  fs::remove_all(run);
  const std::string case_file = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.toml";
  ASSERT_EQ(run_granrt("'" + case_file + "' --out '" + run.string() +
                       "' --set continuum.nx=64 --set continuum.nz=16 --set run.t_end=90 --set run.output_interval=2 "
                       "--set run.progress_interval_s=0 --set run.checkpoint_wall_s=0 --set continuum.calibration=default"),
            0);
  const auto s = read_series(run);
  const auto A = s.column("lateral_rms"), si = s.column("si"), t = s.column("t");
  ASSERT_GT(A.size(), 40u);
  const double A0 = A.front(), Amax = *std::max_element(A.begin(), A.end());
  std::printf("R_rho = 1: lateral rms initial %.3e, max %.3e (ratio %.3f), final %.3e; SI final %.3f\n", A0, Amax,
              Amax / A0, A.back(), si.back());
  EXPECT_GT(A0, 1e-5);                 // the seeded noise is there
  EXPECT_LE(Amax, 1.1 * A0);           // and nothing grows out of it
  EXPECT_LT(A.back(), A0);             // diffusion damps it
  EXPECT_GT(si.back(), 0.3);           // while the column does segregate vertically (size segregation)
  fs::remove_all(run);
}

}  // namespace
