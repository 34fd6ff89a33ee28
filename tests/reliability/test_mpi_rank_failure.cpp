// A failure on one rank of `mpirun -n 2 granrt continuum` must end the job, not hang it
// (granrt/collective_failure.hpp): the failing rank prints its error and aborts the job while the
// other waits in a collective call; a failure common to all ranks ends the run as in one process
// (exit 1, last good state checkpointed, summary marked failed). Either way every file under its
// final name is complete. The failures are injected (granrt/fault_injection.hpp). A hang is caught
// by the harness, not by a timed assertion: the job runs under `timeout` (status 124) and this
// test has a CTest TIMEOUT (tests/CMakeLists.txt).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "reliability_support.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
const std::string kRun = " --set continuum.nx=32 --set continuum.nz=16 --set run.t_end=6 --set run.output_interval=1"
                         " --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0 --set run.checkpoint_interval=2";

struct Job {
  int status = -1;
  std::string log;
};

/// `mpirun -n 2 granrt continuum` with GRANRT_FAULT=fault, under `timeout` (a hang gives 124).
Job two_ranks_with_fault(const std::string& fault, const fs::path& out) {
  const fs::path log = out.string() + ".log";
  const std::string cmd = "GRANRT_FAULT='" + fault + "' GRANRT_PLOT_SCRIPT=/nonexistent OMP_WAIT_POLICY=PASSIVE "
                          "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout -k 10 150 "
                          "mpirun --oversubscribe -np 2 '" + std::string(GRANRT_BINARY) + "' continuum '" + kCase + "'" +
                          kRun + " --quiet --force --out '" + out.string() + "' > '" + log.string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  Job j;
  j.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  j.log = testsupport::slurp(log.string());
  return j;
}

class MpiRankFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    base = fs::temp_directory_path() / ("granrt_rank_failure_" + std::to_string(::getpid()));
    fs::remove_all(base);
    fs::create_directories(base);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(base);
  }
  fs::path base;
};

/// The job ended with status 1 (not 124: hung), rank `rank` printed the injected fault at `site`
/// and that it aborts the job, and every file under its final name is complete.
void expect_aborted_by(const Job& j, int rank, const std::string& site, const fs::path& run) {
  EXPECT_EQ(j.status, 1) << "124 = hung until the timeout\n" << j.log;
  EXPECT_TRUE(reliability::contains(j.log, "run failed on rank " + std::to_string(rank) + " of 2: ")) << j.log;
  EXPECT_TRUE(reliability::contains(j.log, "injected fault at " + site + " on rank " + std::to_string(rank))) << j.log;
  EXPECT_TRUE(reliability::contains(j.log, "aborting the job")) << j.log;
  EXPECT_EQ(reliability::check_run_files(run.string()), "");
}

TEST_F(MpiRankFailure, StokesFailureOnOneRankAbortsTheJob) {
  expect_aborted_by(two_ranks_with_fault("stokes.slab_solve:1:5", base / "run"), 1, "stokes.slab_solve", base / "run");
}

TEST_F(MpiRankFailure, OutputFailureOnTheWritingRankAbortsTheJob) {
  expect_aborted_by(two_ranks_with_fault("run.output:0:3", base / "run"), 0, "run.output", base / "run");
}

/// The run ended as in one process (exit 1, no abort, the fault named, the last good state kept,
/// the summary marked failed) and every file under its final name is complete.
void expect_failed_as_in_one_process(const Job& j, const std::string& fault, const fs::path& run) {
  EXPECT_EQ(j.status, 1) << "124 = hung until the timeout\n" << j.log;
  EXPECT_FALSE(reliability::contains(j.log, "aborting the job")) << j.log;
  EXPECT_TRUE(reliability::contains(j.log, "run failed: ")) << j.log;
  EXPECT_TRUE(reliability::contains(j.log, fault)) << j.log;
  EXPECT_TRUE(reliability::contains(j.log, "last good state at t = ")) << j.log;
  const auto s = testsupport::MiniJson::parse(testsupport::slurp((run / "summary.json").string()));
  EXPECT_TRUE(s.has("failed"));
  EXPECT_EQ(reliability::check_run_files(run.string()), "");
}

TEST_F(MpiRankFailure, FailureOnEveryRankEndsTheRunAsInOneProcess) {
  expect_failed_as_in_one_process(two_ranks_with_fault("stokes.slab_solve:*:20", base / "run"),
                                  "injected fault at stokes.slab_solve on rank 0", base / "run");
}

// A failed write of one rank's columns of a collective field snapshot (its 10th block: the second
// snapshot) is agreed on when the file is closed: every rank fails alike, so the run ends as in one
// process, and the snapshot never gets its final name, nor is its temporary file left behind.
TEST_F(MpiRankFailure, CollectiveWriteFailureOnOneRankFailsEveryRankAlike) {
  const Job j = two_ranks_with_fault("h5.write_columns:1:10", base / "run");
  expect_failed_as_in_one_process(j, "injected fault at h5.write_columns on rank 1", base / "run");
  EXPECT_TRUE(reliability::contains(j.log, "last good state at t = 1.000000 s written to")) << j.log;
  std::vector<std::string> temps;
  (void)reliability::check_run_files((base / "run").string(), nullptr, &temps);
  EXPECT_TRUE(temps.empty()) << temps.front();
  EXPECT_TRUE(fs::exists(base / "run" / "fields" / "000000.h5"));
  EXPECT_FALSE(fs::exists(base / "run" / "fields" / "000001.h5"));
}

}  // namespace
