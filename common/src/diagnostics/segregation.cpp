// Segregation index and depth/horizontal averages (model.md §3).
#include "granrt/diagnostics/segregation.hpp"

#include <cmath>
#include <stdexcept>

namespace granrt::diag {

void SpeciesMoments::add(double solid, double c, double z) {
  const double large = solid * c, small = solid * (1.0 - c);
  vl += large;
  vs += small;
  zl += large * z;
  zs += small * z;
}

double SpeciesMoments::index(double H) const {
  if (vl <= 0 || vs <= 0) return 0.0;  // one species absent: no segregation to measure
  return 2.0 * (zl / vl - zs / vs) / H;
}

SpeciesMoments species_moments(const Field& c, const Field* phi) {
  const Grid& g = c.grid;
  SpeciesMoments m;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) m.add(phi ? (*phi)(i, k) : 1.0, c(i, k), g.z(k));  // solid volume per cell (up to dx dz)
  return m;
}

double segregation_index(const Field& c, const Field* phi) { return species_moments(c, phi).index(c.grid.H); }

std::vector<double> column_segregation_index(const Field& c, const Field* phi) {
  const Grid& g = c.grid;
  std::vector<SpeciesMoments> m(static_cast<size_t>(g.nx));
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) m[static_cast<size_t>(i)].add(phi ? (*phi)(i, k) : 1.0, c(i, k), g.z(k));
  std::vector<double> si(static_cast<size_t>(g.nx));
  for (int i = 0; i < g.nx; ++i) si[static_cast<size_t>(i)] = m[static_cast<size_t>(i)].index(g.H);
  return si;
}

double segregation_index(const std::vector<double>& z, const std::vector<double>& volume,
                         const std::vector<bool>& is_large, double H) {
  if (z.size() != volume.size() || z.size() != is_large.size())
    throw std::invalid_argument("segregation_index: array sizes differ");
  double vl = 0, vs = 0, zl = 0, zs = 0;
  for (size_t p = 0; p < z.size(); ++p) {
    if (is_large[p]) {
      vl += volume[p];
      zl += volume[p] * z[p];
    } else {
      vs += volume[p];
      zs += volume[p] * z[p];
    }
  }
  if (vl <= 0 || vs <= 0) return 0.0;
  return 2.0 * (zl / vl - zs / vs) / H;
}

std::vector<double> depth_average(const Field& c, const Field* phi) {
  const Grid& g = c.grid;
  std::vector<double> out(static_cast<size_t>(g.nx), 0.0);
  for (int i = 0; i < g.nx; ++i) {
    double num = 0, den = 0;
    for (int k = 0; k < g.nz; ++k) {
      const double w = phi ? (*phi)(i, k) : 1.0;
      num += w * c(i, k);
      den += w;
    }
    out[static_cast<size_t>(i)] = den > 0 ? num / den : 0.0;
  }
  return out;
}

std::vector<double> horizontal_average(const Field& f) {
  const Grid& g = f.grid;
  std::vector<double> out(static_cast<size_t>(g.nz), 0.0);
  for (int k = 0; k < g.nz; ++k) {
    double s = 0;
    for (int i = 0; i < g.nx; ++i) s += f(i, k);
    out[static_cast<size_t>(k)] = s / g.nx;
  }
  return out;
}

double lateral_rms(const std::vector<double>& c_bar) {
  if (c_bar.empty()) return 0.0;
  double mean = 0;
  for (double v : c_bar) mean += v;
  mean /= static_cast<double>(c_bar.size());
  double s = 0;
  for (double v : c_bar) s += (v - mean) * (v - mean);
  return std::sqrt(s / static_cast<double>(c_bar.size()));
}

}  // namespace granrt::diag
