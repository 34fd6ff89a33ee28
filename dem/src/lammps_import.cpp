// LAMMPS dump import (see lammps_import.hpp).
#include "granrt/dem/lammps_import.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/diagnostics/species_drift.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/mixture.hpp"

namespace fs = std::filesystem;

namespace granrt::dem {

bool is_lammps_dir(const std::string& dir) {
  return fs::exists(fs::path(dir) / "in.granrt") && fs::exists(fs::path(dir) / "case.resolved.toml");
}

namespace {

const char* const kManifest = "lammps_import.manifest";

// One line per dump.granrt.* and profiles.* file: name, size in bytes, modification time in ns,
// sorted by name.
std::string dump_manifest(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> lines;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("dump.granrt.", 0) != 0 && name.rfind("profiles.", 0) != 0) continue;
    const auto size = fs::file_size(e.path(), ec);
    const auto mtime = fs::last_write_time(e.path(), ec).time_since_epoch();
    lines.push_back(name + " " + std::to_string(size) + " " +
                    std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(mtime).count()));
  }
  std::sort(lines.begin(), lines.end());
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace

bool lammps_dumps_changed_since_import(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "data.h5", ec)) return true;
  std::ifstream in(fs::path(dir) / kManifest);
  if (!in) return true;
  std::stringstream recorded;
  recorded << in.rdbuf();
  return recorded.str() != dump_manifest(dir);
}

std::vector<diag::ParticleFrame> read_lammps_dump(const std::string& path, double dt) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read LAMMPS dump '" + path + "'");
  std::vector<diag::ParticleFrame> frames;
  std::string line;
  size_t lineno = 0;
  auto fail = [&](const std::string& why) {
    throw InputError("LAMMPS dump '" + path + "' line " + std::to_string(lineno) + ": " + why);
  };
  auto next = [&]() -> std::string& {
    if (!std::getline(in, line)) fail("unexpected end of file");
    ++lineno;
    return line;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      fail("expected 'ITEM: TIMESTEP'");
    }
    diag::ParticleFrame f;
    const long long step = std::stoll(next());
    f.t = static_cast<double>(step) * dt;
    if (next().rfind("ITEM: NUMBER OF ATOMS", 0) != 0) fail("expected 'ITEM: NUMBER OF ATOMS'");
    const long long n = std::stoll(next());
    if (n < 0 || n > 100000000) fail("bad atom count");
    if (next().rfind("ITEM: BOX BOUNDS", 0) != 0) fail("expected 'ITEM: BOX BOUNDS'");
    double lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      std::istringstream is(next());
      if (!(is >> lo[d] >> hi[d])) fail("bad box bounds");
    }
    f.L = hi[1] - lo[1];
    std::string& hdr = next();
    if (hdr.rfind("ITEM: ATOMS", 0) != 0) fail("expected 'ITEM: ATOMS'");
    std::istringstream hs(hdr.substr(11));
    std::vector<std::string> cols;
    for (std::string c; hs >> c;) cols.push_back(c);
    std::map<std::string, size_t> col;
    for (size_t j = 0; j < cols.size(); ++j) col[cols[j]] = j;
    for (const char* need : {"id", "type", "radius", "x", "y", "z", "vx", "vy", "vz"})
      if (!col.count(need)) fail(std::string("dump has no column '") + need + "'");
    std::vector<std::pair<long long, size_t>> order;
    std::vector<std::vector<double>> rows(static_cast<size_t>(n));
    for (long long a = 0; a < n; ++a) {
      std::istringstream is(next());
      auto& r = rows[static_cast<size_t>(a)];
      r.resize(cols.size());
      for (size_t j = 0; j < cols.size(); ++j)
        if (!(is >> r[j])) fail("bad atom line");
      order.push_back({static_cast<long long>(r[col["id"]]), static_cast<size_t>(a)});
    }
    // Sort by id so that frames are comparable with granrt's own particle order.
    std::sort(order.begin(), order.end());
    for (const auto& [id, a] : order) {
      const auto& r = rows[a];
      f.x.push_back(r[col["x"]] - lo[0]);
      f.y.push_back(r[col["y"]] - lo[1]);
      f.z.push_back(r[col["z"]]);
      f.vx.push_back(r[col["vx"]]);
      f.vy.push_back(r[col["vy"]]);
      f.vz.push_back(r[col["vz"]]);
      f.radius.push_back(r[col["radius"]]);
      const int type = static_cast<int>(r[col["type"]]);
      f.species.push_back(type == 1 ? 0 : type == 2 ? 1 : 2);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

LammpsProfiles read_lammps_profiles(const std::string& dir, const std::string& species, double dt) {
  const std::string base = "profiles." + species + ".granrt";
  std::vector<std::pair<long long, std::string>> files;  // (first step of the file, path)
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == base) files.push_back({-1, e.path().string()});
    else if (name.rfind(base + ".from", 0) == 0) {
      try {
        files.push_back({std::stoll(name.substr(base.size() + 5)), e.path().string()});
      } catch (const std::exception&) {
        throw InputError("LAMMPS directory '" + dir + "': unexpected profile file name " + name);
      }
    }
  }
  std::sort(files.begin(), files.end());
  struct Row {
    std::vector<double> count, density, vx, vy, vz;
  };
  std::map<long long, Row> rows;
  std::vector<double> z;
  for (const auto& [first, path] : files) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot read LAMMPS profiles '" + path + "'");
    std::string line;
    size_t lineno = 0;
    auto fail = [&](const std::string& why) {
      throw InputError("LAMMPS profiles '" + path + "' line " + std::to_string(lineno) + ": " + why);
    };
    std::map<long long, Row> mine;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream hs(line);
      long long step = 0, n = 0;
      double total = 0;
      if (!(hs >> step >> n >> total) || n < 1 || n > 1000000) fail("expected 'Timestep Number-of-chunks Total-count'");
      Row r;
      std::vector<double> zz;
      bool complete = true;
      for (long long k = 0; k < n; ++k) {
        if (!std::getline(in, line)) {
          complete = false;  // the run stopped while writing this output
          break;
        }
        ++lineno;
        std::istringstream ls(line);
        double chunk = 0, zc = 0, cnt = 0, rho = 0, a = 0, b = 0, cz = 0;
        if (!(ls >> chunk >> zc >> cnt >> rho >> a >> b >> cz)) {
          if (in.peek() == EOF) {
            complete = false;
            break;
          }
          fail("bad layer line (expected: chunk z count density/number vx vy vz)");
        }
        zz.push_back(zc);
        r.count.push_back(cnt);
        r.density.push_back(rho);
        r.vx.push_back(a);
        r.vy.push_back(b);
        r.vz.push_back(cz);
      }
      if (!complete) break;
      if (z.empty()) z = zz;
      if (zz.size() != z.size()) fail("the layer count changed (" + std::to_string(zz.size()) + " after " + std::to_string(z.size()) + ")");
      mine[step] = std::move(r);
    }
    for (auto& [step, r] : mine) rows[step] = std::move(r);  // a later file re-ran these steps
  }
  LammpsProfiles p;
  p.z = z;
  for (const auto& [step, r] : rows) {
    p.t.push_back(static_cast<double>(step) * dt);
    p.count.insert(p.count.end(), r.count.begin(), r.count.end());
    p.number_density.insert(p.number_density.end(), r.density.begin(), r.density.end());
    p.vx.insert(p.vx.end(), r.vx.begin(), r.vx.end());
    p.vy.insert(p.vy.end(), r.vy.begin(), r.vy.end());
    p.vz.insert(p.vz.end(), r.vz.begin(), r.vz.end());
  }
  return p;
}

