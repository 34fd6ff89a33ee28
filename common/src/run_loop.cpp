// The shared time loop (see run_loop.hpp for the sequence).
#include "granrt/run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <utility>

#include "granrt/case.hpp"
#include "granrt/checkpoint.hpp"
#include "granrt/progress.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/signals.hpp"

namespace granrt {

RunLoop::Schedule RunLoop::Schedule::from_case(const Case& c) {
  Schedule s;
  s.t_end = c.real("run.t_end");
  s.output_interval = c.real("run.output_interval");
  s.checkpoint_interval = c.real("run.checkpoint_interval");
  s.checkpoint_wall_s = c.real("run.checkpoint_wall_s");
  s.progress_interval_s = c.real("run.progress_interval_s");
  return s;
}

RunLoop::RunLoop(Settings settings, Schedule schedule, const RunDirectory& dir, const Checkpointer& ckpt)
    : set_(std::move(settings)), sch_(schedule), dir_(dir), ckpt_(ckpt) {
  if (!(sch_.output_interval > 0)) throw std::logic_error("RunLoop: the output interval must be positive");
  if (sch_.snapshot_every < 1 || (sch_.step <= 0 && sch_.snapshot_every != 1))
    throw std::logic_error("RunLoop: snapshots at every m-th output need the step grid (step > 0)");
  if (sch_.outputs < 0 || (sch_.outputs > 0 && sch_.step > 0))
    throw std::logic_error("RunLoop: a fixed number of outputs is for an adaptive integrator (step = 0)");
  next_ckpt_t_ = sch_.checkpoint_interval > 0 ? sch_.checkpoint_interval : std::numeric_limits<double>::infinity();
  last_ckpt_wall_ = set_.wall();
}

double RunLoop::on_step(double t) const {
  return sch_.step > 0 ? static_cast<double>(std::llround(t / sch_.step)) * sch_.step : t;
}

// At t_end, to the rounding of an adaptive integrator's time (a step grid is exact).
bool RunLoop::finished(double t) const { return t >= on_step(sch_.t_end) * (1 - 1e-12); }

// Output k of the step grid, k of a fixed number of outputs, or one interval after the output at t
// (adaptive); never past t_end.
double RunLoop::output_time(long long k, double t) const {
  if (sch_.outputs > 0) return std::min(sch_.t_end, sch_.t_end * static_cast<double>(k) / static_cast<double>(sch_.outputs));
  return std::min(sch_.t_end, sch_.step > 0 ? static_cast<double>(k) * sch_.output_interval : t + sch_.output_interval);
}

bool RunLoop::checkpoint_due(double t) const {
  const bool by_time = t >= next_ckpt_t_ * (1 - 1e-12);
  const bool by_wall = sch_.checkpoint_wall_s > 0 && set_.wall() - last_ckpt_wall_ >= sch_.checkpoint_wall_s;
  return set_.on_all_ranks(by_time || by_wall);
}

void RunLoop::checkpoint(const Driver& d) {
  d.checkpoint();
  const double t = d.now();
  if (sch_.checkpoint_interval > 0)
    while (next_ckpt_t_ <= t * (1 + 1e-12)) next_ckpt_t_ += sch_.checkpoint_interval;
  last_ckpt_wall_ = set_.wall();
}

void RunLoop::report(const Driver& d, Progress& progress) const {
  if (dir_.writes()) progress.update(d.now(), d.work(), d.status());
}

// Advance to t_out chunk by chunk; false if interrupted on the way (before t_out).
bool RunLoop::reach(const Driver& d, double t_out, Progress& progress) {
  while (!d.advance(t_out)) {
    if (set_.on_all_ranks(interrupt_requested())) return false;
    if (checkpoint_due(d.now())) checkpoint(d);
    report(d, progress);
  }
  return true;
}

int RunLoop::run(const Driver& d, bool fresh) {
  install_interrupt_handlers();
  const double t0 = d.now();
  // A restart at t0: the next checkpoint is the first multiple of the interval after t0, and the
  // next output the first on the grid after t0, as in the run that was never stopped.
  if (sch_.checkpoint_interval > 0)
    while (next_ckpt_t_ <= t0 * (1 + 1e-12)) next_ckpt_t_ += sch_.checkpoint_interval;
  const double t_last = on_step(sch_.t_end);
  long long k = 0;
  while (on_step(output_time(k, t0)) <= t0 && on_step(output_time(k, t0)) < t_last) ++k;
  const std::string& u = set_.coordinate_unit;
  Progress progress(set_.label, t0, sch_.t_end, sch_.progress_interval_s, set_.quiet, set_.rate_unit,
                    set_.coordinate + " = %.4g " + u + " / %.4g " + u);

  if (fresh) d.output(true);
  bool interrupted = false;
  try {
    while (!finished(d.now())) {
      const double t_out = output_time(k, d.now());
      if (!reach(d, t_out, progress)) {
        interrupted = true;
        break;
      }
      d.output(k % sch_.snapshot_every == 0 || on_step(t_out) >= t_last);
      ++k;
      report(d, progress);
      if (set_.on_all_ranks(interrupt_requested())) {
        interrupted = true;
        break;
      }
      if (checkpoint_due(d.now()) && !finished(d.now())) checkpoint(d);
    }
  } catch (const RunError& e) {
    if (d.failed) d.failed(e);
    throw;
  }

  const std::string details = d.finish(interrupted);
  if (!set_.quiet)
    std::cout << "[" << set_.label << "] done: " << dir_.path() << "/summary.json  (wall "
              << Progress::format_duration(set_.wall()) << ", " << details << ")\n";
  if (!interrupted) return kExitOk;
  if (dir_.writes())
    std::cerr << "granrt: interrupted by signal " << interrupt_signal() << " at " << set_.coordinate << " = " << d.now() << " "
              << set_.coordinate_unit << "; checkpoint "
              << ckpt_.last_path() << "\n";
  return kExitRunFailed;
}

}  // namespace granrt
