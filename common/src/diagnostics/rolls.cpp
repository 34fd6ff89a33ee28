// Streamfunction, vorticity and convection rolls of the transverse flow (equations in rolls.hpp).
#include "granrt/diagnostics/rolls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granrt::diag {

namespace {

void check_same_grid(const Field& u, const Field& w) {
  const Grid &a = u.grid, &b = w.grid;
  if (a.nx != b.nx || a.nz != b.nz || a.W != b.W || a.H != b.H || u.v.size() != a.size() || w.v.size() != b.size())
    throw std::invalid_argument("rolls: u and w must be on the same grid");
}

// Offset (in cells, |s| <= 1/2) and value of the extremum of the parabola through (-1, fm), (0, f0), (1, fp).
void parabola(double fm, double f0, double fp, double& s, double& value) {
  const double curv = fm - 2.0 * f0 + fp;
  s = 0;
  value = f0;
  if (curv == 0) return;
  s = std::clamp(0.5 * (fm - fp) / curv, -0.5, 0.5);
  value = f0 + 0.5 * (fp - fm) * s + 0.5 * curv * s * s;
}

// psi at the cell centres of column i of u (into psi, same grid); returns the column's flux psi(x_i, H).
double integrate_column(const Field& u, int i, double dz, Field& psi) {
  double below = 0;  // psi at the bottom of cell k
  for (int k = 0; k < u.grid.nz; ++k) {
    const double above = below + u(i, k) * dz;
    psi(i, k) = 0.5 * (below + above);
    below = above;
  }
  return below;
}

// The residual's terms of cell (i, k): (w + dpsi/dx)^2, dpsi/dx the central difference between the
// columns left and right of i, and the squared speed.
void add_residual_terms(const Field& psi, const Field& u, const Field& w, int left, int i, int right, int k, double dx,
                        double& misfit, double& speed) {
  const double dpsi_dx = (psi(right, k) - psi(left, k)) / (2.0 * dx);
  const double r = w(i, k) + dpsi_dx;
  misfit += r * r;
  speed += u(i, k) * u(i, k) + w(i, k) * w(i, k);
}

// omega = dw/dx - du/dz at cell (i, k), dw/dx between the columns left and right of i.
double vorticity_at(const Field& u, const Field& w, int left, int i, int right, int k, double dx, double dz) {
  const int nz = u.grid.nz;
  const double dw_dx = (w(right, k) - w(left, k)) / (2.0 * dx);
  double du_dz = 0;
  if (nz >= 3) {
    if (k == 0) du_dz = (-3.0 * u(i, 0) + 4.0 * u(i, 1) - u(i, 2)) / (2.0 * dz);
    else if (k == nz - 1) du_dz = (3.0 * u(i, k) - 4.0 * u(i, k - 1) + u(i, k - 2)) / (2.0 * dz);
    else du_dz = (u(i, k + 1) - u(i, k - 1)) / (2.0 * dz);
  } else if (nz == 2) {
    du_dz = (u(i, 1) - u(i, 0)) / dz;
  }
  return dw_dx - du_dz;
}

// The distinct columns of a joined region from its parts' (block, first, last, count): parts in
// different blocks touch different columns; several parts in one block (joined through another
// block) may share columns, and there each is an interval (a block that is not the whole grid is not
// periodic).
struct ColumnSpan {
  size_t block = 0;
  int lo = 0, hi = 0, count = 0;
};
int distinct_columns(std::vector<ColumnSpan> spans) {
  std::sort(spans.begin(), spans.end(),
            [](const ColumnSpan& a, const ColumnSpan& b) { return a.block != b.block ? a.block < b.block : a.lo < b.lo; });
  int n = 0;
  for (size_t a = 0; a < spans.size();) {
    size_t e = a + 1;
    while (e < spans.size() && spans[e].block == spans[a].block) ++e;
    if (e == a + 1) {
      n += spans[a].count;
    } else {
      int lo = spans[a].lo, hi = spans[a].hi;
      for (size_t q = a + 1; q < e; ++q) {
        if (spans[q].lo > hi) {  // no shared column: the interval so far is closed
          n += hi - lo + 1;
          lo = spans[q].lo;
          hi = spans[q].hi;
        } else {
          hi = std::max(hi, spans[q].hi);
        }
      }
      n += hi - lo + 1;
    }
    a = e;
  }
  return n;
}

}  // namespace

