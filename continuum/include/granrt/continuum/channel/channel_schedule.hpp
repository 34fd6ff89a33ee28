#pragma once
// The channel march on the shared run loop (run_loop.hpp): its "time" is the downstream distance
// y (m), its end the channel length, its outputs the stations y_s = s L / N (channel.stations,
// exactly as the loop that came before, not a sum of spacings), its checkpoints every
// run.checkpoint_stations stations and every run.checkpoint_wall_s of wall time.
#include "granrt/case.hpp"
#include "granrt/run_loop.hpp"

namespace granrt::continuum {

RunLoop::Schedule channel_schedule(const Case& c);

}  // namespace granrt::continuum
