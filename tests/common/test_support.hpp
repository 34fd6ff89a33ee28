#pragma once
// Test helpers shared by tests/common and tests/cli (header only; not a test executable):
//   - MiniJson: a parsed JSON document as a plain tree, to check summary.json and other outputs by value;
//   - TempDir: a fresh directory under /tmp, removed at the end of the test;
//   - write_synthetic_run: a complete run directory (RunOutput) with known answers.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/json.hpp"
#include "granrt/timeseries.hpp"

namespace testsupport {

/// A diagnostics grid of nx x nz cells over W x H (m).
inline granrt::diag::Grid make_grid(int nx, int nz, double W, double H) {
  granrt::diag::Grid g;
  g.nx = nx;
  g.nz = nz;
  g.W = W;
  g.H = H;
  return g;
}

/// Cellular rolls psi = A sin(k (x - x0)) sin(pi z / H), k = 2 pi n / W (2n rolls across W,
/// contra-rotating; psi > 0 counter-clockwise): u = dpsi/dz, w = -dpsi/dx at the cell centres.
struct CellularFlow {
  granrt::diag::Field u, w;
};
inline CellularFlow cellular_flow(const granrt::diag::Grid& g, double A, int n, double x0 = 0.0) {
  CellularFlow f{granrt::diag::Field(g), granrt::diag::Field(g)};
  const double k = 2 * std::numbers::pi * n / g.W, m = std::numbers::pi / g.H;
  for (int kz = 0; kz < g.nz; ++kz)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i) - x0, z = g.z(kz);
      f.u(i, kz) = A * std::sin(k * x) * m * std::cos(m * z);
      f.w(i, kz) = -A * k * std::cos(k * x) * std::sin(m * z);
    }
  return f;
}

/// Seeded standard normal numbers (Box-Muller on splitmix64): the same sequence with every
/// standard library, unlike std::normal_distribution.
class GaussianNoise {
 public:
  explicit GaussianNoise(uint64_t seed) : state_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(next() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * std::numbers::pi * u2);
    have_spare_ = true;
    return r * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_;
  double spare_ = 0;
  bool have_spare_ = false;
};

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// MiniJson: a JSON document as a plain tree (kind, value, members in order), to check
// summary.json / compare.json by value.
struct MiniJson {
  enum Kind { Null, Bool, Number, String, Object, Array } kind = Null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<std::pair<std::string, MiniJson>> obj;
  std::vector<MiniJson> arr;

  bool has(const std::string& key) const {
    for (const auto& [k, v] : obj)
      if (k == key) return true;
    return false;
  }
  /// Member lookup; dotted names descend ("si.max").
  const MiniJson& at(const std::string& key) const {
    auto dot = key.find('.');
    if (dot != std::string::npos) return at(key.substr(0, dot)).at(key.substr(dot + 1));
    if (kind != Object) throw std::runtime_error("MiniJson: not an object looking up '" + key + "'");
    for (const auto& [k, v] : obj)
      if (k == key) return v;
    throw std::runtime_error("MiniJson: no member '" + key + "'");
  }
  bool has_path(const std::string& key) const {
    try {
      at(key);
      return true;
    } catch (const std::runtime_error&) {
      return false;
    }
  }
  bool is_null() const { return kind == Null; }

  /// Parses with nlohmann's strict parser (throws on bad input) into this plain tree.
  static MiniJson parse(const std::string& text) { return from(nlohmann::ordered_json::parse(text)); }

 private:
  static MiniJson from(const nlohmann::ordered_json& j) {
    MiniJson v;
    if (j.is_boolean()) {
      v.kind = Bool;
      v.b = j.get<bool>();
    } else if (j.is_number()) {
      v.kind = Number;
      v.num = j.get<double>();
    } else if (j.is_string()) {
      v.kind = String;
      v.str = j.get<std::string>();
    } else if (j.is_object()) {
      v.kind = Object;
      for (const auto& [k, e] : j.items()) v.obj.emplace_back(k, from(e));
    } else if (j.is_array()) {
      v.kind = Array;
      for (const auto& e : j) v.arr.push_back(from(e));
    }
    return v;
  }
};

// ---------------------------------------------------------------------------
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "granrt-test-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// Names of the entries of a directory (non-recursive).
inline std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

