// RunOutput: data.h5, per-snapshot HDF5 files, data.xdmf, timeseries.csv, summary.json.
#include "granrt/run_output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/diagnostics/band_history.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;

namespace granrt {

static std::string snapshot_name(const char* dir, size_t n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s/%06zu.h5", dir, n);
  return buf;
}

RunOutput::RunOutput(RunDirectory& dir, const Case& c, const diag::Grid& grid, std::string solver)
    : dir_(dir), case_(c), grid_(grid), solver_(std::move(solver)) {
  if (!dir_.writes()) return;
  std::error_code ec;
  fs::create_directories(dir_.file("fields"), ec);
  fs::create_directories(dir_.file("particles"), ec);
}

static bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// A profile along x to write, checked (the one rule of both snapshot writers).
static bool profile_to_write(const std::string& n, const std::vector<double>& profile, const diag::Grid& g, double t) {
  if (profile.empty()) return false;
  if (profile.size() != static_cast<size_t>(g.nx))
    throw std::logic_error("RunOutput::write_fields: profile '" + n + "' is not along the run grid's x");
  if (!all_finite(profile)) throw RunError("non-finite value in profile '" + n + "' at t = " + std::to_string(t) + " s");
  return true;
}

void RunOutput::write_fields(double t, const std::map<std::string, const diag::Field*>& fields,
                             const std::map<std::string, const std::vector<double>*>& x_profiles) {
  if (!dir_.writes()) return;
  const std::string name = snapshot_name("fields", field_times_.size());
  H5File f(dir_.file(name));
  std::vector<std::string> names;
  for (const auto& [n, field] : fields) {
    if (field->grid.nx != grid_.nx || field->grid.nz != grid_.nz)
      throw std::logic_error("RunOutput::write_fields: field '" + n + "' is not on the run grid");
    if (!all_finite(field->v)) throw RunError("non-finite value in field '" + n + "' at t = " + std::to_string(t) + " s");
    f.write("/" + n, field->v, {static_cast<size_t>(grid_.nz), static_cast<size_t>(grid_.nx)});
    names.push_back(n);
  }
  for (const auto& [n, profile] : x_profiles)
    if (profile_to_write(n, *profile, grid_, t)) f.write("/" + n, *profile, {static_cast<size_t>(grid_.nx)});
  f.write_attribute("/", "time", t);
  f.close();
  field_times_.push_back(t);
  field_names_.push_back(names);
}

void RunOutput::write_field_columns(double t, const std::map<std::string, const std::vector<double>*>& blocks,
                                    const ColumnBlock& own, MPI_Comm comm,
                                    const std::map<std::string, const std::vector<double>*>& x_profiles) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // Every rank checks its own columns (rank 0 the profiles too) and all fail alike.
  std::string bad;
  std::vector<std::string> names;
  for (const auto& [n, block] : blocks) {
    if (block->size() != own.size() || own.rows != grid_.nz || own.nx != grid_.nx)
      throw std::logic_error("RunOutput::write_field_columns: field '" + n + "' is not a block of the run grid");
    if (bad.empty() && !all_finite(*block)) bad = "non-finite value in field '" + n + "' at t = " + std::to_string(t) + " s";
    names.push_back(n);
  }
  std::map<std::string, bool> profiles;
  for (const auto& [n, profile] : x_profiles) try {
      profiles[n] = rank == 0 && profile_to_write(n, *profile, grid_, t);
    } catch (const RunError& e) {
      if (bad.empty()) bad = e.what();
    }
  int ok = bad.empty() ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
  if (!ok) throw RunError(bad.empty() ? "non-finite value in a field on another rank at t = " + std::to_string(t) + " s" : bad);
  const std::string name = snapshot_name("fields", field_times_.size());
  H5File f(dir_.file(name), comm);
  for (const auto& [n, block] : blocks)
    f.write_columns("/" + n, *block, own, {static_cast<size_t>(grid_.nz), static_cast<size_t>(grid_.nx)});
  for (const auto& [n, profile] : x_profiles)
    if (f.rank0_decides(profiles[n])) f.write("/" + n, *profile, {static_cast<size_t>(grid_.nx)});
  f.write_attribute("/", "time", t);
  f.close();
  field_times_.push_back(t);
  field_names_.push_back(names);
}

void RunOutput::write_particles(double t, const ParticleSnapshot& p) {
  if (!dir_.writes()) return;
  const std::string name = snapshot_name("particles", particle_times_.size());
  H5File f(dir_.file(name));
  const size_t n = p.radius.size();
  f.write("/position", p.position, {n, 3});
  f.write("/velocity", p.velocity, {n, 3});
  f.write("/radius", p.radius, {n});
  f.write("/species", p.species, {n});
  f.write_attribute("/", "time", t);
  f.close();
  particle_times_.push_back(t);
  particle_counts_.push_back(n);
}

