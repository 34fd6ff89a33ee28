// The progress line: the percent is of the whole run (also for a segment restarted from a
// checkpoint), the ETA comes from the segment's own progress over its own wall time.
#include <gtest/gtest.h>

#include <string>

#include "granrt/progress.hpp"

using granrt::Progress;

namespace {
bool has(const std::string& line, const std::string& s) { return line.find(s) != std::string::npos; }
}  // namespace

TEST(Progress, FreshRunPercentAndEta) {
  const Progress p("continuum", 0.0, 60.0, 0.0, /*quiet=*/true, "steps/s");
  // 15 s of 60 s after 5 s of wall time: 25 %, 15 s to go.
  const std::string line = p.format(15.0, 5.0, 12.0);
  EXPECT_TRUE(has(line, "[continuum] t = 15 s / 60 s (25.0%)")) << line;
  EXPECT_TRUE(has(line, "ETA 15.0s")) << line;
  EXPECT_TRUE(has(line, "12 steps/s")) << line;
}

TEST(Progress, RestartedRunShowsPercentOfTheWholeRun) {
  // A DEM run restarted at t = 12 s of t_end = 60 s: the segment is [12, 60].
  const Progress p("dem", 12.0, 60.0, 0.0, /*quiet=*/true, "particle-steps/s");
  // Just after the restart: 20 % of the run, not 0.1 % of the segment.
  const std::string first = p.format(12.03, 1.0, 4.1e6);
  EXPECT_TRUE(has(first, "t = 12.03 s / 60 s (20.")) << first;
  EXPECT_FALSE(has(first, "(0.1%)")) << first;
  // At t = 24 s the run is 40 % done; the segment is a quarter done after 10 s of wall time,
  // so 30 s remain (the ETA is not from the run's 40 %, which would give 15 s).
  const std::string line = p.format(24.0, 10.0, 4.1e6);
  EXPECT_TRUE(has(line, "[dem] t = 24 s / 60 s (40.0%)")) << line;
  EXPECT_TRUE(has(line, "ETA 30.0s")) << line;
  EXPECT_TRUE(has(line, "4.1e+06 particle-steps/s")) << line;
  // At the restart itself: 20 %, no ETA yet.
  const std::string at_restart = p.format(12.0, 0.0, 0.0);
  EXPECT_TRUE(has(at_restart, "(20.0%)  ETA ?")) << at_restart;
  // At the end: 100 %, nothing left.
  EXPECT_TRUE(has(p.format(60.0, 100.0, 1.0), "(100.0%)  ETA 0.0s"));
}

TEST(Progress, RestartedContinuumRun) {
  const Progress p("continuum", 30.0, 60.0, 0.0, /*quiet=*/true, "steps/s");
  const std::string line = p.format(45.0, 60.0, 3.0, "dt = 0.01 s");
  EXPECT_TRUE(has(line, "(75.0%)  ETA 1m00s")) << line;
  EXPECT_TRUE(has(line, "  dt = 0.01 s")) << line;
}

TEST(Progress, RunRestartedAtItsEnd) {
  const Progress p("dem", 60.0, 60.0, 0.0, /*quiet=*/true);
  EXPECT_TRUE(has(p.format(60.0, 0.0, 0.0), "(100.0%)  ETA 0.0s"));
}

TEST(Progress, RunStartOtherThanZero) {
  Progress p("x", 15.0, 25.0, 0.0, /*quiet=*/true);
  p.set_run_start(5.0);
  // Run [5, 25], segment [15, 25]: at t = 20 the run is 75 % done, the segment half done.
  const std::string line = p.format(20.0, 8.0, 1.0);
  EXPECT_TRUE(has(line, "(75.0%)  ETA 8.0s")) << line;
}

TEST(Progress, UpdatePrintsTheRunPercent) {
  Progress p("dem", 12.0, 60.0, /*interval_s=*/0.0, /*quiet=*/true, "particle-steps/s");
  const std::string line = p.update(36.0, 1000.0);
  EXPECT_TRUE(has(line, "[dem] t = 36 s / 60 s (60.0%)  ETA ")) << line;
  EXPECT_TRUE(has(line, "particle-steps/s")) << line;
}
