// [diagnostics]: shared by DEM, continuum and LAMMPS imports.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_diagnostics_keys(Schema& s) {
  auto& o = s.real("diagnostics.onset_threshold", 0.1, "-",
                   "Onset: first time the lateral rms A(t) of the depth-averaged concentration exceeds this", 0.0, 1.0);
  o.min_inclusive = false;
  auto& w = s.real("diagnostics.final_window", 0.1, "-",
                   "Fraction of the run (at its end) averaged for the 'final' summary values", 0.0, 1.0);
  w.min_inclusive = false;
  s.integer("diagnostics.field_nx", 0, "-", "Cells across x of coarse-grained fields (0 = W / d_small)", 0, 100000);
  s.integer("diagnostics.field_nz", 0, "-", "Cells along z of coarse-grained fields (0 = H / d_small)", 0, 100000);
}
}  // namespace granrt
