// The shared time loop (run_loop.hpp) on a stand-in solver: a state that is only its step
// count (or its time, for the adaptive one), advanced in chunks, on a wall clock the test
// moves by hand (never a timed test):
//   - outputs on the step grid, snapshots every m-th output and at t_end, checkpoints at the
//     first chunk boundary after each multiple of the checkpoint interval;
//   - an adaptive solver's outputs one interval after the previous one, the last at t_end; a
//     fixed number of outputs at k t_end / n (the channel's stations), in the march's coordinate;
//   - wall-time checkpoints, the clock restarting at each checkpoint;
//   - SIGINT stops at the next chunk boundary without an output there, the final checkpoint is
//     of that state, exit 1 and "granrt: interrupted by signal 2 at t = ..."; an interrupt on
//     another rank (the collective hook) stops this one too;
//   - a restart from any checkpoint continues the outputs and checkpoints of the run that was
//     never stopped;
//   - a failure goes to the driver's handler and on to the caller, without a summary.
#include <gtest/gtest.h>

#include <csignal>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/checkpoint.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_loop.hpp"
#include "granrt/signals.hpp"
#include "test_support.hpp"

using granrt::RunError;
using granrt::RunLoop;
using testsupport::TempDir;

namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A solver in whole steps of dt, `chunk` steps per advance; each chunk costs `wall_per_chunk`
// seconds of the fake wall clock. Records what the loop asked of it, in steps.
struct StepSolver {
  double dt = 0.01;
  long long chunk = 3;
  long long step = 0;
  double wall = 0, wall_per_chunk = 0;
  long long interrupt_at = -1;      // raise SIGINT when this step is reached
  long long fail_at = -1;           // throw RunError when this step is reached
  std::vector<long long> outputs, snapshots, checkpoints;
  std::vector<long long> finals;    // steps of the final checkpoint (finish)
  bool interrupted = false, failed = false;

  RunLoop::Driver driver() {
    RunLoop::Driver d;
    d.now = [this] { return static_cast<double>(step) * dt; };
    d.advance = [this](double t_out) {
      const long long target = std::llround(t_out / dt);
      if (step < target) {
        step = std::min(target, step + chunk);
        wall += wall_per_chunk;
        if (step == fail_at) throw RunError("the stand-in solver failed");
        if (step == interrupt_at) std::raise(SIGINT);
      }
      return step >= target;
    };
    d.output = [this](bool snapshot) {
      outputs.push_back(step);
      if (snapshot) snapshots.push_back(step);
    };
    d.checkpoint = [this] { checkpoints.push_back(step); };
    d.failed = [this](const RunError&) { failed = true; };
    d.finish = [this](bool was_interrupted) {
      finals.push_back(step);
      interrupted = was_interrupted;
      return std::to_string(step) + " steps";
    };
    d.work = [this] { return static_cast<double>(step); };
    d.status = [] { return std::string("ok"); };
    return d;
  }
};

struct Fixture {
  TempDir tmp;
  granrt::Case c = granrt::parse_case_text("title = \"run-loop\"\n", "run_loop");
  granrt::RunDirectory dir{tmp / "run", false};
  granrt::Checkpointer ckpt{dir, c, "dem"};
};

RunLoop::Schedule grid_schedule() {
  RunLoop::Schedule s;
  s.t_end = 1.0;
  s.output_interval = 0.1;
  s.checkpoint_interval = 0.25;
  s.step = 0.01;
  s.snapshot_every = 3;
  return s;
}

int run(Fixture& f, StepSolver& solver, const RunLoop::Schedule& s, bool fresh,
        std::function<bool(bool)> on_all_ranks = [](bool x) { return x; }) {
  RunLoop::Settings set;
  set.label = "stand-in";
  set.quiet = true;
  set.wall = [&solver] { return solver.wall; };
  set.on_all_ranks = std::move(on_all_ranks);
  RunLoop loop(set, s, f.dir, f.ckpt);
  return loop.run(solver.driver(), fresh);
}

using Steps = std::vector<long long>;

}  // namespace

