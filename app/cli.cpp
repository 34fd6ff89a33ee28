// Command-line parsing (see cli.hpp). The tokens are read by hand: with CLI11 each option still
// needs its value check and message here, and CLI11's own messages must be translated into
// these, so it came out longer (338 -> 357 lines for the same messages and exit codes).
#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "commands.hpp"
#include "granrt/case_schema.hpp"
#include "granrt/errors.hpp"

namespace granrt::cli {

const std::vector<CommandSpec>& commands() {
  static const std::vector<CommandSpec> cmds = {
      {"continuum", "granrt continuum CASE.toml [--set KEY=VALUE]... [--out DIR] [--force] [--restart CHECKPOINT] [--quiet] [-- PETSC_OPTIONS]",
       "Run the 2D x-z continuum model (segregation-diffusion-advection + variable-viscosity Stokes).",
       {"--set", "--out", "--force", "--restart", "--quiet", "--"}, 1, 1, cmd::continuum},
      {"channel", "granrt channel CASE.toml [--set KEY=VALUE]... [--out DIR] [--force] [--restart CHECKPOINT] [--quiet] [-- PETSC_OPTIONS]",
       "Steady channel fed with the [initial] mixture: c(x, z) marched along the flow y (docs/channel.md).",
       {"--set", "--out", "--force", "--restart", "--quiet", "--"}, 1, 1, cmd::channel},
      {"dem", "granrt dem CASE.toml [--set KEY=VALUE]... [--out DIR] [--force] [--restart CHECKPOINT] [--export-lammps DIR] "
              "[--engine builtin|lammps [--np N] [--launcher CMD] [--prepare-only]] [--quiet]",
       "Run the soft-sphere DEM chute flow with the built-in DEM or LAMMPS (or export it as a LAMMPS deck).",
       {"--set", "--out", "--force", "--restart", "--export-lammps", "--engine", "--np", "--launcher", "--prepare-only",
        "--quiet"},
       1, 1, cmd::dem},
      {"stability", "granrt stability CASE.toml [--set KEY=VALUE]... [--out DIR] [--force] [--quiet]",
       "Linear stability of the segregating base state: sigma(k, t), fastest wavelength, onset estimate.",
       {"--set", "--out", "--force", "--quiet"}, 1, 1, cmd::stability},
      {"map", "granrt map CASE.toml --vary KEY=START:STOP:N [--vary ...] [--method linear|nonlinear] [--set KEY=VALUE]... [--out DIR] [--force] [--quiet]",
       "Parametric instability map over one or two case keys.",
       {"--vary", "--method", "--set", "--out", "--force", "--quiet"}, 1, 1, cmd::map},
      {"calibrate", "granrt calibrate DEM_RUN_DIR... --out FILE.toml [--fit CLOSURES --base CALIBRATION] [--law LABEL] [--until SECONDS] [--cells] [--from SECONDS] [--collective] [--column-si] [--wall] | granrt calibrate --suite CASE.toml --out FILE.toml [--plan]",
       "Fit the continuum closures (segregation, diffusivity, mu(I), packing) from DEM runs.",
       {"--out", "--suite", "--plan", "--fit", "--base", "--law", "--until", "--cells", "--from", "--collective", "--column-si", "--wall", "--force", "--quiet"}, 0, -1, cmd::calibrate},
      {"compare", "granrt compare RUN_DIR RUN_DIR... [--allow-different] [--time t|strain] [--window SECONDS] [--out DIR] [--force]",
       "Compare runs of the same case (DEM, continuum, LAMMPS, stability): table with differences, figures.",
       {"--allow-different", "--time", "--window", "--out", "--force"}, 2, -1, cmd::compare},
      {"apriori", "granrt apriori RUN_DIR [--set KEY=VALUE]... [--window SECONDS] [--every SECONDS] [--out DIR] [--force] [--quiet] [-- PETSC_OPTIONS]",
       "A priori test: the continuum's Stokes response and tendencies evaluated on the states of a DEM run (docs/a-priori.md).",
       {"--set", "--window", "--every", "--out", "--force", "--quiet", "--"}, 1, 1, cmd::apriori},
      {"analyze", "granrt analyze RUN_DIR",
       "Recompute summary.json and figures of a run directory from its stored data.",
       {"--quiet"}, 1, 1, cmd::analyze},
      {"keys", "granrt keys [--markdown]",
       "List every case-file key with its default, unit and allowed range.",
       {"--markdown"}, 0, 0, cmd::keys},
  };
  return cmds;
}

const CommandSpec* find_command(const std::string& name) {
  for (const auto& c : commands())
    if (c.name == name) return &c;
  return nullptr;
}

std::string main_help() {
  std::ostringstream os;
  os << "granrt — segregation-driven Rayleigh-Taylor instability in granular chute flows\n\n"
        "usage: granrt SUBCOMMAND [ARGS]   |   granrt --help   |   granrt --version\n\nsubcommands:\n";
  for (const auto& c : commands()) {
    os << "  " << c.name;
    os << std::string(c.name.size() < 11 ? 11 - c.name.size() : 1, ' ') << c.summary << "\n";
  }
  os << "\n`granrt SUBCOMMAND --help` shows its options. Exit status: 0 success, 1 run failed, 2 bad input.\n";
  return os.str();
}

std::string command_help(const CommandSpec& c) {
  std::ostringstream os;
  os << "usage: " << c.usage << "\n\n" << c.summary << "\n\noptions:\n";
  auto has = [&](const char* o) { return std::find(c.options.begin(), c.options.end(), o) != c.options.end(); };
  if (has("--set")) os << "  --set KEY=VALUE      override a case key (e.g. --set geometry.theta_deg=24); see `granrt keys`\n";
  if (has("--out")) os << "  --out DIR|FILE       output run directory (default runs/<case>-<solver>)\n";
  if (has("--force")) os << "  --force              allow writing into a non-empty run directory\n";
  if (has("--restart")) os << "  --restart CHECKPOINT continue a run from a checkpoint file\n";
  if (has("--export-lammps")) os << "  --export-lammps DIR  write DIR/in.granrt + data file at t = 0 (after settling) and stop\n";
  if (has("--engine"))
    os << "  --engine builtin|lammps  the built-in DEM (default) or LAMMPS on the exported deck: writes the deck and a\n"
          "                       SLURM job script into --out, runs `lmp` there and turns its dumps into the run directory\n"
          "  --np N               MPI ranks of lmp (--engine lammps; launched with `mpirun -np N` unless --launcher)\n"
          "  --launcher CMD       command prefix for lmp, e.g. \"mpirun -np 8\" or \"srun\" (--engine lammps)\n"
          "  --prepare-only       write the deck and job script, do not run (--engine lammps)\n"
          "  (--engine lammps --restart DIR/restart.granrt.a|b --out DIR continues the LAMMPS run in DIR from that\n"
          "   restart file with DIR/in.granrt.continue and imports all its dumps)\n";
  if (has("--vary")) os << "  --vary KEY=A:B:N     vary a numeric case key over N values from A to B (repeat for 2D maps)\n";
  if (has("--method")) os << "  --method M           linear (stability analysis per point) or nonlinear (continuum per point)\n";
  if (has("--suite")) os << "  --suite CASE.toml    run the DEM calibration suite for the materials of CASE, then fit\n";
  if (has("--plan")) os << "  --plan               with --suite: print the planned runs as granrt dem command lines and exit\n";
  if (has("--allow-different")) os << "  --allow-different    compare runs of different physical cases (named keys differ) anyway\n";
  if (has("--time")) os << "  --time t|strain      time axis of the figures: t (s) or the accumulated base strain (mean downslope speed / H)\n";
  if (has("--window") && c.name == "apriori")
    os << "  --window SECONDS     length of each test interval (default 2.5 s)\n";
  else if (has("--window"))
    os << "  --window SECONDS     time window of the averaged rolls and bands and of the windowed growth rates (default 5 s)\n";
  if (has("--every")) os << "  --every SECONDS      spacing of the test intervals' starts (default: the window, back to back)\n";
  if (has("--fit")) os << "  --fit LIST           closures to fit from these runs: rheology,packing,diffusion,segregation (default rheology,diffusion,segregation; packing alone: phi(c, I) from the layer history, unsteady flows allowed)\n";
  if (has("--base")) os << "  --base CALIBRATION   with --fit: the calibration (a name in calibration/, e.g. default, study, columns, or a file) the other closures come from\n";
  if (has("--law")) os << "  --law LABEL          write this segregation law (e.g. fan/d_bar/inertial) instead of the AICc choice\n";
  if (has("--until"))
    os << "  --until SECONDS      only the outputs at t <= SECONDS of every run (an instability run before its bands form)\n";
  if (has("--cells"))
    os << "  --cells              segregation samples from the per-cell species drift of the field snapshots\n"
          "                       (valid in plumes and rolls; docs/calibration.md)\n";
  if (has("--from")) os << "  --from SECONDS       with --cells: only the snapshots at t >= SECONDS; with --fit packing: only the outputs at t >= SECONDS;\n"
                           "                       with --fit segregation (layers): only the layer drifts at t >= SECONDS (a column's late state)\n";
  if (has("--collective"))
    os << "  --collective         also fit the laws with a collective-diffusion (gradient) term in the layer drift\n"
          "                       (diffusion.kappa_collective; docs/calibration.md §15: chosen by AICc on the columns, it predicts them no better)\n";
  if (has("--column-si"))
    os << "  --column-si          also fit the laws with the column term: w_s + C_SI sqrt(g d_small) ln(1 - SI), SI the column's\n"
          "                       segregation index (segregation.C_SI; docs/calibration.md §16)\n";
  if (has("--wall"))
    os << "  --wall               also fit the laws with the basal wall term: w_s + C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)),\n"
          "                       zeta the height above the base (segregation.C_wall, l_wall; docs/calibration.md §19)\n";
  if (has("--markdown")) os << "  --markdown           print docs/case-format.md tables\n";
  if (has("--quiet")) os << "  --quiet              no progress lines\n";
  if (has("--")) os << "  -- OPTIONS           everything after -- goes to PETSc (e.g. -- -ksp_monitor)\n";
  os << "  --help               this text\n";
  return os.str();
}

static double parse_number(const std::string& what, const std::string& s) {
  char* end = nullptr;
  double d = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(d))
    throw InputError(what + ": '" + s + "' is not a finite number");
  return d;
}

