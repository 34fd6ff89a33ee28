// Packing samples from the layer history (see packing_samples.hpp).
#include "granrt/calibration/packing_samples.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::calibration {

namespace {

std::pair<double, double> mean_and_error(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  const double n = static_cast<double>(v.size());
  return {m, n > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0};
}

}  // namespace

std::vector<PackingPoint> layer_packing_samples(const DemRunData& run, double pure_phase_c, const SampleOptions& opt,
                                                const PackingSampleOptions& popt) {
  const LayerHistory& L = run.layers;
  const continuum::Material& m = run.material;
  const bool single = run.single_species();
  std::vector<size_t> ks;
  for (size_t k = 0; k < L.n_out; ++k)
    if (L.t[k] >= popt.from_s - 1e-9 && L.t[k] <= popt.until_s + 1e-9) ks.push_back(k);
  const size_t nb = std::max(popt.block_outputs, 1);
  if (ks.size() < nb) {
    std::ostringstream os;
    os << "DEM run '" << run.dir << "': " << ks.size() << " outputs at " << popt.from_s << " <= t <= " << popt.until_s
       << " s, fewer than one block of " << nb << " for the packing samples";
    throw InputError(os.str());
  }
  std::vector<PackingPoint> out;
  for (size_t b = 0; b + nb <= ks.size(); b += nb) {
    const size_t k0 = ks[b], k1 = ks[b + nb - 1] + 1;  // the block's outputs are consecutive
    const CoreLayers core = core_layers(run, k0, k1, opt);
    for (size_t j : core.layers) {
      std::vector<double> c, I, phi, phi_s, phi_l;
      for (size_t k = k0; k < k1; ++k) {
        if (!(L.at("all/count", k, j) > 0)) continue;
        c.push_back(L.at("all/c", k, j));
        I.push_back(layer_inertial_number(L, k, j, opt.normal_stress_pressure));
        phi.push_back(L.at("all/phi", k, j));
        phi_s.push_back(L.at("small/phi", k, j));
        phi_l.push_back(L.at("large/phi", k, j));
      }
      if (phi.size() < nb) continue;  // a layer emptied during the block (the surface moved)
      PackingPoint p;
      p.c = single ? pure_phase_c : mean_and_error(c).first;
      p.I = mean_and_error(I).first;
      std::tie(p.phi, p.phi_err) = mean_and_error(phi);
      p.phi_err = std::max(p.phi_err, 1e-6 * std::abs(p.phi));
      p.density_ratio = m.density_ratio;
      p.rho_star = single ? 0.0 : m.bulk_density(mean_and_error(phi_s).first, mean_and_error(phi_l).first) / m.rho_small;
      std::ostringstream os;
      os << run.dir << " layer " << j << " t " << L.t[k0] << "-" << L.t[k1 - 1] << " s";
      p.origin = os.str();
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace granrt::calibration
