// The calibration suite: the plan (runs, overrides validated by the schema, cost) and
// the runner driven by a DEM entry point (here one writing synthetic run directories
// with known closures, so the whole suite -> calibration chain is exercised).
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "granrt/calibration/calibration_suite.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/errors.hpp"
#include "synthetic_dem_run.hpp"

using namespace granrt::calibration;
namespace fs = std::filesystem;

namespace {
const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";

// The suite's slopes 25-28 deg need a mu(I) with mu_s < tan 24 and mu_2 > tan 28.
granrt::calibration::testing::SyntheticTruth suite_truth() {
  granrt::calibration::testing::SyntheticTruth t;
  t.mu_of_i = {0.40, 0.62, 0.3};
  return t;
}
}  // namespace

TEST(CalibrationSuite, PlanCoversSpeciesMixturesSlopesAndDensityRatios) {
  const granrt::Case base = granrt::load_case(kCase);
  const SuitePlan plan = plan_calibration_suite(base);
  const SuiteOptions opt;
  // 4 chute slopes x (pure small + pure large) + 3 density ratios x 3 concentrations
  // + plane-shear cells: (pure small + pure large + 3 mixtures) x 4 inertial numbers.
  EXPECT_EQ(plan.runs.size(), opt.slopes_deg.size() * 2 + opt.segregation_density_ratios.size() * opt.mixtures.size() +
                                  (2 + opt.mixtures.size()) * opt.shear_inertial_numbers.size());
  std::set<std::string> names;
  std::set<std::string> rr, seeds;
  for (const auto& r : plan.runs) {
    names.insert(r.name);
    EXPECT_GT(r.particles, 100) << r.name;
    EXPECT_GT(r.steps, 1e5) << r.name;
    for (const auto& o : r.overrides) {
      if (r.name.rfind("seg_", 0) == 0 && o.rfind("material.density_ratio=", 0) == 0) rr.insert(o.substr(23));
      if (o.rfind("initial.seed=", 0) == 0) seeds.insert(o);
    }
  }
  EXPECT_EQ(names.size(), plan.runs.size());  // unique directory names
  EXPECT_EQ(seeds.size(), plan.runs.size());  // independent seeds
  EXPECT_EQ(rr, (std::set<std::string>{"1", "1.5", "2"}));
  // Paper stiffness (dt = 2e-6 s): 16 s = 8e6 steps per rheology run, 4 s = 2e6 per segregation run.
  EXPECT_DOUBLE_EQ(plan.runs.front().steps, 8e6);
  int shear = 0;
  for (const auto& r : plan.runs) {
    if (r.name.rfind("seg_", 0) == 0) {
      EXPECT_DOUBLE_EQ(r.steps, 2e6) << r.name;
    }
    if (r.name.rfind("shear_", 0) != 0) continue;
    // A shear cell: its strain (target rate x t_end) and one output per unit strain.
    ++shear;
    granrt::Case c = base;
    for (const auto& o : r.overrides) c.set_from_string(o);
    c.resolve();
    EXPECT_EQ(c.str("dem.cell"), "shear") << r.name;
    const double cl = c.real("initial.large_fraction"), d = c.real("material.d_small"), R = c.real("material.size_ratio");
    const double d_bar = cl * R * d + (1 - cl) * d;
    const double rho = c.real("material.rho_small"), rho_bar = cl * c.real("material.density_ratio") * rho + (1 - cl) * rho;
    const double rate = c.real("dem.shear_inertial_number") * std::sqrt(c.real("dem.shear_pressure") / rho_bar) / d_bar;
    const double strain = opt.shear_strain * std::max(1.0, c.real("dem.shear_inertial_number") / 0.1);
    EXPECT_NEAR(rate * c.real("run.t_end"), strain, 1e-4 * strain) << r.name;
    EXPECT_NEAR(rate * c.real("run.output_interval"), opt.shear_strain_per_output, 1e-4) << r.name;
  }
  EXPECT_EQ(shear, 20);
  // The budget: the whole suite within an hour on 2 cores (at the measured rate).
  std::cout << plan.text();
  EXPECT_LT(plan.wall_seconds, 3600.0);
  // The pure large phase is the case's large species as a one-species material.
  bool large_found = false;
  for (const auto& r : plan.runs)
    if (r.name == "rheo_large_th25") {
      large_found = true;
      granrt::Case c = base;
      for (const auto& o : r.overrides) c.set_from_string(o);
      EXPECT_DOUBLE_EQ(c.real("material.d_small"), base.real("material.d_small") * base.real("material.size_ratio"));
      EXPECT_DOUBLE_EQ(c.real("material.rho_small"), base.real("material.rho_small") * base.real("material.density_ratio"));
      EXPECT_DOUBLE_EQ(c.real("material.size_ratio"), 1.0);
    }
  EXPECT_TRUE(large_found);
}

