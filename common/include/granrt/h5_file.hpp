#pragma once
// HDF5 output (the OpenMPI build of HDF5) with crash safety: the file is written under a
// temporary name and renamed by close().
//
// Collective files (H5File(path, comm) over more than one rank, MPI-IO): every rank calls every
// method in the same order with the same names. A cell field split in x-slabs of columns is
// written by write_columns, each rank its own block of the same dataset; any other dataset and
// every attribute carry the values of the comm's rank 0 (sizes and values are broadcast from it).
// Write errors are kept until close(), where the ranks agree on them: either every rank's file is
// renamed into place or none is and every rank throws the same RunError, so no rank is left
// waiting in a collective call and no half-written file gets its final name.
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace granrt {

/// The columns [first, first + columns) of a field of `rows` x nx values stored row by row
/// (index i + nx k, x fastest): one rank's x-slab, or the whole field (first 0, columns nx).
struct ColumnBlock {
  int rows = 0, nx = 0, first = 0, columns = 0;
  static ColumnBlock whole(int rows, int nx) { return {rows, nx, 0, nx}; }
  bool is_whole() const { return first == 0 && columns == nx; }
  size_t size() const { return static_cast<size_t>(rows) * static_cast<size_t>(columns); }
};

class H5File {
 public:
  enum class Mode { Create, Read };
  /// Create: writes to a temp sibling, close() renames to `path`. Read: opens `path`.
  H5File(const std::string& path, Mode mode = Mode::Create);
  /// Create collectively over comm (one temporary name, chosen by rank 0); a comm of one rank
  /// makes the same file as H5File(path).
  H5File(const std::string& path, MPI_Comm comm);
  ~H5File();  ///< Create mode without close(): the temp file is removed (nothing half-written remains)
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  H5File(H5File&& o) noexcept
      : id_(o.id_), path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), mode_(o.mode_), comm_(o.comm_), rank_(o.rank_),
        error_(std::move(o.error_)) {
    o.id_ = -1;
  }
  bool collective() const { return comm_ != MPI_COMM_NULL; }

  /// Write a dataset (row-major, dims outermost first). Groups in `name` are created.
  void write(const std::string& name, const std::vector<double>& data, const std::vector<size_t>& dims);
  void write(const std::string& name, const std::vector<int32_t>& data, const std::vector<size_t>& dims);
  void write(const std::string& name, const std::vector<int64_t>& data, const std::vector<size_t>& dims);
  void write(const std::string& name, const std::vector<uint64_t>& data, const std::vector<size_t>& dims);
  /// A text of any length as a 1D byte dataset (attributes are limited to 64 KiB).
  void write_text(const std::string& name, const std::string& text);
  std::string read_text(const std::string& name) const;
  void write_attribute(const std::string& object, const std::string& name, const std::string& value);
  void write_attribute(const std::string& object, const std::string& name, double value);

  /// This rank's block of a cell field whose dataset has dimensions `dims` (rows x nx values in
  /// all: (rows, nx), or one dimension of rows nx). Collective files: every rank its own block.
  void write_columns(const std::string& name, const std::vector<double>& block, const ColumnBlock& b,
                     const std::vector<size_t>& dims);
  /// The block of columns b of such a dataset (a hyperslab: nothing else is read).
  std::vector<double> read_columns(const std::string& name, const ColumnBlock& b) const;
  /// Rank 0's `value` on every rank of a collective file (what a condition on rank-0-only data
  /// must be when it decides which datasets exist); `value` itself otherwise.
  bool rank0_decides(bool value) const;

  std::vector<double> read(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::vector<int32_t> read_int(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::vector<int64_t> read_int64(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::vector<uint64_t> read_uint64(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  bool exists(const std::string& name) const;
  /// The dimensions of a dataset (InputError if there is none).
  std::vector<size_t> dims(const std::string& name) const;

  /// Flush, close and (Create mode) rename into place. Throws RunError on failure.
  void close();

 private:
  void ensure_groups(const std::string& name);
  void create_serial();
  void close_collective();
  /// Throw (serial) or keep for close() (collective) a write error.
  void fail(const std::string& what);
  long long id_ = -1;
  std::string path_, tmp_;
  Mode mode_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // set for a collective file over more than one rank
  int rank_ = 0;
  std::string error_;  // the first write error of a collective file
};

/// Read every dataset of a file fully (integrity check used by crash tests).
/// Returns the number of datasets; throws RunError if any read fails.
size_t h5_full_read_check(const std::string& path);

}  // namespace granrt
