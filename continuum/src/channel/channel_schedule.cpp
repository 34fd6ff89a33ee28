// When the channel march records stations and checkpoints (channel/channel_schedule.hpp).
#include "granrt/continuum/channel/channel_schedule.hpp"

namespace granrt::continuum {

RunLoop::Schedule channel_schedule(const Case& c) {
  RunLoop::Schedule s;
  s.t_end = c.length_m("channel.length");
  s.outputs = c.integer("channel.stations");
  s.output_interval = s.t_end / static_cast<double>(s.outputs);
  const long long every = c.integer("run.checkpoint_stations");
  s.checkpoint_interval = every > 0 ? s.output_interval * static_cast<double>(every) : 0.0;
  s.checkpoint_wall_s = c.real("run.checkpoint_wall_s");
  s.progress_interval_s = c.real("run.progress_interval_s");
  return s;
}

}  // namespace granrt::continuum
