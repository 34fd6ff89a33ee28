// The DEM engine: setup, preparation (base, placement, settling, tilt), velocity-Verlet
// stepping with list rebuilds on the skin/2 displacement criterion, guards and
// measurements (see engine.hpp). SI units throughout.
#include "granrt/dem/engine.hpp"

#include "granrt/transverse_forcing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granrt/case.hpp"
#include "granrt/dem/guards.hpp"
#include "granrt/dem/integrator.hpp"
#include "granrt/dem/measurements.hpp"
#include "granrt/dem/particle_sort.hpp"
#include "granrt/dem/preparation.hpp"
#include "granrt/errors.hpp"

namespace granrt::dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

Engine::Engine(const Case& c) : Engine(DemParameters::from_case(c)) {}

Engine::Engine(const DemParameters& p) : par_(p), rng_(p.seed) {
  box_.W = par_.W;
  box_.L = par_.L;
}

const RoughBase& Engine::build_rough_base() {
  if (!dirty_) pending_ = hist_.collect(list_, p_);
  p_.remove_base();
  base_ = dem::build_rough_base(par_, rng_);
  for (const BaseGrain& g : base_.grains) p_.add(kBase, g.r, par_.species[kBase].density, g.x, g.y, 0.0, next_id_++);
  dirty_ = true;
  return base_;
}

std::int64_t Engine::add_particle(Species s, double radius, const std::array<double, 3>& x,
                                  const std::array<double, 3>& v, const std::array<double, 3>& w) {
  if (!(radius > 0)) throw InputError("dem: particle radius must be positive");
  if (!dirty_) pending_ = hist_.collect(list_, p_);
  const std::int64_t id = next_id_++;
  const std::size_t k = p_.add(s, radius, par_.species[s].density, x[0], x[1], x[2], id);
  if (s != kBase) {
    p_.vx[k] = v[0];
    p_.vy[k] = v[1];
    p_.vz[k] = v[2];
    p_.wx[k] = w[0];
    p_.wy[k] = w[1];
    p_.wz[k] = w[2];
  }
  dirty_ = true;
  return id;
}

void Engine::set_gravity(const std::array<double, 3>& g) {
  gravity_ = g;
  forces_stale_ = true;
}

void Engine::rebuild(bool allow_sort) {
  const auto t0 = Clock::now();
  std::vector<ContactHistory::Entry> entries = dirty_ ? std::move(pending_) : hist_.collect(list_, p_);
  pending_.clear();
  wrap_positions(p_, box_);
  if (lid_.active()) lid_.on_rebuild(p_, box_.L);
  const long long total = prep_steps_ + step_;
  if (allow_sort && par_.sort_interval > 0 && (sorts_ == 0 || total - last_sort_step_ >= par_.sort_interval)) {
    CellGrid g;
    NeighborList::bin(p_, box_, par_.max_cutoff(), g);
    p_.permute_moving(spatial_order(p_, g));
    ++sorts_;
    last_sort_step_ = total;
  }
  list_.build(p_, box_, par_.skin, par_.max_cutoff(), active_threads());
  hist_.assign(list_, p_, std::move(entries));
  std::copy(p_.x.begin(), p_.x.begin() + static_cast<std::ptrdiff_t>(p_.n_moving), p_.x0.begin());
  std::copy(p_.y.begin(), p_.y.begin() + static_cast<std::ptrdiff_t>(p_.n_moving), p_.y0.begin());
  std::copy(p_.z.begin(), p_.z.begin() + static_cast<std::ptrdiff_t>(p_.n_moving), p_.z0.begin());
  cnt_.wall_neighbor_s += seconds_since(t0);
}

ForceStats Engine::compute_forces(bool update_history) {
  const auto t0 = Clock::now();
  ForceStats s = forces_.compute(p_, list_, hist_, box_, par_.coefficients, gravity_, par_.dt, par_.floor,
                                 update_history, active_threads());
  cnt_.wall_force_s += seconds_since(t0);
  after_force_pass();
  return s;
}

