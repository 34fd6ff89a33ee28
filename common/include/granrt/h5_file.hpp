#pragma once
// HDF5 output (OpenMPI build of HDF5, used serially here) with crash safety:
// the file is written under a temporary name and renamed by close().
#include <cstdint>
#include <string>
#include <vector>

namespace granrt {

class H5File {
 public:
  enum class Mode { Create, Read };
  /// Create: writes to a temp sibling, close() renames to `path`. Read: opens `path`.
  H5File(const std::string& path, Mode mode = Mode::Create);
  ~H5File();  ///< Create mode without close(): the temp file is removed (nothing half-written remains)
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  H5File(H5File&& o) noexcept : id_(o.id_), path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), mode_(o.mode_) { o.id_ = -1; }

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

  std::vector<double> read(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::vector<int32_t> read_int(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::vector<int64_t> read_int64(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::vector<uint64_t> read_uint64(const std::string& name, std::vector<size_t>* dims = nullptr) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  bool exists(const std::string& name) const;

  /// Flush, close and (Create mode) rename into place. Throws RunError on failure.
  void close();

 private:
  void ensure_groups(const std::string& name);
  long long id_ = -1;
  std::string path_, tmp_;
  Mode mode_;
};

/// Read every dataset of a file fully (integrity check used by crash tests).
/// Returns the number of datasets; throws RunError if any read fails.
size_t h5_full_read_check(const std::string& path);

}  // namespace granrt
