// libFuzzer harness for the case-file parser: any byte string must either
// parse into a valid, resolved case or raise granrt::InputError — never crash,
// hang, leak or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "granrt/case.hpp"
#include "granrt/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    granrt::Case c = granrt::parse_case_text(text, "<fuzz>");
    // A parsed case must serialise and re-parse to the same values.
    granrt::Case again = granrt::parse_case_text(c.to_toml(), "<fuzz-roundtrip>");
    if (!again.differing_keys(c).empty()) __builtin_trap();
  } catch (const granrt::InputError&) {
    // expected for bad input
  }
  return 0;
}
