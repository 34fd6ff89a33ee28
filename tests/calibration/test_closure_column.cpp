// Closure test (cases/closure/README.md): the calibrated continuum column reproduces the DEM.
//
// DEM side (cases/closure/README.md): `granrt dem cases/closure/column_H20_R*.toml` — a narrow
// periodic column (H = 20d, W = L = 8d, R_d = 2) that segregates without lateral structure —
// reduced by scripts/closure_reference.py to cases/closure/reference/<name>/{si.csv,
// profile.csv, meta.json}. Calibration: calibration/columns_si.toml, the segregation law with the
// column term fitted by `granrt calibrate --column-si` to the three 20 d columns started mixed
// (R_rho = 1, 1.5, 2; docs/calibration.md §16), the rest from calibration/columns.toml.
//
// Continuum side: the 1D segregation-diffusion column of the continuum model (no transverse
// flow; stability::BaseColumn = TransportOperator + ClosureCoefficients + ARKODE, exactly what
// `granrt continuum` evolves for an x-uniform state) with that calibration.
//
// Both sides start from the DEM column's own state at t = 0 (its layers mapped by solid volume):
// a homogeneous bed of ~800 grains has a placement fluctuation of SI of ±0.065 (0.086 for seed 1,
// −0.048 for seed 2 of the 8 d boxes; docs/calibration.md §17), which the continuum started uniform
// would miss for the first 10–20 s.
//
// Measured and checked (tolerances and their reasons in cases/closure/README.md):
//  1. SI(t): the DEM must lie inside the continuum's calibration-uncertainty band — the
//     envelope of columns with the segregation coefficient(s) and kappa_z at +-2 stderr —
//     widened by the residual of the mapping at t = 0 (|SI_dem(0) - SI_cont(0)| <= 0.005) and
//     by 3x the DEM's sample noise.
//  2. The half-segregation time t_1/2 (SI halfway from 0 to its final value) within 25 %.
//  3. The final concentration profile c(z) in the core (2d above the base to 2d below the
//     surface): rms difference <= 0.1.
// This file asserts that the comparison is well defined and the criteria 1-3 where the model meets
// them: R_rho = 1 (fitted), R_rho = 1.25 (a prediction: no column at 1.25 in any fit) and
// R_rho = 1.5 over its three DEM columns (seeds 1 and 2 of the 8 d box, the 16 d box: t_1/2 of one
// DEM run scatters by ~13 % between two runs of one case, so the clock is judged on their mean).
// R_rho = 2 and the spun-up restart fail: test_closure_column_known_failing.cpp. All DEM
// references are at the paper stiffness t_c = 1e-4 s (reference/column_H20_*); the t_c = 3e-4 s
// runs (R1_tc3e-4, R1.5_tc3e-4) and the first 40 s runs (R1_tc1e-4, R1.5_tc1e-4, no t = 0 state
// kept) stay in the repository, unused here.
#include "closure_column_support.hpp"

TEST(ClosureColumn, DensityRatioOnePointFiveComparisonIsWellDefined) {
  check_well_defined(closure("column_H20_R1.5", "cases/closure/column_H20_R1.5.toml"));
}

// R_rho = 1 (fitted): DEM inside the band, t_1/2 +4 %, core rms 0.063 (docs/calibration.md §16).
TEST(ClosureColumn, DensityRatioOneMeetsTheCriteria) {
  const ClosureResult r = closure("column_H20_R1", "cases/closure/column_H20_R1.toml");
  check_well_defined(r);
  expect_criteria(r);
}

// R_rho = 1.25, in no fit: DEM inside the band, t_1/2 +13 %, core rms 0.070.
TEST(ClosureColumn, IntermediateDensityRatioIsPredicted) {
  const ClosureResult r = closure("column_H20_R1.25", "cases/closure/column_H20_R1.25.toml");
  check_well_defined(r);
  expect_criteria(r);
}

// R_rho = 1.5 over its three DEM columns (one fitted: seed 1 of the 8 d box): each inside its band
// and within the profile tolerance; the mean of the three t_1/2 ratios within 25 %.
TEST(ClosureColumn, DensityRatioOnePointFiveMeetsTheCriteriaOverItsColumns) {
  std::vector<double> ratio;
  for (const char* col : {"column_H20_R1.5", "column_H20_R1.5_seed2", "column_H20_R1.5_W16"}) {
    const ClosureResult r = closure(col, std::string("cases/closure/") + col + ".toml");
    check_well_defined(r);
    EXPECT_LE(r.max_excess, 0.0) << col << ": SI_dem outside the calibration band";
    EXPECT_LE(r.profile_rms, 0.1) << col << ": core profile rms difference";
    ratio.push_back(r.t_half_cont / r.t_half_dem);
  }
  double m = 0, v = 0;
  for (double x : ratio) m += x / ratio.size();
  for (double x : ratio) v += (x - m) * (x - m) / (ratio.size() - 1);
  std::printf("[closure R_rho = 1.5] t_1/2 continuum/DEM: %.3f, %.3f, %.3f; mean %.3f +- %.3f (standard error)\n", ratio[0],
              ratio[1], ratio[2], m, std::sqrt(v / ratio.size()));
  EXPECT_LE(std::fabs(m - 1.0), 0.25) << "mean t_1/2 continuum/DEM = " << m;
}