/// Names (recursive, relative) of files that look like granrt temporaries (".NAME.tmp-...").
inline std::vector<std::string> temp_files(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp-") != std::string::npos) out.push_back(fs::relative(e.path(), dir).string());
  }
  return out;
}

// ---------------------------------------------------------------------------
// A synthetic run with known answers (used by test_io and test_cli).
//
// Time: t_j = 0.25 j, j = 0..40 (t_end = 10 s). With the default case,
// H = 20 d = 0.12 m and W = 80 d = 0.48 m.
//   lateral rms A(t) = 0 (t < 4), 0.03 (t - 4) (4 <= t < 8), 0.3/sqrt(2) (t >= 8)
//     -> onset (threshold 0.1) by linear interpolation at t = 4 + 0.1/0.03 = 22/3 s,
//        first sample above it at t = 7.5 s.
//   c_bar(x, t) = 0.5 + sqrt(2) A cos(2 pi 4 x / W) for t < 8 (lateral rms = A),
//                 0.5 + 0.3 cos(2 pi 2 x / W)          for t >= 8
//     -> wavelength at onset W/4 = 1.0 H, final wavelength W/2 = 2.0 H.
//   si(t) = 0.9 t / 5 (t <= 5), 0.9 - 0.02 (t - 5) after -> si.max 0.9 at 5 s,
//     si.final = mean over t in [9, 10] = 0.81.
//   mean_downslope_speed = 0.4 + 0.01 t -> final 0.495 m/s;
//   max_transverse_speed = 0.05 + 0.001 t -> final 0.0595 m/s, ratio 0.0595 / 0.495.
//   wall_s = 0.5 t -> wall time 5 s.
struct SyntheticRun {
  static constexpr int kRows = 41;
  static constexpr double kDt = 0.25;
  static constexpr double kOnset = 22.0 / 3.0;
  static constexpr double kSiMax = 0.9, kSiTMax = 5.0, kSiFinal = 0.81;
  static constexpr double kWavelengthOnset = 1.0, kWavelengthFinal = 2.0;
  static constexpr double kVFinal = 0.495, kRatioFinal = 0.0595 / 0.495;
  static constexpr double kWall = 5.0;
  static double A(double t) {
    if (t < 4) return 0.0;
    if (t < 8) return 0.03 * (t - 4);
    return 0.3 / std::sqrt(2.0);
  }
  static double si(double t) { return t <= 5 ? 0.9 * t / 5 : 0.9 - 0.02 * (t - 5); }
  static std::vector<double> c_bar(double t, const granrt::diag::Grid& g) {
    std::vector<double> row(static_cast<size_t>(g.nx));
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i);
      row[static_cast<size_t>(i)] =
          t < 8 ? 0.5 + std::sqrt(2.0) * A(t) * std::cos(2 * std::numbers::pi * 4 * x / g.W)
                : 0.5 + 0.3 * std::cos(2 * std::numbers::pi * 2 * x / g.W);
    }
    return row;
  }
  static std::vector<std::string> columns() {
    return {"t", "si", "lateral_rms", "vrms", "max_transverse_speed", "mean_downslope_speed", "wall_s"};
  }
  /// `time_scale` s stretches the clock: row j is at s t_j with the values of t_j, so every
  /// time (onset, SI peak) scales by s and every value (SI, wavelengths, speeds) is unchanged.
  static granrt::TimeSeries series(double time_scale = 1.0) {
    granrt::TimeSeries ts(columns());
    for (int j = 0; j < kRows; ++j) {
      const double t = kDt * j;
      ts.add_row({time_scale * t, si(t), A(t), 0.01, 0.05 + 0.001 * t, 0.4 + 0.01 * t, 0.5 * t});
    }
    return ts;
  }
  static granrt::diag::Grid grid(const granrt::Case& c, int nx = 32, int nz = 8) {
    granrt::diag::Grid g;
    g.nx = nx;
    g.nz = nz;
    g.W = c.length_m("geometry.W");
    g.H = c.length_m("geometry.H");
    return g;
  }
  static granrt::diag::SpaceTime spacetime(const granrt::diag::Grid& g, double time_scale = 1.0) {
    granrt::diag::SpaceTime st(g.W);
    for (int j = 0; j < kRows; ++j) st.add(time_scale * kDt * j, c_bar(kDt * j, g));
    return st;
  }
};

