#pragma once
// toml11 parse errors are multi-line with a source excerpt; granrt's messages are
// one line: "line N: <reason>" (used by the case and the calibration parsers).
#include <string>

namespace granrt {

/// One-line summary of a toml11 exception message: " line N: reason" (N omitted if unknown).
std::string toml_error_one_line(const std::string& toml11_message);

/// TOML files must be valid UTF-8. Returns the byte offset of the first invalid sequence,
/// or -1 if `text` is valid. (Checked before toml11 sees the text: toml11 3.7 reads past the
/// end of its buffer on some invalid UTF-8 inside literal strings — found by the fuzzer.)
long long first_invalid_utf8(const std::string& text);

}  // namespace granrt
