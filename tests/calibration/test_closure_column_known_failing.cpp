// Closure criteria (cases/closure/README.md) the calibrated continuum column does not meet yet,
// with calibration/columns_si.toml (closure_column_support.hpp; R_rho = 1 and the R_rho = 1.25
// prediction meet them: test_closure_column.cpp):
//
// R_rho = 1.5 (H = 20 d, paper stiffness): SI inside the calibration band (widened by the DEM's
// offset and 3x its noise), t_1/2 within 25 %, core c(z) rms <= 0.1.
//
// Restart: the continuum column from the DEM state at t0 = 15 s (after the DEM spin-up), the
// approach to the plateau on the same clock.
//
// KNOWN-FAILING: at R_rho = 1.5 the plateau, the band and the profile are met, but the continuum
// reaches half its segregation 37 % later than the DEM (8.33 s against 6.07 s), and from the
// spun-up state it approaches the plateau 1.9x slower (docs/calibration.md §16: the drift of the
// nearly mixed column is still above the law). CTest runs this executable with WILL_FAIL and the label known-failing
// (tests/CMakeLists.txt: files named *_known_failing.cpp), so CI stays green while the claim is
// not met, prints the numbers every run, and turns red the day the criteria pass (then remove the
// suffix).
#include "closure_column_support.hpp"

TEST(ClosureColumnKnownFailing, DensityRatioOnePointFiveMeetsTheCriteria) {
  expect_criteria(closure("R1.5_tc1e-4", "cases/closure/column_H20_R1.5.toml"));
}

// From the DEM's state after its spin-up (t0 = 15 s: the core shear rate has reached ~90 % of its
// steady value), the continuum column should approach the DEM's plateau on the DEM's clock
// (R_rho = 1 does: ratio 1.15; R_rho = 1.5 does not: 1.9).
TEST(ClosureColumnKnownFailing, FromTheSpunUpDemStateTheClockAgrees) {
  for (const char* col : {"column_H20_R1", "column_H20_R1.5"}) {
    const RestartResult r = closure_from_dem_state(col, std::string("cases/closure/") + col + ".toml", 15.0);
    EXPECT_LE(std::fabs(r.p_half_cont / r.p_half_dem - 1.0), 0.25) << col;
  }
}
