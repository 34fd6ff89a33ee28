// A block's roll regions as a record of doubles (roll_block_record.hpp).
#include "granrt/diagnostics/roll_block_record.hpp"

#include <stdexcept>

namespace granrt::diag {

std::vector<double> pack_roll_block(const RollBlock& b) {
  std::vector<double> r = {static_cast<double>(b.first),          static_cast<double>(b.columns),
                           static_cast<double>(b.first_column.size()), static_cast<double>(b.regions.size()),
                           b.sums.max_abs_psi,                    b.sums.misfit,
                           b.sums.speed};
  r.reserve(r.size() + 2 * b.first_column.size() + kRollRegionValues * b.regions.size());
  for (int l : b.first_column) r.push_back(l);
  for (int l : b.last_column) r.push_back(l);
  for (const RegionPart& p : b.regions) {
    const Roll& o = p.roll;
    r.insert(r.end(), {static_cast<double>(o.sense), p.peak, o.strength_m2_s, o.x_centre_m, o.z_centre_m,
                       o.circulation_m2_s, static_cast<double>(o.cells), static_cast<double>(p.columns),
                       static_cast<double>(p.lo), static_cast<double>(p.hi)});
  }
  return r;
}

std::vector<RollBlock> unpack_roll_blocks(const std::vector<double>& records) {
  std::vector<RollBlock> blocks;
  size_t q = 0;
  auto need = [&](size_t n) {
    if (records.size() - q < n) throw std::invalid_argument("roll block record truncated");
  };
  auto as_int = [](double x) { return static_cast<int>(x); };
  while (q < records.size()) {
    need(kRollBlockHeaderValues);
    RollBlock b;
    b.first = as_int(records[q]);
    b.columns = as_int(records[q + 1]);
    const size_t nz = static_cast<size_t>(records[q + 2]), regions = static_cast<size_t>(records[q + 3]);
    b.sums = {records[q + 4], records[q + 5], records[q + 6]};
    q += kRollBlockHeaderValues;
    need(2 * nz + kRollRegionValues * regions);
    for (auto* edge : {&b.first_column, &b.last_column}) {
      edge->resize(nz);
      for (size_t k = 0; k < nz; ++k) (*edge)[k] = as_int(records[q++]);
    }
    b.regions.resize(regions);
    for (RegionPart& p : b.regions) {
      const double* v = &records[q];
      p.roll.sense = as_int(v[0]);
      p.peak = v[1];
      p.roll.strength_m2_s = v[2];
      p.roll.x_centre_m = v[3];
      p.roll.z_centre_m = v[4];
      p.roll.circulation_m2_s = v[5];
      p.roll.cells = as_int(v[6]);
      p.columns = as_int(v[7]);
      p.lo = as_int(v[8]);
      p.hi = as_int(v[9]);
      q += kRollRegionValues;
    }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

}  // namespace granrt::diag
