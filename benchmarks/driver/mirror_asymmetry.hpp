#pragma once
// Departure from mirror symmetry x -> W - x of a field on the cell grid (cell i <-> nx - 1 - i),
// measured against the field's own lateral structure: for a mirror-symmetric start of a model whose
// operators all commute with the reflection, the ratio stays at round-off and solver tolerance
// (docs/verification.md, Symmetry).
#include <algorithm>
#include <cmath>

#include "granrt/diagnostics/field.hpp"

namespace granrt::benchmarks {

struct MirrorAsymmetry {
  double asymmetry = 0;          ///< max |f(x) - f(W - x)|
  double lateral_deviation = 0;  ///< max |f - row mean|: the structure that has to stay symmetric
  double ratio() const { return lateral_deviation > 0 ? asymmetry / lateral_deviation : 0.0; }
};

inline MirrorAsymmetry mirror_asymmetry(const diag::Field& f) {
  const diag::Grid& g = f.grid;
  MirrorAsymmetry m;
  for (int k = 0; k < g.nz; ++k) {
    double mean = 0;
    for (int i = 0; i < g.nx; ++i) mean += f.v[g.index(i, k)] / g.nx;
    for (int i = 0; i < g.nx; ++i) {
      const double a = f.v[g.index(i, k)], b = f.v[g.index(g.nx - 1 - i, k)];
      m.asymmetry = std::max(m.asymmetry, std::fabs(a - b));
      m.lateral_deviation = std::max(m.lateral_deviation, std::fabs(a - mean));
    }
  }
  return m;
}

}  // namespace granrt::benchmarks
