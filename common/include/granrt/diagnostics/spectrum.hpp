#pragma once
// Dominant lateral wavelength of a periodic signal (the depth-averaged concentration).
#include <vector>

namespace granrt::diag {

struct DominantMode {
  int mode = 0;            ///< Fourier index m >= 1 of the largest amplitude (0: signal is constant)
  double wavelength = 0;   ///< W / m (same unit as W); 0 when mode = 0
  double amplitude = 0;    ///< amplitude of that mode (a cos + b sin -> sqrt(a^2 + b^2))
};

/// Amplitudes of the modes m = 0..n/2 of a periodic signal sampled at n equal points.
std::vector<double> mode_amplitudes(const std::vector<double>& signal);

/// The dominant non-constant Fourier mode of a periodic signal over width W.
DominantMode dominant_mode(const std::vector<double>& signal, double W);

}  // namespace granrt::diag