TEST(RunLoop, OutputsOnTheStepGridAndCheckpointsAfterEachInterval) {
  Fixture f;
  StepSolver solver;
  EXPECT_EQ(run(f, solver, grid_schedule(), true), granrt::kExitOk);
  EXPECT_EQ(solver.outputs, (Steps{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100}));
  // Every third output on the grid (k = 0, 3, 6, 9) and the last.
  EXPECT_EQ(solver.snapshots, (Steps{0, 30, 60, 90, 100}));
  // Chunks of 3 steps from each output: t = 0.25 is first passed at step 26 (mid-interval),
  // 0.5 at the output at step 50, 0.75 at step 76; none at t_end, where the final one is.
  EXPECT_EQ(solver.checkpoints, (Steps{26, 50, 76}));
  EXPECT_EQ(solver.finals, (Steps{100}));
  EXPECT_FALSE(solver.interrupted);
}

TEST(RunLoop, OutputsFallOnTheNearestStep) {
  // output_interval / dt = 3.3: output k at step round(3.3 k), the last at round(t_end / dt) = 11.
  Fixture f;
  StepSolver solver;
  RunLoop::Schedule s = grid_schedule();
  s.t_end = 0.11;
  s.output_interval = 0.033;
  s.snapshot_every = 1;
  s.checkpoint_interval = 0;
  EXPECT_EQ(run(f, solver, s, true), granrt::kExitOk);
  EXPECT_EQ(solver.outputs, (Steps{0, 3, 7, 10, 11}));
}

TEST(RunLoop, AdaptiveOutputsOneIntervalAfterThePrevious) {
  Fixture f;
  double t = 0;
  std::vector<double> outputs;
  RunLoop::Driver d;
  d.now = [&] { return t; };
  d.advance = [&](double t_next) {
    t = t_next;  // an adaptive integrator lands on the time asked for
    return true;
  };
  d.output = [&](bool snapshot) {
    EXPECT_TRUE(snapshot);
    outputs.push_back(t);
  };
  d.checkpoint = [] {};
  d.finish = [](bool) { return std::string(); };
  d.work = [] { return 0.0; };
  d.status = [] { return std::string(); };
  RunLoop::Schedule s;
  s.t_end = 0.35;
  s.output_interval = 0.1;
  RunLoop::Settings set;
  set.label = "adaptive";
  set.quiet = true;
  set.wall = [] { return 0.0; };
  RunLoop loop(set, s, f.dir, f.ckpt);
  EXPECT_EQ(loop.run(d, true), granrt::kExitOk);
  // The sum of intervals (not k * interval: 0.1 + 0.1 + 0.1 != 0.3 in doubles), then t_end.
  ASSERT_EQ(outputs.size(), 5u);
  EXPECT_EQ(outputs[0], 0.0);
  EXPECT_EQ(outputs[1], 0.1);
  EXPECT_EQ(outputs[2], 0.1 + 0.1);
  EXPECT_EQ(outputs[3], 0.1 + 0.1 + 0.1);
  EXPECT_EQ(outputs[4], 0.35);
}

// The channel's stations: a fixed number of outputs at k t_end / outputs (not a sum of
// intervals), a restart from a station continuing them, and the march's coordinate y (m) in the
// interrupt line.
TEST(RunLoop, FixedNumberOfOutputsAtKTEndOverNAndTheirCoordinate) {
  auto march = [](double y0, bool fresh, double interrupt_at, std::vector<double>& outputs, std::string& err) {
    Fixture f;
    double y = y0;
    RunLoop::Driver d;
    d.now = [&] { return y; };
    d.advance = [&](double y_next) {
      y = y_next;
      if (y == interrupt_at) std::raise(SIGINT);
      return true;
    };
    d.output = [&](bool) { outputs.push_back(y); };
    d.checkpoint = [] {};
    d.finish = [](bool) { return std::string(); };
    d.work = [] { return 0.0; };
    d.status = [] { return std::string(); };
    RunLoop::Schedule s;
    s.t_end = 1.0;
    s.outputs = 10;
    s.output_interval = s.t_end / 10;
    RunLoop::Settings set;
    set.label = "march";
    set.quiet = true;
    set.coordinate = "y";
    set.coordinate_unit = "m";
    set.wall = [] { return 0.0; };
    RunLoop loop(set, s, f.dir, f.ckpt);
    testing::internal::CaptureStderr();
    const int status = loop.run(d, fresh);
    err = testing::internal::GetCapturedStderr();
    granrt::reset_interrupt();
    return status;
  };
  auto stations = [](int from, int to) {
    std::vector<double> y;
    for (int k = from; k <= to; ++k) y.push_back(1.0 * k / 10);
    return y;
  };
  std::vector<double> outputs, restarted, stopped;
  std::string err;
  EXPECT_EQ(march(0.0, true, -1, outputs, err), granrt::kExitOk);
  EXPECT_EQ(outputs, stations(0, 10));
  EXPECT_NE(0.1 + 0.1 + 0.1, 1.0 * 3 / 10);  // the sum of intervals would miss the station
  EXPECT_EQ(march(1.0 * 7 / 10, false, -1, restarted, err), granrt::kExitOk);
  EXPECT_EQ(restarted, stations(8, 10));
  EXPECT_EQ(march(0.0, true, 1.0 * 3 / 10, stopped, err), granrt::kExitRunFailed);
  EXPECT_EQ(stopped, stations(0, 3));
  EXPECT_TRUE(has(err, "granrt: interrupted by signal " + std::to_string(SIGINT) + " at y = 0.3 m; checkpoint ")) << err;
  // A fixed number of outputs is not for a step grid.
  Fixture f;
  RunLoop::Settings set;
  set.wall = [] { return 0.0; };
  RunLoop::Schedule grid = grid_schedule();
  grid.snapshot_every = 1;
  grid.outputs = 10;
  EXPECT_THROW(RunLoop(set, grid, f.dir, f.ckpt), std::logic_error);
}

