#pragma once
// The x-slab of cell columns one MPI rank owns in a distributed `granrt continuum` run.
//
// The nx columns of the periodic x-z grid are split into P contiguous slabs, rank r owning
// columns [first, first + columns) with columns = nx / P, one more on the first nx % P ranks (the
// split PETSc's DMStag makes by default; the Stokes grid is told this very split,
// stokes/stokes_solver.hpp, so a rank's concentration, density and face velocities are its own).
//
// Ghost columns: the transport stencils reach two columns to each side (the MUSCL reconstruction of
// an x-face uses the two cells upwind of it and one downwind), so a rank works on its *extended*
// grid: its slab with `ghost` columns on each side, copied from the periodic neighbours (rank r - 1
// and r + 1 modulo P). The extended grid is a diag::Grid of columns + 2 ghost columns with the
// global dx, so the serial finite-volume operator, closures and column base flow run on it
// unchanged; only the results on the owned columns are used (the outermost ghost cells see the
// grid's own periodic wrap, which is wrong but never reaches an owned cell).
//
// Rows: line solves along x (transport/diffusion_preconditioner.hpp) need whole periodic rows, so the
// nz cell rows are split over the ranks too (rank r: rows [first_row, first_row + rows_owned), same
// rule as the columns) and columns_to_rows / rows_to_columns transpose a cell field between the two
// splits (one all-to-all).
//
// Layout of a field with `rows` rows (cells: nz; z-faces: nz + 1): owned, index (i - first) +
// columns k; extended, index (i - first + ghost) + (columns + 2 ghost) k.
#include <mpi.h>

#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

class ColumnSlab {
 public:
  static constexpr int kTransportGhost = 2;  ///< columns of the MUSCL reconstruction's reach

  /// The slab of this rank of `comm` for grid g. InputError if a rank would own fewer than
  /// `ghost` columns (its neighbours' ghosts must come from one rank each).
  ColumnSlab(const diag::Grid& g, MPI_Comm comm, int ghost = kTransportGhost);

  const diag::Grid& grid() const { return grid_; }  ///< the whole grid
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int ranks() const { return size_; }
  int first() const { return first_; }      ///< first owned column
  int columns() const { return columns_; }  ///< owned columns
  int ghost() const { return ghost_; }
  size_t owned_cells() const { return static_cast<size_t>(columns_) * grid_.nz; }
  int first_row() const { return first_row_; }  ///< first cell row of this rank's whole rows
  int rows_owned() const { return rows_; }      ///< whole rows this rank holds after columns_to_rows
  /// Owned cells (index (i - first) + columns k) -> this rank's whole rows (index i + nx (k -
  /// first_row)). Collective.
  void columns_to_rows(const double* owned, std::vector<double>& rows) const;
  /// The inverse of columns_to_rows. Collective.
  void rows_to_columns(const std::vector<double>& rows, double* owned) const;
  /// Columns owned by each rank, in rank order (what the Stokes grid is split by).
  const std::vector<int>& columns_per_rank() const { return per_rank_; }

  /// The owned columns with `ghost` columns each side, same dx and dz.
  const diag::Grid& extended_grid() const { return ext_; }
  /// Extended-grid column of the global column i (owned or ghost).
  int extended_column(int i) const { return i - first_ + ghost_; }

  /// Owned values (rows x columns) -> extended array with the ghost columns filled from the
  /// neighbours. Collective over comm.
  void extend(const double* owned, int rows, std::vector<double>& extended) const;
  /// Fill the ghost columns of an extended array whose owned columns are set. Collective.
  void fill_ghosts(std::vector<double>& extended, int rows) const;
  /// The owned columns of an extended array.
  void restrict_to_owned(const std::vector<double>& extended, int rows, double* owned) const;
  /// The whole field (rows x nx, index i + nx k) on every rank from each rank's owned values.
  /// Collective; only where every rank needs the whole field.
  void gather(const double* owned, int rows, std::vector<double>& whole) const;
  /// The same on the output rank only (the rank that writes the run directory, launch.hpp); the
  /// other ranks get an empty `whole`. Collective; for the output rank's diagnostics.
  void gather_to_output_rank(const double* owned, int rows, std::vector<double>& whole) const;
  static constexpr int kOutputRank = 0;
  /// Each rank's record (any length) on the output rank, concatenated in rank order; the other ranks
  /// get an empty `all`. Collective; for the small per-rank summaries of the output diagnostics.
  void gather_records_to_output_rank(const std::vector<double>& mine, std::vector<double>& all) const;
  /// The values this rank has received in gathers so far, records included (zero on a rank that
  /// never gathers): how much of the whole field it was handed, for the run's summary and its tests.
  long long gathered_values() const { return gathered_; }
  bool is_output_rank() const { return rank_ == kOutputRank; }
  /// This rank's owned values out of the whole field (index i + nx k).
  void scatter_from_whole(const std::vector<double>& whole, int rows, double* owned) const;

 private:
  diag::Grid grid_, ext_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1, first_ = 0, columns_ = 0, ghost_ = 0, first_row_ = 0, rows_ = 0;
  std::vector<int> per_rank_, first_per_rank_, rows_per_rank_, first_row_per_rank_;
  void gather_to(const double* owned, int rows, std::vector<double>& whole, bool root_only) const;

  mutable std::vector<double> send_, recv_;  // transpose buffers
  mutable long long gathered_ = 0;
};

}  // namespace granrt::continuum
