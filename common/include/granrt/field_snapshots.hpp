#pragma once
// Field snapshots of a run directory read back (run_output.hpp writes them):
// fields/NNNNNN.h5 with datasets (nz x nx) on the field grid, profiles along x (nx) such as
// /surface_height, and the attribute `time` (s).
// The grid's W and H come from data.h5 /grid (for DEM and LAMMPS runs H is the field grid's
// height, taller than the flow). Snapshots are read in file-name order, which is time order.
#include <map>
#include <string>
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt {

struct FieldSnapshot {
  double t_s = 0;
  std::map<std::string, diag::Field> fields;  ///< the requested datasets present in the file
  std::map<std::string, std::vector<double>> profiles;  ///< the requested x profiles present in the file
};

/// The snapshots of RUN_DIR/fields/ holding every one of `names` (others are skipped), with those
/// of the optional x profiles `profile_names` and optional fields `optional_names` they hold. Throws
/// InputError naming the file for a damaged snapshot or one off the grid of data.h5.
std::vector<FieldSnapshot> read_field_snapshots(const std::string& run_dir, const std::vector<std::string>& names,
                                                const std::vector<std::string>& profile_names = {},
                                                const std::vector<std::string>& optional_names = {});

/// The output spacing of snapshots (the median gap between consecutive times, s; 0 for fewer than
/// two): the previous snapshot is a later one's start state when their gap is within 1.5 of it.
double output_spacing(const std::vector<FieldSnapshot>& snaps);

}  // namespace granrt
