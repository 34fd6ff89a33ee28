// The channel's carrier speed (see channel/channel_carrier.hpp).
#include "granrt/continuum/channel/channel_carrier.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::continuum {

ChannelVelocity channel_velocity_kind(const std::string& name) {
  if (name == "profile") return ChannelVelocity::profile;
  if (name == "uniform") return ChannelVelocity::uniform;
  throw InputError("channel.velocity = '" + name + "': expected \"profile\" or \"uniform\"");
}

std::vector<double> ChannelCarrier::rate_weight() const {
  std::vector<double> w(v.size());
  for (size_t j = 0; j < v.size(); ++j) w[j] = 1.0 / v[j];
  return w;
}

double ChannelCarrier::large_flux(const std::vector<double>& c) const {
  double q = 0;
  for (size_t j = 0; j < v.size(); ++j) q += v[j] * c[j];
  return q * grid.dx() * grid.dz();
}

ChannelCarrier channel_carrier(const BaseFlow& base, const std::vector<double>& c_inlet, ChannelVelocity kind) {
  BaseFlowState st;
  base.compute(c_inlet, st);
  const diag::Grid& g = base.grid();
  double sum = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double v = st.v[g.index(i, k)];
      if (!(v > 0.0) || !std::isfinite(v)) {
        std::ostringstream os;
        os << "the channel needs a downslope speed v > 0 in every cell, but the " << base.name()
           << " base flow of the inlet state has v = " << v << " m/s in cell (i = " << i << ", k = " << k
           << ", z = " << g.z(k) << " m); raise geometry.theta_deg above the stopping angle or refine the base flow";
        throw InputError(os.str());
      }
      sum += v;
    }
  ChannelCarrier cr;
  cr.grid = g;
  cr.kind = kind;
  cr.v_mean = sum / static_cast<double>(g.size());
  if (kind == ChannelVelocity::uniform) cr.v.assign(g.size(), cr.v_mean);
  else cr.v = st.v;
  const auto [lo, hi] = std::minmax_element(cr.v.begin(), cr.v.end());
  cr.v_min = *lo;
  cr.v_max = *hi;
  return cr;
}

}  // namespace granrt::continuum
