#pragma once
// Command-line parsing for every granrt subcommand (one spec per subcommand).
// Bad command lines throw granrt::InputError -> exit 2 with a message naming
// the argument, the value and what is allowed.
#include <string>
#include <vector>

#include "granrt/run_options.hpp"

namespace granrt::cli {

struct Vary {
  std::string key;
  double start = 0, stop = 0;
  long long n = 1;
};

struct Args {
  std::string command;
  std::vector<std::string> positional;  ///< CASE.toml or RUN_DIRs
  std::vector<std::string> sets;        ///< --set KEY=VALUE, in order
  std::vector<Vary> vary;               ///< map: --vary KEY=START:STOP:N
  std::string method = "linear";        ///< map: linear | nonlinear
  std::string suite;                    ///< calibrate --suite CASE.toml
  bool plan_only = false;               ///< calibrate --suite ... --plan
  std::string fit_list;                 ///< calibrate --fit rheology,diffusion,segregation
  std::string base_calibration;         ///< calibrate --base CALIBRATION
  std::string segregation_law;          ///< calibrate --law LABEL
  double until_s = -1;                  ///< calibrate --until SECONDS (< 0: not given)
  bool collective = false;              ///< calibrate --collective: also the laws with a gradient term in the drift
  bool wall = false;                    ///< calibrate --wall: also the laws with the basal wall term
  bool column_si = false;               ///< calibrate --column-si: also the laws with the column term C_SI ln(1 - SI)
  bool cells = false;                   ///< calibrate --cells: segregation from the per-cell species drift
  double from_s = -1;                   ///< calibrate --from SECONDS (with --cells; < 0: not given)
  bool allow_different = false;         ///< compare: runs of different physical cases
  std::string time_axis = "t";          ///< compare: figure time axis, t | strain
  double window_s = 5.0;                ///< compare: window of the averaged rolls and bands (s); apriori: interval
  bool window_given = false;            ///< --window was on the command line
  double every_s = 0;                   ///< apriori: spacing of the intervals (s; 0 = the window)
  std::string engine = "builtin";       ///< dem: builtin | lammps
  int np = 1;                           ///< dem --engine lammps: MPI ranks of lmp
  std::string launcher;                 ///< dem --engine lammps: command prefix (default "mpirun -np NP" when NP > 1)
  bool prepare_only = false;            ///< dem --engine lammps: write the deck and job script, do not run
  bool help = false;
  RunOptions run;
};

/// A subcommand: the options it accepts (for parsing and --help) and what runs it. This table
/// is the single dispatch of main.cpp.
struct CommandSpec {
  std::string name;
  std::string usage;
  std::string summary;
  std::vector<std::string> options;  ///< e.g. "--set", "--out", "--force"
  int min_positional, max_positional;  ///< -1 = unbounded
  int (*run)(const Args&);             ///< the subcommand (commands.hpp); returns the exit status
};

const std::vector<CommandSpec>& commands();
const CommandSpec* find_command(const std::string& name);

/// Parse argv[1..]: argv[1] is the subcommand.
Args parse(int argc, char** argv);

std::string main_help();
std::string command_help(const CommandSpec& c);

/// Parse "KEY=START:STOP:N" with validation against the case schema.
Vary parse_vary(const std::string& text);

}  // namespace granrt::cli