namespace {

// data.h5 /profiles from the two species' layer profiles (nothing when the run wrote none, or
// the two files disagree on the outputs: e.g. one species' file cut mid-output).
void write_profiles(H5File& f, const LammpsProfiles& s, const LammpsProfiles& l, const Mixture& mix) {
  if (s.t.empty() || s.t != l.t || s.z != l.z) return;
  const std::vector<size_t> dims = {s.t.size(), s.z.size()};
  f.write("/profiles/t", s.t, {s.t.size()});
  f.write("/profiles/z", s.z, {s.z.size()});
  for (const auto* sp : {&s, &l}) {
    const std::string g = sp == &s ? "/profiles/small/" : "/profiles/large/";
    f.write(g + "count", sp->count, dims);
    f.write(g + "number_density", sp->number_density, dims);
    f.write(g + "vx", sp->vx, dims);
    f.write(g + "vy", sp->vy, dims);
    f.write(g + "vz", sp->vz, dims);
  }
  const double pi6 = std::numbers::pi / 6.0;
  const double vs = pi6 * std::pow(mix.d_small, 3), vl = pi6 * std::pow(mix.d_large(), 3);
  std::vector<double> c(s.count.size(), 0.0), phi(s.count.size(), 0.0);
  for (size_t q = 0; q < c.size(); ++q) {
    const double solid_s = s.number_density[q] * vs, solid_l = l.number_density[q] * vl;
    phi[q] = solid_s + solid_l;
    c[q] = phi[q] > 0 ? solid_l / phi[q] : 0.0;
  }
  f.write("/profiles/c", c, dims);
  f.write("/profiles/phi", phi, dims);
  f.write_attribute("/profiles", "source", "LAMMPS fix ave/chunk (instantaneous, per output), nominal diameters");
}

}  // namespace

