// Bit-exact restart of the continuum driver: a run to 2T (checkpoint at T) and a run to T followed by
// `--restart CHECKPOINT` to 2T give the same last timeseries row (every column but wall_s) to 1e-12
// relative. At a checkpoint the continuous run re-creates the integrator from the checkpointed state
// and dt, and resets the Stokes solver's warm start and kept preconditioner/factorisation, exactly what
// a restarted process starts from; nothing else carries state across. Both Stokes paths are covered:
// direct (LU kept across solves, FGMRES with the old LU) and iterative (AMG kept, warm start).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "granrt/timeseries.hpp"

#include "continuum_cli_support.hpp"

namespace fs = std::filesystem;
using continuum_cli::run_granrt;
using continuum_cli::read_series;

namespace {



void check_restart(const std::string& solver, const std::string& grid) {
  const fs::path base = continuum_cli::scratch("granrt_test_continuum_restart_" + solver);
  fs::remove_all(base);
  const std::string case_file = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
  const double T = 6.0;
  const std::string common = "'" + case_file + "' " + grid + " --set continuum.stokes_solver=" + solver +
                             " --set run.output_interval=1 --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0";
  const std::string full = (base / "full").string(), first = (base / "first").string(),
                    second = (base / "second").string();
  ASSERT_EQ(run_granrt(common + " --out '" + full + "' --set run.t_end=" + std::to_string(2 * T) +
                       " --set run.checkpoint_interval=" + std::to_string(T)),
            0);
  ASSERT_EQ(run_granrt(common + " --out '" + first + "' --set run.t_end=" + std::to_string(T)), 0);
  fs::path ckpt;
  for (const auto& e : fs::directory_iterator(fs::path(first) / "checkpoints"))
    if (e.path().extension() == ".h5") ckpt = e.path();
  ASSERT_FALSE(ckpt.empty());
  ASSERT_EQ(run_granrt(common + " --out '" + second + "' --set run.t_end=" + std::to_string(2 * T) +
                       " --set run.checkpoint_interval=" + std::to_string(T) + " --restart '" + ckpt.string() + "'"),
            0);
  const auto a = read_series(full), b = read_series(second);
  ASSERT_EQ(a.rows(), b.rows());
  const auto& ra = a.row(a.rows() - 1);
  const auto& rb = b.row(b.rows() - 1);
  int compared = 0;
  for (size_t j = 0; j < a.columns().size(); ++j) {
    const std::string& name = a.columns()[j];
    if (name == "wall_s") continue;
    const double scale = std::max({std::fabs(ra[j]), std::fabs(rb[j]), 1e-300});
    EXPECT_LE(std::fabs(ra[j] - rb[j]), 1e-12 * scale) << solver << ": column " << name << ": " << ra[j] << " vs " << rb[j];
    ++compared;
  }
  EXPECT_EQ(compared, 21);  // every column of kColumns but wall_s
  EXPECT_NEAR(ra[0], 2 * T, 1e-12);
  EXPECT_GT(ra[a.columns().size() - 3], ra[a.columns().size() - 4]);  // Stokes solves > steps: every_rhs coupling ran
  fs::remove_all(base);
}

TEST(ContinuumRestart, RestartedRunEqualsContinuousRunDirectStokes) {
  check_restart("direct", "--set continuum.nx=32 --set continuum.nz=16");
}

TEST(ContinuumRestart, RestartedRunEqualsContinuousRunIterativeStokes) {
  check_restart("iterative", "--set continuum.nx=32 --set continuum.nz=16");
}

}  // namespace
