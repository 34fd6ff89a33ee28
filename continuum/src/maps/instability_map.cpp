// Instability maps: point grid, MPI/OpenMP distribution, resume, gathering.
#include "granrt/continuum/maps/instability_map.hpp"

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <toml.hpp>

#include "granrt/atomic_file.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/progress.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;

namespace granrt::continuum {

namespace {

std::vector<std::string> point_sets(const MapSpec& spec, const std::vector<double>& values) {
  std::vector<std::string> sets = spec.sets;
  for (size_t a = 0; a < spec.axes.size(); ++a) {
    const KeySpec* k = Schema::granrt().find(spec.axes[a].key);
    char buf[64];
    if (k && k->type == KeyType::Integer)
      std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(std::llround(values[a])));
    else
      std::snprintf(buf, sizeof buf, "%.17g", values[a]);
    sets.push_back(spec.axes[a].key + "=" + buf);
  }
  return sets;
}

std::string spec_text(const MapSpec& spec) {
  std::ostringstream os;
  os << "case = " << format_value(Value(fs::absolute(spec.case_path).string())) << "\n";
  os << "method = " << format_value(Value(spec.method)) << "\n";
  os << "sets = [";
  for (size_t j = 0; j < spec.sets.size(); ++j) os << (j ? ", " : "") << format_value(Value(spec.sets[j]));
  os << "]\n";
  for (size_t a = 0; a < spec.axes.size(); ++a) {
    os << "[axis" << a << "]\nkey = " << format_value(Value(spec.axes[a].key)) << "\nstart = " << format_value(Value(spec.axes[a].start))
       << "\nstop = " << format_value(Value(spec.axes[a].stop)) << "\nn = " << spec.axes[a].n << "\n";
  }
  return os.str();
}

std::string point_file(const std::string& dir, size_t idx) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", idx);
  return (fs::path(dir) / "points" / (std::string(buf) + ".toml")).string();
}

std::string opt_text(const std::optional<double>& v) { return v ? format_value(Value(*v)) : "\"none\""; }

void write_point(const std::string& path, const std::vector<double>& values, const PointResult& r) {
  std::ostringstream os;
  os << "values = [";
  for (size_t j = 0; j < values.size(); ++j) os << (j ? ", " : "") << format_value(Value(values[j]));
  os << "]\nok = " << (r.ok ? "true" : "false") << "\nreason = " << format_value(Value(r.reason))
     << "\nunstable = " << (r.unstable ? "true" : "false") << "\nonset_time_s = " << opt_text(r.onset_time_s)
     << "\nwavelength_over_H = " << opt_text(r.wavelength_over_H)
     << "\ngrowth_rate_max_per_s = " << opt_text(r.growth_rate_max_per_s) << "\n";
  write_file_atomic(path, os.str());
}

std::optional<PointResult> read_point(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  try {
    const auto t = toml::parse(path);
    PointResult r;
    r.ok = toml::find<bool>(t, "ok");
    r.reason = toml::find<std::string>(t, "reason");
    r.unstable = toml::find<bool>(t, "unstable");
    auto opt = [&](const char* k) -> std::optional<double> {
      const auto& v = toml::find(t, k);
      if (v.is_string()) return std::nullopt;
      return v.is_integer() ? static_cast<double>(v.as_integer()) : v.as_floating();
    };
    r.onset_time_s = opt("onset_time_s");
    r.wavelength_over_H = opt("wavelength_over_H");
    r.growth_rate_max_per_s = opt("growth_rate_max_per_s");
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // damaged point file: recompute it
  }
}

}  // namespace

std::vector<std::vector<double>> map_points(const MapSpec& spec) {
  if (spec.axes.empty() || spec.axes.size() > 2) throw InputError("granrt map: one or two --vary axes are needed");
  std::vector<std::vector<double>> pts;
  const long long n0 = spec.axes[0].n, n1 = spec.axes.size() > 1 ? spec.axes[1].n : 1;
  if (n0 * n1 > 1000000) throw InputError("granrt map: " + std::to_string(n0 * n1) + " points is too many (at most 10^6)");
  for (long long j = 0; j < n1; ++j)
    for (long long i = 0; i < n0; ++i) {
      std::vector<double> v = {spec.axes[0].value(i)};
      if (spec.axes.size() > 1) v.push_back(spec.axes[1].value(j));
      pts.push_back(v);
    }
  // Validate the first point's full case now (bad --set, bad case file) -> InputError before any work.
  const Case first = load_case(spec.case_path, point_sets(spec, pts.front()));
  // A nonlinear map whose every point would fail (grid too large, bad calibration) is bad input.
  if (spec.method == "nonlinear") check_continuum_inputs(first);
  return pts;
}