/// Field snapshots of a synthetic run with known rolls: at every output time (0.25 s apart),
/// cellular rolls of strength A (m^2/s, n_pairs pairs, cellular_flow) plus independent Gaussian
/// noise of standard deviation sigma (m/s) on every u and w value; c as in the default snapshots.
/// With `surface_slope` s != 0 every snapshot also holds phi = 1, c = c_bar(x, t) at every depth
/// and the free surface /surface_height = H - s (c_bar - 1/2) (free_surface.hpp).
struct SyntheticFlow {
  double A = 0;
  int n_pairs = 1;
  double sigma = 0;
  uint64_t seed = 1;
  double surface_slope = 0;  ///< m per unit c_bar
};

/// Write a complete synthetic run directory at `dir` (must not exist or be empty):
/// case.resolved.toml, field snapshots, timeseries.csv, data.h5, data.xdmf, summary.json.
/// `overrides` are --set assignments applied to the default case; `time_scale` as in
/// SyntheticRun::series(). Without `flow`: 3 snapshots at 0, 5, 10 s (times not scaled) of a
/// sinusoidal u, w growing with time; with it: one snapshot per output of that flow.
inline granrt::Case write_synthetic_run(const std::string& dir, const std::string& name = "synthetic",
                                        const std::vector<std::string>& overrides = {}, double time_scale = 1.0,
                                        const SyntheticFlow* flow = nullptr) {
  granrt::Case c;
  c.set_from_string("run.t_end=" + std::to_string(10.0 * time_scale));  // the series' last output: a finished run
  for (const auto& o : overrides) c.set_from_string(o);
  c.resolve();
  c.name = name;
  granrt::RunDirectory rd(dir, false);
  rd.write_case(c);
  const auto g = SyntheticRun::grid(c);
  granrt::RunOutput out(rd, c, g, "continuum");
  const auto series = SyntheticRun::series(time_scale);
  const auto st = SyntheticRun::spacetime(g, time_scale);
  if (flow) {
    GaussianNoise noise(flow->seed);
    const CellularFlow rolls = cellular_flow(g, flow->A, flow->n_pairs);
    granrt::diag::Field cf(g);
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) cf(i, k) = (k >= g.nz / 2) ? 1.0 : 0.0;
    for (int j = 0; j < SyntheticRun::kRows; ++j) {
      granrt::diag::Field u = rolls.u, w = rolls.w;
      for (auto& v : u.v) v += flow->sigma * noise();
      for (auto& v : w.v) v += flow->sigma * noise();
      const double t = time_scale * SyntheticRun::kDt * j;
      if (flow->surface_slope == 0) {
        out.write_fields(t, {{"c", &cf}, {"u", &u}, {"w", &w}});
        continue;
      }
      const auto row = SyntheticRun::c_bar(SyntheticRun::kDt * j, g);
      granrt::diag::Field cb(g), phi(g, 1.0);
      std::vector<double> h(row.size());
      for (int i = 0; i < g.nx; ++i) {
        for (int k = 0; k < g.nz; ++k) cb(i, k) = row[static_cast<size_t>(i)];
        h[static_cast<size_t>(i)] = g.H - flow->surface_slope * (row[static_cast<size_t>(i)] - 0.5);
      }
      out.write_fields(t, {{"c", &cb}, {"phi", &phi}, {"u", &u}, {"w", &w}}, {{"surface_height", &h}});
    }
  }
  for (int s = 0; s < 3 && !flow; ++s) {
    granrt::diag::Field cf(g), u(g), w(g);
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        cf(i, k) = (k >= g.nz / 2) ? 1.0 : 0.0;
        u(i, k) = 0.01 * s * std::sin(2 * std::numbers::pi * g.x(i) / g.W);
        w(i, k) = -0.01 * s * std::cos(2 * std::numbers::pi * g.x(i) / g.W);
      }
    out.write_fields(5.0 * s, {{"c", &cf}, {"u", &u}, {"w", &w}});
  }
  out.update(series, st);
  granrt::diag::SummaryInputs in;
  in.solver = "continuum";
  in.the_case = &c;
  in.series = &series;
  in.spacetime = &st;
  in.wall_time_s = SyntheticRun::kWall;
  out.finish(granrt::diag::build_summary(in), false);
  return c;
}

}  // namespace testsupport
