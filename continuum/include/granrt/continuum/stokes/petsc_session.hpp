#pragma once
// PETSc lifetime for one process. PetscInitialize may run only once per process
// (it may call MPI_Init, which cannot be repeated after MPI_Finalize), so:
//
//   int main(int argc, char** argv) { granrt::continuum::PetscSession petsc(&argc, &argv); ... }
//
// initialises PETSc (and MPI if needed) unless it is already initialised, and the
// destructor finalises it only if this guard was the one that initialised it.
// Library code that needs PETSc calls PetscSession::ensure_initialized(): it initialises
// on first use and registers finalisation at process exit (std::atexit), so tests and
// tools need no guard of their own. Using PETSc after it was finalised is a RunError.
namespace granrt::continuum {

class PetscSession {
 public:
  /// argc/argv may be null; PETSc then reads options only from PETSC_OPTIONS.
  explicit PetscSession(int* argc = nullptr, char*** argv = nullptr);
  ~PetscSession();
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;

  /// Initialise PETSc if it is not yet; finalise at exit if we did. Throws RunError if
  /// PETSc was already finalised in this process.
  static void ensure_initialized();
  static bool initialized();

 private:
  bool owns_ = false;
};

}  // namespace granrt::continuum
