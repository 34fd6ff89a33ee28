// The benchmark driver executable (granrt_benchmark, benchmarks/driver/benchmark_driver.cpp) on
// synthetic benchmark folders, with a stand-in for granrt that writes a run directory holding a
// prepared timeseries.csv (so nothing is solved):
//   - every quantity within tolerance: exit 0 and the PASS verdict; one beyond: exit 1 and FAIL,
//     with the value, reference and tolerance of each quantity printed;
//   - a folder declaring known_failing: its CTest (benchmarks/CMakeLists.txt) passes only when the
//     output matches the PASS_REGULAR_EXPRESSION read from that file, which the FAIL verdict does,
//     and an unexpected pass, a failed run or a malformed folder do not (they turn CI red);
//   - a failed run: exit 2 with the run's own output; a malformed folder: exit 2 naming the key.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <regex>
#include <string>

#include "../common/test_support.hpp"
#include "granrt/case.hpp"

namespace {

using testsupport::TempDir;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Stands in for `granrt COMMAND CASE ... --out RUN --force --quiet`: the run directory gets the
// case as its resolved case and the folder's run_timeseries.csv as its timeseries.csv. With a
// file `fail` in the folder it fails as a diverged run would.
const char* kStandIn = R"(#!/bin/sh
case_file=$2
folder=$(dirname "$case_file")
out=""
while [ $# -gt 0 ]; do
  if [ "$1" = "--out" ]; then out=$2; fi
  shift
done
if [ -e "$folder/fail" ]; then echo "granrt stand-in: diverged at t = 3 s" >&2; exit 1; fi
mkdir -p "$out"
cp "$case_file" "$out/case.resolved.toml"
cp "$folder/run_timeseries.csv" "$out/timeseries.csv"
)";

// SI(t) every 0.2 s: 0.1 + 0.2 t up to t = 3, then 0.7: plateau 0.7, half time 1.5 s.
std::string si_timeseries() {
  std::string csv = "t,si\n";
  for (int j = 0; j <= 50; ++j) {
    const double t = 0.2 * j;
    csv += std::to_string(t) + "," + std::to_string(t <= 3.0 ? 0.1 + 0.2 * t : 0.7) + "\n";
  }
  return csv;
}

struct Result {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

class BenchmarkDriver : public ::testing::Test {
 protected:
  void SetUp() override {
    granrt_ = tmp_ / "granrt";
    testsupport::spit(granrt_, kStandIn);
    testsupport::fs::permissions(granrt_, testsupport::fs::perms::owner_all);
  }

  // A benchmark folder: the default case, the stand-in run's timeseries, and a tolerances.toml with
  // the SI plateau and half time against the references given, after the top-level `header`.
  std::string folder(const std::string& name, double plateau_reference, double half_time_reference,
                     const std::string& header = "") {
    const std::string dir = tmp_ / name;
    testsupport::fs::create_directories(dir);
    granrt::Case c;
    c.resolve();
    testsupport::spit(dir + "/case.toml", c.to_toml());
    testsupport::spit(dir + "/run_timeseries.csv", si_timeseries());
    testsupport::spit(dir + "/tolerances.toml",
                      header + "\n[[quantity]]\nname = \"SI plateau\"\nmeasure = \"si_plateau\"\n" +
                          "reference = { value = " + std::to_string(plateau_reference) + ", source = \"synthetic\" }\n" +
                          "absolute = 0.01\nwhy = \"synthetic\"\n\n" +
                          "[[quantity]]\nname = \"half time\"\nmeasure = \"si_half_time\"\n" +
                          "reference = { value = " + std::to_string(half_time_reference) + " }\n" +
                          "relative = 0.1\nwhy = \"synthetic\"\n");
    return dir;
  }

  Result run(const std::string& dir, const std::string& extra = "") const {
    const std::string cmd = std::string("'") + GRANRT_BENCHMARK_DRIVER + "' '" + dir + "' --granrt '" + granrt_ + "' " + extra + " 2>&1";
    Result r;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
    const int st = ::pclose(p);
    r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
  }

