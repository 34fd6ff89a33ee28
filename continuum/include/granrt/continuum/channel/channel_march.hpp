#pragma once
// The state of the channel march a restart continues from (`granrt channel --restart CKPT`): the
// field c(x, z) at the last station y, the integrator's last step and cumulative counts, and the
// station records so far (the series, c_bar(x, y), the surface rows). Checkpointed in the
// continuum's layout (checkpoint.hpp; solver "channel"):
//   /               time = y (m), step, solver, resolved_toml, case_hash
//   /state/c        c of every cell; attributes dt (the last step in y), steps, stokes_solves
//   /series/csv     the station series;  /spacetime/t, /spacetime/c_bar  c_bar(x, y)
//   /channel/c_surface  the surface row c(x, z = H - dz/2) of every station (plan view)
// What the summary needs besides (onset seen, the largest flux error) follows from the series.
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/timeseries.hpp"

namespace granrt::continuum {

struct ChannelMarch {
  double y = 0;                     ///< the last station (m)
  std::vector<double> c;            ///< c at y, every cell
  double dy = 0;                    ///< the integrator's last step in y (m): the first after a restart
  long steps = 0;                   ///< integrator steps since the inlet
  long stokes_solves = 0;           ///< Stokes solves since the inlet
  TimeSeries series;                ///< one row per station
  diag::SpaceTime spacetime;        ///< c_bar(x, y), one row per station
  std::vector<double> station_y;    ///< y of every station so far
  std::vector<double> surface;      ///< the surface row (nx) of every station

  /// The state datasets of a checkpoint (the Checkpointer writes the attributes of /).
  void write(H5File& f) const;
  /// The march of a channel checkpoint, checked against the current case (open_checkpoint: the
  /// same case but run.*, else InputError) and its grid.
  static ChannelMarch read(const std::string& path, const Case& c, const diag::Grid& g);
};

}  // namespace granrt::continuum
