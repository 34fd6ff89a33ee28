// [channel]: the steady channel of the experiments (`granrt channel`, docs/channel.md). The inlet
// state is the case's [initial] state; the transverse grid and model are [continuum]'s.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_channel_keys(Schema& s) {
  auto& L = s.real("channel.length", 3000.0, "length_unit",
                   "Channel length along the flow (y) from the inlet to the last station (at least one transverse cell)",
                   0.0, 1e9);
  L.min_inclusive = false;
  s.integer("channel.stations", 60, "-",
            "Output stations along the channel, equally spaced after the inlet: c(x, z) fields, diagnostics, plan view",
            1, 100000);
  s.choice("channel.velocity", "profile", {"profile", "uniform"},
           "Speed carrying c downstream: the base flow's v(x, z) of the inlet state, or its area mean (uniform; "
           "then the channel is the periodic run with t = y / v)");
}
}  // namespace granrt
