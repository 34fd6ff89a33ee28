#pragma once
// Cell list + Verlet pair list with a skin (half list: each pair once, Newton's third law).
//
// Cells are at least as wide as the largest cutoff 2 r_max + skin, so one ring of
// neighbour cells holds every candidate whatever the size ratio or polydispersity.
// A pair (i, j), i < j, i moving, is listed when |r_i - r_j| < r_i + r_j + skin at
// the build. Between builds no particle moves more than skin / 2 (checked by the
// engine), so no contact is missed. Base–base pairs are never listed.
//
// Layout: pairs grouped by their first particle i (CSR: offset[i] .. offset[i + 1]),
// in a fixed order that does not depend on the thread count. The transposed index
// lists, for each particle j, the pairs where j is second, in increasing pair order:
// fixed-order per-particle force sums need both. Along the transposed index the list
// also keeps the pair's first particle and the image code seen from j (8 - code: the
// opposite shift), so that the force pass can evaluate a pair from its second particle's
// side without indirect loads (contact_forces.hpp). Each pair also records its species
// pair code S_first * kNumSpecies + S_second (the coefficient-table index; species are
// fixed between builds), so the force kernel reads it contiguously.
#include <cstdint>
#include <vector>

#include "granrt/dem/particles.hpp"
#include "granrt/dem/periodic_box.hpp"

namespace granrt::dem {

struct CellGrid {
  int nx = 0, ny = 0, nz = 0;
  double wx = 0, wy = 0, wz = 0;  ///< cell widths (m)
  double z_min = 0;               ///< bottom of the cell grid (m)
  std::vector<std::int32_t> start;  ///< ncells + 1 offsets into items
  std::vector<std::int32_t> items;  ///< particle indices grouped by cell (increasing within a cell)
  std::vector<std::int32_t> cell_of;  ///< cell index of every particle
  std::size_t cells() const { return static_cast<std::size_t>(nx) * ny * nz; }
};

class NeighborList {
 public:
  /// Bin all particles (positions already wrapped into the box) into cells of width
  /// at least `min_cell` (m). Throws RunError if fewer than 3 cells fit across x or y.
  static void bin(const Particles& p, const PeriodicBox& box, double min_cell, CellGrid& grid);

  /// Rebuild the pair list from the current (wrapped) positions.
  void build(const Particles& p, const PeriodicBox& box, double skin, double min_cell, int threads);

  /// Install a saved pair list (checkpoint restart): offsets and the transposed index
  /// are recomputed. `first` must be non-decreasing and every first < n_moving.
  void restore(const Particles& p, std::vector<std::int32_t> first, std::vector<std::int32_t> second,
               std::vector<std::uint8_t> code, std::int64_t builds);

  std::size_t pairs() const { return second_.size(); }
  const std::vector<std::int32_t>& first() const { return first_; }
  const std::vector<std::int32_t>& second() const { return second_; }
  const std::vector<std::uint8_t>& shift_code() const { return code_; }
  const std::vector<std::uint8_t>& species_pair() const { return spair_; }  ///< S_first * kNumSpecies + S_second
  const std::vector<std::int64_t>& offset() const { return offset_; }        ///< n_moving + 1
  const std::vector<std::int64_t>& t_offset() const { return t_offset_; }    ///< n + 1
  const std::vector<std::int64_t>& t_pairs() const { return t_pairs_; }
  const std::vector<std::int32_t>& t_first() const { return t_first_; }   ///< first[t_pairs[q]]
  const std::vector<std::uint8_t>& t_code() const { return t_code_; }     ///< 8 - code[t_pairs[q]]
  const CellGrid& grid() const { return grid_; }
  std::int64_t builds() const { return builds_; }
  /// Changes (to a value never used before in the process) whenever the pairs change:
  /// build() and restore().
  std::uint64_t generation() const { return generation_; }

 private:
  void index(const Particles& p);
  CellGrid grid_;
  std::vector<std::int32_t> first_, second_;
  std::vector<std::uint8_t> code_, spair_;
  std::vector<std::int64_t> offset_, t_offset_, t_pairs_;
  std::vector<std::int32_t> t_first_;
  std::vector<std::uint8_t> t_code_;
  std::int64_t builds_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace granrt::dem
