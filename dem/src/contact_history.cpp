// Contact history transfer by particle identity: springs xi (m) keyed by
// (lower id, higher id), oriented from the lower id; xi changes sign with the pair order.
// assign() finds each entry's pair through the new list's CSR rows (the entries need no order).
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
  return out;
}

void ContactHistory::assign(const NeighborList& list, const Particles& p, std::vector<Entry> entries) {
  reset(list.pairs());
  if (entries.empty()) return;
  const auto& s = list.second();
  const auto& off = list.offset();
  // Particle index of every id: a direct table when the ids are dense (as the engine's
  // counter makes them), else a sorted (id, index) table.
  const std::size_t n = p.size();
  std::int64_t id_min = 0, id_max = -1;
  for (std::size_t i = 0; i < n; ++i) {
    id_min = i == 0 ? p.id[i] : std::min(id_min, p.id[i]);
    id_max = i == 0 ? p.id[i] : std::max(id_max, p.id[i]);
  }
  const bool dense = n > 0 && id_min >= 0 && id_max < static_cast<std::int64_t>(8 * n + 1024);
  std::vector<std::int64_t> where;
  std::vector<std::pair<std::int64_t, std::int64_t>> sorted;
  if (dense) {
    where.assign(static_cast<std::size_t>(id_max) + 1, -1);
    for (std::size_t i = 0; i < n; ++i) where[static_cast<std::size_t>(p.id[i])] = static_cast<std::int64_t>(i);
  } else {
    sorted.resize(n);
    for (std::size_t i = 0; i < n; ++i) sorted[i] = {p.id[i], static_cast<std::int64_t>(i)};
    std::sort(sorted.begin(), sorted.end());
  }
  auto index_of = [&](std::int64_t id) -> std::int64_t {
    if (dense) return id >= 0 && id <= id_max ? where[static_cast<std::size_t>(id)] : -1;
    auto it = std::lower_bound(sorted.begin(), sorted.end(), std::pair<std::int64_t, std::int64_t>{id, -1});
    return it != sorted.end() && it->first == id ? it->second : -1;
  };
  // Each entry's pair is listed under its lower index as first particle: scan that
  // particle's few pairs for the other one. The spring is oriented from the lower id.
  const std::size_t nm = off.empty() ? 0 : off.size() - 1;
  for (const Entry& e : entries) {
    const std::int64_t a = index_of(e.id_lo), b = index_of(e.id_hi);
    if (a < 0 || b < 0) continue;
    const std::int64_t first = std::min(a, b), second = std::max(a, b);
    if (static_cast<std::size_t>(first) >= nm) continue;
    const double sg = first == a ? 1.0 : -1.0;  // first particle has id_lo: as stored, else flipped
    for (std::int64_t k = off[static_cast<std::size_t>(first)]; k < off[static_cast<std::size_t>(first) + 1]; ++k)
      if (s[static_cast<std::size_t>(k)] == second) {
        xi_x[k] = sg * e.xi[0];
        xi_y[k] = sg * e.xi[1];
        xi_z[k] = sg * e.xi[2];
      }
  }
}

std::size_t ContactHistory::active() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < xi_x.size(); ++k) n += (xi_x[k] != 0.0 || xi_y[k] != 0.0 || xi_z[k] != 0.0);
  return n;
}

}  // namespace granrt::dem
