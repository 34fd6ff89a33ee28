#pragma once
// Export of a granrt DEM case to LAMMPS (the cross-check of docs/performance-dem.md):
// the same particles, base, box, gravity, contact law and coefficients, run by
// `lmp -in in.granrt` (or under `mpirun -np N lmp -in in.granrt`) from DIR. The output
// follows the import contract of lammps_import.hpp, so `granrt analyze DIR` turns it
// into a run directory.
//
//   DIR/case.resolved.toml  the case (with its seed)
//   DIR/data.granrt         particles at t = 0 (lammps_data.hpp)
//   DIR/in.granrt           the deck
//
// The deck (LAMMPS 29 Sep 2021, GRANULAR package):
//   units si; atom_style sphere; boundary p p m; processors * * 1; comm_modify vel yes
//   pair_style granular with, for every type pair (1 small, 2 large, 3 base),
//     pair_coeff i j hooke k_n gamma_n tangential linear_history k_t x_gamma_t mu damping velocity
//   (absolute damping gamma_n in kg/s, x_gamma_t = gamma_t / gamma_n = dem.tangential_damping);
//   the base (type 3) is not integrated and feels no gravity; base-base pairs are
//   excluded from the neighbour list; the flat floor z = 0 is a fix wall/gran granular
//   per moving species (small and large) with the species-base coefficients;
//   fix gravity g (0, sin theta, -cos theta) on the moving particles; fix nve/sphere;
//   timestep = granrt's dt; reset_timestep 0 at t = 0; dump.granrt.* at granrt's own output
//   steps round(k T / dt) and the last step round(t_end / dt) (a dump_modify every variable)
//   with `id type radius x y z vx vy vz`; restart files restart.granrt.a / .b (alternating) every
//   run.checkpoint_interval; run to t_end.
//   DIR/in.granrt.continue continues the flow run from one of those restart files to the same
//   last step (lmp -in in.granrt.continue -var restart_file restart.granrt.a; its dumps start
//   after the restart step). The restart file carries the pair springs (fix NEIGH_HISTORY);
//   LAMMPS 29 Sep 2021 stores no state of fix wall/gran, so the springs of the few grains touching
//   the floor restart at zero (measured on the tiny case: 5 grains, velocity kick 5e-6 m/s against
//   1.5e-2 m/s when every spring restarts at zero, as from a data file).
//
// What the deck starts from. A data file carries no pair history, so LAMMPS starts any
// exported state with every tangential spring at zero. export_lammps therefore exports the
// one state of granrt's run that has no springs, the random placement at rest (no contacts),
// and the deck repeats granrt's preparation from there: it settles under untilted gravity
// until granrt's settling criterion holds, then tilts gravity (t = 0). Both engines
// then integrate the same model from the same state. Exporting the settled, tilted bed
// instead (write_lammps_deck on a prepared engine) drops the springs that hold the settled
// bed: LAMMPS starts from another state than `granrt dem` (measured: it segregates faster).
//
// Differences to granrt that remain (documented in docs/performance-dem.md):
//   - the settled beds differ by chaos-amplified round-off (as two round-off replicas of a
//     granrt run do): the same seed gives two realisations of the same settling, which may
//     end at another multiple of the check interval;
//   - LAMMPS skips the projection of the spring onto the contact plane when
//     |xi . n| k_t < 1e-10 mu |F_n| (granrt always projects): a round-off-level difference;
//   - summation order, masses (4/3 pi r^3 rho evaluated in a different order) and
//     periodic-image arithmetic differ at the last bit.
#include <string>

namespace granrt {
class Case;
}

namespace granrt::dem {

class Engine;

struct LammpsDeckOptions {
  double t_end = 0;             ///< s of simulated time after the exported state
  double output_interval = 0;   ///< s between dump.granrt.* files
  double skin = 0;              ///< m, `neighbor SKIN ...` (<= 0: lammps_default_skin)
  std::string neighbor_style = "bin";  ///< "bin" or "multi"
  /// > 0: also dump every step of the first trace_steps steps to dump.trace.* with
  /// id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz (cross-check test).
  long long trace_steps = 0;
  bool dumps = true;            ///< false: no dump.granrt.* (benchmark runs)
  /// With the dumps: layer profiles per species every output (fix ave/chunk: bins of d_small from z = 0,
  /// number density and mean velocity), profiles.small.granrt and profiles.large.granrt; a
  /// continuation writes profiles.<species>.granrt.from<step>. Compact where the dumps are not
  /// (a few kB per output against ~40 MB of dump at 2.6e5 grains); lammps_import.hpp reads them.
  bool profiles = true;
  /// s between LAMMPS restart files restart.granrt.a / .b (alternating); 0: none.
  double restart_interval = 0;
  long long thermo_interval = 0;  ///< steps between thermo lines (0: every output interval)
  /// true: the exported state is granrt's placement at rest (Engine::place()); the deck first
  /// settles it as Engine::prepare() does (untilted gravity, stopped at the first multiple of
  /// Engine::kSettleCheckSteps steps, after settle_min_steps(), where the kinetic energy per
  /// moving particle, translation + rotation, is below dem.settle_ke_threshold; fix halt), then
  /// tilts gravity by theta: t = 0 of the run and of the dumps.
  bool settle = false;
};

/// The neighbour setting found fastest for LAMMPS on the benchmark case (bench/dem.sh
/// scan, docs/performance-dem.md), in units of d_small.
inline constexpr double kLammpsSkinOverD = 0.1;
inline constexpr const char* kLammpsNeighborStyle = "bin";

/// Deck options from the case: run.t_end, run.output_interval, run.checkpoint_interval (restart
/// files), the tuned neighbour setting.
LammpsDeckOptions lammps_deck_options(const Case& c);

/// Write DIR/in.granrt, DIR/in.granrt.continue, DIR/data.granrt and DIR/case.resolved.toml for the engine's
/// current particles (taken as t = 0 of the LAMMPS run). DIR must exist.
void write_lammps_deck(const Engine& e, const Case& c, const std::string& dir, const LammpsDeckOptions& o);

/// Build the engine from the case, place() it (base, random placement at rest) and write
/// that state and a deck that settles it as prepare() does and then tilts gravity, into DIR. Refuses a non-empty DIR unless `force`
/// (InputError); with force, stale dump.granrt.* / dump.trace.* / log.lammps files go.
void export_lammps(const Case& c, const std::string& dir, bool force);

}  // namespace granrt::dem
