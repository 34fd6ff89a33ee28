#pragma once
// toml11 parse errors are multi-line with a source excerpt; granrt's messages are
// one line: "line N: <reason>" (used by the case and the calibration parsers).
#include <string>

namespace granrt {

/// One-line summary of a toml11 exception message: " line N: reason" (N omitted if unknown).
std::string toml_error_one_line(const std::string& toml11_message);

}  // namespace granrt