TEST(RunLoop, WallTimeCheckpointsRestartTheirClockAtEachCheckpoint) {
  Fixture f;
  StepSolver solver;
  solver.wall_per_chunk = 3.0;  // 3 s of wall time per chunk of 3 steps
  RunLoop::Schedule s = grid_schedule();
  s.checkpoint_interval = 0;
  s.checkpoint_wall_s = 7;
  s.t_end = 0.3;
  EXPECT_EQ(run(f, solver, s, true), granrt::kExitOk);
  // Chunks end at steps 3, 6, 9, 10 | 13, 16, 19, 20 | 23, 26, 29, 30, 3 s each: 9 s >= 7 s at
  // every third chunk after the previous checkpoint (the first counted from the loop's start),
  // mid-interval or not; none at t_end.
  EXPECT_EQ(solver.checkpoints, (Steps{9, 16, 23}));
  EXPECT_EQ(solver.outputs, (Steps{0, 10, 20, 30}));
}

TEST(RunLoop, SigintStopsAtTheNextChunkWithoutAnOutputThere) {
  Fixture f;
  StepSolver solver;
  solver.interrupt_at = 46;  // mid-interval: the chunk 43 -> 46 ends, then the loop stops
  RunLoop::Settings set;
  set.label = "stand-in";
  set.quiet = false;
  set.wall = [&] { return solver.wall; };
  RunLoop loop(set, grid_schedule(), f.dir, f.ckpt);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int status = loop.run(solver.driver(), true);
  const std::string out = testing::internal::GetCapturedStdout(), err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(granrt::interrupt_requested());
  granrt::reset_interrupt();
  EXPECT_EQ(status, granrt::kExitRunFailed);
  EXPECT_EQ(solver.outputs, (Steps{0, 10, 20, 30, 40}));
  EXPECT_EQ(solver.checkpoints, (Steps{26}));
  EXPECT_EQ(solver.finals, (Steps{46}));
  EXPECT_TRUE(solver.interrupted);
  EXPECT_TRUE(has(err, "granrt: interrupted by signal " + std::to_string(SIGINT) + " at t = 0.46 s; checkpoint ")) << err;
  EXPECT_TRUE(has(out, "[stand-in] done: " + f.dir.path() + "/summary.json  (wall ")) << out;
  EXPECT_TRUE(has(out, ", 46 steps)")) << out;
}

TEST(RunLoop, SigintInTheChunkReachingAnOutputKeepsThatOutput) {
  Fixture f;
  StepSolver solver;
  solver.interrupt_at = 50;  // the chunk 48 -> 50 ends on output 5
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(f, solver, grid_schedule(), true), granrt::kExitRunFailed);
  (void)testing::internal::GetCapturedStderr();
  granrt::reset_interrupt();
  EXPECT_EQ(solver.outputs, (Steps{0, 10, 20, 30, 40, 50}));
  EXPECT_EQ(solver.checkpoints, (Steps{26}));  // the stop comes before the checkpoint due at 50
  EXPECT_EQ(solver.finals, (Steps{50}));
}