int run_map(const MapSpec& spec, const PointEvaluator& eval, const MapOptions& opt) {
  const auto pts = map_points(spec);
  int rank = 0, size = 1, mpi_on = 0;
  MPI_Initialized(&mpi_on);
  if (mpi_on) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  const std::string dir = opt.out_dir;
  const std::string spec_now = spec_text(spec);
  // Directory policy (rank 0 decides, everybody follows after the barrier).
  int verdict = 0;  // 0 ok, 1 refuse
  std::string why;
  if (rank == 0) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
      verdict = 1;
      why = "--out '" + dir + "' exists and is not a directory";
    } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
      std::string old;
      try {
        old = read_file((fs::path(dir) / "map.spec.toml").string());
      } catch (const InputError&) {
      }
      if (old != spec_now) {
        if (!opt.force) {
          verdict = 1;
          why = "--out '" + dir + "' holds a different map (or other files); refusing to overwrite it (use --force)";
        } else {
          fs::remove_all(fs::path(dir) / "points", ec);
        }
      }
    }
    if (!verdict) {
      fs::create_directories(fs::path(dir) / "points", ec);
      if (ec) {
        verdict = 1;
        why = "--out '" + dir + "': cannot create directory: " + ec.message();
      } else {
        write_file_atomic((fs::path(dir) / "map.spec.toml").string(), spec_now);
      }
    }
  }
  if (mpi_on) MPI_Bcast(&verdict, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (verdict) throw InputError(rank == 0 ? why : "map output directory refused by rank 0");

  std::vector<size_t> mine;
  for (size_t p = 0; p < pts.size(); ++p)
    if (static_cast<int>(p % static_cast<size_t>(size)) == rank && !read_point(point_file(dir, p))) mine.push_back(p);
  const size_t skipped_total = pts.size() / static_cast<size_t>(size);
  if (rank == 0 && !opt.quiet)
    std::cout << "[map] " << pts.size() << " points over " << size << " rank(s); " << mine.size()
              << " to compute on rank 0 (finished points are reused)\n";
  (void)skipped_total;
  Progress progress("map", 0, static_cast<double>(mine.size()), 5.0, opt.quiet || rank != 0, "points/s",
                    "point %.0f / %.0f");
  size_t done = 0;
  auto do_point = [&](size_t p) {
    PointResult r;
    try {
      const Case c = load_case(spec.case_path, point_sets(spec, pts[p]));
      char sub[32];
      std::snprintf(sub, sizeof sub, "point_%06zu", p);
      r = eval(c, (fs::path(dir) / "points" / sub).string());
    } catch (const std::exception& e) {
      r = PointResult{};
      r.ok = false;
      r.reason = e.what();
    }
    write_point(point_file(dir, p), pts[p], r);
  };
  if (opt.thread_safe) {
#pragma omp parallel for schedule(dynamic, 1)
    for (size_t j = 0; j < mine.size(); ++j) {
      do_point(mine[j]);
#pragma omp critical
      {
        ++done;
        progress.update(static_cast<double>(done), static_cast<double>(done));
      }
    }
  } else {
    for (size_t j = 0; j < mine.size(); ++j) {
      do_point(mine[j]);
      ++done;
      progress.update(static_cast<double>(done), static_cast<double>(done));
    }
  }
  if (mpi_on) MPI_Barrier(MPI_COMM_WORLD);
  int failed = 0;
  if (rank == 0) {
    // Gather every point from disk into map.csv and map.h5.
    std::ostringstream csv;
    for (const auto& a : spec.axes) csv << a.key << ",";
    csv << "ok,unstable,onset_time_s,wavelength_over_H,growth_rate_max_per_s,reason\n";
    const size_t np = pts.size();
    std::vector<double> uns(np), onset(np), wl(np), gr(np), okv(np), vals(np * spec.axes.size());
    // No NaN in outputs: -1 marks "none" for the positive quantities (onset time,
    // wavelength); failed points carry ok = 0 and growth rate 0.
    auto nanor = [](const std::optional<double>& v) { return v ? *v : -1.0; };
    for (size_t p = 0; p < np; ++p) {
      auto r = read_point(point_file(dir, p));
      if (!r) throw RunError("map point " + std::to_string(p) + " has no result file after the run");
      for (size_t a = 0; a < spec.axes.size(); ++a) {
        csv << format_value(Value(pts[p][a])) << ",";
        vals[p * spec.axes.size() + a] = pts[p][a];
      }
      std::string reason = r->reason;
      for (auto& ch : reason)
        if (ch == ',' || ch == '\n') ch = ';';
      auto o = [](const std::optional<double>& v) { return v ? format_value(Value(*v)) : std::string(""); };
      csv << (r->ok ? 1 : 0) << "," << (r->unstable ? 1 : 0) << "," << o(r->onset_time_s) << "," << o(r->wavelength_over_H)
          << "," << o(r->growth_rate_max_per_s) << "," << reason << "\n";
      failed += r->ok ? 0 : 1;
      okv[p] = r->ok;
      uns[p] = r->unstable;
      onset[p] = nanor(r->onset_time_s);
      wl[p] = nanor(r->wavelength_over_H);
      gr[p] = r->growth_rate_max_per_s ? *r->growth_rate_max_per_s : 0.0;
    }
    write_file_atomic((fs::path(dir) / "map.csv").string(), csv.str());
    H5File h((fs::path(dir) / "map.h5").string());
    std::vector<size_t> shape;
    for (size_t a = spec.axes.size(); a-- > 0;) shape.push_back(static_cast<size_t>(spec.axes[a].n));  // slowest first
    h.write("/ok", okv, shape);
    h.write("/unstable", uns, shape);
    h.write("/onset_time_s", onset, shape);  // -1 = none (stable or failed)
    h.write("/wavelength_over_H", wl, shape);
    h.write("/growth_rate_max_per_s", gr, shape);
    h.write("/values", vals, {np, spec.axes.size()});
    for (size_t a = 0; a < spec.axes.size(); ++a) {
      std::vector<double> ax;
      for (long long j = 0; j < spec.axes[a].n; ++j) ax.push_back(spec.axes[a].value(j));
      h.write("/axis" + std::to_string(a), ax, {ax.size()});
      h.write_attribute("/axis" + std::to_string(a), "key", spec.axes[a].key);
    }
    h.write_attribute("/", "method", spec.method);
    h.write_attribute("/", "granrt_version", std::string(kVersionString));
    h.write_attribute("/", "spec", spec_now);
    h.close();
    if (!opt.quiet)
      std::cout << "[map] " << np << " points, " << failed << " failed; map.csv and map.h5 in " << dir << "\n";
  }
  if (mpi_on) MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return failed;
}

}  // namespace granrt::continuum
