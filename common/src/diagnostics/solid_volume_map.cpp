// Map a coarse-grained particle state onto a flow-depth grid by solid volume (solid_volume_map.hpp).
#include "granrt/diagnostics/solid_volume_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granrt::diag {

namespace {
// One source column resampled onto nz equal fractions of its solid volume: the mean large-grain
// fraction of the solids in each fraction (exact for phi, c constant per source cell).
std::vector<double> column_by_solid_fraction(const Field& c, const Field& phi, int i, int nz_target, double* solid) {
  const Grid& g = c.grid;
  std::vector<double> S(static_cast<size_t>(g.nz) + 1, 0.0), L(S.size(), 0.0);  // at the cell bottoms/tops
  for (int k = 0; k < g.nz; ++k) {
    const double p = phi(i, k);
    if (!(p >= 0) || !std::isfinite(p))
      throw std::invalid_argument("map_by_solid_volume: phi(" + std::to_string(i) + ", " + std::to_string(k) +
                                  ") = " + std::to_string(p) + " is not a solid fraction");
    const double ck = std::clamp(c(i, k), 0.0, 1.0);
    S[k + 1] = S[k] + p * g.dz();
    L[k + 1] = L[k] + p * ck * g.dz();
  }
  const double total = S.back();
  if (!(total > 0))
    throw std::invalid_argument("map_by_solid_volume: source column " + std::to_string(i) + " holds no grains");
  *solid = total;
  // L as a function of S: linear between the cell tops, slope c of the cell.
  size_t k = 0;
  auto large_below = [&](double s) {
    while (k + 1 < S.size() - 1 && S[k + 1] < s) ++k;
    const double ck = S[k + 1] > S[k] ? (L[k + 1] - L[k]) / (S[k + 1] - S[k]) : 0.0;
    return L[k] + ck * (std::min(s, S[k + 1]) - S[k]);
  };
  std::vector<double> out(static_cast<size_t>(nz_target));
  double l0 = 0.0;
  for (int m = 0; m < nz_target; ++m) {
    const double l1 = m + 1 == nz_target ? L.back() : large_below(total * (m + 1) / nz_target);
    out[static_cast<size_t>(m)] = std::clamp((l1 - l0) / (total / nz_target), 0.0, 1.0);
    l0 = l1;
  }
  return out;
}
}  // namespace

Field map_by_solid_volume(const Field& c, const Field& phi, const Grid& target) {
  const Grid& g = c.grid;
  if (phi.grid.nx != g.nx || phi.grid.nz != g.nz || c.v.size() != g.size() || phi.v.size() != g.size())
    throw std::invalid_argument("map_by_solid_volume: c and phi are not on one grid");
  if (target.nx < 1 || target.nz < 1 || g.nx < 1 || g.nz < 1)
    throw std::invalid_argument("map_by_solid_volume: empty grid");
  if (std::fabs(target.W - g.W) > 1e-9 * std::max(target.W, g.W))
    throw std::invalid_argument("map_by_solid_volume: source width " + std::to_string(g.W) + " m differs from the target's " +
                                std::to_string(target.W) + " m");
  std::vector<std::vector<double>> cols(static_cast<size_t>(g.nx));
  std::vector<double> solid(static_cast<size_t>(g.nx));
  for (int j = 0; j < g.nx; ++j) cols[j] = column_by_solid_fraction(c, phi, j, target.nz, &solid[j]);
  Field out(target);
  const double dxs = g.W / g.nx, dxt = g.W / target.nx;
  for (int i = 0; i < target.nx; ++i) {
    const double a = i * dxt, b = (i + 1) * dxt;
    const int j0 = std::max(0, static_cast<int>(std::floor(a / dxs)) - 1);
    const int j1 = std::min(g.nx - 1, static_cast<int>(std::ceil(b / dxs)) + 1);
    for (int k = 0; k < target.nz; ++k) {
      double num = 0, den = 0;
      for (int j = j0; j <= j1; ++j) {
        const double o = std::max(0.0, std::min(b, (j + 1) * dxs) - std::max(a, j * dxs));
        num += o * solid[j] * cols[j][static_cast<size_t>(k)];
        den += o * solid[j];
      }
      out(i, k) = std::clamp(num / den, 0.0, 1.0);
    }
  }
  // The target's columns all have the depth H, the source's hold different amounts of grains:
  // the remap carries the large fraction of the whole bed only to that order. Spread the
  // residual over the mixed cells in proportion to c (1 - c) (pure cells stay pure).
  double mean = 0, w = 0;
  for (double x : out.v) mean += x / static_cast<double>(out.v.size()), w += x * (1 - x);
  const double residual = solid_large_fraction(c, phi) - mean;
  if (w > 0)
    for (double& x : out.v) x = std::clamp(x + residual * static_cast<double>(out.v.size()) * x * (1 - x) / w, 0.0, 1.0);
  return out;
}