void import_lammps_run(const std::string& dir, bool quiet) {
  const std::string toml_path = (fs::path(dir) / "case.resolved.toml").string();
  Case c = parse_case_text(read_file(toml_path), toml_path);
  c.name = c.str("title").empty() ? fs::path(dir).filename().string() : c.str("title");
  const double dt = c.real("dem.contact_time") * c.real("dem.dt_over_contact_time");
  std::vector<std::pair<long long, std::string>> dumps;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("dump.granrt.", 0) == 0) {
      try {
        dumps.push_back({std::stoll(name.substr(12)), e.path().string()});
      } catch (const std::exception&) {
        throw InputError("LAMMPS directory '" + dir + "': unexpected dump file name " + name);
      }
    }
  }
  if (dumps.empty()) throw InputError("LAMMPS directory '" + dir + "' has no dump.granrt.* files (did `lmp -in in.granrt` run?)");
  std::sort(dumps.begin(), dumps.end());
  const std::string manifest = dump_manifest(dir);  // before reading: a dump written meanwhile re-imports next time
  RunDirectory rd(dir, true);  // in place: the deck and dumps stay
  const double H = c.length_m("geometry.H"), W = c.length_m("geometry.W");
  const double d = c.real("material.d_small");
  diag::Grid g;
  g.W = W;
  g.H = 1.25 * H;  // room for the dilated flow above the nominal depth
  g.nx = c.integer("diagnostics.field_nx") > 0 ? static_cast<int>(c.integer("diagnostics.field_nx"))
                                               : std::max(4, static_cast<int>(std::lround(W / d)));
  g.nz = c.integer("diagnostics.field_nz") > 0 ? static_cast<int>(c.integer("diagnostics.field_nz"))
                                               : std::max(4, static_cast<int>(std::lround(g.H / d)));
  const double sigma = c.real("dem.coarse_grain_width") * d;
  RunOutput out(rd, c, g, "lammps");
  TimeSeries ts({"t", "si", "lateral_rms", "vrms", "max_transverse_speed", "mean_downslope_speed", "kinetic_energy"});
  diag::SpaceTime st(W);
  const Mixture mixture = Mixture::from_case(c);
  // One dump file per output, read one at a time (memory: one frame). The last file of a run
  // that is still going or was killed may be half written: it is left out and the run is
  // imported up to its last complete output, marked interrupted; a damaged earlier file is an error.
  bool incomplete = false;
  diag::ParticleFrame previous;  // the last output's frame, for the per-cell species drift
  bool have_previous = false;
  for (size_t q = 0; q < dumps.size(); ++q) {
    const std::string& path = dumps[q].second;
    std::vector<diag::ParticleFrame> frames;
    try {
      frames = read_lammps_dump(path, dt);
    } catch (const InputError& e) {
      if (q + 1 < dumps.size()) throw;
      std::cerr << "granrt analyze: " << e.what() << ": the last dump is incomplete; imported up to the output before it\n";
      incomplete = true;
      break;
    }
    for (auto& f : frames) {  // moved into `previous` at the end of each pass
      f.density_small = mixture.rho_small;
      f.density_large = mixture.rho_large();
      const auto fd = diag::analyze_frame(f, g, H, sigma);
      ts.add_row({f.t, fd.si, fd.lateral_rms, fd.vrms, fd.max_transverse_speed, fd.mean_downslope_speed, fd.kinetic_energy});
      st.add(f.t, fd.c_bar);
      // The species drift over the interval since the last output (diagnostics/species_drift.hpp),
      // the same measure as the built-in DEM's; none at the first output.
      diag::SpeciesDrift drift = diag::species_drift({}, g, 0.0);
      if (have_previous && f.t > previous.t) {
        try {
          drift = diag::species_drift(diag::frame_displacements(previous, f, W), g, f.t - previous.t);
        } catch (const std::invalid_argument& e) {
          throw InputError("LAMMPS dump '" + path + "': " + e.what() + " (atoms lost between outputs?)");
        }
      }
      out.write_fields(f.t,
                       {{"c", &fd.c}, {"phi", &fd.phi}, {"rho_star", &fd.rho_star}, {"u", &fd.u}, {"v", &fd.v},
                        {"w", &fd.w}, {"w_large", &drift.w_large}, {"w_small", &drift.w_small},
                        {"n_large", &drift.n_large}, {"n_small", &drift.n_small}, {"Dz_large", &drift.Dz_large},
                         {"Dz_small", &drift.Dz_small}, {"Dx_large", &drift.Dx_large}, {"Dx_small", &drift.Dx_small}},
                       {{"surface_height", &fd.surface_height}});
      previous = std::move(f);
      have_previous = true;
    }
  }
  if (ts.rows() == 0) throw InputError("LAMMPS directory '" + dir + "': no complete dump to import");
  rd.write_case(c);
  const LammpsProfiles prof_small = read_lammps_profiles(dir, "small", dt), prof_large = read_lammps_profiles(dir, "large", dt);
  out.update(ts, st, [&](H5File& f) { write_profiles(f, prof_small, prof_large, mixture); });
  diag::SummaryInputs si;
  si.solver = "lammps";
  si.the_case = &c;
  si.series = &ts;
  si.spacetime = &st;
  const double t_end = c.real("run.t_end");
  si.interrupted = incomplete || ts.column("t").back() < t_end - 1e-9 * std::max(1.0, t_end);
  out.finish(diag::build_summary(si));
  write_file_atomic((fs::path(dir) / kManifest).string(), manifest);
  if (!quiet) std::cout << "granrt analyze: imported " << ts.rows() << " LAMMPS frames from " << dir << "\n";
}

}  // namespace granrt::dem