TEST(CalibrationSuite, BadSlopeIsAnInputError) {
  SuiteOptions opt;
  opt.slopes_deg = {24.0, 95.0};
  EXPECT_THROW(plan_calibration_suite(granrt::load_case(kCase), opt), granrt::InputError);
}

TEST(CalibrationSuite, RunnerRunsEveryPlannedRunResumesAndCalibrates) {
  const fs::path root = fs::temp_directory_path() / ("granrt_calib_suite_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string out = (root / "suite.toml").string();
  const auto truth = suite_truth();
  int calls = 0;
  DemRunner fake = [&](const granrt::Case& c, const granrt::RunOptions& ro) {
    ++calls;
    granrt::calibration::testing::SyntheticRunSpec spec;
    spec.c_slope = 0.6;
    spec.pure_c = c.real("material.d_small") > 1.5 * 6e-3 ? 1.0 : 0.0;
    spec.seed = static_cast<unsigned>(c.integer("initial.seed"));
    spec.n_out = static_cast<int>(std::lround(c.real("run.t_end") / c.real("run.output_interval"))) + 1;
    spec.output_interval = c.real("run.output_interval");
    granrt::calibration::testing::write_synthetic_run(ro.out_dir, c, spec, truth);
    std::ofstream(fs::path(ro.out_dir) / "summary.json") << "{\"solver\": \"dem\"}\n";
    return 0;
  };
  SuiteOptions opt;
  opt.t_end_steady = opt.t_end_segregation = 3.0;  // 13 outputs of 0.25 s
  ASSERT_EQ(run_calibration_suite(kCase, out, false, fake, opt), 0);
  const size_t planned = plan_calibration_suite(granrt::load_case(kCase), opt).runs.size();
  EXPECT_EQ(static_cast<size_t>(calls), planned);
  const auto cal = granrt::continuum::load_calibration(out);
  const auto& mu_s = cal.entries.at("rheology.mu_s");
  EXPECT_LT(std::abs(mu_s.value - truth.mu_of_i.mu_s), 4 * mu_s.std_error);
  // Second call: every run is complete, nothing is rerun; the calibration is redone.
  calls = 0;
  ASSERT_EQ(run_calibration_suite(kCase, out, true, fake, opt), 0);
  EXPECT_EQ(calls, 0);
  // A kept run must have the planned physics: one whose case differs is rerun, one that
  // differs only in the thread count is kept.
  {
    const fs::path runs = root / "suite-runs";
    granrt::Case c = granrt::load_case((runs / "seg_r150_c050" / "case.resolved.toml").string());
    c.set_from_string("geometry.theta_deg=27");
    std::ofstream(runs / "seg_r150_c050" / "case.resolved.toml") << c.to_toml();
    granrt::Case k = granrt::load_case((runs / "rheo_small_th26" / "case.resolved.toml").string());
    k.set_from_string("dem.threads=1");
    std::ofstream(runs / "rheo_small_th26" / "case.resolved.toml") << k.to_toml();
  }
  calls = 0;
  ASSERT_EQ(run_calibration_suite(kCase, out, true, fake, opt), 0);
  EXPECT_EQ(calls, 1);
  // An existing output without --force is refused before any run.
  EXPECT_THROW(run_calibration_suite(kCase, out, false, fake, opt), granrt::InputError);
  fs::remove_all(root);
}
