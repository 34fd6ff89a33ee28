// A DEM run that fails reports it (numerical guards, docs/reliability.md): on the tiny case with an
// overlap limit far below the static overlap of the settled bed (1e-5 d_small; the weight
// of a few grains on contacts with t_c = 3e-4 s gives ~1e-4 d_small), the overlap guard
// fires during settling. `granrt dem` must exit 1 (not 2, not a crash) with one error
// "granrt: run failed:" message naming the overlap, the time and the two particles, and leave a summary.json
// marked "failed" with that message.
#include <gtest/gtest.h>

#include <filesystem>

#include "dem_cli_support.hpp"

namespace fs = std::filesystem;
using demtest::run_granrt;
using demtest::tiny_case;
using testsupport::MiniJson;
using testsupport::slurp;
using testsupport::spit;
using testsupport::TempDir;

TEST(DemFailure, OverlapGuardGivesExitOneAndFailedSummary) {
  TempDir tmp;
  spit(tmp / "tiny.toml", tiny_case(0.003, 0.003));
  const auto r = run_granrt(tmp.path(), {"dem", "tiny.toml", "--set", "dem.max_overlap=1e-5", "--out", "run", "--quiet"});
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.rfind("granrt: run failed: ", 0), 0u) << r.err;
  for (const char* needle : {"overlap", "exceeds the limit", "t = ", "particle"})
    EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " not in: " << r.err;
  ASSERT_TRUE(fs::exists(tmp / "run/summary.json"));
  const MiniJson s = MiniJson::parse(slurp(tmp / "run/summary.json"));
  ASSERT_TRUE(s.has("failed"));
  EXPECT_NE(s.at("failed").str.find("overlap"), std::string::npos) << s.at("failed").str;
  EXPECT_EQ(s.at("solver").str, "dem");
}

// Questionable input: a slope above the angle where mu(I) has no steady flow (atan mu_2 =
// 32.7 deg) is allowed (accelerating flows are legitimate runs) but warned about, on stderr
// and in the run log; a slope below it gives no warning.
TEST(DemFailure, RunawaySlopeWarnsButRuns) {
  TempDir tmp;
  spit(tmp / "tiny.toml", tiny_case(0.002, 0.002));
  const auto steep = run_granrt(tmp.path(), {"dem", "tiny.toml", "--set", "geometry.theta_deg=35", "--out", "steep", "--quiet"});
  EXPECT_EQ(steep.status, 0) << steep.err;
  EXPECT_NE(steep.err.find("granrt: warning: geometry.theta_deg = 35 deg"), std::string::npos) << steep.err;
  EXPECT_NE(steep.err.find("accelerate without bound"), std::string::npos) << steep.err;
  EXPECT_NE(slurp(tmp / "steep/log.txt").find("accelerate without bound"), std::string::npos);
  EXPECT_TRUE(fs::exists(tmp / "steep/summary.json"));
  const auto mild = run_granrt(tmp.path(), {"dem", "tiny.toml", "--set", "geometry.theta_deg=25", "--out", "mild", "--quiet"});
  EXPECT_EQ(mild.status, 0) << mild.err;
  EXPECT_EQ(mild.err.find("warning"), std::string::npos) << mild.err;
}
