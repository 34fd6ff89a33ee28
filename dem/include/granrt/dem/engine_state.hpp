#pragma once
// Everything a DEM run needs to continue bit-identically from a checkpoint: the
// particle arrays (including the forces of the current step, the floor springs and the
// positions at the last list build), the pair list exactly as built (its order fixes
// the force summation order), the contact springs, counters, gravity, the RNG state and the shear-cell lid.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "granrt/dem/particles.hpp"
#include "granrt/dem/shear_lid.hpp"

namespace granrt::dem {

struct EngineState {
  Particles particles;
  std::vector<std::int32_t> pair_first, pair_second;
  std::vector<std::uint8_t> pair_code;
  std::vector<double> xi_x, xi_y, xi_z;
  std::int64_t list_builds = 0, sorts = 0, last_sort_step = 0;
  long long step = 0;          ///< steps since t = 0
  long long prep_steps = 0;    ///< settling steps before t = 0
  bool prepared = false;       ///< t = 0 reached (gravity tilted)
  std::array<double, 3> gravity{0, 0, 0};
  std::string rng_state;
  std::int64_t next_id = 0;
  ShearLid lid;                ///< shear cell only (inactive for chutes)
};

}  // namespace granrt::dem
