#pragma once
// The local shear rate of the downslope flow on the x-z field grid: |dv/dz| of the coarse-grained
// downslope velocity v(x, z) in a column, by central differences (one-sided in the bottom and top
// rows). The rate the segregation and diffusion closures take (model.md §4), measured in a DEM or
// LAMMPS run's own state.
#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

/// |dv/dz| at cell (i, k) (1/s); 0 on a grid of one row.
double shear_rate(const Field& v, int i, int k);

}  // namespace granrt::diag
