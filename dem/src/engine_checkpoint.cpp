// EngineState to and from HDF5 (see engine_checkpoint.hpp): bit-exact, every array as stored.
#include "granrt/dem/engine_checkpoint.hpp"

#include <cstdint>
#include <vector>

#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"

namespace granrt::dem {

namespace {

// Attribute on "/" holding the length of dataset `name` ('/' is not used in attribute names).
std::string count_key(std::string name) {
  for (char& ch : name)
    if (ch == '/') ch = '.';
  return "count" + name;
}

template <class T>
void put(H5File& f, const std::string& name, const std::vector<T>& v) {
  f.write_attribute("/", count_key(name), static_cast<double>(v.size()));
  if (!v.empty()) f.write(name, v, {v.size()});
}

std::size_t count_of(const H5File& f, const std::string& name) {
  return static_cast<std::size_t>(f.read_double_attribute("/", count_key(name)));
}

std::vector<double> get_d(const H5File& f, const std::string& name) {
  return count_of(f, name) ? f.read(name) : std::vector<double>{};
}
std::vector<std::int32_t> get_i(const H5File& f, const std::string& name) {
  return count_of(f, name) ? f.read_int(name) : std::vector<std::int32_t>{};
}
std::vector<std::int64_t> get_l(const H5File& f, const std::string& name) {
  return count_of(f, name) ? f.read_int64(name) : std::vector<std::int64_t>{};
}

// The double arrays of Particles, by name.
template <class P>
auto double_fields(P& p) {
  using V = decltype(&p.x);
  return std::vector<std::pair<const char*, V>>{
      {"x", &p.x},       {"y", &p.y},         {"z", &p.z},         {"vx", &p.vx},
      {"vy", &p.vy},     {"vz", &p.vz},       {"wx", &p.wx},       {"wy", &p.wy},
      {"wz", &p.wz},     {"fx", &p.fx},       {"fy", &p.fy},       {"fz", &p.fz},
      {"tx", &p.tx},     {"ty", &p.ty},       {"tz", &p.tz},       {"radius", &p.radius},
      {"mass", &p.mass}, {"inv_mass", &p.inv_mass}, {"inv_inertia", &p.inv_inertia},
      {"x0", &p.x0},     {"y0", &p.y0},       {"z0", &p.z0},       {"hwx", &p.hwx},
      {"hwy", &p.hwy},   {"hwz", &p.hwz}};
}

}  // namespace

void write_engine_state(H5File& f, const EngineState& s, const std::string& g) {
  const Particles& p = s.particles;
  for (const auto& [name, v] : double_fields(p)) put(f, g + "/particles/" + name, *v);
  put(f, g + "/particles/image_x", p.image_x);
  put(f, g + "/particles/image_y", p.image_y);
  put(f, g + "/particles/id", p.id);
  put(f, g + "/particles/species", std::vector<std::int32_t>(p.species.begin(), p.species.end()));
  put(f, g + "/pairs/first", s.pair_first);
  put(f, g + "/pairs/second", s.pair_second);
  put(f, g + "/pairs/code", std::vector<std::int32_t>(s.pair_code.begin(), s.pair_code.end()));
  put(f, g + "/pairs/xi_x", s.xi_x);
  put(f, g + "/pairs/xi_y", s.xi_y);
  put(f, g + "/pairs/xi_z", s.xi_z);
  put(f, g + "/gravity", std::vector<double>(s.gravity.begin(), s.gravity.end()));
  put(f, g + "/counters",
      std::vector<std::int64_t>{static_cast<std::int64_t>(p.n_moving), s.list_builds, s.sorts, s.last_sort_step,
                                static_cast<std::int64_t>(s.step), static_cast<std::int64_t>(s.prep_steps),
                                s.prepared ? 1 : 0, s.next_id});
  f.write_text(g + "/rng", s.rng_state);
  // Shear-cell lid (shear_lid.hpp); absent for chutes and in checkpoints of earlier versions.
  if (s.lid.active()) {
    const ShearLid& l = s.lid;
    put(f, g + "/lid/range", std::vector<std::int64_t>{static_cast<std::int64_t>(l.begin), static_cast<std::int64_t>(l.end)});
    put(f, g + "/lid/state", std::vector<double>{l.speed, l.w, l.force_z, l.mass, l.area, l.pressure, l.dy, l.dz, l.impulse_z});
  }
}

EngineState read_engine_state(const H5File& f, const std::string& g) {
  if (!f.exists(g + "/counters")) throw InputError("checkpoint has no DEM engine state (" + g + "/counters missing)");
  EngineState s;
  Particles& p = s.particles;
  for (const auto& [name, v] : double_fields(p)) *v = get_d(f, g + "/particles/" + name);
  p.image_x = get_i(f, g + "/particles/image_x");
  p.image_y = get_i(f, g + "/particles/image_y");
  p.id = get_l(f, g + "/particles/id");
  const auto sp = get_i(f, g + "/particles/species");
  p.species.assign(sp.begin(), sp.end());
  const std::size_t n = p.x.size();
  for (const auto& [name, v] : double_fields(p))
    if (v->size() != n) throw InputError(std::string("checkpoint: particle array '") + name + "' has the wrong length");
  if (p.image_x.size() != n || p.image_y.size() != n || p.id.size() != n || p.species.size() != n)
    throw InputError("checkpoint: particle images/ids/species have the wrong length");
  s.pair_first = get_i(f, g + "/pairs/first");
  s.pair_second = get_i(f, g + "/pairs/second");
  const auto code = get_i(f, g + "/pairs/code");
  s.pair_code.assign(code.begin(), code.end());
  s.xi_x = get_d(f, g + "/pairs/xi_x");
  s.xi_y = get_d(f, g + "/pairs/xi_y");
  s.xi_z = get_d(f, g + "/pairs/xi_z");
  const std::size_t np = s.pair_first.size();
  if (s.pair_second.size() != np || s.pair_code.size() != np || s.xi_x.size() != np || s.xi_y.size() != np ||
      s.xi_z.size() != np)
    throw InputError("checkpoint: pair list arrays differ in length");
  const auto gr = get_d(f, g + "/gravity");
  const auto c = get_l(f, g + "/counters");
  if (gr.size() != 3 || c.size() != 8) throw InputError("checkpoint: malformed engine counters");
  s.gravity = {gr[0], gr[1], gr[2]};
  p.n_moving = static_cast<std::size_t>(c[0]);
  if (p.n_moving > n) throw InputError("checkpoint: n_moving exceeds the particle count");
  s.list_builds = c[1];
  s.sorts = c[2];
  s.last_sort_step = c[3];
  s.step = c[4];
  s.prep_steps = c[5];
  s.prepared = c[6] != 0;
  s.next_id = c[7];
  s.rng_state = f.read_text(g + "/rng");
  if (f.exists(g + "/lid/range")) {
    const auto r = get_l(f, g + "/lid/range");
    const auto v = get_d(f, g + "/lid/state");
    if (r.size() != 2 || v.size() != 9 || r[0] < static_cast<std::int64_t>(p.n_moving) || r[1] < r[0] ||
        r[1] > static_cast<std::int64_t>(n) || !(v[3] > 0))
      throw InputError("checkpoint: malformed shear-cell lid state");
    ShearLid& l = s.lid;
    l.begin = static_cast<std::size_t>(r[0]);
    l.end = static_cast<std::size_t>(r[1]);
    l.speed = v[0];
    l.w = v[1];
    l.force_z = v[2];
    l.mass = v[3];
    l.area = v[4];
    l.pressure = v[5];
    l.dy = v[6];
    l.dz = v[7];
    l.impulse_z = v[8];
  }
  return s;
}

}  // namespace granrt::dem