// Everything that follows a force pass (fused or not), outside the kernel.
void Engine::after_force_pass() {
  apply_transverse_forcing();
  if (lid_.active())
    lid_.force_z = lid_contact_force_z(lid_, list_, forces_) + apply_ceiling(lid_, p_, par_.coefficients);
}

// A separate pass after the force kernel (fused or not): the kernel stays untouched, and it
// costs nothing when the forcing is off. The forces are final here; the closing half kick
// that uses them comes later (the next step's drift hook or close_step).
void Engine::apply_transverse_forcing() {
  if (forcing_A_ == 0) return;
  for (std::size_t i = 0; i < p_.n_moving; ++i)
    p_.fx[i] += p_.mass[i] * transverse_forcing_acceleration(forcing_A_, p_.z[i], forcing_H_);
}

int Engine::active_threads() const {
  int nt = par_.threads;
#ifdef _OPENMP
  if (nt <= 0) nt = omp_get_max_threads();
#else
  nt = 1;
#endif
  const std::size_t per = std::max<std::size_t>(1, par_.min_particles_per_thread);
  const int fit = static_cast<int>(std::max<std::size_t>(1, p_.n_moving / per));
  return std::max(1, std::min(nt, fit));
}

void Engine::ensure_ready() {
  if (dirty_) {
    rebuild(true);
    dirty_ = false;
    forces_stale_ = true;
  }
  if (forces_stale_) {
    last_ = compute_forces(false);
    forces_stale_ = false;
  }
}

void Engine::step(long long n) {
  ensure_ready();
  if (n <= 0) return;
  const double half_skin2 = 0.25 * par_.skin * par_.skin;
  const int threads = active_threads();
  struct alignas(64) Part {  // one cache line per thread
    DriftResult r;
  };
  std::vector<Part> part(static_cast<std::size_t>(threads));
  // Each step runs in one parallel region (the force pass's): every thread applies the
  // previous step's closing half kick (deferred to here: the force pass reads the
  // neighbours' velocities, so it cannot kick in place), the opening half kick and the
  // drift to its share (the particles whose forces it computes next), then all agree
  // after a barrier whether a guard or a list rebuild comes first; if so the force pass
  // is left to the path below.
  bool pending_kick = false;  // the closing half kick of the previous step is due
  double t_drift = 0;
  DriftResult drift_all;
  // A pair closes by at most the largest grain displacement plus the lid's (shear cell).
  auto needs_rebuild = [&](const DriftResult& dr) {
    const double s = std::sqrt(dr.max_displacement2) + lid_.displacement();
    return s * s > half_skin2;
  };
  Clock::time_point t_start;
  ContactForces::StepHooks hooks;
  hooks.drift = [&](int t, std::size_t lo, std::size_t hi) {
    if (t == 0) t_start = Clock::now();
    part[static_cast<std::size_t>(t)].r = VelocityVerlet::kick_drift_range(p_, par_.dt, lo, hi, pending_kick);
    if (t == 0 && lid_.active()) {  // opening half kick and drift of the lid (its closing kick follows the forces)
      lid_.kick(0.5 * par_.dt);
      lid_.drift(p_, par_.dt);
    }
  };
  hooks.proceed = [&](int t, int team) {
    DriftResult dr = part[0].r;
    for (int u = 1; u < team; ++u) dr = VelocityVerlet::combine(dr, part[static_cast<std::size_t>(u)].r);
    if (t == 0) {
      t_drift = seconds_since(t_start);
      drift_all = dr;
    }
    return dr.finite && !(par_.floor && dr.min_z < 0.0) && !needs_rebuild(dr);
  };
  auto close_step = [&] {
    const auto t0 = Clock::now();
    VelocityVerlet::kick(p_, par_.dt, threads);
    pending_kick = false;
    cnt_.wall_integrate_s += seconds_since(t0);
  };
  for (long long k = 0; k < n; ++k) {
    const auto t0 = Clock::now();
    ForceStats st;
    const bool fused = forces_.step_after(hooks, st, p_, list_, hist_, box_, par_.coefficients, gravity_, par_.dt,
                                          par_.floor, threads);
    pending_kick = false;  // applied by the drift hook
    if (fused) {
      const double total = seconds_since(t0);
      cnt_.wall_integrate_s += t_drift;
      cnt_.wall_force_s += total - t_drift;
      last_ = st;
      after_force_pass();
    } else {
      // The kicks and the drift are done; finish the step as the unfused sequence does.
      cnt_.wall_integrate_s += seconds_since(t0);
      const DriftResult& dr = drift_all;
      if (!dr.finite) report_non_finite(p_, time(), step_);
      if (par_.floor && dr.min_z < 0.0) check_above_base(p_, time(), step_);
      if (needs_rebuild(dr)) rebuild(true);
      last_ = compute_forces(true);
    }
    if (lid_.active()) lid_.close_step(par_.dt);
    pending_kick = true;
    ++step_;
    try {
      check_overlap(last_, p_, list_, par_.max_overlap, par_.species[kSmall].diameter, time(), step_);
    } catch (...) {
      close_step();  // leave the state as the step completed
      throw;
    }
  }
  close_step();
}

