#pragma once
// Convection rolls of a noisy flow: the rolls (rolls.hpp) of the transverse flow averaged over a
// time window of field snapshots, each counted only when it stands out of the averaging noise.
//
// Why: an instantaneous DEM snapshot of (u, w) is dominated by grain velocity fluctuations
// (max transverse speed ~0.065 of the downslope speed before any band exists, while the
// continuum's roll flow is 0.013-0.03 of it), so rolls are found in the time mean.
//
// Given snapshots (t_j, u_j, w_j) on one grid and a time t:
//   1. the window (window_mean.hpp: width T, default 5 s, shifted inside the run near its ends);
//   2. <u>, <w> = the mean flow over the n snapshots in it, and psi_j = the streamfunction of
//      snapshot j (rolls.hpp). psi is linear in u, so <psi> = psi(<u>) is the streamfunction of
//      the mean flow, and its noise is the standard error of <psi> from the scatter of the psi_j
//      (this keeps the correlation of the noise along a column, which psi integrates):
//          se_psi(x_i, z_k) = sd_j(psi_j(x_i, z_k)) / sqrt(n);
//   3. the noise of psi at height z_k, pooled over x (the fluctuations are statistically the
//      same across the periodic x; pooling makes the estimate itself steady with few snapshots):
//          noise_psi(z_k) = sqrt(mean_i se_psi(x_i, z_k)^2)   (m^2/s);
//   4. candidates = find_rolls(<u>, <w>); a candidate is a roll when
//          |strength| > k * noise_psi(z of its centre)        (k = noise_factor, default 5).
//      k = 5, not 3: a pure-noise window has ~10^2 independent psi extrema and its strongest
//      candidate is then a "3 sigma" event in about half the windows (look-elsewhere). Measured
//      on 400 windows of 11 snapshots of independent noise per cell on an 80 x 25 grid: strongest
//      candidate / noise median 3.1, 99th percentile 4.3, maximum 4.9 (15 windows above 4, none
//      above 5; 64 x 16: median 2.9, maximum 4.6). tests/common/test_windowed_rolls.cpp checks it.
//   Alternation and max |strength| are those of the counted rolls. With fewer than
//   min_snapshots snapshots there is no noise estimate and no roll is counted (candidates are
//   still listed).
// Also reported: the standard error of the mean flow itself, rms over the cells of
// sqrt(se_u^2 + se_w^2) (m/s), next to the rms speed of the mean flow.
#include <vector>

#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/rolls.hpp"
#include "granrt/diagnostics/window_mean.hpp"

namespace granrt::diag {

struct WindowedRollOptions {
  NoiseWindow window;
  RollOptions rolls;
};

struct WindowedRollReport {
  TimeWindow window;
  int snapshots = 0;
  bool noise_known = false;               ///< snapshots >= min_snapshots
  Field u_mean, w_mean;                   ///< m/s (empty grid without snapshots)
  Field psi_mean;                         ///< m^2/s, the streamfunction of the mean flow
  Field psi_standard_error;               ///< m^2/s, per cell
  std::vector<double> psi_noise_m2_s;     ///< per row k, pooled over x: the noise the rule uses
  double flow_standard_error_m_s = 0;     ///< rms over cells of sqrt(se_u^2 + se_w^2)
  double flow_rms_m_s = 0;                ///< rms over cells of |(<u>, <w>)|
  RollReport rolls;                       ///< counted rolls (strength > k noise)
  std::vector<double> roll_noise_m2_s;    ///< noise_psi at each counted roll's centre
  std::vector<Roll> candidates;           ///< every roll of the mean flow before the noise rule
  std::vector<double> candidate_noise_m2_s;
  /// The strongest counted roll's noise (0 without counted rolls).
  double max_strength_noise_m2_s() const;
  /// Index of the strongest candidate (-1 if none).
  int strongest_candidate() const;
};

/// noise_psi at the height z (m) of a roll centre: the row containing z.
double psi_noise_at(const WindowedRollReport& r, double z_m);

/// The windowed roll report at time t_s from snapshots at times_s (ascending) with flows
/// u[j], w[j] (all on one grid).
WindowedRollReport windowed_rolls(const std::vector<double>& times_s, const std::vector<const Field*>& u,
                                  const std::vector<const Field*>& w, double t_s,
                                  const WindowedRollOptions& opt = {});

}  // namespace granrt::diag
