// Streamfunction, vorticity and convection rolls of the transverse flow (equations in rolls.hpp).
#include "granrt/diagnostics/rolls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

}  // namespace

Streamfunction streamfunction(const Field& u, const Field& w) {
  check_same_grid(u, w);
  const Grid& g = u.grid;
  Streamfunction s;
  s.psi = Field(g);
  s.column_flux.assign(static_cast<size_t>(g.nx), 0.0);
  const double dz = g.dz(), dx = g.dx();
  for (int i = 0; i < g.nx; ++i) {
    double below = 0;  // psi at the bottom of cell k
    for (int k = 0; k < g.nz; ++k) {
      const double above = below + u(i, k) * dz;
      s.psi(i, k) = 0.5 * (below + above);
      below = above;
    }
    s.column_flux[static_cast<size_t>(i)] = below;
  }
  double mis = 0, speed = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double dpsi_dx = (s.psi(periodic_column(i + 1, g.nx), k) - s.psi(periodic_column(i - 1, g.nx), k)) / (2.0 * dx);
      const double r = w(i, k) + dpsi_dx;
      mis += r * r;
      speed += u(i, k) * u(i, k) + w(i, k) * w(i, k);
    }
  s.residual = speed > 0 ? std::sqrt(mis / speed) : 0.0;
  return s;
}

Field vorticity(const Field& u, const Field& w) {
  check_same_grid(u, w);
  const Grid& g = u.grid;
  Field om(g);
  const double dz = g.dz(), dx = g.dx();
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double dw_dx = (w(periodic_column(i + 1, g.nx), k) - w(periodic_column(i - 1, g.nx), k)) / (2.0 * dx);
      double du_dz = 0;
      if (g.nz >= 3) {
        if (k == 0) du_dz = (-3.0 * u(i, 0) + 4.0 * u(i, 1) - u(i, 2)) / (2.0 * dz);
        else if (k == g.nz - 1) du_dz = (3.0 * u(i, k) - 4.0 * u(i, k - 1) + u(i, k - 2)) / (2.0 * dz);
        else du_dz = (u(i, k + 1) - u(i, k - 1)) / (2.0 * dz);
      } else if (g.nz == 2) {
        du_dz = (u(i, 1) - u(i, 0)) / dz;
      }
      om(i, k) = dw_dx - du_dz;
    }
  return om;
}

RollReport find_rolls(const Field& u, const Field& w, const RollOptions& opt) {
  const Streamfunction sf = streamfunction(u, w);
  const Grid& g = u.grid;
  const Field& psi = sf.psi;
  RollReport rep;
  rep.residual = sf.residual;
  double pmax = 0;
  for (double p : psi.v) pmax = std::max(pmax, std::fabs(p));
  if (!(pmax > opt.absolute_floor_m2_s)) return rep;
  const double neutral = opt.neutral_fraction * pmax;
  const Field om = vorticity(u, w);
  const double cell_area = g.dx() * g.dz();

  // Label the regions of one sign (4-connected, periodic in x) by flood fill.
  std::vector<int> label(g.size(), -1);
  std::vector<int> stack;
  int next_label = 0;
  auto sign_of = [&](size_t j) { return psi.v[j] > neutral ? 1 : (psi.v[j] < -neutral ? -1 : 0); };
  for (int k0 = 0; k0 < g.nz; ++k0)
    for (int i0 = 0; i0 < g.nx; ++i0) {
      const size_t j0 = g.index(i0, k0);
      const int sgn = sign_of(j0);
      if (sgn == 0 || label[j0] >= 0) continue;
      const int id = next_label++;
      Roll r;
      r.sense = sgn;
      int best_i = i0, best_k = k0;
      double best = 0;
      std::vector<char> column(static_cast<size_t>(g.nx), 0);
      stack.assign(1, static_cast<int>(j0));
      label[j0] = id;
      while (!stack.empty()) {
        const size_t j = static_cast<size_t>(stack.back());
        stack.pop_back();
        const int i = static_cast<int>(j % static_cast<size_t>(g.nx)), k = static_cast<int>(j / static_cast<size_t>(g.nx));
        ++r.cells;
        column[static_cast<size_t>(i)] = 1;
        r.circulation_m2_s += om.v[j] * cell_area;
        if (sgn * psi.v[j] > best) {
          best = sgn * psi.v[j];
          best_i = i;
          best_k = k;
        }
        const int ni[4] = {periodic_column(i + 1, g.nx), periodic_column(i - 1, g.nx), i, i};
        const int nk[4] = {k, k, k + 1, k - 1};
        for (int q = 0; q < 4; ++q) {
          if (nk[q] < 0 || nk[q] >= g.nz) continue;
          const size_t jn = g.index(ni[q], nk[q]);
          if (label[jn] < 0 && sign_of(jn) == sgn) {
            label[jn] = id;
            stack.push_back(static_cast<int>(jn));
          }
        }
      }
      // Centre: the extremum cell, refined by parabolas in x (periodic) and in z (interior rows).
      const double f0 = psi(best_i, best_k);
      double sx = 0, vx = f0, sz = 0, vz = f0;
      if (g.nx >= 3) parabola(psi(periodic_column(best_i - 1, g.nx), best_k), f0, psi(periodic_column(best_i + 1, g.nx), best_k), sx, vx);
      if (best_k > 0 && best_k < g.nz - 1) parabola(psi(best_i, best_k - 1), f0, psi(best_i, best_k + 1), sz, vz);
      r.strength_m2_s = f0 + (vx - f0) + (vz - f0);
      double x = g.x(best_i) + sx * g.dx();
      x = std::fmod(x, g.W);
      if (x < 0) x += g.W;
      r.x_centre_m = x;
      r.z_centre_m = g.z(best_k) + sz * g.dz();
      // A region through every column has open streamlines (a drift or shear layer): no roll.
      const bool spans = std::all_of(column.begin(), column.end(), [](char c) { return c != 0; });
      if (!spans) rep.rolls.push_back(r);
    }
  // Keep the regions strong enough to be rolls.
  std::vector<Roll> kept;
  for (const auto& r : rep.rolls)
    if (std::fabs(r.strength_m2_s) > opt.min_strength_fraction * pmax) kept.push_back(r);
  return roll_report(std::move(kept), sf.residual);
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
