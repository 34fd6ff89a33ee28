// Crash safety of the continuum driver (docs/reliability.md, Crash safety):
//   - SIGKILL at seeded random moments, and at moments when a file is being written
//     (a temporary ".NAME.tmp-PID-N" is present in the run directory): afterwards every
//     file under its final name is complete (HDF5 full read, timeseries.csv parses,
//     summary.json absent or complete), the newest checkpoint restarts (`--restart` into a
//     new directory, exit 0) and nothing outside the run directory changed;
//   - SIGINT and SIGTERM: exit 1, summary.json with "interrupted": true, and a checkpoint
//     that restarts.
// The same kills for the DEM driver (`granrt dem` on a ~120-particle case).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "reliability_support.hpp"

namespace fs = std::filesystem;
using reliability::Child;
using reliability::contains;
using reliability::Result;
using reliability::RunSpec;
using testsupport::MiniJson;
using testsupport::slurp;
using testsupport::spit;

namespace {

// Small grid, frequent outputs and a checkpoint at every output; t_end far beyond what
// the test waits for, so that every kill lands in the middle of the run.
const char* kCase =
    "title = \"crash\"\n"
    "[geometry]\nH = 20\nW = 40\ntheta_deg = 23\n"
    "[initial]\nkind = \"two_layer\"\nnoise = 0.01\nseed = 3\n"
    "[run]\nt_end = 400\noutput_interval = 0.5\ncheckpoint_interval = 0.5\ncheckpoint_wall_s = 0\n"
    "keep_checkpoints = 2\nprogress_interval_s = 0\n"
    "[continuum]\nnx = 16\nnz = 8\n";

std::vector<std::string> final_checkpoints(const std::string& run) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run + "/checkpoints", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("ckpt_", 0) == 0 && e.path().extension() == ".h5") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool has_temp(const std::string& run) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(run, ec); it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) return false;
    if (it->path().filename().string().find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

class CrashSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(GRANRT_BINARY)) << GRANRT_BINARY;
    spit(tmp / "case.toml", kCase);
    spit(tmp / "untouched.txt", "outside every run directory\n");
  }

  Child start(const std::string& out) {
    RunSpec s;
    s.cwd = tmp.path();
    s.args = {solver_, case_file_, "--out", out, "--quiet"};
    s.timeout_s = 120;
    return reliability::start_granrt(s);
  }

  /// Wait (draining the pipes) until `pred` holds or the child ends; true if `pred` held.
  bool wait_for(Child& c, const std::function<bool()>& pred, double max_s, double poll_s = 0.002) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_s);
    while (std::chrono::steady_clock::now() < until) {
      if (pred()) return true;
      siginfo_t info{};
      if (::waitid(P_PID, static_cast<id_t>(c.pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == c.pid)
        return false;  // ended (not reaped: wait_granrt does that)
      reliability::drain(c, poll_s);
    }
    return pred();
  }

  /// The run directory after a kill or an interrupt: complete files, nothing outside changed.
  void check_after(const std::string& run, const std::map<std::string, reliability::Entry>& outside_before,
                   size_t* files_checked) {
    std::vector<std::string> temps;
    const std::string problems = reliability::check_run_files(tmp / run, files_checked, &temps);
    EXPECT_EQ(problems, "") << "incomplete files under final names in " << run << ":\n" << problems;
    const auto after = reliability::snapshot_tree(tmp.path(), outside_skip());
    EXPECT_EQ(reliability::tree_diff(outside_before, after), "") << "files outside the run directory changed";
    EXPECT_EQ(reliability::tree_diff(source_before_, reliability::snapshot_tree(source_dir())), "")
        << "the calibration directory of the source tree changed";
  }

  /// Restart from the newest checkpoint into `into`, running two more outputs. Returns the restart time.
  double restart_newest(const std::string& run, const std::string& into) {
    const auto cks = final_checkpoints(tmp / run);
    if (cks.empty()) return -1;
    double t_ck = 0;
    {
      granrt::H5File f(cks.back(), granrt::H5File::Mode::Read);
      t_ck = f.read_double_attribute("/", "time");
    }
    char t_end[64];
    std::snprintf(t_end, sizeof t_end, "run.t_end=%.17g", t_ck + restart_span_s_);
    RunSpec s;
    s.cwd = tmp.path();
    s.args = {solver_, case_file_, "--restart", cks.back(), "--out", into, "--quiet", "--set", t_end};
    s.timeout_s = 120;
    const Result r = reliability::run_granrt(s);
    EXPECT_EQ(r.status, 0) << "restart from " << cks.back() << " failed:\n" << r.err;
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(reliability::check_run_files(tmp / into), "");
    EXPECT_TRUE(fs::exists(tmp / (into + "/summary.json")));
    if (fs::exists(tmp / (into + "/timeseries.csv"))) {
      const auto ts = granrt::TimeSeries::from_csv(slurp(tmp / (into + "/timeseries.csv")));
      EXPECT_GT(ts.column("t").back(), t_ck) << "the restarted run did not advance past the checkpoint";
    }
    return t_ck;
  }

  std::vector<std::string> outside_skip() const { return skip_; }
  static std::string source_dir() { return std::string(GRANRT_SOURCE_DIR) + "/calibration"; }

  testsupport::TempDir tmp;
  std::vector<std::string> skip_;
  std::string solver_ = "continuum", case_file_ = "case.toml";
  double restart_span_s_ = 1.0;  // simulated time a restart runs past its checkpoint
  std::map<std::string, reliability::Entry> source_before_ = reliability::snapshot_tree(source_dir());
};

}  // namespace