void Engine::place() {
  if (prepared_ || placed_) throw RunError("dem: place() after place() or prepare()");
  if (par_.rough_base && n_base() == 0) build_rough_base();
  double r_base = 0;
  for (std::size_t i = p_.n_moving; i < p_.size(); ++i) r_base = std::max(r_base, p_.radius[i]);
  const double gap = 0.01 * par_.species[kSmall].diameter;
  const double z_bottom = (n_base() > 0 ? r_base : 0.0) + gap;
  for (const PlacedGrain& g : random_placement(par_, rng_, z_bottom))
    add_particle(static_cast<Species>(g.species), g.r, {g.x, g.y, g.z});
  set_gravity({0.0, 0.0, -par_.gravity});
  placed_ = true;
}

// Particles start at rest: the kinetic energy is below any threshold at first. Settling
// can only be complete after the highest grain has had time to fall to the base.
long long Engine::settle_min_steps() const {
  double z_top = 0;
  for (std::size_t i = 0; i < p_.n_moving; ++i) z_top = std::max(z_top, p_.z[i]);
  return static_cast<long long>(std::ceil(std::sqrt(2.0 * z_top / par_.gravity) / par_.dt));
}

long long Engine::settle_max_steps() const {
  return static_cast<long long>(std::ceil(par_.settle_max_time / par_.dt));
}

void Engine::prepare() {
  if (prepared_) throw RunError("dem: prepare() called twice");
  if (!placed_) place();
  const long long min_steps = settle_min_steps();
  const long long check = kSettleCheckSteps;
  const long long max_steps = settle_max_steps();
  const double n = static_cast<double>(std::max<std::size_t>(1, p_.n_moving));
  while (true) {
    step(check);
    if (step_ >= min_steps && kinetic_energy() / n < par_.settle_ke_threshold) break;
    if (step_ >= max_steps) {
      std::ostringstream m;
      m << "dem: settling did not reach " << par_.settle_ke_threshold << " J per particle within settle_max_time = "
        << par_.settle_max_time << " s (now " << kinetic_energy() / n << " J per particle)";
      throw RunError(m.str());
    }
  }
  prep_steps_ += step_;
  step_ = 0;
  if (par_.shear_cell) {
    build_lid();
    set_gravity({0.0, 0.0, 0.0});
  } else {
    set_gravity(slope_gravity(par_.gravity, par_.theta));
  }
  prepared_ = true;
}

