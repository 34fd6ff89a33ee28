// Reading fields/NNNNNN.h5 of a run directory (format in field_snapshots.hpp).
#include "granrt/field_snapshots.hpp"

#include <algorithm>
#include <filesystem>

#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"

namespace fs = std::filesystem;

namespace granrt {

std::vector<FieldSnapshot> read_field_snapshots(const std::string& run_dir, const std::vector<std::string>& names,
                                                const std::vector<std::string>& profile_names,
                                                const std::vector<std::string>& optional_names) {
  std::vector<FieldSnapshot> out;
  const fs::path dir = fs::path(run_dir) / "fields";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    // Only complete snapshots: H5File writes under a temporary name and renames on close.
    if (e.path().extension() == ".h5" && n.find(".tmp") == std::string::npos) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return out;
  double W = 0, H = 0;
  {
    H5File h5((fs::path(run_dir) / "data.h5").string(), H5File::Mode::Read);
    W = h5.read_double_attribute("/grid", "W");
    H = h5.read_double_attribute("/grid", "H");
  }
  for (const auto& p : files) {
    try {
      H5File f(p.string(), H5File::Mode::Read);
      if (!std::all_of(names.begin(), names.end(), [&](const std::string& n) { return f.exists("/" + n); })) continue;
      FieldSnapshot s;
      s.t_s = f.read_double_attribute("/", "time");
      std::vector<std::string> present = names;
      for (const auto& n : optional_names)
        if (f.exists("/" + n)) present.push_back(n);
      for (const auto& n : present) {
        std::vector<size_t> dims;
        std::vector<double> v = f.read("/" + n, &dims);
        if (dims.size() != 2 || dims[0] * dims[1] != v.size())
          throw InputError("field snapshot '" + p.string() + "': dataset " + n + " is not a 2D (nz x nx) field");
        diag::Grid g;
        g.nz = static_cast<int>(dims[0]);
        g.nx = static_cast<int>(dims[1]);
        g.W = W;
        g.H = H;
        diag::Field fld(g);
        fld.v = std::move(v);
        s.fields.emplace(n, std::move(fld));
      }
      for (const auto& n : profile_names) {
        if (!f.exists("/" + n)) continue;
        std::vector<size_t> dims;
        std::vector<double> v = f.read("/" + n, &dims);
        if (dims.size() != 1 || (!s.fields.empty() && v.size() != static_cast<size_t>(s.fields.begin()->second.grid.nx)))
          throw InputError("field snapshot '" + p.string() + "': profile " + n + " is not along the field grid's x");
        s.profiles.emplace(n, std::move(v));
      }
      out.push_back(std::move(s));
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError("field snapshot '" + p.string() + "' cannot be read: " + e.what());
    }
  }
  return out;
}

double output_spacing(const std::vector<FieldSnapshot>& snaps) {
  if (snaps.size() < 2) return 0.0;
  std::vector<double> gaps;
  for (size_t n = 1; n < snaps.size(); ++n) gaps.push_back(snaps[n].t_s - snaps[n - 1].t_s);
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

}  // namespace granrt