// The integrity checker itself: it must notice a truncated file under a final name
// (otherwise the kill tests below would pass vacuously).
TEST_F(CrashSafety, CheckerDetectsTruncatedFiles) {
  const std::string d = tmp / "run";
  testsupport::write_synthetic_run(d);
  size_t n = 0;
  ASSERT_EQ(reliability::check_run_files(d, &n), "");
  EXPECT_GE(n, 6u);  // case.resolved.toml, data.h5, 3 snapshots, timeseries.csv, summary.json, data.xdmf
  for (const char* f : {"data.h5", "fields/000001.h5", "timeseries.csv", "summary.json", "data.xdmf"}) {
    const std::string p = d + "/" + f;
    const std::string keep = slurp(p);
    spit(p, keep.substr(0, keep.size() * 2 / 3));
    EXPECT_TRUE(contains(reliability::check_run_files(d), f)) << "truncated " << f << " not detected";
    spit(p, keep);
  }
  std::vector<std::string> temps;
  spit(d + "/.data.h5.tmp-1-0", "partial");
  EXPECT_EQ(reliability::check_run_files(d, nullptr, &temps), "");
  EXPECT_EQ(temps, std::vector<std::string>{".data.h5.tmp-1-0"});
}

TEST_F(CrashSafety, SigkillAtRandomMomentsAndDuringOutput) {
  std::mt19937 rng(20240607);  // seeded: the same kill schedule every time
  std::uniform_real_distribution<double> when(0.2, 2.5);
  struct Kill {
    bool during_output;
    double after_first_checkpoint_s;
  };
  std::vector<Kill> schedule;
  for (int k = 0; k < 8; ++k) schedule.push_back({k % 2 == 1, when(rng)});  // alternate: random moment, mid-write
  int kills = 0, mid_write = 0, restarts = 0;
  size_t files_checked = 0;
  for (size_t k = 0; k < schedule.size(); ++k) {
    const std::string run = "kill" + std::to_string(k), again = "restart" + std::to_string(k);
    skip_ = {run, again};
    const auto outside_before = reliability::snapshot_tree(tmp.path(), skip_);
    Child c = start(run);
    // Start the clock at the first output: PETSc start-up is not what the kills probe.
    const bool running = wait_for(c, [&] { return fs::exists(tmp / (run + "/timeseries.csv")); }, 90, 0.01);
    ASSERT_TRUE(running) << "the run ended before its first output:\n" << reliability::wait_granrt(c).err;
    // Every kill comes after the first checkpoint, so that each one has a checkpoint to restart from.
    wait_for(c, [&] { return !final_checkpoints(tmp / run).empty(); }, 60, 0.005);
    if (schedule[k].during_output) {
      // Kill while a file is being written (a temporary is present).
      wait_for(c, [&] { return has_temp(tmp / run); }, 20, 0.0005);
    } else {
      wait_for(c, [] { return false; }, schedule[k].after_first_checkpoint_s, 0.01);
    }
    ASSERT_EQ(::kill(c.pid, SIGKILL), 0);
    const Result r = reliability::wait_granrt(c);
    ASSERT_EQ(r.signal, SIGKILL) << "the run was not killed (exit " << r.status << "):\n" << r.err;
    ++kills;
    std::vector<std::string> temps;
    (void)reliability::check_run_files(tmp / run, nullptr, &temps);
    if (!temps.empty()) ++mid_write;
    SCOPED_TRACE("kill " + std::to_string(k) + (temps.empty() ? "" : " (mid-write: " + temps.front() + ")"));
    check_after(run, outside_before, &files_checked);
    if (fs::exists(tmp / (run + "/summary.json"))) {
      // Only a finished run writes summary.json; a killed one never has a partial one (parsed above).
      EXPECT_TRUE(MiniJson::parse(slurp(tmp / (run + "/summary.json"))).has("solver"));
    }
    if (restart_newest(run, again) >= 0) ++restarts;
    EXPECT_EQ(reliability::tree_diff(outside_before, reliability::snapshot_tree(tmp.path(), skip_)), "");
  }
  EXPECT_EQ(slurp(tmp / "untouched.txt"), "outside every run directory\n");
  // How many kills caught a write in progress is reported, not asserted (it depends on timing).
  EXPECT_EQ(restarts, kills) << "a kill left no checkpoint to restart from";
  std::cout << "[crash-safety] " << kills << " SIGKILLs survived (" << mid_write << " during a write), " << restarts
            << " restarts from the newest checkpoint, " << files_checked << " files verified\n";
}