void RunOutput::update(const TimeSeries& series, const diag::SpaceTime& st,
                       const std::function<void(H5File&)>& extra) {
  if (!dir_.writes()) return;
  dir_.write_text("timeseries.csv", series.csv());
  // The band tracks so far (diagnostics/band_history.hpp), replayed from the whole diagram.
  if (!st.rows().empty() && series.has("t") && series.has("si"))
    dir_.write_text("bands.csv", diag::band_tracks_csv(diag::band_history(st, series.column("t"), series.column("si"),
                                                                           diag::band_history_options(case_, solver_))));
  H5File f(dir_.file("data.h5"));
  f.write_attribute("/", "solver", solver_);
  f.write_attribute("/", "granrt_version", std::string(kVersionString));
  f.write_attribute("/", "case_name", case_.name);
  f.write_attribute("/", "case_hash", case_.hash({"run.", "title", "description"}));
  f.write_attribute("/", "resolved_toml", case_.to_toml());
  std::vector<double> x(static_cast<size_t>(grid_.nx)), z(static_cast<size_t>(grid_.nz));
  for (int i = 0; i < grid_.nx; ++i) x[static_cast<size_t>(i)] = grid_.x(i);
  for (int k = 0; k < grid_.nz; ++k) z[static_cast<size_t>(k)] = grid_.z(k);
  f.write("/grid/x", x, {x.size()});
  f.write("/grid/z", z, {z.size()});
  f.write_attribute("/grid", "W", grid_.W);
  f.write_attribute("/grid", "H", grid_.H);
  // The flow depth of the case (the field grid of DEM/LAMMPS runs is taller, to hold the dilated flow).
  f.write_attribute("/grid", "H_flow", case_.length_m("geometry.H"));
  for (const auto& col : series.columns()) {
    auto v = series.column(col);
    f.write("/timeseries/" + col, v, {v.size()});
  }
  if (!st.rows().empty()) {
    f.write("/spacetime/t", st.times(), {st.times().size()});
    f.write("/spacetime/c_bar", st.flat(), {st.rows().size(), st.nx()});
  }
  f.write("/snapshots/t", field_times_, {field_times_.size()});
  f.write("/snapshots/particle_t", particle_times_, {particle_times_.size()});
  if (extra) extra(f);
  f.close();
  write_xdmf();
}

void RunOutput::write_xdmf() {
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  const int nx = grid_.nx, nz = grid_.nz;
  if (!field_times_.empty()) {
    x << "<Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (size_t s = 0; s < field_times_.size(); ++s) {
      const std::string file = snapshot_name("fields", s);
      // 2DCoRectMesh: dimensions and spacing are given slowest first, i.e. (z, x).
      x << " <Grid Name=\"fields_" << s << "\" GridType=\"Uniform\">\n"
        << "  <Time Value=\"" << field_times_[s] << "\"/>\n"
        << "  <Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"" << nz + 1 << " " << nx + 1 << "\"/>\n"
        << "  <Geometry GeometryType=\"ORIGIN_DXDY\">\n"
        << "   <DataItem Dimensions=\"2\" Format=\"XML\">0 0</DataItem>\n"
        << "   <DataItem Dimensions=\"2\" Format=\"XML\">" << grid_.dz() << " " << grid_.dx() << "</DataItem>\n"
        << "  </Geometry>\n";
      for (const auto& n : field_names_[s])
        x << "  <Attribute Name=\"" << n << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          << "   <DataItem Dimensions=\"" << nz << " " << nx << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
          << file << ":/" << n << "</DataItem>\n  </Attribute>\n";
      x << " </Grid>\n";
    }
    x << "</Grid>\n";
  }
  if (!particle_times_.empty()) {
    x << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (size_t s = 0; s < particle_times_.size(); ++s) {
      const std::string file = snapshot_name("particles", s);
      const size_t n = particle_counts_[s];
      x << " <Grid Name=\"particles_" << s << "\" GridType=\"Uniform\">\n"
        << "  <Time Value=\"" << particle_times_[s] << "\"/>\n"
        << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
        << "  <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << n
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/position</DataItem></Geometry>\n"
        << "  <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"" << n
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/radius</DataItem></Attribute>\n"
        << "  <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"" << n
        << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << file << ":/species</DataItem></Attribute>\n"
        << "  <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\"><DataItem Dimensions=\"" << n
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/velocity</DataItem></Attribute>\n"
        << " </Grid>\n";
    }
    x << "</Grid>\n";
  }
  x << "</Domain>\n</Xdmf>\n";
  dir_.write_text("data.xdmf", x.str());
}

void RunOutput::finish(const Json& summary, bool figures) {
  if (!dir_.writes()) return;
  try {
    check_finite(summary);
  } catch (const std::logic_error& e) {
    throw RunError(std::string("summary.json would contain a ") + e.what());
  }
  dir_.write_text("summary.json", json_text(summary));
  if (figures) make_figures(dir_.path());
}

bool make_figures(const std::string& run_dir, const std::string& script_name) {
  // Debian's python3 (with python3-matplotlib and python3-h5py) lives in /usr/bin;
  // a python3 earlier on PATH (pyenv, venv) may lack them.
  std::string py = "/usr/bin/python3";
  if (!fs::exists(py)) py = "python3";
  std::string script = std::string(GRANRT_SOURCE_DIR) + "/scripts/" + script_name;
  if (const char* s = std::getenv("GRANRT_PLOT_SCRIPT")) script = s;
  if (!fs::exists(script)) {
    std::cerr << "granrt: figures skipped: plotting script " << script << " not found\n";
    return false;
  }
  const std::string probe = py + " -c 'import matplotlib, h5py' >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) {
    std::cerr << "granrt: figures skipped: " << py
              << " lacks matplotlib/h5py (install python3-matplotlib python3-h5py)\n";
    return false;
  }
  std::error_code ec;
  fs::create_directories(fs::path(run_dir) / "figures", ec);  // a kept run directory may have none
  const std::string cmd = py + " '" + script + "' '" + run_dir + "' > '" + run_dir + "/figures/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "granrt: figures failed; see " << run_dir << "/figures/plot.log\n";
    return false;
  }
  return true;
}

}  // namespace granrt
