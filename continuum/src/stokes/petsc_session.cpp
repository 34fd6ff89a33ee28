// PETSc initialisation once per process, and error-code conversion.
#include "granrt/continuum/stokes/petsc_session.hpp"

#include <petscsys.h>

#include <cstdlib>
#include <mutex>

#include "granrt/continuum/stokes/petsc_handle.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

namespace petsc {
void check(PetscErrorCode ierr, const char* what) {
  if (ierr == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(ierr, &text, nullptr);
  throw RunError(std::string("PETSc: ") + what + ": " + (text ? text : "unknown error") +
                 " (error " + std::to_string(static_cast<int>(ierr)) + ")");
}
}  // namespace petsc

namespace {
std::mutex g_mutex;

void finalize_at_exit() {
  PetscBool finalized = PETSC_FALSE;
  PetscFinalized(&finalized);
  if (!finalized) PetscFinalize();
}

void check_not_finalized() {
  PetscBool finalized = PETSC_FALSE;
  petsc::check(PetscFinalized(&finalized), "PetscFinalized");
  if (finalized) throw RunError("PETSc: already finalised in this process; cannot initialise again");
}
}  // namespace

PetscSession::PetscSession(int* argc, char*** argv) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (initialized()) return;
  check_not_finalized();
  petsc::check(PetscInitialize(argc, argv, nullptr, nullptr), "PetscInitialize");
  owns_ = true;
}

PetscSession::~PetscSession() {
  if (owns_) PetscFinalize();
}

bool PetscSession::initialized() {
  PetscBool init = PETSC_FALSE;
  PetscInitialized(&init);
  return init == PETSC_TRUE;
}

void PetscSession::ensure_initialized() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (initialized()) return;
  check_not_finalized();
  petsc::check(PetscInitializeNoArguments(), "PetscInitializeNoArguments");
  std::atexit(finalize_at_exit);
}

}  // namespace granrt::continuum
