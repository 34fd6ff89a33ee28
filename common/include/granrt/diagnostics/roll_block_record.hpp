#pragma once
// A block's roll regions (rolls.hpp, RollBlock) as a record of doubles, so that the ranks of a
// distributed run can gather them to one rank in a single message: O(nz + regions) values per block
// where its flow is O(nz columns).
//
// Layout (integers are exact in a double):
//   first, columns, nz, regions, max|psi|, misfit, speed        (kRollBlockHeaderValues)
//   first_column labels (nz), last_column labels (nz)
//   per region: sense, peak, strength, x_centre, z_centre, circulation, cells, columns, lo, hi
//                                                                (kRollRegionValues each)
// Records packed one after another are self-delimiting (nz and regions are in each header).
#include <vector>

#include "granrt/diagnostics/rolls.hpp"

namespace granrt::diag {

constexpr int kRollBlockHeaderValues = 7;
constexpr int kRollRegionValues = 10;

/// The record of one block.
std::vector<double> pack_roll_block(const RollBlock& b);

/// The blocks of records packed one after another. std::invalid_argument if a record is truncated.
std::vector<RollBlock> unpack_roll_blocks(const std::vector<double>& records);

}  // namespace granrt::diag
