#pragma once
// EngineState <-> HDF5 (DEM checkpoints). Everything the engine needs to
// continue bit-identically, under one group (default "/state"):
//   particles/<field>   every Particles array (doubles as written, no conversion:
//                       x y z vx vy vz wx wy wz fx fy fz tx ty tz radius mass inv_mass
//                       inv_inertia x0 y0 z0 hwx hwy hwz; image_x image_y int32; id int64;
//                       species int32), attribute n_moving
//   pairs/first, pairs/second (int32), pairs/code (int32): the pair list as built (its
//                       order fixes the force summation order)
//   pairs/xi_x, xi_y, xi_z  the tangential springs along the pair list (m)
//   rng                 text: the std::mt19937_64 state
//   attributes          step, prep_steps, list_builds, sorts, last_sort_step, next_id,
//                       prepared, gravity_x/y/z (integers stored as int64 datasets
//                       in "counters" so that no value is rounded through a double)
// Empty arrays are written with a count attribute only (HDF5 zero-size datasets avoided).
#include <string>

#include "granrt/dem/engine_state.hpp"

namespace granrt {
class H5File;
}

namespace granrt::dem {

void write_engine_state(H5File& f, const EngineState& s, const std::string& group = "/state");
/// Throws InputError when the group is missing or inconsistent (damaged checkpoint).
EngineState read_engine_state(const H5File& f, const std::string& group = "/state");

}  // namespace granrt::dem
