#pragma once
// Read access to a field of the Stokes grid (cells, x-faces or z-faces) held either whole or as a
// window of consecutive columns: a distributed solve hands the operator only the columns its rank
// reads (its own and, for the viscosity, one each side), so no rank keeps an array of the whole
// grid for it (stokes/stokes_operator.hpp).
//
// Values are stored row by row, the window's columns fastest: value(i, j) = values[c + columns j],
// c the window column of the global column i. i is a global column or one of its periodic images
// (-1, nx): c = (i - first) mod nx, so a window of nx columns from column 0 is the whole grid with
// its periodic wrap, and a window starting at first = -1 (the left neighbour of column 0) is read at
// i = -1 or i = nx - 1 alike. A window is read only inside its columns.
#include <vector>

namespace granrt::continuum {

struct ColumnWindow {
  const double* values = nullptr;
  int first = 0;    ///< global column of the window's first column (may be -1)
  int columns = 0;  ///< columns held (row stride)
  int nx = 0;       ///< columns of the whole periodic grid

  /// The whole field of a grid with nx columns (index i + nx j).
  static ColumnWindow whole(const std::vector<double>& v, int nx) { return {v.data(), 0, nx, nx}; }

  int column(int i) const { return ((i - first) % nx + nx) % nx; }
  double operator()(int i, int j) const {
    return values[static_cast<std::size_t>(column(i)) + static_cast<std::size_t>(columns) * static_cast<std::size_t>(j)];
  }
};

}  // namespace granrt::continuum
