// The calibration suite (see calibration_suite.hpp).
#include "granrt/calibration/calibration_suite.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/calibration/calibrate_runs.hpp"
#include "granrt/json.hpp"
#include "granrt/checkpoint.hpp"
#include "granrt/errors.hpp"
#include "granrt/mixture.hpp"

namespace fs = std::filesystem;

namespace granrt::calibration {

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The physics of a DEM run: its resolved case without names, execution settings and the
// continuum/stability keys (which a DEM run does not read).
std::string physics_hash(const Case& c) {
  std::vector<std::string> ignore = {"title", "description", "dem.threads", "run.progress_interval_s",
                                     "run.checkpoint_interval"};
  for (const auto& p : keys_unread_by("dem")) ignore.push_back(p);
  return c.hash(ignore);
}

std::string shell_quote(const std::string& s) {
  if (s.find_first_of(" '\"$`\\") == std::string::npos) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string tag(double v) {  // 0.25 -> "025", 1.5 -> "150", 24 -> "24"
  char b[32];
  if (std::abs(v - std::round(v)) < 1e-9 && v >= 10)
    std::snprintf(b, sizeof b, "%d", static_cast<int>(std::lround(v)));
  else
    std::snprintf(b, sizeof b, "%03d", static_cast<int>(std::lround(v * 100)));
  return b;
}

std::string hms(double s) {
  char b[32];
  const long t = std::lround(s);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

// A run finished earlier: its summary parses and says neither failed nor interrupted (a
// half-written or damaged summary counts as unfinished, and the run is done again).
bool finished_earlier(const fs::path& summary) {
  const Json s = Json::parse(read_file(summary.string()), nullptr, /*allow_exceptions=*/false);
  return s.is_object() && !s.contains("failed") && !s.value("interrupted", false);
}

}  // namespace

SuitePlan plan_calibration_suite(const Case& base, const SuiteOptions& opt) {
  SuitePlan plan;
  const Mixture mix = Mixture::from_case(base);
  const long long seed0 = base.integer("initial.seed");
  const std::vector<std::string> common = {
      "geometry.length_unit=d_small", "geometry.H=" + fmt(opt.H), "geometry.W=" + fmt(opt.W),
      "geometry.L=" + fmt(opt.L), "initial.kind=homogeneous", "run.output_interval=" + fmt(opt.output_interval)};
  auto add = [&](const std::string& name, const std::string& purpose, std::vector<std::string> ov, double t_end) {
    SuiteRun r;
    r.name = name;
    r.purpose = purpose;
    r.overrides = common;
    r.overrides.insert(r.overrides.end(), ov.begin(), ov.end());
    r.overrides.push_back("run.t_end=" + fmt(t_end));
    r.overrides.push_back("initial.seed=" + std::to_string(seed0 + static_cast<long long>(plan.runs.size())));
    Case c = base;
    for (const auto& o : r.overrides) c.set_from_string(o);  // schema validation of every override
    c.resolve();
    // Cost (lengths in d_small of the run's own material).
    const Mixture m = Mixture::from_case(c);
    const double cl = c.real("initial.large_fraction");
    const double V = c.length_m("geometry.H") * c.length_m("geometry.W") * c.length_m("geometry.L");
    r.particles = c.real("dem.solid_fraction") * V * ((1 - cl) / m.grain_volume_small() + cl / m.grain_volume_large());
    r.steps = t_end / (c.real("dem.dt_over_contact_time") * c.real("dem.contact_time"));
    r.core_seconds = r.particles * r.steps / opt.particle_steps_per_core_s;
    plan.particle_steps += r.particles * r.steps;
    plan.runs.push_back(std::move(r));
  };
  for (double th : opt.slopes_deg) {
    const std::string ts = "geometry.theta_deg=" + fmt(th);
    add("rheo_small_th" + tag(th), "pure small phase: mu(I), phi, kappa",
        {ts, "material.size_ratio=1", "material.density_ratio=1"}, opt.t_end_steady);
    add("rheo_large_th" + tag(th), "pure large phase: mu(I), phi_large, kappa",
        {ts, "material.d_small=" + fmt(mix.d_large()), "material.rho_small=" + fmt(mix.rho_large()),
         "material.size_ratio=1", "material.density_ratio=1"},
        opt.t_end_steady);
  }
  for (double R : opt.segregation_density_ratios)
    for (double c : opt.mixtures)
      add("seg_r" + tag(R) + "_c" + tag(c), "segregation transient: w_s(c, gammadot, p)",
          {"geometry.theta_deg=" + fmt(opt.segregation_slope_deg), "material.density_ratio=" + fmt(R),
           "initial.large_fraction=" + fmt(c)},
          opt.t_end_segregation);
  // Plane-shear cells: the phase's overrides, then the lid. t_end from the target shear rate
  // U / H = I sqrt(P / rho_bar) / d_bar of the phase (wall slip makes the real one ~10 % lower).
  struct Phase {
    std::string name;
    std::vector<std::string> ov;
    double d_bar, rho_bar;
  };
  std::vector<Phase> phases = {
      {"small", {"material.size_ratio=1", "material.density_ratio=1"}, mix.d_small, mix.rho_small},
      {"large",
       {"material.d_small=" + fmt(mix.d_large()), "material.rho_small=" + fmt(mix.rho_large()), "material.size_ratio=1",
        "material.density_ratio=1"},
       mix.d_large(), mix.rho_large()}};
  for (double c : opt.mixtures)
    phases.push_back({"c" + tag(c), {"initial.large_fraction=" + fmt(c)}, mix.d_bar(c), mix.rho_p(c)});
  for (const Phase& ph : phases)
    for (double I : opt.shear_inertial_numbers) {
      const double rate = I * std::sqrt(opt.shear_pressure / ph.rho_bar) / ph.d_bar;  // 1/s
      std::vector<std::string> ov = ph.ov;
      for (const std::string& o : {std::string("dem.cell=shear"), "dem.shear_pressure=" + fmt(opt.shear_pressure),
                                   "dem.shear_inertial_number=" + fmt(I),
                                   "run.output_interval=" + fmt(opt.shear_strain_per_output / rate)})
        ov.push_back(o);
      add("shear_" + ph.name + "_I" + tag(I), "plane shear at I = " + fmt(I) + ": mu(I, c), phi(I, c), kappa", ov,
          opt.shear_strain * std::max(1.0, I / 0.1) / rate);
    }
  double core = 0;
  for (const auto& r : plan.runs) core += r.core_seconds;
  plan.wall_seconds = core / std::max(1, opt.parallel_runs);
  return plan;
}

std::string SuitePlan::text() const {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%-20s %9s %9s %10s  %s\n", "run", "particles", "steps", "est. core", "purpose");
  os << line;
  for (const auto& r : runs) {
    std::snprintf(line, sizeof line, "%-20s %9.0f %9.3g %10s  %s\n", r.name.c_str(), r.particles, r.steps,
                  hms(r.core_seconds).c_str(), r.purpose.c_str());
    os << line;
  }
  std::snprintf(line, sizeof line, "%zu runs, %.3g particle-steps, estimated wall time %s\n", runs.size(),
                particle_steps, hms(wall_seconds).c_str());
  os << line;
  return os.str();
}

std::string SuitePlan::commands(const std::string& case_path, const std::string& runs_dir) const {
  std::ostringstream os;
  for (const auto& r : runs) {
    os << "granrt dem " << shell_quote(case_path) << " --out " << shell_quote((fs::path(runs_dir) / r.name).string())
       << " --force --quiet --set title=" << r.name;
    for (const auto& o : r.overrides) os << " --set " << shell_quote(o);
    os << "\n";
  }
  return os.str();
}

fs::path suite_runs_dir(const std::string& out) {
  return fs::path(out).parent_path() / (fs::path(out).stem().string() + "-runs");
}

std::string suite_plan_text(const std::string& case_path, const std::string& out, const SuiteOptions& opt) {
  const SuitePlan plan = plan_calibration_suite(load_case(case_path), opt);
  return plan.text() + plan.commands(case_path, suite_runs_dir(out).string());
}

int run_calibration_suite(const std::string& case_path, const std::string& out, bool force, const DemRunner& run_dem,
                          const SuiteOptions& opt) {
  if (!run_dem) throw std::logic_error("run_calibration_suite: no DEM runner");
  const Case base = load_case(case_path);
  const SuitePlan plan = plan_calibration_suite(base, opt);
  std::error_code ec;
  if (fs::exists(out, ec) && !force) throw InputError("granrt calibrate: '" + out + "' exists (use --force to replace it)");
  const fs::path runs_dir = suite_runs_dir(out);
  fs::create_directories(runs_dir, ec);
  std::cout << plan.text() << std::flush;
  std::vector<std::string> dirs;
  double done_est = 0, total_est = 0, spent = 0;
  for (const auto& r : plan.runs) total_est += r.core_seconds;
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    const SuiteRun& r = plan.runs[i];
    const fs::path dir = runs_dir / r.name;
    dirs.push_back(dir.string());
    const fs::path summary = dir / "summary.json";
    Case c = base;
    for (const auto& o : r.overrides) c.set_from_string(o);
    c.resolve();
    c.name = r.name;
    if (fs::exists(summary) && finished_earlier(summary)) {
      std::string why;
      try {
        if (physics_hash(load_case((dir / "case.resolved.toml").string())) == physics_hash(c)) {
          std::cout << "[" << i + 1 << "/" << plan.runs.size() << "] " << r.name << ": done earlier, kept\n";
          done_est += r.core_seconds;
          continue;
        }
        why = "its case differs from the plan";
      } catch (const std::exception& e) {
        why = std::string("its case cannot be read: ") + e.what();
      }
      std::cout << "[" << i + 1 << "/" << plan.runs.size() << "] " << r.name << ": existing run replaced (" << why
                << ")\n";
    }
    RunOptions ro;
    ro.out_dir = dir.string();
    ro.force = true;  // a failed or interrupted earlier attempt is replaced
    ro.quiet = true;
    const double eta = spent > 0 && done_est > 0 ? (total_est - done_est) * spent / done_est : total_est - done_est;
    std::cout << "[" << i + 1 << "/" << plan.runs.size() << "] " << r.name << " (" << r.purpose << "), ETA "
              << hms(eta / std::max(1, opt.parallel_runs)) << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = run_dem(c, ro);
    spent += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    done_est += r.core_seconds;
    if (rc != 0) {
      std::cout << "run " << r.name << " interrupted; rerun the same command to resume\n";
      return rc;
    }
  }
  CalibrationOptions copt;
  copt.samples.unsteady_segregation_only = true;
  return run_calibrate(dirs, out, force, copt);
}

}  // namespace granrt::calibration
