#pragma once
// Initial large-particle concentration c(x, z, 0) from the case's [initial] section.
//
//   homogeneous: c = large_fraction + noise
//   two_layer:   c = 1 above the interface z_i(x), 0 below, with
//                z_i(x) = H (interface_height + perturbation_amplitude cos(2 pi x / perturbation_wavelength))
//                and a tanh profile of width smoothing_width when > 0:
//                c = (1 + tanh((z - z_i(x)) / smoothing_width)) / 2, averaged over each cell.
// Noise (seeded by initial.seed, mean-free, so the amount of large particles is the one of the
// noise-free field: mass is set by the case, not by the seed):
//   homogeneous: a uniform perturbation of c of amplitude `noise` per cell, bounded so that
//                0 <= c <= 1; or (noise_kind = "grains") the composition noise of a bed of
//                finite grains, var c = c (1 - c) [(1 - c) v_l + c v_s] / (phi dx dz L) per cell
//                (the seed a DEM box of length L gives itself; transport/initial_condition.cpp);
//   two_layer:   a displacement of the interface by noise H r(x) per column (r uniform in
//                [-1, 1]): a perturbation of c itself would be clipped away where c = 0 or 1.
//   fields:      the state of another run (a DEM, LAMMPS-imported or continuum field snapshot
//                RUN/fields/NNNNNN.h5 with c and phi), mapped onto the grid by solid volume
//                (diagnostics/solid_volume_map.hpp; a continuum snapshot, whose z is already the
//                flow depth, by cell volume); the run starts at the snapshot's time. No
//                noise is added: the source's own fluctuations are the seed. The snapshot's run
//                directory (RUN/data.h5) must hold the same width W.
// A block of columns (one rank's x-slab in a distributed run) is built alone, with the serial run's
// values bit for bit: the seeded numbers are drawn in the serial order and each rank keeps those of
// its cells; the sums of the noise's corrections (its mean, the bounded noise's net change) are made
// over every cell in that order on every rank, O(1) memory (the draws cost O(nx nz) time per rank,
// far less than one Stokes solve). A `fields` start maps the whole snapshot, then keeps the block.
#include <string>

#include "granrt/case.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/h5_file.hpp"

namespace granrt::continuum {

struct InitialState {
  diag::Field c;
  double t0 = 0.0;     ///< s: 0, or the time of the snapshot the state was read from
  std::string source;  ///< how it was made, for the run log
};

/// `solid_fraction`: the bed's packing phi at initial.large_fraction, needed (only) by
/// initial.noise_kind = "grains".
InitialState initial_state(const Case& c, const diag::Grid& g, double solid_fraction = 0.0);
/// The same state on the columns `own` of g only (own.rows = g.nz, own.nx = g.nx): state.c is a field
/// on the block's grid (own.columns x nz, the run's dx, dz), index (i - own.first) + columns k.
InitialState initial_state(const Case& c, const diag::Grid& g, double solid_fraction, const ColumnBlock& own);

/// The grains' composition noise as a white-noise strength K = var(c) x cell area (m^2):
/// var c = K / (dx dz) per cell, K = c (1 - c) [(1 - c) v_l + c v_s] / (phi L) at
/// c = initial.large_fraction, L = geometry.L (transport/initial_condition.cpp).
double grain_noise_strength(const Case& c, double solid_fraction);
/// The lateral rms of c_bar(x) that one Fourier mode of that noise carries, sqrt(2 K / (W H)):
/// the seed A_noise of the linear onset estimate for stability.seed = "grains".
double grain_noise_mode_amplitude(const Case& c, double solid_fraction);

/// initial_state(c, g, solid_fraction).c
diag::Field initial_concentration(const Case& c, const diag::Grid& g, double solid_fraction = 0.0);

}  // namespace granrt::continuum