Streamfunction streamfunction(const Field& u, const Field& w) {
  check_same_grid(u, w);
  const Grid& g = u.grid;
  Streamfunction s;
  s.psi = Field(g);
  s.column_flux.assign(static_cast<size_t>(g.nx), 0.0);
  const double dz = g.dz(), dx = g.dx();
  for (int i = 0; i < g.nx; ++i) s.column_flux[static_cast<size_t>(i)] = integrate_column(u, i, dz, s.psi);
  double mis = 0, speed = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      add_residual_terms(s.psi, u, w, periodic_column(i - 1, g.nx), i, periodic_column(i + 1, g.nx), k, dx, mis, speed);
  s.residual = speed > 0 ? std::sqrt(mis / speed) : 0.0;
  return s;
}

Field vorticity(const Field& u, const Field& w) {
  check_same_grid(u, w);
  const Grid& g = u.grid;
  Field om(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      om(i, k) = vorticity_at(u, w, periodic_column(i - 1, g.nx), i, periodic_column(i + 1, g.nx), k, g.dx(), g.dz());
  return om;
}

BlockFlow block_flow(const Grid& whole, int first, Field u_halo, Field w_halo) {
  const Grid& h = u_halo.grid;
  if (h.nx < 3 || h.nx - 2 > whole.nx || h.nz != whole.nz || w_halo.grid.nx != h.nx || w_halo.grid.nz != h.nz ||
      u_halo.v.size() != h.size() || w_halo.v.size() != h.size() || first < 0 || first + h.nx - 2 > whole.nx)
    throw std::invalid_argument("rolls: a block's u, w must be its columns and one halo column each side, within the grid");
  BlockFlow f;
  f.whole = whole;
  f.first = first;
  f.psi = Field(h);
  for (int c = 0; c < h.nx; ++c) integrate_column(u_halo, c, whole.dz(), f.psi);
  f.u = std::move(u_halo);
  f.w = std::move(w_halo);
  return f;
}

BlockFlow block_of(const Field& u, const Field& w, int first, int columns) {
  check_same_grid(u, w);
  const Grid& g = u.grid;
  if (columns < 1 || first < 0 || first + columns > g.nx) throw std::invalid_argument("rolls: a block's columns must be within the grid");
  Grid h = g;
  h.nx = columns + 2;
  h.W = g.dx() * h.nx;
  Field uh(h), wh(h);
  for (int k = 0; k < g.nz; ++k)
    for (int c = -1; c <= columns; ++c) {
      const int i = periodic_column(first + c, g.nx);
      uh(c + 1, k) = u(i, k);
      wh(c + 1, k) = w(i, k);
    }
  return block_flow(g, first, std::move(uh), std::move(wh));
}

StreamfunctionSums streamfunction_sums(const BlockFlow& f) {
  StreamfunctionSums s;
  const int n = f.columns();
  for (int k = 0; k < f.whole.nz; ++k)
    for (int c = 1; c <= n; ++c) {
      s.max_abs_psi = std::max(s.max_abs_psi, std::fabs(f.psi(c, k)));
      add_residual_terms(f.psi, f.u, f.w, c - 1, c, c + 1, k, f.whole.dx(), s.misfit, s.speed);
    }
  return s;
}

RollBlock label_roll_regions(const BlockFlow& f, const StreamfunctionSums& own, double max_abs_psi,
                             const RollOptions& opt) {
  const Grid& g = f.whole;
  const int n = f.columns(), nz = g.nz;
  RollBlock b;
  b.first = f.first;
  b.columns = n;
  b.sums = own;
  b.first_column.assign(static_cast<size_t>(nz), -1);
  b.last_column.assign(static_cast<size_t>(nz), -1);
  if (!(max_abs_psi > opt.absolute_floor_m2_s)) return b;
  const double neutral = opt.neutral_fraction * max_abs_psi;
  const double cell_area = g.dx() * g.dz();
  const bool periodic = n == g.nx;  // the whole grid: its x-neighbours wrap within the block
  // Own cell (c, k) is halo-grid cell (c + 1, k); labels index c + n k.
  auto psi = [&](int c, int k) { return f.psi(c + 1, k); };
  auto sign_of = [&](int c, int k) { return psi(c, k) > neutral ? 1 : (psi(c, k) < -neutral ? -1 : 0); };
  std::vector<int> label(static_cast<size_t>(n) * nz, -1);
  std::vector<int> stack;
  // Label the regions of one sign (4-connected) by flood fill.
  for (int k0 = 0; k0 < nz; ++k0)
    for (int c0 = 0; c0 < n; ++c0) {
      const size_t j0 = static_cast<size_t>(c0) + static_cast<size_t>(n) * k0;
      const int sgn = sign_of(c0, k0);
      if (sgn == 0 || label[j0] >= 0) continue;
      const int id = static_cast<int>(b.regions.size());
      RegionPart part;
      Roll& r = part.roll;
      r.sense = sgn;
      int best_c = c0, best_k = k0;
      double best = 0;
      std::vector<char> column(static_cast<size_t>(n), 0);
      stack.assign(1, static_cast<int>(j0));
      label[j0] = id;
      while (!stack.empty()) {
        const size_t j = static_cast<size_t>(stack.back());
        stack.pop_back();
        const int c = static_cast<int>(j % static_cast<size_t>(n)), k = static_cast<int>(j / static_cast<size_t>(n));
        ++r.cells;
        column[static_cast<size_t>(c)] = 1;
        r.circulation_m2_s += vorticity_at(f.u, f.w, c, c + 1, c + 2, k, g.dx(), g.dz()) * cell_area;
        if (sgn * psi(c, k) > best) {
          best = sgn * psi(c, k);
          best_c = c;
          best_k = k;
        }
        const int right = c + 1 < n ? c + 1 : (periodic ? 0 : -1), left = c > 0 ? c - 1 : (periodic ? n - 1 : -1);
        const int nc[4] = {right, left, c, c};
        const int nk[4] = {k, k, k + 1, k - 1};
        for (int q = 0; q < 4; ++q) {
          if (nc[q] < 0 || nk[q] < 0 || nk[q] >= nz) continue;
          const size_t jn = static_cast<size_t>(nc[q]) + static_cast<size_t>(n) * nk[q];
          if (label[jn] < 0 && sign_of(nc[q], nk[q]) == sgn) {
            label[jn] = id;
            stack.push_back(static_cast<int>(jn));
          }
        }
      }
      // Centre: the extremum cell, refined by parabolas in x (through the halo at the block's edges)
      // and in z (interior rows).
      const double f0 = psi(best_c, best_k);
      double sx = 0, vx = f0, sz = 0, vz = f0;
      if (g.nx >= 3) parabola(psi(best_c - 1, best_k), f0, psi(best_c + 1, best_k), sx, vx);
      if (best_k > 0 && best_k < nz - 1) parabola(psi(best_c, best_k - 1), f0, psi(best_c, best_k + 1), sz, vz);
      r.strength_m2_s = f0 + (vx - f0) + (vz - f0);
      double x = g.x(f.first + best_c) + sx * g.dx();
      x = std::fmod(x, g.W);
      if (x < 0) x += g.W;
      r.x_centre_m = x;
      r.z_centre_m = g.z(best_k) + sz * g.dz();
      part.peak = best;
      for (int c = 0; c < n; ++c)
        if (column[static_cast<size_t>(c)]) {
          if (part.columns == 0) part.lo = f.first + c;
          part.hi = f.first + c;
          ++part.columns;
        }
      b.regions.push_back(part);
    }
  for (int k = 0; k < nz; ++k) {
    b.first_column[static_cast<size_t>(k)] = label[static_cast<size_t>(n) * k];
    b.last_column[static_cast<size_t>(k)] = label[static_cast<size_t>(n - 1) + static_cast<size_t>(n) * k];
  }
  return b;
}

RollReport merge_rolls(std::vector<RollBlock> blocks, int nx, const RollOptions& opt) {
  std::stable_sort(blocks.begin(), blocks.end(), [](const RollBlock& a, const RollBlock& b) { return a.first < b.first; });
  if (blocks.empty()) throw std::invalid_argument("rolls: no blocks to merge");
  const size_t nz = blocks.front().first_column.size();
  std::vector<size_t> offset(blocks.size());
  size_t parts = 0;
  int at = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const RollBlock& k = blocks[b];
    if (k.first != at || k.columns < 1 || k.first_column.size() != nz || k.last_column.size() != nz)
      throw std::invalid_argument("rolls: the blocks must be contiguous columns covering the grid, with nz edge labels each");
    for (const auto* edge : {&k.first_column, &k.last_column})
      for (int l : *edge)
        if (l < -1 || l >= static_cast<int>(k.regions.size())) throw std::invalid_argument("rolls: a block's edge label is not one of its regions");
    at += k.columns;
    offset[b] = parts;
    parts += k.regions.size();
  }
  if (at != nx) throw std::invalid_argument("rolls: the blocks cover " + std::to_string(at) + " of " + std::to_string(nx) + " columns");
  // max|psi| and the residual over the grid.
  StreamfunctionSums all;
  for (const auto& k : blocks) {
    all.max_abs_psi = std::max(all.max_abs_psi, k.sums.max_abs_psi);
    all.misfit += k.sums.misfit;
    all.speed += k.sums.speed;
  }
  const double residual = all.speed > 0 ? std::sqrt(all.misfit / all.speed) : 0.0;
  if (!(all.max_abs_psi > opt.absolute_floor_m2_s)) return roll_report({}, residual);

  // Join the parts that touch across a block boundary through cells of one sign (union-find; the
  // root is the smallest part id, so a joined region comes in the order of its first part).
  std::vector<size_t> parent(parts);
  for (size_t p = 0; p < parts; ++p) parent[p] = p;
  auto find = [&](size_t p) {
    while (parent[p] != p) p = parent[p] = parent[parent[p]];
    return p;
  };
  for (size_t b = 0; b < blocks.size(); ++b) {
    const size_t e = (b + 1) % blocks.size();
    const RollBlock &left = blocks[b], &right = blocks[e];
    for (size_t k = 0; k < nz; ++k) {
      const int a = left.last_column[k], c = right.first_column[k];
      if (a < 0 || c < 0) continue;
      if (left.regions[static_cast<size_t>(a)].roll.sense != right.regions[static_cast<size_t>(c)].roll.sense) continue;
      const size_t ra = find(offset[b] + static_cast<size_t>(a)), rc = find(offset[e] + static_cast<size_t>(c));
      if (ra < rc) parent[rc] = ra;
      else if (rc < ra) parent[ra] = rc;
    }
  }
  // Each joined region: the extremum of its parts (the first part's on a tie), the sums of the rest.
  std::vector<size_t> joined_of(parts, 0);
  std::vector<RegionPart> joined;
  std::vector<std::vector<ColumnSpan>> spans;
  for (size_t b = 0; b < blocks.size(); ++b)
    for (size_t q = 0; q < blocks[b].regions.size(); ++q) {
      const size_t id = offset[b] + q, root = find(id);
      const RegionPart& p = blocks[b].regions[q];
      if (root == id) {
        joined_of[id] = joined.size();
        joined.push_back(p);
        spans.push_back({{b, p.lo, p.hi, p.columns}});
        continue;
      }
      const size_t j = joined_of[root];
      RegionPart& r = joined[j];
      r.roll.circulation_m2_s += p.roll.circulation_m2_s;
      r.roll.cells += p.roll.cells;
      if (p.peak > r.peak) {
        r.peak = p.peak;
        r.roll.strength_m2_s = p.roll.strength_m2_s;
        r.roll.x_centre_m = p.roll.x_centre_m;
        r.roll.z_centre_m = p.roll.z_centre_m;
      }
      spans[j].push_back({b, p.lo, p.hi, p.columns});
    }
  // A region through every column has open streamlines (a drift or shear layer): no roll. Keep the
  // regions strong enough to be rolls.
  std::vector<Roll> kept;
  for (size_t j = 0; j < joined.size(); ++j) {
    if (distinct_columns(spans[j]) >= nx) continue;
    if (std::fabs(joined[j].roll.strength_m2_s) > opt.min_strength_fraction * all.max_abs_psi) kept.push_back(joined[j].roll);
  }
  return roll_report(std::move(kept), residual);
}

RollReport find_rolls(const Field& u, const Field& w, const RollOptions& opt) {
  const BlockFlow f = block_of(u, w, 0, u.grid.nx);
  const StreamfunctionSums s = streamfunction_sums(f);
  return merge_rolls({label_roll_regions(f, s, s.max_abs_psi, opt)}, u.grid.nx, opt);
}

RollReport roll_report(std::vector<Roll> rolls, double residual) {
  RollReport rep;
  rep.residual = residual;
  std::sort(rolls.begin(), rolls.end(), [](const Roll& a, const Roll& b) { return a.x_centre_m < b.x_centre_m; });
  rep.rolls = std::move(rolls);
  for (const auto& r : rep.rolls) rep.max_strength_m2_s = std::max(rep.max_strength_m2_s, std::fabs(r.strength_m2_s));
  const size_t n = rep.rolls.size();
  rep.alternating = n >= 2;
  for (size_t a = 0; a < n && rep.alternating; ++a)
    if (rep.rolls[a].sense == rep.rolls[(a + 1) % n].sense) rep.alternating = false;
  return rep;
}

}  // namespace granrt::diag
