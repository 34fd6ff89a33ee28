#pragma once
// The time loop of the DEM and continuum runs: outputs every run.output_interval up to
// run.t_end, checkpoints every run.checkpoint_interval of simulated time and
// run.checkpoint_wall_s of wall time, SIGINT/SIGTERM, the progress line, and the end of the
// run (final checkpoint, summary, the "[solver] done: ..." line, exit status).
//
// The sequence (RunLoop::run):
//   fresh run: output at the start time
//   until t_end:
//     advance toward the next output, one chunk at a time (the DEM: 500 steps; the continuum's
//     adaptive integrator: the whole interval); between chunks:
//       interrupted -> stop (no output); checkpoint if due; progress line
//     output (a snapshot with every snapshot_every-th output and the last); progress line
//     interrupted -> stop; checkpoint if due (not at t_end: the final one follows)
//   final checkpoint and summary (the driver's finish), done line, interrupt message
//   exit 0, or 1 when interrupted (errors.hpp)
// A failure (RunError) goes to the driver's `failed` (the last good state kept, a summary
// marked failed), then on to the caller (exit 1).
//
// The driver supplies the physics of each step (RunLoop::Driver); the loop owns when they happen.
// A restarted run continues the schedule of the run that was never stopped: the same outputs
// and checkpoints at the same times, so that a run to 2T and a run to T restarted to 2T agree.
#include <functional>
#include <string>

#include "granrt/errors.hpp"

namespace granrt {

class Case;
class Checkpointer;
class Progress;
class RunDirectory;

class RunLoop {
 public:
  /// When outputs and checkpoints happen.
  struct Schedule {
    double t_end = 0;                ///< run.t_end (s)
    double output_interval = 0;      ///< run.output_interval (s)
    double checkpoint_interval = 0;  ///< run.checkpoint_interval (s of simulated time; 0: none)
    double checkpoint_wall_s = 0;    ///< run.checkpoint_wall_s (s of wall time; 0: none)
    double progress_interval_s = 0;  ///< run.progress_interval_s
    /// > 0: the solver moves in whole steps of this length (the DEM's dt): output k falls on
    /// the step nearest k output_interval, on one grid for the whole run. 0: an adaptive
    /// integrator that ends each advance on the time asked for (the continuum): each output
    /// one output_interval after the previous one.
    double step = 0;
    /// A field/particle snapshot with every m-th output on the grid (k % m == 0) and the last.
    long long snapshot_every = 1;
    /// > 0 (adaptive integrator only): exactly this many outputs after the start, output k at
    /// k t_end / outputs (the channel's stations, not a sum of intervals). 0: see step.
    long long outputs = 0;

    static Schedule from_case(const Case& c);
  };

  /// What the driver does at each point of the sequence.
  struct Driver {
    std::function<double()> now;               ///< simulated time of the current state (s)
    std::function<bool(double)> advance;       ///< one chunk toward output time t_out; true once there
    std::function<void(bool)> output;          ///< record the state (true: with the snapshot)
    std::function<void()> checkpoint;          ///< a checkpoint mid-run (a restart point)
    std::function<std::string(bool)> finish;   ///< final checkpoint and summary (arg: interrupted);
                                               ///< returns the done line's details
    std::function<void(const RunError&)> failed;  ///< keep the last good state, say why; may throw
    std::function<double()> work;              ///< cumulative work for the progress rate
    std::function<std::string()> status;       ///< the progress line's tail (e.g. "SI 0.123")
  };

  struct Settings {
    std::string label;                    ///< "dem", "continuum": the progress and done lines
    std::string rate_unit = "steps/s";    ///< unit of the progress rate
    bool quiet = false;                   ///< no progress or done line
    /// The loop's "time" in the progress and interrupt lines: the channel marches in y (m).
    std::string coordinate = "t";
    std::string coordinate_unit = "s";
    std::function<double()> wall;         ///< wall seconds since the run started
    /// A decision every process must take alike (interrupt, checkpoint): under MPI, taken if any
    /// rank takes it. Default: this process's own.
    std::function<bool(bool)> on_all_ranks = [](bool x) { return x; };
  };

  /// The loop reports on the run directory's output process only (dir.writes()); the
  /// interrupt message names ckpt's last checkpoint.
  RunLoop(Settings settings, Schedule schedule, const RunDirectory& dir, const Checkpointer& ckpt);

  /// Run from d.now() (fresh: with an output there first) to t_end. Returns the exit status.
  /// A RunError from the driver goes to d.failed, then on to the caller.
  int run(const Driver& d, bool fresh);

 private:
  double on_step(double t) const;
  bool finished(double t) const;
  double output_time(long long k, double t) const;
  bool checkpoint_due(double t) const;
  bool reach(const Driver& d, double t_out, Progress& progress);
  void checkpoint(const Driver& d);
  void report(const Driver& d, Progress& progress) const;

  Settings set_;
  Schedule sch_;
  const RunDirectory& dir_;
  const Checkpointer& ckpt_;
  double next_ckpt_t_;
  double last_ckpt_wall_;
};

}  // namespace granrt
