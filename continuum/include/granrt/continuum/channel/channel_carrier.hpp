#pragma once
// The downslope speed that carries the concentration along the steady channel (docs/channel.md).
//
// Steady channel, y along the flow from the inlet, periodic x (wide-channel approximation):
//   v(x, z) dc/dy + div(c u) + d/dz(w_s c (1 - c)) = div(D grad c)
// i.e. the periodic model's dc/dt with d/dt -> v d/dy. The transverse problem is marched in y with
// the integrator's per-cell rate weight omega = 1/v (transport/imex_integrator.hpp):
//   dc/dy = (1/v) [E(c) + I(c)]
// Conserved to round-off: the large-grain flux Q = sum v c dx dz (m^3/s), because sum E = sum I = 0.
//
// v is the base flow of the inlet state (continuum.base_flow, column mu(I) or full 2D), frozen along
// the channel: a y-dependent v would need a y-momentum and continuity balance (div u != 0) that the
// transverse Stokes problem does not carry. The closures (w_s, D, the viscosity) still follow the
// local c, exactly as in the periodic model.
//   velocity = "profile": v(x, z) of the inlet base flow at the cell centres.
//   velocity = "uniform": its area mean V = sum v dx dz / (W H) in every cell (the same volume
//                         flux); then c(y) is the periodic run's c(t = y / V) (verification limit).
// v -> 0 at the rough base: the no-slip base flow has v(0) = 0, but the first cell centre sits at
// z = dz/2 where v ~ gammadot_base dz/2 > 0 for any slope above the stopping angle. No floor is
// applied (a floor would change the conserved flux): a cell with v <= 0 or a non-finite v is an
// InputError naming the slope key. The smallest v sets the march's explicit step,
// dy <= cfl v_min dz / (w_s + w) (transport/transport_operator.hpp), so the cost grows like v_mean / v_min.
// Cost: one base-flow evaluation. Run: `granrt channel CASE.toml --set channel.velocity=uniform|profile`
// (channel/channel_run.hpp); tests: tests/continuum/test_channel_weight.cpp, test_channel.cpp.
#include <string>
#include <vector>

#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

enum class ChannelVelocity { profile, uniform };

/// channel.velocity of a case: "profile" or "uniform".
ChannelVelocity channel_velocity_kind(const std::string& name);

struct ChannelCarrier {
  diag::Grid grid;
  ChannelVelocity kind = ChannelVelocity::profile;
  std::vector<double> v;  ///< carrier speed per cell, m/s (> 0)
  double v_mean = 0;      ///< area mean of the inlet base flow's v, m/s
  double v_min = 0, v_max = 0;  ///< over the cells of `v`, m/s

  /// The integrator's rate weight 1/v per cell (s/m).
  std::vector<double> rate_weight() const;
  /// Large-grain flux sum v c dx dz (m^3/s).
  double large_flux(const std::vector<double>& c) const;
};

/// The carrier of the inlet state c_inlet (cells) from the case's base flow. InputError if the base
/// flow has v <= 0 or a non-finite v in some cell.
ChannelCarrier channel_carrier(const BaseFlow& base, const std::vector<double>& c_inlet, ChannelVelocity kind);

}  // namespace granrt::continuum
