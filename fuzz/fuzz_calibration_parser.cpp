// libFuzzer harness for the calibration-file parser (continuum.calibration):
// any byte string must either parse into a validated CalibrationFile or raise
// granrt::InputError — never crash, hang, leak or throw anything else. A file
// that parses must satisfy the validator's own promises (every required entry
// present, finite and inside its range, mu_2 > mu_s).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const CalibrationFile cal = parse_calibration_text(text, "<fuzz>");
    for (const auto& spec : calibration_entry_specs()) {
      auto it = cal.entries.find(spec.name);
      if (it == cal.entries.end()) continue;  // optional entries (duan / pressure-weakening only)
      const double v = it->second.value;
      if (!std::isfinite(v)) __builtin_trap();
      if (spec.min_inclusive ? v < spec.min : v <= spec.min) __builtin_trap();
      if (spec.max_inclusive ? v > spec.max : v >= spec.max) __builtin_trap();
      if (!(it->second.std_error >= 0.0) || !std::isfinite(it->second.std_error)) __builtin_trap();
      if (it->second.units != spec.units) __builtin_trap();
    }
    for (const char* required : {"rheology.mu_s", "rheology.mu_2", "rheology.I_0", "packing.phi_small",
                                 "packing.phi_large", "diffusion.kappa_x", "diffusion.kappa_z"})
      if (!cal.entries.count(required)) __builtin_trap();
    if (!(cal.mu_of_i.mu_2 > cal.mu_of_i.mu_s)) __builtin_trap();
    (void)cal.describe();
  } catch (const granrt::InputError&) {
    // expected for bad input
  }
  return 0;
}