Vary parse_vary(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos) throw InputError("--vary '" + text + "': expected KEY=START:STOP:N");
  Vary v;
  v.key = text.substr(0, eq);
  const KeySpec* k = Schema::granrt().find(v.key);
  if (!k)
    throw InputError("--vary: unknown key '" + v.key + "' (nearest valid key: '" + Schema::granrt().nearest(v.key) + "')");
  if (k->type != KeyType::Real && k->type != KeyType::Integer)
    throw InputError("--vary: key '" + v.key + "' is not numeric (it is a " + type_name(k->type) + ")");
  std::vector<std::string> parts;
  std::istringstream is(text.substr(eq + 1));
  std::string p;
  while (std::getline(is, p, ':')) parts.push_back(p);
  if (parts.size() != 3) throw InputError("--vary '" + text + "': expected KEY=START:STOP:N");
  v.start = parse_number("--vary " + v.key + " START", parts[0]);
  v.stop = parse_number("--vary " + v.key + " STOP", parts[1]);
  char* end = nullptr;
  v.n = std::strtoll(parts[2].c_str(), &end, 10);
  if (parts[2].empty() || end != parts[2].c_str() + parts[2].size() || v.n < 1)
    throw InputError("--vary " + v.key + ": N = '" + parts[2] + "' must be an integer >= 1");
  if (v.n > 100000) throw InputError("--vary " + v.key + ": N = " + parts[2] + " is too large (at most 100000)");
  if (v.n == 1 && v.start != v.stop)
    throw InputError("--vary " + v.key + ": N = 1 needs START = STOP");
  for (double x : {v.start, v.stop}) {
    Value val = k->type == KeyType::Integer ? Value(static_cast<long long>(std::llround(x))) : Value(x);
    if (k->type == KeyType::Integer && std::floor(x) != x)
      throw InputError("--vary " + v.key + ": " + parts[0] + ":" + parts[1] + " must be integers for an integer key");
    try {
      Schema::granrt().validate(*k, val);
    } catch (const InputError& e) {
      throw InputError("--vary: " + std::string(e.what()));
    }
  }
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw InputError("no subcommand given\n" + main_help());
  a.command = argv[1];
  const CommandSpec* spec = find_command(a.command);
  if (!spec) {
    std::string best;
    size_t bd = 1000;
    for (const auto& c : commands()) {
      size_t d = 0;
      for (size_t i = 0; i < std::max(c.name.size(), a.command.size()); ++i)
        d += (i >= c.name.size() || i >= a.command.size() || c.name[i] != a.command[i]);
      if (d < bd) { bd = d; best = c.name; }
    }
    throw InputError("unknown subcommand '" + a.command + "' (nearest: '" + best + "'); see granrt --help");
  }
  auto allowed = [&](const std::string& o) {
    return std::find(spec->options.begin(), spec->options.end(), o) != spec->options.end();
  };
  bool markdown = false;
  for (int i = 2; i < argc; ++i) {
    std::string s = argv[i];
    std::string val;
    bool has_inline = false;
    if (s.rfind("--", 0) == 0 && s.size() > 2) {
      auto eq = s.find('=');
      if (eq != std::string::npos) {
        val = s.substr(eq + 1);
        s = s.substr(0, eq);
        has_inline = true;
      }
    }
    auto need_value = [&](const std::string& opt) -> std::string {
      if (has_inline) return val;
      if (i + 1 >= argc) throw InputError(opt + " needs a value; see granrt " + a.command + " --help");
      return argv[++i];
    };
    if (s == "--help" || s == "-h") {
      a.help = true;
      return a;
    }
    if (s == "--") {
      if (!allowed("--")) throw InputError("granrt " + a.command + " takes no PETSc options after --");
      for (int j = i + 1; j < argc; ++j) a.run.petsc_args.push_back(argv[j]);
      break;
    }
    if (s.rfind("-", 0) == 0 && s.size() > 1) {
      if (!allowed(s)) {
        std::string opts;
        for (const auto& o : spec->options) opts += " " + o;
        throw InputError("granrt " + a.command + ": unknown option '" + s + "' (allowed:" + opts + " --help)");
      }
      if (s == "--set") a.sets.push_back(need_value(s));
      else if (s == "--out") a.run.out_dir = need_value(s);
      else if (s == "--force") a.run.force = true;
      else if (s == "--quiet") a.run.quiet = true;
      else if (s == "--restart") a.run.restart = need_value(s);
      else if (s == "--export-lammps") a.run.export_lammps = need_value(s);
      else if (s == "--engine") {
        a.engine = need_value(s);
        if (a.engine != "builtin" && a.engine != "lammps")
          throw InputError("--engine '" + a.engine + "': allowed values are builtin | lammps");
      }
      else if (s == "--np") {
        const double n = parse_number("--np", need_value(s));
        if (!(n >= 1 && n <= 1e6) || n != std::floor(n)) throw InputError("--np: a whole number of MPI ranks >= 1");
        a.np = static_cast<int>(n);
      }
      else if (s == "--launcher") a.launcher = need_value(s);
      else if (s == "--prepare-only") a.prepare_only = true;
      else if (s == "--vary") a.vary.push_back(parse_vary(need_value(s)));
      else if (s == "--suite") a.suite = need_value(s);
      else if (s == "--plan") a.plan_only = true;
      else if (s == "--markdown") markdown = true;
      else if (s == "--allow-different") a.allow_different = true;
      else if (s == "--fit") a.fit_list = need_value(s);
      else if (s == "--base") a.base_calibration = need_value(s);
      else if (s == "--law") a.segregation_law = need_value(s);
      else if (s == "--cells") a.cells = true;
      else if (s == "--collective") a.collective = true;
      else if (s == "--column-si") a.column_si = true;
      else if (s == "--wall") a.wall = true;
      else if (s == "--from") {
        a.from_s = parse_number("--from", need_value(s));
        if (!(a.from_s >= 0) || !std::isfinite(a.from_s)) throw InputError("--from: a time >= 0 (s)");
      } else if (s == "--until") {
        a.until_s = parse_number("--until", need_value(s));
        if (!(a.until_s > 0) || !std::isfinite(a.until_s)) throw InputError("--until: a time > 0 (s)");
      }
      else if (s == "--time") {
        a.time_axis = need_value(s);
        if (a.time_axis != "t" && a.time_axis != "strain")
          throw InputError("--time '" + a.time_axis + "': allowed values are t | strain");
      }
      else if (s == "--window") {
        a.window_s = parse_number("--window", need_value(s));
        a.window_given = true;
        if (!(a.window_s > 0)) throw InputError("--window " + std::to_string(a.window_s) + ": must be > 0 (seconds)");
      }
      else if (s == "--every") {
        a.every_s = parse_number("--every", need_value(s));
        if (!(a.every_s > 0)) throw InputError("--every " + std::to_string(a.every_s) + ": must be > 0 (seconds)");
      }
      else if (s == "--method") {
        a.method = need_value(s);
        if (a.method != "linear" && a.method != "nonlinear")
          throw InputError("--method '" + a.method + "': allowed values are linear | nonlinear");
      }
      if (s == "--out" && a.run.out_dir.empty()) throw InputError("--out needs a non-empty value");
      if (s == "--restart" && a.run.restart.empty()) throw InputError("--restart needs a checkpoint path");
      continue;
    }
    a.positional.push_back(argv[i]);
  }
  if (markdown) a.method = "markdown";
  const int np = static_cast<int>(a.positional.size());
  if (a.command == "calibrate") {
    if (a.suite.empty() && np == 0) throw InputError("granrt calibrate: give DEM run directories or --suite CASE.toml");
    if (!a.suite.empty() && np > 0) throw InputError("granrt calibrate: --suite and run directories are exclusive");
    if (a.plan_only && a.suite.empty()) throw InputError("granrt calibrate: --plan needs --suite CASE.toml");
    if (a.run.out_dir.empty()) throw InputError("granrt calibrate: --out FILE.toml is required");
    if (!a.suite.empty() && (!a.fit_list.empty() || !a.base_calibration.empty() || !a.segregation_law.empty() || a.until_s > 0))
      throw InputError("granrt calibrate: --fit, --base, --law and --until go with run directories, not with --suite");
    if (!a.suite.empty() && (a.cells || a.from_s >= 0))
      throw InputError("granrt calibrate: --cells and --from go with run directories, not with --suite");
    if (a.from_s >= 0 && !a.cells && a.fit_list.find("packing") == std::string::npos &&
        a.fit_list.find("segregation") == std::string::npos)
      throw InputError("granrt calibrate: --from needs --cells, --fit packing or --fit segregation");
    if (a.collective && (!a.suite.empty() || a.cells || (!a.fit_list.empty() && a.fit_list.find("segregation") == std::string::npos)))
      throw InputError("granrt calibrate: --collective needs the layer segregation fit (run directories, no --cells, segregation among --fit)");
    if (a.column_si && (!a.suite.empty() || a.cells || (!a.fit_list.empty() && a.fit_list.find("segregation") == std::string::npos)))
      throw InputError("granrt calibrate: --column-si needs the layer segregation fit (run directories, no --cells, segregation among --fit)");
    if (a.wall && (!a.suite.empty() || a.cells || (!a.fit_list.empty() && a.fit_list.find("segregation") == std::string::npos)))
      throw InputError("granrt calibrate: --wall needs the layer segregation fit (run directories, no --cells, segregation among --fit)");
    if (a.from_s >= 0 && a.until_s > 0 && !(a.until_s > a.from_s))
      throw InputError("granrt calibrate: --until must be later than --from");
    if (!a.base_calibration.empty() && a.fit_list.empty())
      throw InputError("granrt calibrate: --base needs --fit (the closures to fit; the others come from the base)");
  } else {
    if (np < spec->min_positional)
      throw InputError("granrt " + a.command + ": missing argument; usage: " + spec->usage);
    if (spec->max_positional >= 0 && np > spec->max_positional)
      throw InputError("granrt " + a.command + ": unexpected argument '" + a.positional[static_cast<size_t>(spec->max_positional)] +
                       "'; usage: " + spec->usage);
  }
  if (a.command == "map") {
    if (a.vary.empty()) throw InputError("granrt map: at least one --vary KEY=START:STOP:N is required");
    if (a.vary.size() > 2) throw InputError("granrt map: at most two --vary options (1D or 2D maps)");
    if (a.vary.size() == 2 && a.vary[0].key == a.vary[1].key)
      throw InputError("granrt map: --vary " + a.vary[0].key + " given twice");
    for (const auto& v : a.vary)
      for (const auto& s : a.sets)
        if (s.rfind(v.key + "=", 0) == 0)
          throw InputError("granrt map: key '" + v.key + "' is both varied (--vary) and set (--set)");
  }
  if (!a.run.restart.empty() && !a.run.export_lammps.empty())
    throw InputError("granrt dem: --restart and --export-lammps are exclusive");
  if (a.engine != "lammps" && (a.np != 1 || !a.launcher.empty() || a.prepare_only))
    throw InputError("granrt dem: --np, --launcher and --prepare-only go with --engine lammps");
  if (a.engine == "lammps" && !a.run.export_lammps.empty())
    throw InputError("granrt dem --engine lammps: --export-lammps is for the built-in engine "
                     "(--engine lammps --prepare-only writes the deck)");
  if (a.engine == "lammps" && !a.run.restart.empty() && a.prepare_only)
    throw InputError("granrt dem --engine lammps: --restart continues a LAMMPS run; --prepare-only writes a new deck");
  return a;
}

}  // namespace granrt::cli
