#pragma once
// LAMMPS data file (atom_style sphere) of a granrt particle state, written by the
// exporter and read back to start granrt from exactly the particles LAMMPS starts from.
//
//   Atoms # sphere      id type diameter density x y z     (m, kg/m^3)
//   Velocities          id vx vy vz wx wy wz                (m/s, rad/s)
// LAMMPS id = granrt id + 1 (LAMMPS ids start at 1); type 1 small, 2 large, 3 base.
// Every real is printed with 17 significant digits, so the text round-trips the
// doubles exactly. x and y are wrapped into [0, W) and [0, L) (as granrt wraps them)
// before writing, so LAMMPS does not remap them (which would change their rounding).
// Contact springs are not part of a data file: a run started from it has all
// tangential springs (pairs and floor) at zero.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "granrt/dem/particles.hpp"

namespace granrt::dem {

class Engine;

struct LammpsBox {
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0, zlo = 0, zhi = 0;  ///< m
};

struct LammpsAtom {
  std::int64_t id = 0;  ///< LAMMPS id (granrt id + 1)
  int type = 1;         ///< 1 small, 2 large, 3 base
  double diameter = 0, density = 0;
  std::array<double, 3> x{}, v{}, w{};
};

struct LammpsData {
  LammpsBox box;
  std::vector<LammpsAtom> atoms;  ///< sorted by id
};

/// LAMMPS type of a granrt species code and back.
int lammps_type(std::int8_t species);
std::int8_t species_of_lammps_type(int type);

/// The engine's particles as LAMMPS atoms (positions wrapped) in the given box.
LammpsData lammps_data_of(const Engine& e, const LammpsBox& box);
/// Data-file text of `d` (header comment first line).
std::string format_lammps_data(const LammpsData& d, const std::string& comment);
/// Parse a data file written by format_lammps_data. Throws InputError naming the file
/// and line on anything it does not understand.
LammpsData read_lammps_data(const std::string& path);
/// Add the atoms to an engine without particles (in id order, so granrt id = LAMMPS id - 1
/// when the engine is fresh). Throws InputError if the engine already holds particles.
void load_lammps_data(Engine& e, const LammpsData& d);

}  // namespace granrt::dem
