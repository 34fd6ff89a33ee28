// Contact history transfer by particle identity: springs xi (m) keyed by
// (lower id, higher id), oriented from the lower id; xi changes sign with the pair order.
#include "granrt/dem/contact_history.hpp"

#include <algorithm>

namespace granrt::dem {

void ContactHistory::reset(std::size_t pairs) {
  xi_x.assign(pairs, 0.0);
  xi_y.assign(pairs, 0.0);
  xi_z.assign(pairs, 0.0);
}

std::vector<ContactHistory::Entry> ContactHistory::collect(const NeighborList& list, const Particles& p) const {
  std::vector<Entry> out;
  const auto& f = list.first();
  const auto& s = list.second();
  for (std::size_t k = 0; k < xi_x.size(); ++k) {
    if (xi_x[k] == 0.0 && xi_y[k] == 0.0 && xi_z[k] == 0.0) continue;
    const std::int64_t a = p.id[f[k]], b = p.id[s[k]];
    if (a < b) out.push_back({a, b, {xi_x[k], xi_y[k], xi_z[k]}});
    else out.push_back({b, a, {-xi_x[k], -xi_y[k], -xi_z[k]}});
  }
  std::sort(out.begin(), out.end(), [](const Entry& u, const Entry& v) {
    return u.id_lo != v.id_lo ? u.id_lo < v.id_lo : u.id_hi < v.id_hi;
  });
  return out;
}

void ContactHistory::assign(const NeighborList& list, const Particles& p, std::vector<Entry> entries) {
  reset(list.pairs());
  if (entries.empty()) return;
  const auto& f = list.first();
  const auto& s = list.second();
  auto less = [](const Entry& u, const Entry& v) { return u.id_lo != v.id_lo ? u.id_lo < v.id_lo : u.id_hi < v.id_hi; };
  for (std::size_t k = 0; k < list.pairs(); ++k) {
    const std::int64_t a = p.id[f[k]], b = p.id[s[k]];
    const bool flip = b < a;
    Entry key{flip ? b : a, flip ? a : b, {0, 0, 0}};
    auto it = std::lower_bound(entries.begin(), entries.end(), key, less);
    if (it == entries.end() || it->id_lo != key.id_lo || it->id_hi != key.id_hi) continue;
    const double sg = flip ? -1.0 : 1.0;
    xi_x[k] = sg * it->xi[0];
    xi_y[k] = sg * it->xi[1];
    xi_z[k] = sg * it->xi[2];
  }
}

std::size_t ContactHistory::active() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < xi_x.size(); ++k) n += (xi_x[k] != 0.0 || xi_y[k] != 0.0 || xi_z[k] != 0.0);
  return n;
}

}  // namespace granrt::dem