// The shear cell's lid: a second rough monolayer (lid_compacity, seeded like the base)
// just above the highest settled grain, appended to the frozen range.
void Engine::build_lid() {
  double top = 0;
  for (std::size_t i = 0; i < p_.n_moving; ++i) top = std::max(top, p_.z[i] + p_.radius[i]);
  DemParameters q = par_;
  q.base_compacity = par_.lid_compacity;
  const RoughBase g = dem::build_rough_base(q, rng_);
  double r_max = 0;
  for (const BaseGrain& b : g.grains) r_max = std::max(r_max, b.r);
  const double z_lid = top + r_max + 0.01 * par_.species[kSmall].diameter;
  lid_ = ShearLid{};
  lid_.begin = p_.size();
  for (const BaseGrain& b : g.grains) add_particle(kBase, b.r, {b.x, b.y, z_lid});
  lid_.end = p_.size();
  for (std::size_t i = lid_.begin; i < lid_.end; ++i) {
    lid_.mass += p_.mass[i];
    p_.vy[i] = par_.shear_wall_speed();
  }
  lid_.speed = par_.shear_wall_speed();
  lid_.area = par_.W * par_.L;
  lid_.pressure = par_.shear_pressure;
}

StepCounters Engine::counters() const {
  StepCounters c = cnt_;
  c.steps = step_;
  c.prep_steps = prep_steps_;
  c.list_builds = list_.builds();
  c.sorts = sorts_;
  c.listed_pairs = list_.pairs();
  c.contacts = last_.contacts;
  c.floor_contacts = last_.floor_contacts;
  c.max_overlap = last_.max_overlap;
  return c;
}

double Engine::kinetic_energy() const { return dem::kinetic_energy(p_); }
double Engine::elastic_energy() const {
  return dem::elastic_energy(p_, list_, hist_, box_, par_.coefficients, par_.floor);
}
std::array<double, 3> Engine::momentum() const { return dem::momentum(p_); }
std::array<double, 3> Engine::mean_velocity() const { return dem::mean_velocity(p_); }
std::vector<double> Engine::contact_moments() const {
  return dem::contact_moments(p_, list_, forces_, box_, par_.floor);
}
std::vector<std::int64_t> Engine::escaped() const { return particles_above(p_, par_.escape_height); }

std::array<double, 3> Engine::unwrapped_position(std::size_t i) const {
  return {p_.x[i] + p_.image_x[i] * box_.W, p_.y[i] + p_.image_y[i] * box_.L, p_.z[i]};
}

EngineState Engine::state() const {
  if (dirty_ || forces_stale_)
    throw RunError("dem: state() needs a stepped engine (call step() after adding particles or changing gravity)");
  EngineState s;
  s.particles = p_;
  s.pair_first = list_.first();
  s.pair_second = list_.second();
  s.pair_code = list_.shift_code();
  s.xi_x = hist_.xi_x;
  s.xi_y = hist_.xi_y;
  s.xi_z = hist_.xi_z;
  s.list_builds = list_.builds();
  s.sorts = sorts_;
  s.last_sort_step = last_sort_step_;
  s.step = step_;
  s.prep_steps = prep_steps_;
  s.prepared = prepared_;
  s.gravity = gravity_;
  s.rng_state = rng_.state();
  s.next_id = next_id_;
  s.lid = lid_;
  return s;
}

void Engine::restore(const EngineState& s) {
  if (s.xi_x.size() != s.pair_first.size() || s.xi_y.size() != s.pair_first.size() ||
      s.xi_z.size() != s.pair_first.size())
    throw RunError("dem: checkpoint contact history does not match its pair list");
  p_ = s.particles;
  list_.restore(p_, s.pair_first, s.pair_second, s.pair_code, s.list_builds);
  hist_.xi_x = s.xi_x;
  hist_.xi_y = s.xi_y;
  hist_.xi_z = s.xi_z;
  sorts_ = s.sorts;
  last_sort_step_ = s.last_sort_step;
  step_ = s.step;
  prep_steps_ = s.prep_steps;
  prepared_ = s.prepared;
  placed_ = s.prepared;
  gravity_ = s.gravity;
  rng_.set_state(s.rng_state);
  next_id_ = s.next_id;
  lid_ = s.lid;
  pending_.clear();
  dirty_ = false;
  forces_stale_ = false;
  // The per-pair force arrays (for contact moments) are refreshed by the next step.
  last_ = ForceStats{};
}

}  // namespace granrt::dem
