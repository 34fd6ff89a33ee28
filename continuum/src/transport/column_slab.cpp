// The x-slab of cell columns of one rank and its ghost-column exchange (see transport/column_slab.hpp).
#include "granrt/continuum/transport/column_slab.hpp"

#include <stdexcept>
#include <string>

#include "granrt/errors.hpp"

namespace granrt::continuum {

namespace {
void check_mpi(int rc, const char* call) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI call ") + call + " failed");
}

/// n items over `parts` contiguous parts: n / parts each, one more on the first n % parts.
void split(int n, int parts, std::vector<int>& count, std::vector<int>& first) {
  count.resize(parts);
  first.resize(parts);
  for (int r = 0, at = 0; r < parts; ++r) {
    count[r] = n / parts + (r < n % parts ? 1 : 0);
    first[r] = at;
    at += count[r];
  }
}
/// Per-rank block sizes of an all-to-all and their offsets in the packed buffer.
struct Blocks {
  std::vector<int> counts, displs;
  size_t total = 0;
};
template <class Count>
Blocks blocks_of(int ranks, Count count) {
  Blocks b;
  b.counts.resize(ranks);
  b.displs.resize(ranks);
  for (int r = 0; r < ranks; ++r) {
    b.counts[r] = count(r);
    b.displs[r] = static_cast<int>(b.total);
    b.total += static_cast<size_t>(b.counts[r]);
  }
  return b;
}
}  // namespace

ColumnSlab::ColumnSlab(const diag::Grid& g, MPI_Comm comm, int ghost) : grid_(g), comm_(comm), ghost_(ghost) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  if (g.nx < ghost * size_)
    throw InputError("continuum.nx = " + std::to_string(g.nx) + " columns over " + std::to_string(size_) +
                     " ranks: the distributed transport needs at least " + std::to_string(ghost) +
                     " columns per rank");
  split(g.nx, size_, per_rank_, first_per_rank_);
  first_ = first_per_rank_[rank_];
  columns_ = per_rank_[rank_];
  split(g.nz, size_, rows_per_rank_, first_row_per_rank_);
  first_row_ = first_row_per_rank_[rank_];
  rows_ = rows_per_rank_[rank_];
  ext_.nx = columns_ + 2 * ghost_;
  ext_.nz = g.nz;
  ext_.W = g.dx() * ext_.nx;
  ext_.H = g.H;
}

void ColumnSlab::extend(const double* owned, int rows, std::vector<double>& extended) const {
  const int nxe = ext_.nx;
  extended.resize(static_cast<size_t>(nxe) * rows);
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < columns_; ++c)
      extended[static_cast<size_t>(c + ghost_) + static_cast<size_t>(nxe) * k] =
          owned[static_cast<size_t>(c) + static_cast<size_t>(columns_) * k];
  fill_ghosts(extended, rows);
}

void ColumnSlab::fill_ghosts(std::vector<double>& extended, int rows) const {
  const int nxe = ext_.nx, g = ghost_;
  const size_t n = static_cast<size_t>(g) * rows;
  std::vector<double> to_left(n), to_right(n), from_left(n), from_right(n);
  auto at = [&](int col, int k) -> double& { return extended[static_cast<size_t>(col) + static_cast<size_t>(nxe) * k]; };
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < g; ++c) {
      to_left[c + static_cast<size_t>(g) * k] = at(g + c, k);                  // my first owned columns
      to_right[c + static_cast<size_t>(g) * k] = at(g + columns_ - g + c, k);  // my last owned columns
    }
  const int left = (rank_ + size_ - 1) % size_, right = (rank_ + 1) % size_;
  const int count = static_cast<int>(n);
  // Two tags: with two ranks the left and the right neighbour are the same process.
  check_mpi(MPI_Sendrecv(to_left.data(), count, MPI_DOUBLE, left, 1, from_right.data(), count, MPI_DOUBLE, right, 1,
                         comm_, MPI_STATUS_IGNORE),
            "MPI_Sendrecv(ghost columns to the left)");
  check_mpi(MPI_Sendrecv(to_right.data(), count, MPI_DOUBLE, right, 2, from_left.data(), count, MPI_DOUBLE, left, 2,
                         comm_, MPI_STATUS_IGNORE),
            "MPI_Sendrecv(ghost columns to the right)");
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < g; ++c) {
      at(c, k) = from_left[c + static_cast<size_t>(g) * k];
      at(g + columns_ + c, k) = from_right[c + static_cast<size_t>(g) * k];
    }
}

void ColumnSlab::restrict_to_owned(const std::vector<double>& extended, int rows, double* owned) const {
  const int nxe = ext_.nx;
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < columns_; ++c)
      owned[static_cast<size_t>(c) + static_cast<size_t>(columns_) * k] =
          extended[static_cast<size_t>(c + ghost_) + static_cast<size_t>(nxe) * k];
}

void ColumnSlab::gather(const double* owned, int rows, std::vector<double>& whole) const {
  gather_to(owned, rows, whole, false);
}

void ColumnSlab::gather_to_output_rank(const double* owned, int rows, std::vector<double>& whole) const {
  gather_to(owned, rows, whole, true);
}

