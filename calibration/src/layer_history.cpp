// Reading data.h5 /layers (see layer_history.hpp).
#include "granrt/calibration/layer_history.hpp"

#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"

namespace granrt::calibration {

const std::vector<std::string>& required_layer_datasets() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> r;
    for (const char* g : {"small", "large", "all"})
      for (const char* q : {"count", "phi", "dx_mean", "dz_mean", "msd_x", "msd_z", "p", "tau", "shear_rate"})
        r.push_back(std::string(g) + "/" + q);
    for (const char* q : {"c", "mu", "inertial_number", "szz"}) r.push_back(std::string("all/") + q);
    return r;
  }();
  return v;
}

LayerHistory read_layer_history(const std::string& data_h5) {
  LayerHistory h;
  h.path = data_h5;
  H5File f(data_h5, H5File::Mode::Read);
  std::string missing;
  for (const char* d : {"/layers/t", "/layers/interval_s", "/layers/z"})
    if (!f.exists(d)) missing += std::string(" ") + d;
  for (const auto& gq : required_layer_datasets())
    if (!f.exists("/layers/" + gq)) missing += " /layers/" + gq;
  if (!missing.empty()) {
    const bool none = !f.exists("/layers/t");
    throw InputError("DEM run data '" + data_h5 + "': " +
                     (none ? std::string("no /layers statistics (not a DEM run, or written by a granrt dem without "
                                         "layer statistics); missing:")
                           : std::string("incomplete /layers statistics; missing:")) +
                     missing);
  }
  h.t = f.read("/layers/t");
  h.interval = f.read("/layers/interval_s");
  h.z = f.read("/layers/z");
  h.n_out = h.t.size();
  h.n_layers = h.z.size();
  h.thickness = h.n_layers > 1 ? h.z[1] - h.z[0] : 0.0;
  try {
    h.thickness = f.read_double_attribute("/layers", "thickness_m");
  } catch (const std::exception&) {
    // older files: spacing of the layer centres
  }
  try {
    h.phi_method = f.read_string_attribute("/layers", "phi_method");
  } catch (const std::exception&) {
    // written before the attribute existed
  }
  if (h.interval.size() != h.n_out)
    throw InputError("DEM run data '" + data_h5 + "': /layers/interval_s has " + std::to_string(h.interval.size()) +
                     " values for " + std::to_string(h.n_out) + " outputs");
  std::vector<std::string> to_read = required_layer_datasets();
  // Optional: the mean velocities (the transverse viscosity fit needs all/vx and says so if absent).
  for (const char* gq : {"all/vx", "all/vy", "all/vz"})
    if (f.exists(std::string("/layers/") + gq)) to_read.push_back(gq);
  for (const auto& gq : to_read) {
    std::vector<size_t> dims;
    auto v = f.read("/layers/" + gq, &dims);
    if (dims.size() != 2 || dims[0] != h.n_out || dims[1] != h.n_layers)
      throw InputError("DEM run data '" + data_h5 + "': /layers/" + gq + " is not " + std::to_string(h.n_out) + " x " +
                       std::to_string(h.n_layers));
    h.data[gq] = std::move(v);
  }
  return h;
}

}  // namespace granrt::calibration
