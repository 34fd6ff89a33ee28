// LAMMPS data file (atom_style sphere) of a granrt particle state (see lammps_data.hpp).
// Units: m, kg/m^3, m/s, rad/s.
#include "granrt/dem/lammps_data.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "granrt/dem/engine.hpp"
#include "granrt/errors.hpp"

namespace granrt::dem {

int lammps_type(std::int8_t species) { return species == kSmall ? 1 : species == kLarge ? 2 : 3; }

std::int8_t species_of_lammps_type(int type) {
  if (type == 1) return kSmall;
  if (type == 2) return kLarge;
  if (type == 3) return kBase;
  throw InputError("LAMMPS data: atom type " + std::to_string(type) + " is not 1 (small), 2 (large) or 3 (base)");
}

LammpsData lammps_data_of(const Engine& e, const LammpsBox& box) {
  Particles p = e.particles();
  wrap_positions(p, e.box());  // the same rounding as granrt's own wrap
  const DemParameters& par = e.parameters();
  LammpsData d;
  d.box = box;
  d.atoms.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    LammpsAtom& a = d.atoms[i];
    a.id = p.id[i] + 1;
    a.type = lammps_type(p.species[i]);
    a.diameter = 2.0 * p.radius[i];
    a.density = par.species[p.species[i]].density;
    a.x = {p.x[i], p.y[i], p.z[i]};
    a.v = {p.vx[i], p.vy[i], p.vz[i]};
    a.w = {p.wx[i], p.wy[i], p.wz[i]};
  }
  std::sort(d.atoms.begin(), d.atoms.end(), [](const LammpsAtom& u, const LammpsAtom& v) { return u.id < v.id; });
  return d;
}

std::string format_lammps_data(const LammpsData& d, const std::string& comment) {
  std::string out;
  char buf[512];
  auto put = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof buf, fmt, args...);
    out += buf;
  };
  out += comment.empty() ? "granrt particle state" : comment;
  out += "\n\n";
  put("%zu atoms\n3 atom types\n\n", d.atoms.size());
  put("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", d.box.xlo, d.box.xhi, d.box.ylo, d.box.yhi,
      d.box.zlo, d.box.zhi);
  out += "Atoms # sphere\n\n";
  for (const LammpsAtom& a : d.atoms)
    put("%lld %d %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(a.id), a.type, a.diameter, a.density, a.x[0],
        a.x[1], a.x[2]);
  out += "\nVelocities\n\n";
  for (const LammpsAtom& a : d.atoms)
    put("%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(a.id), a.v[0], a.v[1], a.v[2], a.w[0],
        a.w[1], a.w[2]);
  return out;
}

LammpsData read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read LAMMPS data file '" + path + "'");
  LammpsData d;
  std::string line;
  std::size_t lineno = 0, natoms = 0;
  auto fail = [&](const std::string& why) {
    throw InputError("LAMMPS data file '" + path + "' line " + std::to_string(lineno) + ": " + why);
  };
  auto strip = [](std::string s) {
    const auto h = s.find('#');
    if (h != std::string::npos) s.erase(h);
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return std::string();
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
  };
  std::getline(in, line);  // comment line
  ++lineno;
  bool have_atoms = false, have_velocities = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string s = strip(line);
    if (s.empty()) continue;
    std::istringstream is(s);
    if (s.find("xlo xhi") != std::string::npos) {
      if (!(is >> d.box.xlo >> d.box.xhi)) fail("bad xlo xhi");
    } else if (s.find("ylo yhi") != std::string::npos) {
      if (!(is >> d.box.ylo >> d.box.yhi)) fail("bad ylo yhi");
    } else if (s.find("zlo zhi") != std::string::npos) {
      if (!(is >> d.box.zlo >> d.box.zhi)) fail("bad zlo zhi");
    } else if (s.find("atom types") != std::string::npos) {
      int nt = 0;
      if (!(is >> nt) || nt != 3) fail("expected 3 atom types");
    } else if (s.find("atoms") != std::string::npos) {
      if (!(is >> natoms)) fail("bad atom count");
    } else if (s == "Atoms" || s == "Velocities") {
      const bool atoms = s == "Atoms";
      if (atoms) d.atoms.resize(natoms);
      std::vector<std::size_t> index;  // Velocities: row of each id
      if (!atoms) {
        if (!have_atoms) fail("Velocities before Atoms");
        index.resize(natoms + 1, natoms);
        for (std::size_t k = 0; k < natoms; ++k) {
          const auto id = d.atoms[k].id;
          if (id < 1 || static_cast<std::size_t>(id) > natoms) fail("atom id out of 1.." + std::to_string(natoms));
          index[static_cast<std::size_t>(id)] = k;
        }
      }
      std::size_t read = 0;
      while (read < natoms && std::getline(in, line)) {
        ++lineno;
        const std::string r = strip(line);
        if (r.empty()) continue;
        std::istringstream rs(r);
        long long id = 0;
        if (atoms) {
          LammpsAtom& a = d.atoms[read];
          if (!(rs >> id >> a.type >> a.diameter >> a.density >> a.x[0] >> a.x[1] >> a.x[2]))
            fail("bad Atoms line (expected id type diameter density x y z)");
          a.id = id;
        } else {
          double v[6];
          if (!(rs >> id >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]))
            fail("bad Velocities line (expected id vx vy vz wx wy wz)");
          if (id < 1 || static_cast<std::size_t>(id) > natoms || index[static_cast<std::size_t>(id)] == natoms)
            fail("unknown atom id " + std::to_string(id));
          LammpsAtom& a = d.atoms[index[static_cast<std::size_t>(id)]];
          a.v = {v[0], v[1], v[2]};
          a.w = {v[3], v[4], v[5]};
        }
        ++read;
      }
      if (read < natoms) fail("section " + s + " ends after " + std::to_string(read) + " of " +
                              std::to_string(natoms) + " atoms");
      (atoms ? have_atoms : have_velocities) = true;
    } else {
      fail("unexpected line '" + s + "'");
    }
  }
  if (!have_atoms) fail("no Atoms section");
  if (!have_velocities) fail("no Velocities section");
  std::sort(d.atoms.begin(), d.atoms.end(), [](const LammpsAtom& u, const LammpsAtom& v) { return u.id < v.id; });
  for (std::size_t k = 0; k < d.atoms.size(); ++k)
    if (d.atoms[k].id != static_cast<std::int64_t>(k + 1))
      throw InputError("LAMMPS data file '" + path + "': atom ids are not 1.." + std::to_string(natoms));
  return d;
}

void load_lammps_data(Engine& e, const LammpsData& d) {
  if (e.particles().size() != 0) throw InputError("load_lammps_data: the engine already holds particles");
  for (const LammpsAtom& a : d.atoms) {
    const std::int8_t s = species_of_lammps_type(a.type);
    e.add_particle(static_cast<Species>(s), 0.5 * a.diameter, a.x, a.v, a.w);
  }
}

}  // namespace granrt::dem
