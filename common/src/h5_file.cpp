// HDF5 output via the C API of the OpenMPI HDF5 build: serial files, and collective ones over
// MPI-IO (h5_file.hpp).
#include "granrt/h5_file.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>

#include "granrt/atomic_file.hpp"
#include "granrt/errors.hpp"
#include "granrt/fault_injection.hpp"

namespace granrt {

namespace {
struct QuietErrors {
  // HDF5 prints its own error stack to stderr; we report errors ourselves.
  QuietErrors() {
    // No HDF5 clean-up at exit: after a failed close (disk full) it would crash the process
    // that already reported the error; every file we open is closed explicitly.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const QuietErrors quiet_errors;

hid_t hid(long long id) { return static_cast<hid_t>(id); }

// Rank 0's values on every rank of comm (HDF5 wants the same metadata from every rank).
std::string rank0_string(MPI_Comm comm, std::string s) {
  unsigned long long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  s.resize(n);
  if (n) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
  return s;
}
std::vector<size_t> rank0_dims(MPI_Comm comm, const std::vector<size_t>& dims) {
  std::vector<unsigned long long> d(dims.begin(), dims.end());
  unsigned long long n = d.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  d.resize(n);
  if (n) MPI_Bcast(d.data(), static_cast<int>(n), MPI_UNSIGNED_LONG_LONG, 0, comm);
  return std::vector<size_t>(d.begin(), d.end());
}

// Create dataset `name` (dims) and write `n` values of `data` into the part of it `select` picks
// (every rank of a collective file its own part; the calls are collective).
template <class Select>
herr_t write_selection(hid_t file, const std::string& name, hid_t type, const std::vector<size_t>& dims,
                       const void* data, size_t n, Select select) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = -1;
  if (ds >= 0) {
    const hsize_t m = std::max<hsize_t>(n, 1);
    hid_t mem = H5Screate_simple(1, &m, nullptr);
    if (n == 0) H5Sselect_none(mem);
    hid_t part = H5Scopy(space);
    st = select(part);
    hid_t xfer = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE);
    if (st >= 0) st = H5Dwrite(ds, type, mem, part, xfer, data);
    H5Pclose(xfer);
    H5Sclose(part);
    H5Sclose(mem);
    H5Dclose(ds);
  }
  H5Sclose(space);
  return st;
}

// The columns of block b in a dataset space of rows x nx values: (rows, nx) or one dimension.
herr_t select_columns(hid_t space, const ColumnBlock& b) {
  if (b.columns == 0 || b.rows == 0) return H5Sselect_none(space);
  if (H5Sget_simple_extent_ndims(space) == 2) {
    const hsize_t start[2] = {0, static_cast<hsize_t>(b.first)};
    const hsize_t count[2] = {static_cast<hsize_t>(b.rows), static_cast<hsize_t>(b.columns)};
    return H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  }
  // Row k's block starts at first + nx k: rows blocks of `columns` values, nx apart.
  const hsize_t start = static_cast<hsize_t>(b.first), stride = static_cast<hsize_t>(b.nx),
                count = static_cast<hsize_t>(b.rows), block = static_cast<hsize_t>(b.columns);
  return H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, &stride, &count, &block);
}

void check_block(const std::string& name, size_t n, const ColumnBlock& b, const std::vector<size_t>& dims) {
  size_t total = 1;
  for (auto x : dims) total *= x;
  const bool shape = dims.size() == 1 || (dims.size() == 2 && dims[0] == static_cast<size_t>(b.rows) &&
                                          dims[1] == static_cast<size_t>(b.nx));
  if (!shape || total != static_cast<size_t>(b.rows) * static_cast<size_t>(b.nx) || n != b.size() || b.first < 0 ||
      b.first + b.columns > b.nx)
    throw std::logic_error("HDF5 columns " + name + ": the block does not fit the dataset");
}
}  // namespace

