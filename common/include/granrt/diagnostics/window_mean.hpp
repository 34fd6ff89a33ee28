#pragma once
// Mean over a time window of sampled fields, with the standard error of that mean from the
// sample-to-sample scatter. Used to separate a steady (or slowly evolving) flow from the grain
// velocity fluctuations of a DEM snapshot (model.md §3: "time-averaged where needed").
//
// Window: the samples at times t_j (ascending) with |t_j - t| <= T/2. Near either end of the run
// the window keeps its width and is shifted to lie inside [t_first, t_last] (so "the end of a run"
// averages its last T seconds); when the run spans less than T it is the whole span. The shift
// is allowed only for t in [t_first - T/2, t_last + T/2]; farther out the window is empty (a run
// that stopped before t says nothing about t).
//
// Mean and standard error of n samples x_j at one point:
//     mean = (1/n) sum x_j,   s^2 = sum (x_j - mean)^2 / (n - 1),   standard error = s / sqrt(n).
// The standard error is the noise of the mean only for uncorrelated samples: DEM snapshots
// 0.5 s apart are (grain velocity fluctuations decorrelate in a few collision times). A flow that
// changes within the window (growing rolls) adds its change to the scatter, so the error is then
// an upper bound. Needs n >= 2 (0 for a single sample, which has no scatter).
#include <cstddef>
#include <vector>

namespace granrt::diag {

/// How a noisy sequence of snapshots is averaged and judged (windowed_rolls.hpp, windowed_bands.hpp).
struct NoiseWindow {
  double width_s = 5.0;       ///< window T (s): 11 snapshots at the usual 0.5 s output interval
  double noise_factor = 5.0;  ///< k: a structure counts when it exceeds k times its noise (windowed_rolls.hpp)
  int min_snapshots = 3;      ///< fewer in the window: no noise estimate, nothing counted
};

struct TimeWindow {
  double t_begin_s = 0, t_end_s = 0;  ///< the window actually used (after any shift)
  std::vector<size_t> members;        ///< indices of the samples in it (ascending)
  double mean_time_s = 0;             ///< mean of the member times (0 if empty)
  bool empty() const { return members.empty(); }
};

/// The samples of `times_s` (ascending) in the window of width `width_s` around `t_s` (see above).
TimeWindow select_window(const std::vector<double>& times_s, double t_s, double width_s);

struct SampleMean {
  std::vector<double> mean;            ///< per point
  std::vector<double> standard_error;  ///< per point, s / sqrt(n) (0 for n < 2)
  int samples = 0;
};

/// Pointwise mean and standard error of equally long samples (at least one).
SampleMean sample_mean(const std::vector<const std::vector<double>*>& samples);

}  // namespace granrt::diag
