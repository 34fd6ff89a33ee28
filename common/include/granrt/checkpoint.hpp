#pragma once
// Checkpoints: HDF5 files checkpoints/ckpt_<step>.h5 written atomically, with
// the resolved case, its hash, the solver, step and time as attributes; the
// solver adds its state datasets; the newest `run.keep_checkpoints` are kept. When they
// are written (by simulated and by wall time) is the run loop's (run_loop.hpp).
//
// Restart (`--restart FILE`): the checkpoint's case and the current case may
// differ only in run.t_end and the output/checkpoint/progress settings; any
// other difference is refused, listing the differing keys.
#include <functional>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/h5_file.hpp"

namespace granrt {

class RunDirectory;

class Checkpointer {
 public:
  Checkpointer(RunDirectory& dir, const Case& c, std::string solver);
  /// Write a checkpoint at (t, step); `fill` adds the solver state. Returns its path. With a
  /// communicator of more than one rank every rank calls it and the file is written collectively
  /// (h5_file.hpp: `fill` runs on every rank), else the writing rank alone writes it.
  std::string write(double t, long long step, const std::function<void(H5File&)>& fill, MPI_Comm comm = MPI_COMM_NULL);
  const std::string& last_path() const { return last_; }

 private:
  RunDirectory& dir_;
  const Case& case_;
  std::string solver_;
  std::string last_;
  std::vector<std::string> written_;
};

/// Key prefixes a solver never reads (the DEM ignores continuum.*, stability.*, map.*). A restart
/// may change them, and the calibration suite's physics hash ignores them: one rule for both.
const std::vector<std::string>& keys_unread_by(const std::string& solver);

/// Keys a restart of `solver` may change: run.* settings, names, threads, snapshot cadence, and
/// the keys that solver does not read.
bool restart_may_change(const std::string& key, const std::string& solver);

/// Open a checkpoint for restart and check it against the current case and solver.
/// Throws InputError (missing/damaged file, other solver, differing keys).
H5File open_checkpoint(const std::string& path, const Case& current, const std::string& solver);

/// The resolved case stored in a checkpoint.
Case checkpoint_case(const std::string& path);

}  // namespace granrt
