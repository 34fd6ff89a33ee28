#pragma once
// Per-pair tangential spring xi (m) of the Cundall–Strack law, stored along the pair
// list. xi is the accumulated tangential displacement of the first particle relative
// to the second, kept in the contact plane (rotated onto it each step by the
// tangential law). It is zero for pairs not in contact.
//
// Across neighbour-list rebuilds, particle re-sorts and periodic wraps the springs are
// carried by particle identity: before a rebuild every non-zero spring is keyed by
// (lower id, higher id) and oriented as seen from the lower id (xi -> -xi when the
// lower id is second); after the rebuild each new pair looks its key up.
#include <cstdint>
#include <vector>

#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/particles.hpp"

namespace granrt::dem {

class ContactHistory {
 public:
  struct Entry {
    std::int64_t id_lo, id_hi;
    double xi[3];  ///< as seen from id_lo
  };

  std::vector<double> xi_x, xi_y, xi_z;  ///< one per listed pair

  /// Resize to the list, all springs zero.
  void reset(std::size_t pairs);
  /// Key every non-zero spring by particle identity (call before a rebuild or re-sort).
  std::vector<Entry> collect(const NeighborList& list, const Particles& p) const;
  /// Assign springs to a freshly built list from collected entries (ids, not indices).
  void assign(const NeighborList& list, const Particles& p, std::vector<Entry> entries);
  /// Number of non-zero springs.
  std::size_t active() const;
};

}  // namespace granrt::dem