void ColumnSlab::gather_to(const double* owned, int rows, std::vector<double>& whole, bool root_only) const {
  std::vector<int> counts(size_), displs(size_);
  for (int r = 0; r < size_; ++r) {
    counts[r] = per_rank_[r] * rows;
    displs[r] = first_per_rank_[r] * rows;
  }
  const bool receives = !root_only || rank_ == kOutputRank;
  std::vector<double> packed(receives ? static_cast<size_t>(grid_.nx) * rows : 0);
  if (root_only)
    check_mpi(MPI_Gatherv(owned, counts[rank_], MPI_DOUBLE, packed.data(), counts.data(), displs.data(), MPI_DOUBLE,
                          kOutputRank, comm_),
              "MPI_Gatherv(slabs)");
  else
    check_mpi(MPI_Allgatherv(owned, counts[rank_], MPI_DOUBLE, packed.data(), counts.data(), displs.data(),
                             MPI_DOUBLE, comm_),
              "MPI_Allgatherv(slabs)");
  if (!receives) {
    whole.clear();
    return;
  }
  whole.resize(packed.size());
  gathered_ += static_cast<long long>(packed.size());
  for (int r = 0; r < size_; ++r)
    for (int k = 0; k < rows; ++k)
      for (int c = 0; c < per_rank_[r]; ++c)
        whole[static_cast<size_t>(first_per_rank_[r] + c) + static_cast<size_t>(grid_.nx) * k] =
            packed[static_cast<size_t>(displs[r]) + c + static_cast<size_t>(per_rank_[r]) * k];
}

void ColumnSlab::gather_records_to_output_rank(const std::vector<double>& mine, std::vector<double>& all) const {
  const bool root = rank_ == kOutputRank;
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(root ? size_ : 0), displs(counts.size());
  check_mpi(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, kOutputRank, comm_), "MPI_Gather(record sizes)");
  size_t total = 0;
  for (size_t r = 0; r < counts.size(); ++r) {
    displs[r] = static_cast<int>(total);
    total += static_cast<size_t>(counts[r]);
  }
  all.assign(total, 0.0);
  check_mpi(MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, kOutputRank,
                        comm_),
            "MPI_Gatherv(records)");
  gathered_ += static_cast<long long>(total);
}

void ColumnSlab::scatter_from_whole(const std::vector<double>& whole, int rows, double* owned) const {
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < columns_; ++c)
      owned[static_cast<size_t>(c) + static_cast<size_t>(columns_) * k] =
          whole[static_cast<size_t>(first_ + c) + static_cast<size_t>(grid_.nx) * k];
}

// Transpose between the column split and the row split: the block of rank s's columns and rank
// r's rows goes from s to r, packed row by row (x fastest) in both directions.
void ColumnSlab::columns_to_rows(const double* owned, std::vector<double>& rows) const {
  // To rank r: my columns of its rows; from rank s: its columns of my rows.
  const Blocks out = blocks_of(size_, [&](int r) { return columns_ * rows_per_rank_[r]; });
  const Blocks in = blocks_of(size_, [&](int s) { return per_rank_[s] * rows_; });
  send_.resize(out.total);
  recv_.resize(in.total);
  size_t q = 0;
  for (int r = 0; r < size_; ++r)
    for (int k = first_row_per_rank_[r]; k < first_row_per_rank_[r] + rows_per_rank_[r]; ++k)
      for (int c = 0; c < columns_; ++c) send_[q++] = owned[static_cast<size_t>(c) + static_cast<size_t>(columns_) * k];
  check_mpi(MPI_Alltoallv(send_.data(), out.counts.data(), out.displs.data(), MPI_DOUBLE, recv_.data(),
                          in.counts.data(), in.displs.data(), MPI_DOUBLE, comm_),
            "MPI_Alltoallv(columns to rows)");
  rows.resize(static_cast<size_t>(grid_.nx) * rows_);
  q = 0;
  for (int s = 0; s < size_; ++s)
    for (int k = 0; k < rows_; ++k)
      for (int c = 0; c < per_rank_[s]; ++c)
        rows[static_cast<size_t>(first_per_rank_[s] + c) + static_cast<size_t>(grid_.nx) * k] = recv_[q++];
}

void ColumnSlab::rows_to_columns(const std::vector<double>& rows, double* owned) const {
  // To rank r: its columns of my rows; from rank s: my columns of its rows.
  const Blocks out = blocks_of(size_, [&](int r) { return per_rank_[r] * rows_; });
  const Blocks in = blocks_of(size_, [&](int s) { return columns_ * rows_per_rank_[s]; });
  send_.resize(out.total);
  recv_.resize(in.total);
  size_t q = 0;
  for (int r = 0; r < size_; ++r)
    for (int k = 0; k < rows_; ++k)
      for (int c = 0; c < per_rank_[r]; ++c)
        send_[q++] = rows[static_cast<size_t>(first_per_rank_[r] + c) + static_cast<size_t>(grid_.nx) * k];
  check_mpi(MPI_Alltoallv(send_.data(), out.counts.data(), out.displs.data(), MPI_DOUBLE, recv_.data(),
                          in.counts.data(), in.displs.data(), MPI_DOUBLE, comm_),
            "MPI_Alltoallv(rows to columns)");
  q = 0;
  for (int s = 0; s < size_; ++s)
    for (int k = first_row_per_rank_[s]; k < first_row_per_rank_[s] + rows_per_rank_[s]; ++k)
      for (int c = 0; c < columns_; ++c) owned[static_cast<size_t>(c) + static_cast<size_t>(columns_) * k] = recv_[q++];
}

}  // namespace granrt::continuum
