#pragma once
// Per-species statistics in horizontal layers, for the calibration of the continuum
// closures (segregation velocity, diffusivities, mu(I), phi(c); docs/calibration.md).
//
// Layers: n_layers slabs of equal thickness h = z_top / n_layers (~ d_small) covering
// 0 <= z < z_top (the field grid's height), averaged over x and y; layer volume
// V = W L h. A particle belongs to the layer holding its centre (top-hat binning), except for
// the solid volume (phi, c): each grain adds its exact sphere-slab overlap volume to every layer
// it intersects, so that grains of d_l = 2 h do not make a layered packing look like alternating
// dense and empty layers (centre binning gave phi 0.49-0.61 and c 0.25-0.41 in alternate layers
// of the 20 d closure column).
// Species groups: "small", "large" and "all" (the flowing mixture). At each output t_k:
//
//   count          particles in the layer
//   phi            solid volume of the group inside the layer / V (overlap volumes)
//   c              (all only) large-particle solid volume / solid volume inside the layer
//   vx, vy, vz     mass-weighted mean velocity of the group (m/s)
//   dx_mean, dz_mean, msd_x, msd_z
//                  mean and mean-square displacement (m, m^2) of the group's particles
//                  over the output interval (t_{k-1}, t_k], from unwrapped positions
//                  (periodic wraps removed), binned by the layer at t_{k-1};
//                  var = msd - mean^2 is the diffusive spreading, mean / interval the drift
//                  (segregation velocity). Zero in the first row (no interval).
//   sxx, syy, szz, syz, p, tau
//                  partial stress of the group (Pa): contact moments W_i of its particles
//                  (measurements.hpp; "all" also takes the base particles' half of the base
//                  contacts) plus the kinetic flux sum m (v - v_group)(v - v_group), over V;
//                  (compression positive); p = (sxx + syy + szz) / 3, tau = -syz the
//                  shear stress resisting the downslope flow (> 0; stress_field.hpp)
//   shear_rate     d vy / dz of the group's mean velocity (1/s), central differences
//                  (one-sided at the ends; 0 where a neighbour layer is empty)
//   inertial_number  I = |shear_rate| d / sqrt(p_all / rho_p): d and rho_p the species'
//                  nominal diameter and density; for "all" d_bar = c d_l + (1 - c) d_s and
//                  rho_p = c rho_l + (1 - c) rho_s (model.md §4); p_all the mixture pressure
//   mu             (all only) tau / p, the effective friction coefficient (tau / szz
//                  -> tan(theta) in steady uniform flow)
// Empty layers (count 0) hold 0 for every mean.
//
// HDF5 layout (data.h5 and checkpoints), n_out outputs x n_layers:
//   /layers/t (n_out), /layers/interval_s (n_out), /layers/z (n_layers; centres, m),
//   attributes /layers thickness_m and phi_method (granrt/layer_phi_method.hpp; files written before
//   the overlap volumes have neither the attribute nor the method);
//   /layers/<group>/<quantity> (n_out x n_layers), row-major.
// Checkpoints also hold /layers_reference/{id, x, z, t}: the unwrapped positions at the
// last output (the start of the current interval), so a restart continues exactly.
#include <map>
#include <string>
#include <vector>

#include "granrt/diagnostics/species_drift.hpp"
#include "granrt/layer_phi_method.hpp"
#include "granrt/dem/parameters.hpp"

namespace granrt {
class H5File;
}

namespace granrt::dem {

class Engine;

/// Volume of the sphere of centre height zc and radius r between the planes z = a and z = b (> a).
double sphere_slab_volume(double zc, double r, double a, double b);

class LayerStatistics {
 public:
  LayerStatistics(const DemParameters& p, double z_top, int n_layers);

  /// Append one output row at time t from the engine state; `moments` = Engine::contact_moments().
  void record(double t, const Engine& e, const std::vector<double>& moments);

  /// The full history under `group` (data.h5 /layers).
  void write(H5File& f, const std::string& group = "/layers") const;
  /// History plus the displacement reference (checkpoints).
  void write_checkpoint(H5File& f) const;
  /// Restore history and reference from a checkpoint (throws InputError if inconsistent).
  void read_checkpoint(const H5File& f);

  /// The moving grains' displacements over the interval that the last record() closed (start
  /// position, unwrapped displacement, species), for the per-cell drift (diagnostics/species_drift.hpp);
  /// empty after the first record (no interval yet).
  const std::vector<diag::GrainDisplacement>& last_displacements() const { return last_displacements_; }
  double last_interval_s() const { return interval_.empty() ? 0.0 : interval_.back(); }

  int n_layers() const { return n_; }
  std::size_t rows() const { return t_.size(); }
  /// Row `k` of `group`/`quantity` (n_layers values).
  std::vector<double> row(const std::string& group, const std::string& quantity, std::size_t k) const;
  static const std::vector<std::string>& groups();
  static std::vector<std::string> quantities(const std::string& group);

 private:
  DemParameters par_;
  double z_top_, h_;
  int n_;
  std::vector<double> t_, interval_;
  std::map<std::string, std::vector<double>> data_;  ///< "group/quantity" -> rows x n_layers
  // Displacement reference: unwrapped positions at the last output, by permanent id.
  std::vector<std::int64_t> ref_id_;
  std::vector<double> ref_x_, ref_z_;
  double ref_t_ = 0;
  bool have_ref_ = false;
  std::vector<diag::GrainDisplacement> last_displacements_;
};

}  // namespace granrt::dem
