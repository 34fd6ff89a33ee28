#pragma once
// Periodic spatial re-sort of the moving particles in memory (cache locality of the
// pair kernel): moving particles are ordered by x cell fastest, then y cell, then z in
// quarter-cell sub-layers (particle_sort.cpp says why), stably, so the order is a
// deterministic function of the positions. Identities, springs (contact history is carried
// by identity) and every per-particle field move along.
#include <cstddef>
#include <vector>

#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/particles.hpp"

namespace granrt::dem {

/// Order of the moving particles by cell of `grid` (binned from the same positions).
std::vector<std::size_t> spatial_order(const Particles& p, const CellGrid& grid);

}  // namespace granrt::dem
