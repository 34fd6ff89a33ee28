#pragma once
// The convective state of each compared run (granrt compare): rolls of the window-averaged
// transverse flow and bands of the window-averaged c_bar with their noise (shared diagnostics
// windowed_rolls.hpp, windowed_bands.hpp), and the free surface over the bands
// (free_surface.hpp: the snapshots' /surface_height, or for DEM and LAMMPS snapshots written
// without it the surface found from their phi) and the convective flux of large grains
// (convective_flux.hpp), at the times the comparison matches runs at
// (the reference's onset, SI peak and end) and along the whole run for rolls.csv.
#include <optional>
#include <string>
#include <vector>

#include "granrt/diagnostics/convective_flux.hpp"
#include "granrt/diagnostics/free_surface.hpp"
#include "granrt/diagnostics/windowed_bands.hpp"
#include "granrt/diagnostics/windowed_rolls.hpp"
#include "granrt/json.hpp"
#include "granrt/run_record.hpp"

namespace granrt::cmd {

struct MatchedTime {
  std::string label;  ///< "onset", "SI peak", "end"
  std::string key;    ///< "onset", "si_peak", "end" (JSON keys)
  double t_s = 0;
};

/// The reference's onset (if unstable), SI peak and last output, in that order.
std::vector<MatchedTime> matched_times(const Json& reference_summary, double reference_t_last_s);

struct ConvectionAt {
  MatchedTime when;
  diag::WindowedRollReport rolls;  ///< snapshots == 0 when the run has no flow snapshots there
  diag::WindowedBandReport bands;  ///< rows == 0 when the run has no c_bar rows there
  diag::WindowedSurface surface;   ///< snapshots == 0 when the run has no surface there
  diag::WindowedConvectiveFlux flux;  ///< convective flux of large grains (snapshots == 0 without flow)
};

struct RunConvection {
  bool has_flow = false;               ///< fields/ holds snapshots with u and w
  std::vector<double> snapshot_times;  ///< s
  std::vector<ConvectionAt> at;        ///< one per matched time
  std::vector<diag::WindowedRollReport> along;  ///< windows centred every T/2 over the snapshots
  std::vector<diag::WindowedBandReport> along_bands;
  std::vector<diag::WindowedSurface> along_surface;
  std::vector<diag::WindowedConvectiveFlux> along_flux;
  std::vector<double> surface_times;  ///< s, snapshots with a surface height
};

RunConvection run_convection(const RunRecord& run, const std::vector<MatchedTime>& times, const diag::NoiseWindow& window);

/// Per-time report of one run for compare.json.
Json convection_json(const RunConvection& c, const diag::NoiseWindow& window);

}  // namespace granrt::cmd
