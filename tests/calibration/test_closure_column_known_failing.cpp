// Closure criteria (cases/closure/README.md) the calibrated continuum column does not meet yet,
// with calibration/columns_si.toml (closure_column_support.hpp; R_rho = 1, the R_rho = 1.25
// prediction and the R_rho = 1.5 columns meet them: test_closure_column.cpp). Both sides start
// from the DEM column's state at t = 0.
//
// R_rho = 2 (H = 20 d, paper stiffness, a fitted column), and R_rho = 1.5 at 27 deg (a prediction):
// SI inside the calibration band, t_1/2 within 25 %, core c(z) rms <= 0.1.
//
// Restart: the continuum column from the DEM state at t0 = 15 s (after the DEM spin-up), the
// approach to the plateau on the same clock.
//
// KNOWN-FAILING: at R_rho = 2 the plateau (0.531 against 0.536), the band and the profile (0.060)
// are met, but the continuum reaches half its segregation 38 % later than the DEM (8.96 s against
// 6.50 s): the early drift of the nearly mixed column falls with R_rho faster in the law than in
// the DEM (t_1/2 ratio 0.98 / 1.08 / 1.19 / 1.38 at R_rho = 1 / 1.25 / 1.5 / 2;
// docs/calibration.md §17). From the spun-up state at 15 s the half-approach time scatters from
// 0.53x (R_rho = 2) to 1.92x (R_rho = 1.5, seed 1). CTest runs this executable with WILL_FAIL and the label known-failing
// (tests/CMakeLists.txt: files named *_known_failing.cpp), so CI stays green while the claim is
// not met, prints the numbers every run, and turns red the day the criteria pass (then remove the
// suffix).
#include "closure_column_support.hpp"

TEST(ClosureColumnKnownFailing, DensityRatioTwoMeetsTheCriteria) {
  expect_criteria(closure("column_H20_R2", "cases/closure/column_H20_R2.toml"));
}

// The slope: the same column at 27 deg (every fitted column ran at 25 deg), a prediction. The DEM
// halves its t_1/2 (3.99 s against 6.93 s at 25 deg); the continuum gives 7.60 s (+90 %). The
// DEM's half-time falls inside its ~10 s spin-up from rest, where the continuum (its base flow
// steady from t = 0) falls short; why is not located. From the DEM's state at 5 s the
// continuum follows within 0.02 to 16 s. The plateau's fall with the slope has the right sign
// (0.630 against the DEM's 0.597). docs/calibration.md §18.
TEST(ClosureColumnKnownFailing, SteeperSlopeIsPredicted) {
  expect_criteria(closure("column_H20_R1.5_27deg", "cases/closure/column_H20_R1.5_27deg.toml"));
}

// From the DEM's state after its spin-up (t0 = 15 s: the core shear rate has reached ~90 % of its
// steady value), the continuum column should approach the DEM's plateau on the DEM's clock: the
// time to half of the remaining approach within 25 %, in every DEM column. The remaining approach
// is small (0.08–0.33 in SI) against the DEM's plateau noise, so the ratio scatters between columns
// of one case (R_rho = 1.5: 1.92 / 0.87 / 1.59 for seeds 1, 2 and the 16 d box); R_rho = 1, 1.25
// and H30 meet it (1.15, 1.16, 1.12), R_rho = 2 is fast (0.53).
TEST(ClosureColumnKnownFailing, FromTheSpunUpDemStateTheClockAgrees) {
  for (const char* col : {"column_H20_R1", "column_H20_R1.25", "column_H20_R1.5", "column_H20_R1.5_seed2", "column_H20_R1.5_W16",
                          "column_H20_R2", "column_H30_R1.5"}) {
    const RestartResult r = closure_from_dem_state(col, std::string("cases/closure/") + col + ".toml", 15.0);
    EXPECT_LE(std::fabs(r.p_half_cont / r.p_half_dem - 1.0), 0.25) << col;
  }
}