H5File::H5File(const std::string& path, Mode mode) : path_(path), mode_(mode) {
  if (mode == Mode::Create) {
    create_serial();
  } else {
    if (!std::filesystem::exists(path)) throw InputError("HDF5 file '" + path + "' does not exist");
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) throw InputError("cannot open HDF5 file '" + path + "' (not HDF5 or damaged)");
    id_ = f;
  }
}

H5File::H5File(const std::string& path, MPI_Comm comm) : path_(path), mode_(Mode::Create) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1) {
    create_serial();
    return;
  }
  MPI_Comm_rank(comm, &rank_);
  comm_ = comm;
  tmp_ = rank0_string(comm, rank_ == 0 ? temp_path_for(path) : std::string());
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  hid_t f = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  int ok = f >= 0 ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
  if (!ok) {
    if (rank_ == 0) std::remove(tmp_.c_str());
    throw RunError("cannot create HDF5 file " + path + " (collectively over " + std::to_string(size) + " ranks)");
  }
  id_ = f;
}

void H5File::create_serial() {
  tmp_ = temp_path_for(path_);
  hid_t f = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw RunError("cannot create HDF5 file " + path_);
  id_ = f;
}

void H5File::fail(const std::string& what) {
  if (!collective()) throw RunError(what);
  if (error_.empty()) error_ = what + " (rank " + std::to_string(rank_) + ")";
}

H5File::~H5File() {
  if (id_ >= 0 && collective()) {
    // Closing is collective, and the other ranks may be elsewhere (this rank is unwinding alone):
    // the handle is left to the end of the job, the temporary file removed.
    id_ = -1;
    if (rank_ == 0) std::remove(tmp_.c_str());
    return;
  }
  if (id_ >= 0) {
    H5Fclose(hid(id_));
    id_ = -1;
    if (mode_ == Mode::Create) std::remove(tmp_.c_str());
  }
}

void H5File::ensure_groups(const std::string& name) {
  size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos) {
    const std::string g = name.substr(0, pos);
    if (g.empty() || g == "/") continue;
    if (H5Lexists(hid(id_), g.c_str(), H5P_DEFAULT) <= 0) {
      hid_t gid = H5Gcreate2(hid(id_), g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (gid < 0) {
        fail("HDF5: cannot create group " + g + " in " + path_);
        continue;
      }
      H5Gclose(gid);
    }
  }
}

template <class T>
static void write_dataset(hid_t file, const std::string& name, const std::vector<T>& data,
                          const std::vector<size_t>& dims, hid_t type, const std::string& path) {
  size_t n = 1;
  std::vector<hsize_t> d(dims.begin(), dims.end());
  for (auto x : dims) n *= x;
  if (n != data.size()) throw std::logic_error("HDF5 write " + name + ": dims do not match data size");
  hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = ds >= 0 ? H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) : -1;
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  if (st < 0) throw RunError("HDF5: cannot write dataset " + name + " to " + path + " (disk full?)");
}

// Serial: the whole data. Collective: rank 0's data and dims (the other ranks' are not read).
// Returns the error, empty if none.
template <class T>
static std::string write_data(hid_t file, MPI_Comm comm, int rank, const std::string& name, const std::vector<T>& data,
                              const std::vector<size_t>& dims, hid_t type, const std::string& path) {
  if (comm == MPI_COMM_NULL) {
    write_dataset(file, name, data, dims, type, path);
    return "";
  }
  const std::vector<size_t> d = rank0_dims(comm, dims);
  size_t n = 1;
  for (auto x : d) n *= x;
  if (rank == 0 && n != data.size()) throw std::logic_error("HDF5 write " + name + ": dims do not match data size");
  const herr_t st = write_selection(file, name, type, d, data.data(), rank == 0 ? n : 0,
                                    [&](hid_t part) { return rank == 0 ? H5Sselect_all(part) : H5Sselect_none(part); });
  return st < 0 ? "HDF5: cannot write dataset " + name + " to " + path + " (disk full?)" : "";
}

