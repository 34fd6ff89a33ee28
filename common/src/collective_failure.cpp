// The agreement of the ranks on a failure (see collective_failure.hpp).
#include "granrt/collective_failure.hpp"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "granrt/errors.hpp"

namespace granrt {

CollectiveFailure::CollectiveFailure(MPI_Comm comm) {
  MPI_Comm_size(comm, &size_);
  MPI_Comm_rank(comm, &rank_);
  if (size_ > 1) MPI_Comm_dup(comm, &comm_);
}

CollectiveFailure::~CollectiveFailure() {
  // Freeing is collective: only when no rank can still be waiting on the communicator, i.e. none
  // failed, or all did together. (A rank that failed alone aborts the job.)
  if (comm_ != MPI_COMM_NULL && agreed_ != 0) MPI_Comm_free(&comm_);
}

bool CollectiveFailure::every_rank_failed(double grace_s) {
  if (size_ == 1) return true;
  if (agreed_ >= 0) return agreed_ == 1;
  MPI_Request req;
  MPI_Ibarrier(comm_, &req);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  int done = 0;
  for (;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done || std::chrono::steady_clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  agreed_ = done ? 1 : 0;
  return done != 0;
}

void CollectiveFailure::abort_job(const std::string& message) const {
  std::cerr << "granrt: run failed on rank " << rank_ << " of " << size_ << ": " << message
            << "\ngranrt: the other ranks did not fail (they wait in a collective call): aborting the job\n"
            << std::flush;
  MPI_Abort(MPI_COMM_WORLD, kExitRunFailed);
  std::abort();  // MPI_Abort does not return
}

}  // namespace granrt
