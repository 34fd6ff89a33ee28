#pragma once
// RAII ownership of PETSc objects and the conversion of PETSc error codes into
// granrt::RunError. Every PETSc call in granrt goes through petsc::check().
#include <petscsys.h>

#include <string>
#include <utility>

namespace granrt::continuum::petsc {

/// Throw granrt::RunError("PETSc: <what>: <PETSc message> (error <code>)") if ierr != 0.
void check(PetscErrorCode ierr, const char* what);

/// Unique owner of a PETSc object handle (Mat, Vec, KSP, DM, IS, ...), destroyed with the
/// matching XxxDestroy. Destruction errors cannot be thrown from a destructor; they are ignored
/// (PETSc has already printed them).
template <class T, PetscErrorCode (*Destroy)(T*)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(T h) : h_(h) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  void reset() {
    if (h_) (void)Destroy(&h_);
    h_ = nullptr;
  }
  T get() const { return h_; }
  operator T() const { return h_; }  // NOLINT: pass straight to PETSc calls
  /// For PETSc "create" calls: destroys any held object, then exposes the slot.
  T* out() {
    reset();
    return &h_;
  }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
};

/// Makes a private options database the default for the lifetime of the guard, so that
/// *SetFromOptions and the lazy set-up of sub-solvers (fieldsplit, AMG, LU) read from it
/// and granrt's solvers never see each other's (or the user's global) options.
class OptionsScope {
 public:
  explicit OptionsScope(PetscOptions o) { check(PetscOptionsPush(o), "PetscOptionsPush"); }
  ~OptionsScope() { PetscOptionsPop(); }
  OptionsScope(const OptionsScope&) = delete;
  OptionsScope& operator=(const OptionsScope&) = delete;
};

}  // namespace granrt::continuum::petsc