Field sample_by_solid_height(const Field& f, const Field& phi, double f_bottom, double f_top) {
  const Grid& g = phi.grid;
  const Grid& t = f.grid;
  if (phi.v.size() != g.size() || f.v.size() != t.size() || g.nx < 1 || g.nz < 1 || t.nx < 1 || t.nz < 1)
    throw std::invalid_argument("sample_by_solid_height: empty or inconsistent grid");
  if (std::fabs(t.W - g.W) > 1e-9 * std::max(t.W, g.W))
    throw std::invalid_argument("sample_by_solid_height: source width " + std::to_string(g.W) + " m differs from " +
                                std::to_string(t.W) + " m");
  Field out(g);
  const bool nearest_bottom = std::isnan(f_bottom), nearest_top = std::isnan(f_top);
  std::vector<double> column(static_cast<size_t>(t.nz));
  for (int i = 0; i < g.nx; ++i) {
    // f along the flow-depth coordinate at this source column's x (periodic linear in x).
    const double s = g.x(i) / t.dx() - 0.5;
    const int i0 = static_cast<int>(std::floor(s));
    const double wx = s - i0;
    const int a = ((i0 % t.nx) + t.nx) % t.nx, b = (a + 1) % t.nx;
    for (int m = 0; m < t.nz; ++m) column[static_cast<size_t>(m)] = (1 - wx) * f(a, m) + wx * f(b, m);
    if (nearest_bottom) f_bottom = column.front();
    if (nearest_top) f_top = column.back();
    double total = 0;
    for (int k = 0; k < g.nz; ++k) {
      const double p = phi(i, k);
      if (!(p >= 0) || !std::isfinite(p))
        throw std::invalid_argument("sample_by_solid_height: phi(" + std::to_string(i) + ", " + std::to_string(k) +
                                    ") = " + std::to_string(p) + " is not a solid fraction");
      total += p * g.dz();
    }
    if (!(total > 0)) throw std::invalid_argument("sample_by_solid_height: source column " + std::to_string(i) + " holds no grains");
    double below = 0;
    for (int k = 0; k < g.nz; ++k) {
      const double zeta = std::min(1.0, (below + 0.5 * phi(i, k) * g.dz()) / total);
      below += phi(i, k) * g.dz();
      const double q = zeta * t.nz - 0.5;  // position among f's cell centres
      double v;
      if (zeta >= 1.0) v = f_top;
      else if (q < 0) v = f_bottom + (column.front() - f_bottom) * zeta / (0.5 / t.nz);
      else if (q >= t.nz - 1) v = column.back() + (f_top - column.back()) * (zeta - (t.nz - 0.5) / t.nz) / (0.5 / t.nz);
      else {
        const int m = static_cast<int>(std::floor(q));
        const double wz = q - m;
        v = (1 - wz) * column[static_cast<size_t>(m)] + wz * column[static_cast<size_t>(m + 1)];
      }
      out(i, k) = v;
    }
  }
  return out;
}

double solid_large_fraction(const Field& c, const Field& phi) {
  double num = 0, den = 0;
  for (size_t n = 0; n < c.v.size(); ++n) {
    num += phi.v[n] * std::clamp(c.v[n], 0.0, 1.0);
    den += phi.v[n];
  }
  return den > 0 ? num / den : 0.0;
}

}  // namespace granrt::diag
