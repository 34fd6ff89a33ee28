// Space-time diagram of the depth-averaged concentration.
#include "granrt/diagnostics/spacetime.hpp"

#include <stdexcept>

namespace granrt::diag {

void SpaceTime::add(double t, const std::vector<double>& c_bar) {
  if (!rows_.empty() && c_bar.size() != rows_.front().size())
    throw std::invalid_argument("SpaceTime: row length changed");
  t_.push_back(t);
  rows_.push_back(c_bar);
}

std::vector<double> SpaceTime::flat() const {
  std::vector<double> out;
  out.reserve(rows_.size() * nx());
  for (const auto& r : rows_) out.insert(out.end(), r.begin(), r.end());
  return out;
}

}  // namespace granrt::diag
