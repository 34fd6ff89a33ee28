#pragma once
// Concentration bands (bands.hpp) of the depth-averaged c_bar(x) averaged over a time window,
// counted above the noise of that average.
//
// Given rows c_bar_j(x) at times t_j (the space-time diagram, spacetime.hpp) and a time t:
//   1. the window (window_mean.hpp: width T, shifted inside the run near its ends);
//   2. <c_bar>(x_i) = the mean of the n rows in it, se(x_i) its standard error;
//   3. the noise of <c_bar>, pooled over x: noise = sqrt(mean_i se(x_i)^2);
//   4. bands = find_bands(<c_bar>) with noise_floor = k * noise (k = noise_factor): a band needs
//      a cell where <c_bar> departs from its mean by more than k noise levels.
// Only the fast part of the concentration noise shows in the scatter: the random-placement
// pattern of a DEM start is frozen in (grains move across x by diffusion, slowly), so before
// onset its bands count as bands, as they would in any single snapshot.
// With fewer than min_snapshots rows in the window nothing is counted.
#include <vector>

#include "granrt/diagnostics/bands.hpp"
#include "granrt/diagnostics/window_mean.hpp"

namespace granrt::diag {

struct WindowedBandOptions {
  NoiseWindow window;
  BandOptions bands;  ///< its noise_floor is replaced by k * noise
};

struct WindowedBandReport {
  TimeWindow window;
  int rows = 0;
  bool noise_known = false;          ///< rows >= min_snapshots
  std::vector<double> c_bar_mean;    ///< <c_bar>(x_i)
  double noise = 0;                  ///< pooled standard error of <c_bar> (concentration)
  double max_deviation = 0;          ///< max_i |<c_bar> - mean| (concentration)
  std::vector<Band> bands;           ///< both senses, counted above the noise
  std::vector<Band> large_rich;      ///< sense +1 only
};

/// The windowed band report at time t_s from c_bar rows (domain width W_m) at times_s (ascending).
WindowedBandReport windowed_bands(const std::vector<double>& times_s, const std::vector<const std::vector<double>*>& c_bar,
                                  double W_m, double t_s, const WindowedBandOptions& opt = {});

}  // namespace granrt::diag
