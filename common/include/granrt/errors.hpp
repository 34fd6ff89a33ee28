#pragma once
// Error kinds and the exit codes they map to (CLI contract):
//   InputError  -> exit 2  (bad command line, case file, calibration file)
//   RunError    -> exit 1  (a run that failed: divergence, NaN, I/O error)
#include <stdexcept>
#include <string>

namespace granrt {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

/// Bad user input. The message names the key/argument, the value and what is allowed.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A run that failed at run time. The message says what failed and when.
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace granrt