void H5File::write(const std::string& name, const std::vector<double>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  if (auto e = write_data(hid(id_), comm_, rank_, name, data, dims, H5T_NATIVE_DOUBLE, path_); !e.empty()) fail(e);
}

void H5File::write(const std::string& name, const std::vector<int32_t>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  if (auto e = write_data(hid(id_), comm_, rank_, name, data, dims, H5T_NATIVE_INT32, path_); !e.empty()) fail(e);
}

void H5File::write(const std::string& name, const std::vector<int64_t>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  if (auto e = write_data(hid(id_), comm_, rank_, name, data, dims, H5T_NATIVE_INT64, path_); !e.empty()) fail(e);
}

void H5File::write(const std::string& name, const std::vector<uint64_t>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  if (auto e = write_data(hid(id_), comm_, rank_, name, data, dims, H5T_NATIVE_UINT64, path_); !e.empty()) fail(e);
}

void H5File::write_text(const std::string& name, const std::string& text) {
  ensure_groups(name);
  std::vector<uint8_t> bytes(text.begin(), text.end());
  if (auto e = write_data(hid(id_), comm_, rank_, name, bytes, {bytes.size()}, H5T_NATIVE_UINT8, path_); !e.empty())
    fail(e);
}

void H5File::write_columns(const std::string& name, const std::vector<double>& block, const ColumnBlock& b,
                           const std::vector<size_t>& dims) {
  check_block(name, block.size(), b, dims);
  if (!collective() && b.is_whole()) return write(name, block, dims);
  ensure_groups(name);
  // The test hook: this rank's part of a collective write fails (its collective calls still run).
  std::string err;
  try {
    fault_point("h5.write_columns");
  } catch (const RunError& e) {
    err = e.what();
  }
  const herr_t st = write_selection(hid(id_), name, H5T_NATIVE_DOUBLE, dims, block.data(), err.empty() ? block.size() : 0,
                                    [&](hid_t part) { return err.empty() ? select_columns(part, b) : H5Sselect_none(part); });
  if (err.empty() && st < 0) err = "HDF5: cannot write dataset " + name + " to " + path_ + " (disk full?)";
  if (!err.empty()) fail(err);
}

