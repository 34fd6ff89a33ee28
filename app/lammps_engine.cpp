// `granrt dem --engine lammps` (see lammps_engine.hpp).
#include "lammps_engine.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/dem/lammps_export.hpp"
#include "granrt/dem/lammps_import.hpp"
#include "granrt/errors.hpp"
#include "granrt/run_directory.hpp"

namespace fs = std::filesystem;

namespace granrt::cmd {

namespace {

// An executable named `name` (a path, or looked up on PATH); "" if none.
std::string find_executable(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string dir; std::getline(ss, dir, ':');) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p.string();
  }
  return "";
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string log_tail(const fs::path& file, int lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string l; std::getline(in, l);) {
    last.push_back(l);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += "\n  " + l;
  return out.empty() ? " (empty)" : out;
}

void write_job_script(const Case& c, const fs::path& dir, int np, const std::string& lmp) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# SLURM job for the LAMMPS run of case '" << c.name << "' (written by granrt dem --engine lammps).\n"
    << "# Submit from this directory: sbatch job.slurm. Set --time from docs/scaling.md (particle-steps / rate).\n"
    << "#SBATCH --job-name=granrt-" << c.name << "\n"
    << "#SBATCH --ntasks=" << np << "\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --time=24:00:00\n"
    << "#SBATCH --output=slurm-%j.out\n"
    << "set -euo pipefail\n"
    << "cd \"${SLURM_SUBMIT_DIR:-.}\"\n"
    << "srun " << lmp << " -in in.granrt -log log.lammps -screen none\n"
    << "# To continue from the newer restart file instead (a job that hit its time limit):\n"
    << "#   srun " << lmp << " -in in.granrt.continue -var restart_file $(ls -t restart.granrt.* | head -1) "
       "-log log.continue.lammps -screen none\n"
    << "granrt analyze .\n";
  write_file_atomic((dir / "job.slurm").string(), s.str());
  fs::permissions(dir / "job.slurm", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
}

}  // namespace

int dem_with_lammps(const Case& c, const cli::Args& a) {
  const std::string dir = a.run.out_dir.empty() ? RunDirectory::default_path(c, "lammps") : a.run.out_dir;
  // 0. What runs it, checked before anything is written.
  const std::string lmp_name = std::getenv("GRANRT_LMP") && *std::getenv("GRANRT_LMP") ? std::getenv("GRANRT_LMP") : "lmp";
  std::string launcher = a.launcher;
  if (launcher.empty() && a.np > 1) launcher = "mpirun -np " + std::to_string(a.np);
  if (!a.prepare_only) {
    if (find_executable(lmp_name).empty())
      throw InputError("granrt dem --engine lammps: '" + lmp_name +
                       "' not found (install the Debian package lammps, or set GRANRT_LMP to the LAMMPS binary)");
    std::stringstream ls(launcher);
    std::string first;
    ls >> first;
    if (!first.empty() && find_executable(first).empty())
      throw InputError("granrt dem --engine lammps: launcher '" + first + "' not found" +
                       (first == "mpirun" ? std::string(" (Debian package openmpi-bin)") : std::string("")));
  }
  // 1. The deck and the job script; or, with --restart, the run directory's own continuation deck.
  std::string deck = "in.granrt", log = "log.lammps", vars;
  if (!a.run.restart.empty()) {
    if (a.run.out_dir.empty())
      throw InputError("granrt dem --engine lammps --restart: give the LAMMPS run directory as --out");
    for (const char* f : {"in.granrt.continue", "case.resolved.toml"})
      if (!fs::is_regular_file(fs::path(dir) / f))
        throw InputError("granrt dem --engine lammps --restart: " + dir + " has no " + f +
                         " (not a LAMMPS run directory written by granrt dem --engine lammps)");
    const Case there = load_case((fs::path(dir) / "case.resolved.toml").string());
    const std::vector<std::string> not_physics = {"run.", "title", "description"};
    if (there.hash(not_physics) != c.hash(not_physics))
      throw InputError("granrt dem --engine lammps --restart: " + dir + " holds another case than " + c.name +
                       " (case.resolved.toml differs in its physical keys)");
    const fs::path file = fs::absolute(a.run.restart);
    if (!fs::is_regular_file(file)) throw InputError("--restart " + a.run.restart + ": no such LAMMPS restart file");
    deck = "in.granrt.continue";
    log = "log.continue.lammps";
    vars = " -var restart_file " + quoted(file.string());
  } else {
    dem::export_lammps(c, dir, a.run.force);
    write_job_script(c, dir, a.np, lmp_name);
  }
  if (a.prepare_only) {
    if (!a.run.quiet)
      std::cout << "granrt dem: LAMMPS deck and job script in " << dir << " (run `sbatch job.slurm` there, or `"
                << (launcher.empty() ? "" : launcher + " ") << lmp_name << " -in in.granrt`, then `granrt analyze " << dir
                << "`)\n";
    return 0;
  }
  // 2. Run LAMMPS in the run directory.
  const std::string cmd = "cd " + quoted(dir) + " && " + (launcher.empty() ? "" : launcher + " ") + quoted(lmp_name) +
                          " -in " + deck + vars + " -log " + log + " -screen none > lmp.stdout 2>&1";
  if (!a.run.quiet) std::cout << "granrt dem: running LAMMPS in " << dir << ": " << cmd << "\n" << std::flush;
  const int st = std::system(cmd.c_str());
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (code != 0) {
    const fs::path lf = fs::exists(fs::path(dir) / log) ? fs::path(dir) / log : fs::path(dir) / "lmp.stdout";
    throw RunError("LAMMPS failed (exit " + std::to_string(code) + ") in " + dir + "; the last lines of " +
                   lf.filename().string() + ":" + log_tail(lf, 15));
  }
  // 3. Its dumps as a run directory.
  dem::import_lammps_run(dir, a.run.quiet);
  return 0;
}

}  // namespace granrt::cmd
