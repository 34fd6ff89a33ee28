// Closure criteria (cases/closure/README.md): the calibrated continuum column against the DEM
// column at R_rho = 1 and 1.5 (H = 20 d, paper stiffness): SI inside the calibration band
// (widened by the DEM's offset and 3x its noise), t_1/2 within 25 %, core c(z) rms <= 0.1.
//
// Prediction: a column that no calibration was fitted to (R_rho = 1.25, between the fitted 1, 1.5
// and 2), the same criteria.
//
// Restart: the continuum column from the DEM state at t0 = 15 s (after the DEM spin-up), the
// approach to the plateau on the same clock.
//
// KNOWN-FAILING: with calibration/study.toml the continuum segregates far more completely than the
// DEM (docs/calibration.md §6; the layer-by-layer reason in §7: w_s 5-10x too strong in the deep,
// small-rich layers). CTest runs this executable with WILL_FAIL and the label known-failing
// (tests/CMakeLists.txt: files named *_known_failing.cpp), so CI stays green while the claim is
// not met, prints the numbers every run, and turns red the day the criteria pass (then remove the
// suffix).
#include "closure_column_support.hpp"

namespace {
void expect_criteria(const ClosureResult& r) {
  EXPECT_LE(r.max_excess, 0.0) << "SI_dem outside the calibration band";
  EXPECT_LE(std::fabs(r.t_half_cont / r.t_half_dem - 1.0), 0.25) << "t_1/2 continuum/DEM = " << r.t_half_cont / r.t_half_dem;
  EXPECT_LE(r.profile_rms, 0.1) << "core profile rms difference";
}
}  // namespace

TEST(ClosureColumnKnownFailing, DensityRatioOneMeetsTheCriteria) {
  expect_criteria(closure("R1_tc1e-4", "cases/closure/column_H20_R1.toml"));
}

TEST(ClosureColumnKnownFailing, DensityRatioOnePointFiveMeetsTheCriteria) {
  expect_criteria(closure("R1.5_tc1e-4", "cases/closure/column_H20_R1.5.toml"));
}

TEST(ClosureColumnKnownFailing, IntermediateDensityRatioIsPredicted) {
  expect_criteria(closure("column_H20_R1.25", "cases/closure/column_H20_R1.25.toml"));
}

// From the DEM's state after its spin-up (t0 = 15 s: the core shear rate has reached ~90 % of its
// steady value), the continuum column should approach the DEM's plateau on the DEM's clock.
TEST(ClosureColumnKnownFailing, FromTheSpunUpDemStateTheClockAgrees) {
  for (const char* col : {"column_H20_R1", "column_H20_R1.5"}) {
    const RestartResult r = closure_from_dem_state(col, std::string("cases/closure/") + col + ".toml", 15.0);
    EXPECT_LE(std::fabs(r.p_half_cont / r.p_half_dem - 1.0), 0.25) << col;
  }
}
