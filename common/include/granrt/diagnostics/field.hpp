#pragma once
// A scalar field on the x–z cell-centred grid shared by DEM coarse-graining
// and the continuum: nx cells across x (periodic, width W), nz cells along z
// (0 <= z <= H). Cell (i, k) has centre ((i + 1/2) W/nx, (k + 1/2) H/nz);
// storage index i + nx k (x fastest).
#include <cstddef>
#include <vector>

namespace granrt::diag {

struct Grid {
  int nx = 0, nz = 0;
  double W = 1.0, H = 1.0;  // metres
  double dx() const { return W / nx; }
  double dz() const { return H / nz; }
  double x(int i) const { return (i + 0.5) * dx(); }
  double z(int k) const { return (k + 0.5) * dz(); }
  size_t size() const { return static_cast<size_t>(nx) * nz; }
  size_t index(int i, int k) const { return static_cast<size_t>(i) + static_cast<size_t>(nx) * k; }
};

/// Column index i taken periodically into [0, n) (x is periodic across the flow).
inline int periodic_column(int i, int n) { return ((i % n) + n) % n; }

struct Field {
  Grid grid;
  std::vector<double> v;
  Field() = default;
  explicit Field(const Grid& g, double value = 0.0) : grid(g), v(g.size(), value) {}
  double& operator()(int i, int k) { return v[grid.index(i, k)]; }
  double operator()(int i, int k) const { return v[grid.index(i, k)]; }
};

}  // namespace granrt::diag