class Interrupt : public CrashSafety, public ::testing::WithParamInterface<int> {};

TEST_P(Interrupt, ExitsOneWithInterruptedSummaryAndRestartableCheckpoint) {
  const int sig = GetParam();
  const std::string run = "int", again = "int-restart";
  skip_ = {run, again};
  const auto outside_before = reliability::snapshot_tree(tmp.path(), skip_);
  Child c = start(run);
  // After the first checkpoint the handlers are certainly installed (they precede the first output).
  ASSERT_TRUE(wait_for(c, [&] { return !final_checkpoints(tmp / run).empty(); }, 90, 0.01))
      << reliability::wait_granrt(c).err;
  ASSERT_EQ(::kill(c.pid, sig), 0);
  const Result r = reliability::wait_granrt(c);
  EXPECT_FALSE(r.timed_out) << "the run did not stop after signal " << sig;
  EXPECT_EQ(r.signal, 0) << "the signal killed the run instead of stopping it cleanly";
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "interrupted")) << r.err;
  for (const auto& m : reliability::crash_markers()) EXPECT_FALSE(contains(r.err, m)) << r.err;
  ASSERT_TRUE(fs::exists(tmp / (run + "/summary.json")));
  const MiniJson s = MiniJson::parse(slurp(tmp / (run + "/summary.json")));
  ASSERT_TRUE(s.has("interrupted")) << slurp(tmp / (run + "/summary.json"));
  EXPECT_TRUE(s.at("interrupted").b);
  size_t files = 0;
  check_after(run, outside_before, &files);
  std::vector<std::string> temps;
  (void)reliability::check_run_files(tmp / run, nullptr, &temps);
  EXPECT_TRUE(temps.empty()) << "a clean stop leaves no temporary: " << (temps.empty() ? "" : temps.front());
  // The checkpoint written at the interrupt is at the time the series ends.
  const auto cks = final_checkpoints(tmp / run);
  ASSERT_FALSE(cks.empty());
  {
    granrt::H5File f(cks.back(), granrt::H5File::Mode::Read);
    const auto ts = granrt::TimeSeries::from_csv(slurp(tmp / (run + "/timeseries.csv")));
    EXPECT_EQ(f.read_double_attribute("/", "time"), ts.column("t").back());
  }
  EXPECT_GE(restart_newest(run, again), 0);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& i) { return i.param == SIGINT ? "SIGINT" : "SIGTERM"; });

// The DEM driver under the same kills: a ~120-particle case with soft test contacts
// (t_c = 3e-4 s, as tests/dem), outputs and checkpoints every 0.01 s of flow.
TEST_F(CrashSafety, DemSigkillLeavesCompleteFilesAndARestartableCheckpoint) {
  spit(tmp / "dem.toml",
       "title = \"dem_crash\"\n[geometry]\nH = 3\nW = 8\nL = 8\ntheta_deg = 25.0\n"
       "[initial]\nkind = \"homogeneous\"\nseed = 42\n"
       "[run]\nt_end = 100\noutput_interval = 0.01\ncheckpoint_interval = 0.01\ncheckpoint_wall_s = 0\n"
       "keep_checkpoints = 2\nprogress_interval_s = 1000\n"
       "[dem]\ncontact_time = 3e-4\nplacement_fraction = 0.45\nsettle_ke_threshold = 1e-6\nthreads = 1\n"
       "sort_interval = 500\n");
  solver_ = "dem";
  case_file_ = "dem.toml";
  restart_span_s_ = 0.02;
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> when(0.05, 1.0);
  int kills = 0, restarts = 0;
  size_t files_checked = 0;
  for (int k = 0; k < 3; ++k) {
    const std::string run = "demkill" + std::to_string(k), again = "demrestart" + std::to_string(k);
    skip_ = {run, again};
    const auto outside_before = reliability::snapshot_tree(tmp.path(), skip_);
    Child c = start(run);
    const bool running = wait_for(c, [&] { return !final_checkpoints(tmp / run).empty(); }, 90, 0.005);
    ASSERT_TRUE(running) << "the DEM run ended before its first checkpoint:\n" << reliability::wait_granrt(c).err;
    if (k == 1) wait_for(c, [&] { return has_temp(tmp / run); }, 20, 0.0005);  // mid-write
    else wait_for(c, [] { return false; }, when(rng), 0.01);
    ASSERT_EQ(::kill(c.pid, SIGKILL), 0);
    const Result r = reliability::wait_granrt(c);
    ASSERT_EQ(r.signal, SIGKILL) << "the DEM run was not killed (exit " << r.status << "):\n" << r.err;
    ++kills;
    check_after(run, outside_before, &files_checked);
    if (restart_newest(run, again) >= 0) ++restarts;
  }
  EXPECT_EQ(restarts, kills) << "a DEM kill left no checkpoint to restart from";
  std::cout << "[crash-safety] DEM: " << kills << " SIGKILLs survived, " << restarts << " restarts, " << files_checked
            << " files verified\n";
}