TEST(RunLoop, AnInterruptOnAnotherRankStopsThisOne) {
  Fixture f;
  StepSolver solver;
  // The collective hook: another rank was interrupted once this one reaches step 20.
  auto any_rank = [&](bool mine) { return mine || solver.step >= 20; };
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(f, solver, grid_schedule(), true, any_rank), granrt::kExitRunFailed);
  (void)testing::internal::GetCapturedStderr();
  EXPECT_FALSE(granrt::interrupt_requested());
  EXPECT_EQ(solver.outputs, (Steps{0, 10, 20}));
  EXPECT_TRUE(solver.interrupted);
}

TEST(RunLoop, RestartFromAnyCheckpointContinuesTheSchedule) {
  // The whole run, then the run restarted from each of its checkpoints (mid-interval at 26 and
  // 76, at an output at 50): together they write the same outputs and checkpoints.
  Fixture whole_dir;
  StepSolver whole;
  ASSERT_EQ(run(whole_dir, whole, grid_schedule(), true), granrt::kExitOk);
  for (long long from : whole.checkpoints) {
    Fixture f;
    StepSolver restarted;
    restarted.step = from;
    ASSERT_EQ(run(f, restarted, grid_schedule(), false), granrt::kExitOk);
    Steps before_outputs, before_snapshots, before_checkpoints;
    for (long long k : whole.outputs)
      if (k <= from) before_outputs.push_back(k);
    for (long long k : whole.snapshots)
      if (k <= from) before_snapshots.push_back(k);
    for (long long k : whole.checkpoints)
      if (k <= from) before_checkpoints.push_back(k);
    before_outputs.insert(before_outputs.end(), restarted.outputs.begin(), restarted.outputs.end());
    before_snapshots.insert(before_snapshots.end(), restarted.snapshots.begin(), restarted.snapshots.end());
    before_checkpoints.insert(before_checkpoints.end(), restarted.checkpoints.begin(), restarted.checkpoints.end());
    EXPECT_EQ(before_outputs, whole.outputs) << "restart at step " << from;
    EXPECT_EQ(before_snapshots, whole.snapshots) << "restart at step " << from;
    EXPECT_EQ(before_checkpoints, whole.checkpoints) << "restart at step " << from;
    EXPECT_EQ(restarted.finals, whole.finals);
  }
}

TEST(RunLoop, RestartAtTheEndOnlyFinishes) {
  Fixture f;
  StepSolver solver;
  solver.step = 100;
  EXPECT_EQ(run(f, solver, grid_schedule(), false), granrt::kExitOk);
  EXPECT_TRUE(solver.outputs.empty());
  EXPECT_TRUE(solver.checkpoints.empty());
  EXPECT_EQ(solver.finals, (Steps{100}));
}

TEST(RunLoop, AFailureGoesToTheDriverThenToTheCaller) {
  Fixture f;
  StepSolver solver;
  solver.fail_at = 33;
  EXPECT_THROW(run(f, solver, grid_schedule(), true), RunError);
  EXPECT_TRUE(solver.failed);
  EXPECT_TRUE(solver.finals.empty());  // no summary of a finished run
  EXPECT_EQ(solver.outputs, (Steps{0, 10, 20, 30}));
}

TEST(RunLoop, ScheduleFromTheCaseRunKeys) {
  const granrt::Case c = granrt::parse_case_text(
      "title = \"x\"\n[run]\nt_end = 7\noutput_interval = 0.25\ncheckpoint_interval = 2\ncheckpoint_wall_s = 30\n"
      "progress_interval_s = 4\n",
      "x");
  const RunLoop::Schedule s = RunLoop::Schedule::from_case(c);
  EXPECT_EQ(s.t_end, 7.0);
  EXPECT_EQ(s.output_interval, 0.25);
  EXPECT_EQ(s.checkpoint_interval, 2.0);
  EXPECT_EQ(s.checkpoint_wall_s, 30.0);
  EXPECT_EQ(s.progress_interval_s, 4.0);
  EXPECT_EQ(s.step, 0.0);
  EXPECT_EQ(s.snapshot_every, 1);
}