std::vector<size_t> H5File::dims(const std::string& name) const {
  hid_t ds = H5Dopen2(hid(id_), name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError("HDF5 file '" + path_ + "' has no dataset '" + name + "'");
  hid_t space = H5Dget_space(ds);
  std::vector<hsize_t> d(static_cast<size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  H5Sclose(space);
  H5Dclose(ds);
  return std::vector<size_t>(d.begin(), d.end());
}

std::vector<double> H5File::read_columns(const std::string& name, const ColumnBlock& b) const {
  const std::vector<size_t> dims = this->dims(name);
  hid_t ds = H5Dopen2(hid(id_), name.c_str(), H5P_DEFAULT);
  hid_t space = H5Dget_space(ds);
  size_t total = 1;
  for (auto x : dims) total *= x;
  if (dims.empty() || dims.size() > 2 || total != static_cast<size_t>(b.rows) * static_cast<size_t>(b.nx) ||
      (dims.size() == 2 && (dims[0] != static_cast<size_t>(b.rows) || dims[1] != static_cast<size_t>(b.nx)))) {
    H5Sclose(space);
    H5Dclose(ds);
    throw InputError("HDF5 file '" + path_ + "': dataset '" + name + "' is not a field of " + std::to_string(b.rows) +
                     " x " + std::to_string(b.nx) + " cells");
  }
  std::vector<double> out(b.size());
  const hsize_t m = std::max<hsize_t>(out.size(), 1);
  hid_t mem = H5Screate_simple(1, &m, nullptr);
  if (out.empty()) H5Sselect_none(mem);
  herr_t st = select_columns(space, b);
  if (st >= 0) st = H5Dread(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, out.data());
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(ds);
  if (st < 0) throw InputError("HDF5 file '" + path_ + "': cannot read dataset '" + name + "'");
  return out;
}

bool H5File::rank0_decides(bool value) const {
  if (!collective()) return value;
  int v = value ? 1 : 0;
  MPI_Bcast(&v, 1, MPI_INT, 0, comm_);
  return v != 0;
}

static hid_t open_object(hid_t file, const std::string& object) {
  if (object.empty() || object == "/") return H5Oopen(file, "/", H5P_DEFAULT);
  return H5Oopen(file, object.c_str(), H5P_DEFAULT);
}

void H5File::write_attribute(const std::string& object, const std::string& name, const std::string& given) {
  const std::string value = collective() ? rank0_string(comm_, given) : given;
  if (object != "/" && !object.empty() && H5Lexists(hid(id_), object.c_str(), H5P_DEFAULT) <= 0) {
    ensure_groups(object + "/x");
  }
  hid_t obj = open_object(hid(id_), object);
  if (obj < 0) return fail("HDF5: no object " + object);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = a >= 0 ? H5Awrite(a, type, value.c_str()) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Oclose(obj);
  if (st < 0) fail("HDF5: cannot write attribute " + name + " to " + path_);
}

void H5File::write_attribute(const std::string& object, const std::string& name, double given) {
  double value = given;
  if (collective()) MPI_Bcast(&value, 1, MPI_DOUBLE, 0, comm_);
  if (object != "/" && !object.empty() && H5Lexists(hid(id_), object.c_str(), H5P_DEFAULT) <= 0) {
    ensure_groups(object + "/x");
  }
  hid_t obj = open_object(hid(id_), object);
  if (obj < 0) return fail("HDF5: no object " + object);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = a >= 0 ? H5Awrite(a, H5T_NATIVE_DOUBLE, &value) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Oclose(obj);
  if (st < 0) fail("HDF5: cannot write attribute " + name + " to " + path_);
}

template <class T>
static std::vector<T> read_dataset(hid_t file, const std::string& name, std::vector<size_t>* dims, hid_t type,
                                   const std::string& path) {
  hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError("HDF5 file '" + path + "' has no dataset '" + name + "'");
  hid_t space = H5Dget_space(ds);
  int nd = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> d(static_cast<size_t>(std::max(nd, 0)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  size_t n = 1;
  for (auto x : d) n *= x;
  std::vector<T> out(n);
  herr_t st = n ? H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
  H5Sclose(space);
  H5Dclose(ds);
  if (st < 0) throw InputError("HDF5 file '" + path + "': cannot read dataset '" + name + "'");
  if (dims) dims->assign(d.begin(), d.end());
  return out;
}

std::vector<double> H5File::read(const std::string& name, std::vector<size_t>* dims) const {
  return read_dataset<double>(hid(id_), name, dims, H5T_NATIVE_DOUBLE, path_);
}

std::vector<int32_t> H5File::read_int(const std::string& name, std::vector<size_t>* dims) const {
  return read_dataset<int32_t>(hid(id_), name, dims, H5T_NATIVE_INT32, path_);
}

std::string H5File::read_text(const std::string& name) const {
  const auto bytes = read_dataset<uint8_t>(hid(id_), name, nullptr, H5T_NATIVE_UINT8, path_);
  return std::string(bytes.begin(), bytes.end());
}

std::vector<int64_t> H5File::read_int64(const std::string& name, std::vector<size_t>* dims) const {
  return read_dataset<int64_t>(hid(id_), name, dims, H5T_NATIVE_INT64, path_);
}

std::vector<uint64_t> H5File::read_uint64(const std::string& name, std::vector<size_t>* dims) const {
  return read_dataset<uint64_t>(hid(id_), name, dims, H5T_NATIVE_UINT64, path_);
}

std::string H5File::read_string_attribute(const std::string& object, const std::string& name) const {
  hid_t obj = open_object(hid(id_), object);
  if (obj < 0) throw InputError("HDF5 file '" + path_ + "' has no object '" + object + "'");
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    H5Oclose(obj);
    throw InputError("HDF5 file '" + path_ + "' has no attribute '" + object + ":" + name + "'");
  }
  hid_t type = H5Aget_type(a);
  size_t size = H5Tget_size(type);
  std::string out(size, '\0');
  hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, size);
  H5Aread(a, mem, out.data());
  H5Tclose(mem);
  H5Tclose(type);
  H5Aclose(a);
  H5Oclose(obj);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

double H5File::read_double_attribute(const std::string& object, const std::string& name) const {
  hid_t obj = open_object(hid(id_), object);
  if (obj < 0) throw InputError("HDF5 file '" + path_ + "' has no object '" + object + "'");
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  double v = 0;
  herr_t st = a >= 0 ? H5Aread(a, H5T_NATIVE_DOUBLE, &v) : -1;
  if (a >= 0) H5Aclose(a);
  H5Oclose(obj);
  if (st < 0) throw InputError("HDF5 file '" + path_ + "' has no attribute '" + object + ":" + name + "'");
  return v;
}

bool H5File::exists(const std::string& name) const {
  // Walk the path so that a missing intermediate group is not an error.
  size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string part = name.substr(0, pos);
    if (!part.empty() && part != "/" && H5Lexists(hid(id_), part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

void H5File::close() {
  if (id_ < 0) return;
  if (collective()) return close_collective();
  herr_t st = H5Fclose(hid(id_));
  id_ = -1;
  if (mode_ == Mode::Create) {
    if (st < 0) {
      std::remove(tmp_.c_str());
      throw RunError("HDF5: cannot close " + path_ + " (disk full?)");
    }
    commit_temp_file(tmp_, path_);
  }
}

void H5File::close_collective() {
  const herr_t st = H5Fclose(hid(id_));
  id_ = -1;
  if (st < 0 && error_.empty()) error_ = "HDF5: cannot close " + path_ + " (disk full?) (rank " + std::to_string(rank_) + ")";
  // The first failing rank's error, on every rank; then rank 0 renames, and says whether it could.
  int size = 1;
  MPI_Comm_size(comm_, &size);
  int first_failed = error_.empty() ? size : rank_;
  MPI_Allreduce(MPI_IN_PLACE, &first_failed, 1, MPI_INT, MPI_MIN, comm_);
  std::string err;
  if (first_failed < size) {
    if (rank_ == 0) std::remove(tmp_.c_str());
    unsigned long long n = error_.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, first_failed, comm_);
    err = error_;
    err.resize(n);
    if (n) MPI_Bcast(err.data(), static_cast<int>(n), MPI_CHAR, first_failed, comm_);
  } else {
    if (rank_ == 0) try {
        commit_temp_file(tmp_, path_);
      } catch (const RunError& e) {
        err = e.what();
      }
    err = rank0_string(comm_, err);
  }
  if (!err.empty()) throw RunError(err);
}

namespace {
herr_t count_and_read(hid_t loc, const char* name, const H5L_info_t*, void* op) {
  auto* n = static_cast<size_t*>(op);
  H5O_info_t info;
  if (H5Oget_info_by_name2(loc, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return -1;
  if (info.type == H5O_TYPE_DATASET) {
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    if (ds < 0) return -1;
    hid_t space = H5Dget_space(ds);
    hssize_t np = H5Sget_simple_extent_npoints(space);
    hid_t type = H5Dget_type(ds);
    size_t sz = H5Tget_size(type);
    std::vector<char> buf(static_cast<size_t>(np) * sz + 1);
    herr_t st = np > 0 ? H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) : 0;
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(ds);
    if (st < 0) return -1;
    ++*n;
  }
  return 0;
}
}  // namespace

size_t h5_full_read_check(const std::string& path) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw RunError("HDF5 file '" + path + "' cannot be opened");
  size_t n = 0;
  herr_t st = H5Lvisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, count_and_read, &n);
  H5Fclose(f);
  if (st < 0) throw RunError("HDF5 file '" + path + "' has an unreadable dataset");
  return n;
}

}  // namespace granrt
