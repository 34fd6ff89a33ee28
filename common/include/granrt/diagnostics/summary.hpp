#pragma once
// The summary.json contract, computed the same way for DEM, continuum and LAMMPS.
#include <optional>
#include <string>

#include "granrt/json.hpp"
#include "granrt/timeseries.hpp"

namespace granrt {
class Case;
}

namespace granrt::diag {
class SpaceTime;

struct SummaryInputs {
  std::string solver;            ///< "continuum", "dem", "lammps", "stability"
  const Case* the_case = nullptr;
  const TimeSeries* series = nullptr;  ///< needs t, si, lateral_rms, max_transverse_speed; mean_downslope_speed optional
  const SpaceTime* spacetime = nullptr;  ///< c_bar(x, t) for the wavelengths
  double wall_time_s = 0;
  bool interrupted = false;
};

/// Build summary.json: solver, case, granrt_version, t_end_s, si.{initial,max,t_max_s,final},
/// unstable, onset_time_s, wavelength_over_H, final_wavelength_over_H,
/// max_transverse_speed_over_mean_downslope, mean_downslope_speed_m_s, wall_time_s, and with a
/// space-time diagram bands.* (band_history.hpp: raw rows for the continuum, window means for
/// DEM and LAMMPS).
/// "Final" values average the last diagnostics.final_window of the run.
Json build_summary(const SummaryInputs& in);

}  // namespace granrt::diag
