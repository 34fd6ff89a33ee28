#pragma once
// The granrt soft-sphere DEM engine (docs/model.md §2, the reference DEM setup).
//
//   granrt::dem::Engine e(the_case);   // parameters from the case (SI units inside)
//   e.prepare();                       // rough base, random placement, settle, tilt: t = 0
//   while (e.time() < t_end) e.step(1000);
//   e.particles().x, ...; e.kinetic_energy(); e.counters();
//
// One step (velocity Verlet, integrator.hpp; one parallel region per step, see
// Engine::step): half kick + drift; list rebuild when a
// particle has moved more than skin / 2 since the last build (positions wrapped, history
// carried by identity, periodic spatial re-sort); forces (contact_forces.hpp) with the
// springs advanced; half kick; guards (overlap limit, NaN, below base). Results are a
// deterministic function of the state and do not depend on the thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "granrt/dem/contact_forces.hpp"
#include "granrt/dem/contact_history.hpp"
#include "granrt/dem/engine_state.hpp"
#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/parameters.hpp"
#include "granrt/dem/particles.hpp"
#include "granrt/dem/periodic_box.hpp"
#include "granrt/dem/rng.hpp"
#include "granrt/dem/rough_base.hpp"
#include "granrt/dem/shear_lid.hpp"

namespace granrt {
class Case;
}

namespace granrt::dem {

/// Per-run counters and wall-time profile.
struct StepCounters {
  long long steps = 0;           ///< since t = 0
  long long prep_steps = 0;      ///< settling steps
  std::int64_t list_builds = 0;
  std::int64_t sorts = 0;
  std::size_t listed_pairs = 0;
  std::int64_t contacts = 0;        ///< pairs in contact at the last step
  std::int64_t floor_contacts = 0;  ///< moving particles touching the floor
  double max_overlap = 0;           ///< m, last step
  /// Wall-clock profile (s). wall_integrate_s: the half kicks and the drift (run in the
  /// force pass's parallel region, timed on thread 0 including its wait at the barrier
  /// that follows, so with several threads it also counts load imbalance and descheduling).
  double wall_force_s = 0, wall_neighbor_s = 0, wall_integrate_s = 0;
};

class Engine {
 public:
  explicit Engine(const Case& c);
  explicit Engine(const DemParameters& p);

  const DemParameters& parameters() const { return par_; }

  // --- Setup (before or instead of prepare()) -----------------------------------------
  /// Build the frozen rough base from the parameters (seeded). Replaces any base.
  const RoughBase& build_rough_base();
  /// Add a moving particle (species kSmall or kLarge, density from the species) or a
  /// base particle (kBase). Returns its permanent id.
  std::int64_t add_particle(Species s, double radius, const std::array<double, 3>& x,
                            const std::array<double, 3>& v = {0, 0, 0}, const std::array<double, 3>& w = {0, 0, 0});
  /// Gravity vector (m/s^2). prepare() sets (0, 0, -g) while settling, then the slope.
  void set_gravity(const std::array<double, 3>& g);
  /// Body acceleration across the slope a_x = A sin(pi/2 min(z/H, 1)) on every moving grain
  /// (granrt/transverse_forcing.hpp; A in m/s^2, H in m; A = 0: none). Not part of the engine
  /// state: the driver sets it from the case after preparation or restore.
  void set_transverse_forcing(double A, double H) {
    forcing_A_ = A;
    forcing_H_ = H;
  }
  const std::array<double, 3>& gravity() const { return gravity_; }

  /// Rough base (if enabled and not built yet), random placement, settling under
  /// untilted gravity until the kinetic energy per particle is below the threshold (and
  /// at least the free-fall time of the highest grain, sqrt(2 z_max / g), has passed),
  /// then gravity tilted by theta — or, for the shear cell (parameters().shear_cell), the
  /// lid placed just above the highest grain, gravity off, the lid driven at
  /// shear_wall_speed() under shear_pressure: time() = 0 from here. Throws RunError if settling
  /// takes longer than settle_max_time.
  void prepare();
  /// The first part of prepare(): the rough base (if enabled and not built yet) and the
  /// random non-overlapping placement at rest, gravity untilted; nothing is stepped. prepare()
  /// after place() settles and tilts, exactly as prepare() alone (the LAMMPS export writes this
  /// state, from which the deck settles and tilts as granrt does).
  void place();
  /// Settling (prepare()): steps in chunks of kSettleCheckSteps until, after at least
  /// settle_min_steps() (the free-fall time of the highest placed grain) steps, the kinetic
  /// energy per moving particle (translation + rotation) is below settle_ke_threshold; fails
  /// after settle_max_steps(). The minimum is taken from the current (placed) state.
  static constexpr long long kSettleCheckSteps = 200;
  long long settle_min_steps() const;
  long long settle_max_steps() const;

  // --- Time stepping ------------------------------------------------------------------
  void step(long long n = 1);
  double time() const { return static_cast<double>(step_) * par_.dt; }
  long long steps() const { return step_; }
  double dt() const { return par_.dt; }

  // --- State and measurements ---------------------------------------------------------
  const Particles& particles() const { return p_; }
  std::size_t n_moving() const { return p_.n_moving; }
  std::size_t n_base() const { return p_.size() - p_.n_moving; }
  const NeighborList& neighbor_list() const { return list_; }
  const ContactHistory& contact_history() const { return hist_; }
  const ContactForces& contact_forces() const { return forces_; }
  const PeriodicBox& box() const { return box_; }
  const ShearLid& lid() const { return lid_; }  ///< inactive unless a shear cell
  StepCounters counters() const;

  double kinetic_energy() const;   ///< translational + rotational, moving particles (J)
  double elastic_energy() const;   ///< springs of all contacts (J)
  std::array<double, 3> momentum() const;
  std::array<double, 3> mean_velocity() const;  ///< mass-weighted (m/s)
  double mean_downslope_velocity() const { return mean_velocity()[1]; }
  /// Per-particle contact moments 1/2 sum l (x) F (N m), 9 per particle (measurements.hpp).
  std::vector<double> contact_moments() const;
  /// Ids of moving particles above escape_height.
  std::vector<std::int64_t> escaped() const;
  /// Unwrapped position of particle index i (m).
  std::array<double, 3> unwrapped_position(std::size_t i) const;

  // --- Checkpoint support -------------------------------------------------------------
  EngineState state() const;
  void restore(const EngineState& s);

 private:
  void ensure_ready();
  int active_threads() const;
  void rebuild(bool allow_sort);
  ForceStats compute_forces(bool update_history);
  void apply_transverse_forcing();
  void after_force_pass();
  void build_lid();

  DemParameters par_;
  PeriodicBox box_;
  Particles p_;
  NeighborList list_;
  ContactHistory hist_;
  ContactForces forces_;
  Rng rng_;
  RoughBase base_;
  ShearLid lid_;
  std::array<double, 3> gravity_{0, 0, 0};
  double forcing_A_ = 0, forcing_H_ = 1;  // transverse forcing (m/s^2, m)
  ForceStats last_;
  StepCounters cnt_;
  long long step_ = 0, prep_steps_ = 0, last_sort_step_ = 0;
  std::int64_t sorts_ = 0, next_id_ = 0;
  bool dirty_ = true;            ///< particles added: list and forces must be rebuilt
  bool forces_stale_ = false;    ///< gravity changed: forces recomputed before the next step
  bool prepared_ = false;
  bool placed_ = false;          ///< place() done (prepare() then only settles and tilts)
  std::vector<ContactHistory::Entry> pending_;  ///< springs saved before particles were added
};

}  // namespace granrt::dem
