// HDF5 output via the C API of the OpenMPI HDF5 build (serial access).
#include "granrt/h5_file.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>

#include "granrt/atomic_file.hpp"
#include "granrt/errors.hpp"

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
}  // namespace

H5File::H5File(const std::string& path, Mode mode) : path_(path), mode_(mode) {
  if (mode == Mode::Create) {
    tmp_ = temp_path_for(path);
    hid_t f = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) throw RunError("cannot create HDF5 file " + path);
    id_ = f;
  } else {
    if (!std::filesystem::exists(path)) throw InputError("HDF5 file '" + path + "' does not exist");
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) throw InputError("cannot open HDF5 file '" + path + "' (not HDF5 or damaged)");
    id_ = f;
  }
}

H5File::~H5File() {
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
      if (gid < 0) throw RunError("HDF5: cannot create group " + g + " in " + path_);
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

void H5File::write(const std::string& name, const std::vector<double>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  write_dataset(hid(id_), name, data, dims, H5T_NATIVE_DOUBLE, path_);
}

void H5File::write(const std::string& name, const std::vector<int32_t>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  write_dataset(hid(id_), name, data, dims, H5T_NATIVE_INT32, path_);
}

void H5File::write(const std::string& name, const std::vector<int64_t>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  write_dataset(hid(id_), name, data, dims, H5T_NATIVE_INT64, path_);
}

void H5File::write(const std::string& name, const std::vector<uint64_t>& data, const std::vector<size_t>& dims) {
  ensure_groups(name);
  write_dataset(hid(id_), name, data, dims, H5T_NATIVE_UINT64, path_);
}

void H5File::write_text(const std::string& name, const std::string& text) {
  ensure_groups(name);
  std::vector<uint8_t> bytes(text.begin(), text.end());
  write_dataset(hid(id_), name, bytes, {bytes.size()}, H5T_NATIVE_UINT8, path_);
}

static hid_t open_object(hid_t file, const std::string& object) {
  if (object.empty() || object == "/") return H5Oopen(file, "/", H5P_DEFAULT);
  return H5Oopen(file, object.c_str(), H5P_DEFAULT);
}

void H5File::write_attribute(const std::string& object, const std::string& name, const std::string& value) {
  if (object != "/" && !object.empty() && H5Lexists(hid(id_), object.c_str(), H5P_DEFAULT) <= 0) {
    ensure_groups(object + "/x");
  }
  hid_t obj = open_object(hid(id_), object);
  if (obj < 0) throw RunError("HDF5: no object " + object);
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
  if (st < 0) throw RunError("HDF5: cannot write attribute " + name + " to " + path_);
}

void H5File::write_attribute(const std::string& object, const std::string& name, double value) {
  if (object != "/" && !object.empty() && H5Lexists(hid(id_), object.c_str(), H5P_DEFAULT) <= 0) {
    ensure_groups(object + "/x");
  }
  hid_t obj = open_object(hid(id_), object);
  if (obj < 0) throw RunError("HDF5: no object " + object);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = a >= 0 ? H5Awrite(a, H5T_NATIVE_DOUBLE, &value) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Oclose(obj);
  if (st < 0) throw RunError("HDF5: cannot write attribute " + name + " to " + path_);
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
