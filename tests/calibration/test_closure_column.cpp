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
// Measured and checked (tolerances and their reasons in cases/closure/README.md):
//  1. SI(t): the DEM must lie inside the continuum's calibration-uncertainty band — the
//     envelope of columns with the segregation coefficient(s) and kappa_z at +-2 stderr —
//     widened by the DEM's own excluded-volume offset SI_dem(0) (a homogeneous bed of
//     spheres on a rough base has SI > 0: large centres cannot come within d_l/2 of the
//     base; a continuum has SI = 0) and by 3x the DEM's sample noise.
//  2. The half-segregation time t_1/2 (SI halfway from its start to its final value).
//  3. The final concentration profile c(z) in the core (2d above the base to 2d below the
//     surface): rms difference.
// This file asserts that the comparison is well defined and the criteria 1-3 where the model meets
// them: R_rho = 1 (fitted) and R_rho = 1.25 (a prediction: no column at 1.25 in any fit). At
// R_rho = 1.5 the clock fails: test_closure_column_known_failing.cpp (no lateral instability in
// this narrow box, so the column comparison applies up to the wide case's onset). Both DEM references
// are at the paper stiffness t_c = 1e-4 s (R1_tc1e-4, R1.5_tc1e-4); the t_c = 3e-4 s runs
// (R1_tc3e-4, R1.5_tc3e-4) stay in the repository as the stiffness comparison, unused here.
#include "closure_column_support.hpp"

TEST(ClosureColumn, DensityRatioOnePointFiveComparisonIsWellDefined) {
  check_well_defined(closure("R1.5_tc1e-4", "cases/closure/column_H20_R1.5.toml"));
}

// R_rho = 1 (fitted): DEM inside the band, t_1/2 +4 %, core rms 0.063 (docs/calibration.md §16).
TEST(ClosureColumn, DensityRatioOneMeetsTheCriteria) {
  const ClosureResult r = closure("R1_tc1e-4", "cases/closure/column_H20_R1.toml");
  check_well_defined(r);
  expect_criteria(r);
}

// R_rho = 1.25, in no fit: DEM inside the band, t_1/2 +13 %, core rms 0.070.
TEST(ClosureColumn, IntermediateDensityRatioIsPredicted) {
  const ClosureResult r = closure("column_H20_R1.25", "cases/closure/column_H20_R1.25.toml");
  check_well_defined(r);
  expect_criteria(r);
}