  TempDir tmp_;
  std::string granrt_;
};

// The PASS_REGULAR_EXPRESSION that benchmarks/CMakeLists.txt gives a known-failing benchmark.
std::regex known_failing_pass_expression() {
  const std::string cmake = testsupport::slurp(std::string(GRANRT_SOURCE_DIR) + "/benchmarks/CMakeLists.txt");
  const std::string key = "PASS_REGULAR_EXPRESSION \"";
  const size_t a = cmake.find(key);
  if (a == std::string::npos) throw std::runtime_error("benchmarks/CMakeLists.txt: no PASS_REGULAR_EXPRESSION");
  const size_t b = cmake.find('"', a + key.size());
  std::string re = cmake.substr(a + key.size(), b - a - key.size());
  for (size_t i = re.find("\\\\"); i != std::string::npos; i = re.find("\\\\", i + 1)) re.erase(i, 1);  // CMake's "\\" is "\"
  return std::regex(re);
}

bool ctest_counts_known_failing_as_passed(const Result& r) {
  return std::regex_search(r.output, known_failing_pass_expression());
}

TEST_F(BenchmarkDriver, EveryQuantityWithinToleranceExitsZeroWithThePassVerdict) {
  const Result r = run(folder("passing", 0.705, 1.6));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "[benchmark passing] PASS: 2 of 2 quantities within tolerance")) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("SI plateau +7\\.000000e-01 +7\\.050000e-01 +-5\\.000e-03 +1\\.000e-02  PASS")))
      << r.output;
  EXPECT_TRUE(contains(r.output, "reference: synthetic; tolerance: synthetic")) << r.output;
  EXPECT_FALSE(ctest_counts_known_failing_as_passed(r)) << r.output;
}

TEST_F(BenchmarkDriver, AQuantityBeyondToleranceExitsOneWithTheFailVerdict) {
  // Half time 1.5 s against 1.8 s +- 10 %: 0.3 s off, tolerance 0.18 s.
  const Result r = run(folder("failing", 0.7, 1.8));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "[benchmark failing] FAIL: 1 of 2 quantities within tolerance")) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("half time +1\\.500000e\\+00 +1\\.800000e\\+00 +-3\\.000e-01 +1\\.800e-01  FAIL")))
      << r.output;
}

TEST_F(BenchmarkDriver, KnownFailingBenchmarkPassesCTestOnlyWithItsFailVerdict) {
  const std::string header = "known_failing = \"the model does not meet it yet\"";
  const Result failing = run(folder("known", 0.7, 1.8, header));
  EXPECT_EQ(failing.exit_code, 1) << failing.output;
  EXPECT_TRUE(contains(failing.output, "known-failing (expected to FAIL; CTest label known-failing): the model does not meet it yet"))
      << failing.output;
  EXPECT_TRUE(ctest_counts_known_failing_as_passed(failing)) << failing.output;

  // The model starts to meet it: CTest must turn red until known_failing is removed.
  const Result passing = run(folder("known_now_met", 0.7, 1.5, header));
  EXPECT_EQ(passing.exit_code, 0) << passing.output;
  EXPECT_FALSE(ctest_counts_known_failing_as_passed(passing)) << passing.output;
}

TEST_F(BenchmarkDriver, AFailedRunExitsTwoWithTheRunsOutput) {
  const std::string dir = folder("diverging", 0.7, 1.5, "known_failing = \"not met\"");
  testsupport::spit(dir + "/fail", "");
  // --out in the test's directory: the driver keeps a failed run's log beside the run.
  const Result r = run(dir, "--out '" + tmp_ / "diverged" + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "granrt exited with 1")) << r.output;
  EXPECT_TRUE(contains(r.output, "granrt stand-in: diverged at t = 3 s")) << r.output;
  EXPECT_FALSE(ctest_counts_known_failing_as_passed(r)) << r.output;  // a crash is not the expected failure
}

TEST_F(BenchmarkDriver, AMalformedFolderExitsTwoNamingTheKey) {
  const std::string dir = folder("misspelt", 0.7, 1.5, "known_failing = \"not met\"\nknwon = 1");
  const Result r = run(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "misspelt/tolerances.toml: unknown key 'knwon'")) << r.output;
  EXPECT_FALSE(ctest_counts_known_failing_as_passed(r)) << r.output;
}

TEST_F(BenchmarkDriver, OutKeepsTheRunDirectory) {
  const std::string out = tmp_ / "kept";
  const Result r = run(folder("kept_run", 0.7, 1.5), "--out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(testsupport::fs::is_regular_file(out + "/timeseries.csv"));
  EXPECT_TRUE(testsupport::fs::is_regular_file(out + "/case.resolved.toml"));
}

}  // namespace
