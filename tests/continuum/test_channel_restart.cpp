// The channel march on the run loop (`granrt channel`, docs/channel.md, run_loop.hpp), run as the
// real binary on a small grid (24 x 8, W = 40 d, the profile carrier):
//  (1) a march restarted (`--restart`) from a checkpoint of the middle of the channel equals the
//      uninterrupted march: the station series bitwise (every column but wall_s) and the last c field;
//  (2) SIGINT stops the march between stations with exit 1, "interrupted": true in summary.json and
//      a checkpoint at the last station; restarted from it, the march equals the uninterrupted one;
//  (3) a checkpoint is refused for another case (exit 2, the differing key named), and the periodic
//      continuum's checkpoint of the same case too (exit 2).
// Bitwise: at every checkpoint the continuing march re-creates its integrator and Stokes solver
// state exactly as a restarted process starts (channel_run.cpp), and the CSV keeps 17 digits.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../common/test_support.hpp"
#include "continuum_cli_support.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;
using continuum_cli::read_series;
using continuum_cli::run_subcommand;
using testsupport::MiniJson;

namespace {

const std::string kCase = std::string(GRANRT_SOURCE_DIR) + "/cases/self_induced_H20_R1.5.toml";
// Checkpoints by station only (no wall-time ones: the test must not depend on the clock).
const std::string kSmall = "'" + kCase +
                           "' --set continuum.nx=24 --set continuum.nz=8 --set geometry.W=40 --set initial.noise=0.05"
                           " --set channel.velocity=profile --set run.progress_interval_s=0 --set run.checkpoint_wall_s=0"
                           " --set run.keep_checkpoints=100";

std::string slurp(const fs::path& p) { return testsupport::slurp(p.string()); }

std::vector<fs::path> checkpoints(const fs::path& run) {
  std::vector<fs::path> out;
  if (!fs::exists(run / "checkpoints")) return out;
  for (const auto& e : fs::directory_iterator(run / "checkpoints"))
    if (e.path().extension() == ".h5" && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

double checkpoint_y(const fs::path& ckpt) {
  granrt::H5File f(ckpt.string(), granrt::H5File::Mode::Read);
  return f.read_double_attribute("/", "time");
}

std::vector<double> last_c(const fs::path& run, int snapshots) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fields/%06d.h5", snapshots - 1);
  granrt::H5File f((run / buf).string(), granrt::H5File::Mode::Read);
  return f.read("/c");
}

// Every column but wall_s of every row, bitwise; returns the number of values compared.
size_t expect_same_series(const fs::path& a_run, const fs::path& b_run) {
  const auto a = read_series(a_run), b = read_series(b_run);
  EXPECT_EQ(a.columns(), b.columns());
  EXPECT_EQ(a.rows(), b.rows());
  size_t compared = 0;
  for (const auto& col : a.columns()) {
    if (col == "wall_s") continue;
    const auto x = a.column(col), y = b.column(col);
    for (size_t r = 0; r < std::min(x.size(), y.size()); ++r) {
      EXPECT_EQ(x[r], y[r]) << "column " << col << ", station " << r;
      ++compared;
    }
  }
  return compared;
}

}  // namespace

TEST(ChannelRestart, RestartFromTheMiddleEqualsTheUninterruptedMarch) {
  const fs::path base = continuum_cli::scratch("granrt_test_channel_restart");
  fs::remove_all(base);
  const std::string args = kSmall + " --set channel.length=200 --set channel.stations=6 --set run.checkpoint_stations=2";
  const fs::path full = base / "full", second = base / "second";
  ASSERT_EQ(run_subcommand("channel", args + " --out '" + full.string() + "'"), 0);
  const auto cks = checkpoints(full);
  ASSERT_EQ(cks.size(), 3u);  // stations 2 and 4, and the final one at the outlet
  const fs::path mid = cks[0];
  const MiniJson sf = MiniJson::parse(slurp(full / "summary.json"));
  const double L = sf.at("channel.length_m").num;
  EXPECT_DOUBLE_EQ(checkpoint_y(mid), L * 2 / 6);
  ASSERT_EQ(run_subcommand("channel", args + " --out '" + second.string() + "' --restart '" + mid.string() + "'"), 0);
  const size_t compared = expect_same_series(full, second);
  EXPECT_EQ(compared, 7u * 14u);  // 7 stations (inlet + 6) x 14 columns
  // The restarted run writes the fields of its own stations (3..6): the last is the outlet's.
  EXPECT_EQ(last_c(full, 7), last_c(second, 4));
  const MiniJson ss = MiniJson::parse(slurp(second / "summary.json"));
  for (const char* k : {"si.plateau", "mass.large_flux_rel_error_max", "lateral_rms.max", "integrator.steps",
                        "stokes.solves", "channel.y_end_m", "channel.stations"})
    EXPECT_EQ(sf.at(k).num, ss.at(k).num) << k;
  EXPECT_FALSE(ss.at("interrupted").b);
  fs::remove_all(base);
}

TEST(ChannelRestart, SigintStopsWithACheckpointThatContinuesTheMarch) {
  const fs::path base = continuum_cli::scratch("granrt_test_channel_sigint");
  fs::remove_all(base);
  fs::create_directories(base);
  // Long enough that the signal comes well before the outlet; a restart point at every station.
  const std::string args = kSmall + " --set channel.length=2000 --set channel.stations=40 --set run.checkpoint_stations=1";
  const fs::path run = base / "interrupted", err = base / "stderr.txt", rc = base / "rc.txt";
  // Job control (set -m): a background job of a non-interactive shell would ignore SIGINT (its
  // job report goes to /dev/null).
  const std::string cmd = "bash -c 'set -m; GRANRT_PLOT_SCRIPT=/nonexistent \"" + std::string(GRANRT_BINARY) +
                          "\" channel " + args + " --quiet --force --out \"" + run.string() + "\" > /dev/null 2> \"" +
                          err.string() + "\" & p=$!; i=0; "
                          "while ! ls \"" + run.string() + "\"/checkpoints/*.h5 > /dev/null 2>&1 && [ $i -lt 3000 ]; "
                          "do sleep 0.02; i=$((i+1)); done; kill -INT $p; wait $p; echo $? > \"" + rc.string() + "\"' 2> /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string e = slurp(err);
  EXPECT_EQ(std::stoi(slurp(rc)), 1) << e;
  EXPECT_NE(e.find("granrt: interrupted by signal " + std::to_string(SIGINT) + " at y = "), std::string::npos) << e;
  const MiniJson s = MiniJson::parse(slurp(run / "summary.json"));
  EXPECT_TRUE(s.at("interrupted").b);
  const auto cks = checkpoints(run);
  ASSERT_FALSE(cks.empty());
  const auto series = read_series(run);
  const double y_last = series.column("y").back();
  EXPECT_EQ(checkpoint_y(cks.back()), y_last);  // the final checkpoint is at the last station recorded
  EXPECT_LT(y_last, s.at("channel.length_m").num);
  std::cout << "[channel sigint] stopped at y = " << y_last << " m after " << series.rows() - 1 << " stations\n";

  const fs::path restarted = base / "restarted", full = base / "full";
  ASSERT_EQ(run_subcommand("channel", args + " --out '" + restarted.string() + "' --restart '" + cks.back().string() + "'"), 0);
  ASSERT_EQ(run_subcommand("channel", args + " --out '" + full.string() + "'"), 0);
  EXPECT_EQ(expect_same_series(full, restarted), 41u * 14u);
  fs::remove_all(base);
}

TEST(ChannelRestart, CheckpointOfAnotherCaseIsRefused) {
  const fs::path base = continuum_cli::scratch("granrt_test_channel_restart_other");
  fs::remove_all(base);
  const std::string args = kSmall + " --set channel.length=100 --set channel.stations=2";
  const fs::path first = base / "first", other = base / "other", err = base / "stderr.txt";
  ASSERT_EQ(run_subcommand("channel", args + " --out '" + first.string() + "'"), 0);
  const auto cks = checkpoints(first);
  ASSERT_FALSE(cks.empty());
  struct Other {
    std::string sets, key;
  };
  const Other others[] = {{"--set initial.seed=7", "initial.seed"},
                          {"--set channel.velocity=uniform", "channel.velocity"},
                          {"--set channel.stations=4", "channel.stations"}};
  for (const auto& o : others) {
    EXPECT_EQ(run_subcommand("channel", args + " " + o.sets + " --out '" + other.string() + "' --restart '" +
                                            cks.back().string() + "'",
                             err.string()),
              2)
        << o.sets;
    const std::string e = slurp(err);
    EXPECT_EQ(e.rfind("granrt: error: ", 0), 0u) << e;
    EXPECT_NE(e.find(o.key), std::string::npos) << o.sets << ": " << e;
    EXPECT_FALSE(fs::exists(other / "summary.json")) << o.sets;
  }
  // Nor is the periodic continuum's checkpoint of the same case a channel's.
  const fs::path periodic = base / "periodic";
  ASSERT_EQ(run_subcommand("continuum", args + " --set run.t_end=0.5 --set run.output_interval=0.5 --out '" +
                                            periodic.string() + "'"),
            0);
  const auto pcks = checkpoints(periodic);
  ASSERT_FALSE(pcks.empty());
  EXPECT_EQ(run_subcommand("channel", args + " --out '" + other.string() + "' --restart '" + pcks.back().string() + "'",
                           err.string()),
            2);
  EXPECT_NE(slurp(err).find("is a continuum checkpoint, not a channel one"), std::string::npos) << slurp(err);
  fs::remove_all(base);
}
