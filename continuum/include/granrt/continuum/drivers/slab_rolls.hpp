#pragma once
// The rolls of a distributed run's flow without gathering the flow (diagnostics/rolls.hpp, "Blocks
// of columns"): each rank labels the regions of psi in its own columns, with one halo column of u
// and w on each side from its neighbours (the slab's ghost-column exchange) and max|psi| over the
// ranks (one MPI_Allreduce); the output rank gathers the ranks' region records (O(nz + regions)
// values each, diagnostics/roll_block_record.hpp) and joins the regions across the slab boundaries,
// the periodic one from the last rank to the first included.
#include "granrt/continuum/transport/column_slab.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/rolls.hpp"

namespace granrt::continuum {

/// The rolls of the flow whose own columns are u, w (the slab's columns x nz, cell centres), valid
/// on the output rank (the other ranks get a default value). Collective over the slab's ranks.
diag::RollReport slab_rolls(const diag::Field& u, const diag::Field& w, const ColumnSlab& slab,
                            const diag::RollOptions& opt = {});

}  // namespace granrt::continuum
