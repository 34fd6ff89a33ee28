#pragma once
// A failure on some ranks of a distributed run must not hang the others.
//
// A rank that throws while the others carry on never makes the collective calls they are about to
// make (or makes different ones), so they would wait for it forever and the job would hang. So a
// rank that failed first asks, on a communicator of its own (duplicated at the start and used for
// nothing else, so it cannot be confused with the run's collectives), whether every rank failed:
// it enters a non-blocking barrier there and waits up to a grace period.
//   - Every rank entered it: the failure is one the ranks detect alike (a Stokes solve that did
//     not converge, a step below min_dt: the solvers reduce those decisions over the ranks). The
//     ranks fail together and unwind normally: the output rank writes the last good checkpoint and
//     a summary marked failed, every rank exits with status 1.
//   - Not every rank did within the grace period: the others are blocked in a collective call.
//     The rank prints its error (saying which rank failed and that the job is aborted) and aborts
//     the job (MPI_Abort, exit status 1). Every file of the run directory is written under a
//     temporary name and renamed, so an aborted job leaves its last complete checkpoint and no
//     half-written file under a final name.
// One process (one rank): nothing to agree on; every_rank_failed() is true at once.
#include <mpi.h>

#include <string>

namespace granrt {

class CollectiveFailure {
 public:
  /// Longest wait for the other ranks (s): they are in a catch block within the same collective
  /// call, or about to be, when the failure is common to all; longer than that they are blocked.
  static constexpr double kGraceSeconds = 10.0;

  /// Collective over comm (MPI initialised).
  explicit CollectiveFailure(MPI_Comm comm);
  ~CollectiveFailure();
  CollectiveFailure(const CollectiveFailure&) = delete;
  CollectiveFailure& operator=(const CollectiveFailure&) = delete;

  /// Called by a rank that failed: true if every rank of comm failed too (within grace_s). The
  /// answer is kept: later calls return it without waiting again.
  bool every_rank_failed(double grace_s = kGraceSeconds);
  /// Print `message` (as the rank's error, naming the rank) and abort the whole job with exit
  /// status 1. For a rank that failed alone.
  [[noreturn]] void abort_job(const std::string& message) const;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  int agreed_ = -1;  // -1 not asked yet, 0 this rank failed alone, 1 all failed
};

}  // namespace granrt
