#pragma once
// Onset of the instability over a time series of the lateral rms A(t):
// the first time A exceeds the threshold (linear interpolation between samples).
#include <optional>
#include <cstddef>
#include <vector>

namespace granrt::diag {

struct Onset {
  double time = 0;   ///< interpolated crossing time
  std::size_t index = 0;  ///< first sample at or above the threshold
};

std::optional<Onset> detect_onset(const std::vector<double>& t, const std::vector<double>& A, double threshold);

/// Mean of y over the last `fraction` of the time span of t (at least one sample).
double tail_mean(const std::vector<double>& t, const std::vector<double>& y, double fraction);

}  // namespace granrt::diag
