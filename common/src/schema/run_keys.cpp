// [run]: how long, and how often to write.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_run_keys(Schema& s) {
  auto& t = s.real("run.t_end", 60.0, "s", "Simulated end time (t = 0 is when the slope is tilted)", 0.0, 1e7);
  t.min_inclusive = false;
  auto& o = s.real("run.output_interval", 0.5, "s", "Interval between outputs (time series row, fields)", 0.0, 1e7);
  o.min_inclusive = false;
  s.real("run.checkpoint_interval", 0.0, "s", "Simulated time between checkpoints (0 = only at the end)", 0.0, 1e7);
  s.integer("run.checkpoint_stations", 0, "-",
            "granrt channel: stations between checkpoints of the march (0 = only at the end)", 0, 100000);
  s.real("run.checkpoint_wall_s", 600.0, "s", "Wall time between checkpoints (0 = no wall-time checkpoints)", 0.0, 1e7);
  s.integer("run.keep_checkpoints", 2, "-", "Number of newest checkpoints kept", 1, 1000);
  s.choice("run.mpi_transport", "distributed", {"distributed", "replicated"},
           "Under mpirun -n P (continuum): concentration transport split in x-slabs over the ranks, or integrated "
           "whole on every rank (the Stokes solve is distributed either way)");
  s.real("run.progress_interval_s", 5.0, "s", "Wall time between progress lines", 0.0, 1e5);
}
}  // namespace granrt
