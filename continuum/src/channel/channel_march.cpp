// The channel march's checkpoint (channel/channel_march.hpp): the continuum's layout, plus the
// surface rows of the plan view.
#include "granrt/continuum/channel/channel_march.hpp"

#include "granrt/checkpoint.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

void ChannelMarch::write(H5File& f) const {
  f.write("/state/c", c, {c.size()});
  f.write_attribute("/state", "dt", dy);
  f.write_attribute("/state", "steps", static_cast<double>(steps));
  f.write_attribute("/state", "stokes_solves", static_cast<double>(stokes_solves));
  f.write_text("/series/csv", series.csv());
  f.write("/spacetime/t", spacetime.times(), {spacetime.times().size()});
  f.write("/spacetime/c_bar", spacetime.flat(), {spacetime.rows().size(), spacetime.nx()});
  const size_t nx = spacetime.nx();
  f.write("/channel/c_surface", surface, {nx ? surface.size() / nx : 0, nx});
}

ChannelMarch ChannelMarch::read(const std::string& path, const Case& c, const diag::Grid& g) {
  H5File f = open_checkpoint(path, c, "channel");
  auto damaged = [&](const std::string& what) {
    return InputError("--restart '" + path + "': damaged channel checkpoint (" + what + ")");
  };
  ChannelMarch m;
  if (!f.exists("/state/c") || f.dims("/state/c") != std::vector<size_t>{g.size()})
    throw InputError("--restart '" + path + "': checkpoint grid does not match the case grid");
  m.c = f.read("/state/c");
  m.y = f.read_double_attribute("/", "time");
  m.dy = f.read_double_attribute("/state", "dt");
  m.steps = static_cast<long>(f.read_double_attribute("/state", "steps"));
  m.stokes_solves = static_cast<long>(f.read_double_attribute("/state", "stokes_solves"));
  m.series = TimeSeries::from_csv(f.read_text("/series/csv"));
  if (!m.series.has("y") || m.series.rows() == 0) throw damaged("no station series");
  m.station_y = m.series.column("y");
  std::vector<size_t> dims;
  const auto flat = f.read("/spacetime/c_bar", &dims);
  const auto ys = f.read("/spacetime/t");
  if (dims.size() != 2 || dims[0] != ys.size() || dims[0] != m.station_y.size() || dims[1] != static_cast<size_t>(g.nx))
    throw damaged("/spacetime");
  m.spacetime = diag::SpaceTime(g.W);
  for (size_t r = 0; r < dims[0]; ++r)
    m.spacetime.add(ys[r], std::vector<double>(flat.begin() + static_cast<long>(r * dims[1]),
                                               flat.begin() + static_cast<long>((r + 1) * dims[1])));
  m.surface = f.read("/channel/c_surface");
  if (m.surface.size() != m.station_y.size() * static_cast<size_t>(g.nx)) throw damaged("/channel/c_surface");
  return m;
}

}  // namespace granrt::continuum
