#pragma once
// The per-layer, per-species statistics of a DEM run read back from data.h5 /layers
// (written by granrt dem; layout documented in dem/layer_statistics.hpp):
//
//   /layers/t (n_out), /layers/interval_s (n_out), /layers/z (n_layers, centres, m),
//   attribute /layers thickness_m, /layers/<group>/<quantity> (n_out x n_layers),
//   groups small, large, all; quantities count, phi, vx, vy, vz, dx_mean, dz_mean,
//   msd_x, msd_z, sxx, syy, szz, syz, p, tau, shear_rate, inertial_number, and for
//   all also c and mu. Displacements of row k are over (t_{k-1}, t_k], binned by the
//   layer at t_{k-1}; row 0 has no interval.
#include <map>
#include <string>
#include <vector>

namespace granrt::calibration {

struct LayerHistory {
  std::string path;
  std::vector<double> t, interval, z;
  double thickness = 0;
  /// The /layers attribute phi_method ("sphere_slab_overlap"), or empty when the file predates
  /// it (granrt before 2026-12-18 binned phi and c by the grains' centres).
  std::string phi_method;
  size_t n_out = 0, n_layers = 0;
  std::map<std::string, std::vector<double>> data;  ///< "group/quantity" -> n_out x n_layers

  /// Value of "group/quantity" at output k, layer j (std::out_of_range if absent).
  double at(const std::string& gq, size_t k, size_t j) const { return data.at(gq)[k * n_layers + j]; }
};

/// The datasets the calibration reads ("all/c", "large/dz_mean", ...).
const std::vector<std::string>& required_layer_datasets();

/// Read /layers of `data_h5`. InputError naming the file and every missing dataset
/// ("data.h5 has no /layers: not a DEM run, or written before layer statistics existed"),
/// or a dataset with the wrong shape.
LayerHistory read_layer_history(const std::string& data_h5);

}  // namespace granrt::calibration
