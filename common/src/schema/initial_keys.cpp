// [initial]: the initial large-particle concentration field.
#include "granrt/case.hpp"

namespace granrt {
void add_initial_keys(Schema& s) {
  s.choice("initial.kind", "homogeneous", {"homogeneous", "two_layer", "fields"},
           "Initial state: uniform mixture, pure large (c = 1) above pure small (c = 0), or (continuum only) the "
           "state of another run read from initial.fields_file");
  s.string("initial.fields_file", "",
           "kind = \"fields\": a field snapshot of a DEM, LAMMPS-imported or continuum run (RUN/fields/NNNNNN.h5, "
           "datasets c and phi). The continuum starts at its time, c mapped by solid volume (diagnostics/solid_volume_map.hpp)");
  auto& f = s.real("initial.large_fraction", 0.5, "-",
                   "Solid-volume fraction of large particles in the whole column", 0.0, 1.0);
  f.min_inclusive = false;
  f.max_inclusive = false;
  auto& ih = s.optional_real("initial.interface_height", "H",
                             "two_layer: height of the interface as a fraction of H", 0.0, 1.0);
  ih.derived_default = [](const Case& c) -> Value { return 1.0 - c.real("initial.large_fraction"); };
  ih.derived_doc = "1 - large_fraction";
  s.real("initial.perturbation_amplitude", 0.0, "H",
         "Interface displacement amplitude x cos(2 pi x / perturbation_wavelength), fraction of H", 0.0, 0.5);
  s.real("initial.perturbation_wavelength", 0.0, "length_unit",
         "Wavelength of the sinusoidal interface perturbation (0 = no sinusoid)", 0.0, 1e6);
  s.real("initial.smoothing_width", 0.0, "length_unit", "Width of the tanh interface (0 = sharp)", 0.0, 1e6);
  s.real("initial.noise", 1e-3, "-", "Seeded random perturbation: of c per cell (homogeneous), of the interface height per column as a fraction of H (two_layer)", 0.0, 0.5);
  s.choice("initial.noise_kind", "uniform", {"uniform", "grains", "modes"},
           "homogeneous: \"uniform\" (initial.noise per cell) or \"grains\" (the composition noise of finite grains "
           "in cells of length geometry.L along the flow, var c = c (1 - c) [(1 - c) v_large + c v_small] / (phi dx dz L); "
           "initial.noise unused); two_layer: \"uniform\" (the interface displaced by initial.noise H r per column, r "
           "uniform in [-1, 1]) or \"modes\" (every lateral mode of c_bar with wavelength >= H/4 gets amplitude "
           "initial.noise with a random phase: a seed that does not depend on the grid, e.g. a DEM's measured A_m(0))");
  s.integer("initial.seed", 1, "-", "Seed of every random number used by the case (logged)", 0,
            9007199254740991LL);
}
}  // namespace granrt
