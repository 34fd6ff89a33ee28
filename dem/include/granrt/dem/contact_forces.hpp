#pragma once
// Contact force pass: every listed pair, the flat floor and gravity.
//
// For a pair (i, j) with separation r = r_i - r_j + shift, n = r / |r| (from j to i),
// overlap delta = R_i + R_j - |r| > 0:
//   v_rel = v_i - v_j,  v_n = v_rel . n,  v_t = v_rel - v_n n - (R_i w_i + R_j w_j) x n
//   F_i = F_n n + F_t  (contact/sphere_contact.hpp), F_j = -F_i
//   T_i = -(R_i - delta/2) n x F_t,  T_j = -(R_j - delta/2) n x F_t   (N m)
// (lever arm to the middle of the overlap, as LAMMPS pair granular). The floor at z = 0
// acts on a moving particle with z < R as a pair with an immovable partner of zero
// radius, n = +z and the base-species coefficients; its spring lives in Particles::hw*.
// Its torque is T = -R n x F_t: the lever arm is the full radius, as in LAMMPS fix
// wall/gran (the LAMMPS cross-check found the mid-overlap arm R - delta/2 differing from
// LAMMPS by delta / 2R ~ 6e-5 in the floor torque, which destroys round-off agreement).
//
// Summation order (deterministic, independent of the thread count): each particle's
// force is the sum over its pairs as first particle in list order, then the sum over
// its pairs as second particle in list order (transposed index), then the floor, then
// gravity m g. No atomics and one pass: thread t owns the particles [lo, hi) of a static
// split. Its second-particle sums first receive, in pair order, the pairs whose first
// particle is below lo (evaluated again from the second particle's side: the exactly
// negated force, see contact_forces.cpp), then the owned pairs pushed on in list order;
// since first < second, particle i's sums are complete when the scan reaches i. This is
// the single-thread order for any thread count, without per-pair stores, a second
// reduction pass or a barrier. The portable kernel reads the springs from ContactHistory
// and writes the advanced ones to a second buffer swapped in at the end; the AVX-512
// kernel (contact_forces.cpp; chosen at run time, bit-identical) updates them in place
// and defers only those of pairs shared with a later thread to after the pass. In its
// near-list passes with several threads, a thread reads the other ranges' particles from
// ghost copies that their owners write right after their drift (ThreadScratch::ghost;
// "Boundary ghosts" in contact_forces.cpp): the same values, so the same bits.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "granrt/dem/contact_history.hpp"
#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/pair_coefficients.hpp"
#include "granrt/dem/particles.hpp"
#include "granrt/dem/periodic_box.hpp"

namespace granrt::dem {

struct ForceStats {
  double max_overlap = 0;        ///< m (pairs and floor)
  std::int64_t max_pair = -1;    ///< pair index of the largest overlap (-1: none / floor)
  std::int64_t max_floor = -1;   ///< particle index when the largest overlap is with the floor
  std::int64_t contacts = 0;     ///< pairs with delta > 0
  std::int64_t floor_contacts = 0;
};

class ContactForces {
 public:
  /// Compute forces and torques into p.f*, p.t* (gravity g included). With
  /// update_history the springs advance by one step dt (a time step); without, they are
  /// only read (forces of the current state, e.g. at setup).
  ForceStats compute(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
                     const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor,
                     bool update_history, int threads);

  /// The engine's part of a fused time step, run inside the force pass's parallel region
  /// (one fork/join per step). Every thread calls `drift(thread, lo, hi)` for its own
  /// particle range (the same range whose forces it computes next, so the arrays stay in
  /// that core's cache), then, after one barrier, `proceed(thread, threads)`, which must return
  /// the same value on every thread (false: compute nothing, a list rebuild or a guard
  /// is due first).
  struct StepHooks {
    std::function<void(int thread, std::size_t lo, std::size_t hi)> drift;
    std::function<bool(int thread, int threads)> proceed;
  };
  /// One time step's force pass (springs advanced) preceded by the hooks. Returns false,
  /// computing nothing, when `proceed` returned false.
  bool step_after(const StepHooks& hooks, ForceStats& out, Particles& p, const NeighborList& list,
                  ContactHistory& hist, const PeriodicBox& box, const PairCoefficients& coef,
                  const std::array<double, 3>& g, double dt, bool floor, int threads);

  /// The planned particle ranges of the threads ([bounds[t], bounds[t + 1]) for thread t):
  /// about equal work by a cost model (vector kernel: near pairs, contacts and particles,
  /// scaled by each range's measured time; portable kernel: listed pairs), recomputed
  /// when the pair list changes. A team smaller than planned splits by listed pairs
  /// instead. Any split gives the same bits.
  const std::vector<std::size_t>& thread_bounds() const { return bounds_; }

  /// Force on the first particle of each pair (N), from the last compute() (the vector
  /// kernel keeps them per contact; the per-pair arrays are filled on first access).
  const std::vector<double>& pair_fx() const {
    dense_pair_forces();
    return pfx_;
  }
  const std::vector<double>& pair_fy() const {
    dense_pair_forces();
    return pfy_;
  }
  const std::vector<double>& pair_fz() const {
    dense_pair_forces();
    return pfz_;
  }
  /// Sum over the last pass's contacts whose second particle lies in [begin, end) of
  /// minus the force on the first particle, z component (N): the z force those particles
  /// receive from their pairs (the shear cell's lid). In pair order, the order a sum over
  /// pair_fz() would take, without expanding the per-pair arrays (O(contacts)).
  double second_particle_force_z(const NeighborList& list, std::int32_t begin, std::int32_t end) const;

  /// Floor force on each moving particle (N), zero without floor contact.
  const std::vector<double>& floor_fx() const { return flx_; }
  const std::vector<double>& floor_fy() const { return fly_; }
  const std::vector<double>& floor_fz() const { return flz_; }

  /// True when the pass runs the AVX-512 kernel (x86-64 CPU with AVX-512 F/VL/BW/DQ and
  /// GRANRT_DEM_KERNEL != "scalar"); its results are bit-identical to the portable one.
  static bool vector_kernel();
  /// Allow (default) or forbid the vector kernel for the whole process (tests compare the
  /// two kernels bit for bit).
  static void set_vector_kernel(bool allowed);
  /// Boundary ghosts in near-list passes with several threads (contact_forces.cpp): chosen
  /// by measurement (kAuto, default), or forced for the whole process (tests run both).
  /// Every choice gives the same bits.
  enum class GhostMode { kAuto, kOn, kOff };
  static void set_ghost_mode(GhostMode mode);

  /// Per-thread scratch of the vector kernel.
  struct ThreadScratch {
    // pairs whose first particle belongs to an earlier thread's range
    std::vector<std::int32_t> i, j, k;
    std::vector<std::uint8_t> code, sp;
    // this thread's contacts: pair index and force on the first particle (np entries)
    std::vector<std::int32_t> pk;
    std::vector<double> pf0, pf1, pf2;
    std::size_t np = 0;
    // springs of pairs shared with a later thread, written after the pass
    std::vector<std::int32_t> dk;
    std::vector<double> dh;
    // near lists (pairs within R_i + R_j + s_near when made; see contact_forces.cpp)
    struct PairSet {
      std::vector<std::int32_t> i, j, k;
      std::vector<std::uint8_t> code, sp;
      // The boundary set's own copy of its pairs' springs (near_bnd only): in near-list
      // passes the thread advances it exactly as the owner of the first particle advances
      // the shared one (same inputs, same arithmetic), instead of reading the cache lines
      // that owner writes every step.
      std::vector<double> h0, h1, h2;
      std::size_t n = 0;
      void reserve(std::size_t m, bool springs) {
        if (springs && h0.size() < m)
          for (auto* v : {&h0, &h1, &h2}) v->resize(m);
        if (i.size() >= m) return;
        for (auto* v : {&i, &j, &k}) v->resize(m);
        code.resize(m);
        sp.resize(m);
      }
    };
    PairSet near_own, near_bnd;
    // Boundary ghosts (near-list passes with several threads; see contact_forces.cpp): the
    // state of the other ranges' particles this thread reads, copied there by their owners
    // right after their drift, in kGhostFields arrays of gcap entries (x, y, z, v, omega;
    // the radius and the mass, which never change, are filled once by this thread).
    static constexpr std::size_t kGhostFields = 11;
    std::vector<double> ghost;          // kGhostFields * gcap doubles, plus room to align to 64 bytes
    std::size_t gcap = 0;
    std::vector<std::int32_t> gin_off;  // owner u's block: slots [gin_off[u], gin_off[u] + gin_cnt[u])
    std::vector<std::int32_t> gin_cnt;
    std::vector<std::int32_t> gin_src;  // the particle in each slot (ascending within a block)
    double* ghost_field(std::size_t f) {
      auto a = reinterpret_cast<std::uintptr_t>(ghost.data());
      return reinterpret_cast<double*>((a + 63) & ~std::uintptr_t{63}) + f * gcap;
    }
  };

 private:
  template <bool update>
  bool run(Particles& p, const NeighborList& list, ContactHistory& hist, const PeriodicBox& box,
           const PairCoefficients& coef, const std::array<double, 3>& g, double dt, bool floor, int threads,
           const StepHooks* hooks, ForceStats& out);
  void balance(const Particles& p, const NeighborList& list, const PeriodicBox& box, int team, bool vec);
  void dense_pair_forces() const;
  mutable std::vector<double> pfx_, pfy_, pfz_;
  mutable bool pf_sparse_ = false;  ///< pair forces only in scratch_ (vector kernel)
  std::size_t pf_pairs_ = 0;
  std::vector<double> flx_, fly_, flz_;
  std::vector<double> sx_, sy_, sz_, ux_, uy_, uz_;  ///< second-particle force / torque sums
  std::vector<double> hnx_, hny_, hnz_;             ///< advanced springs (swapped into ContactHistory)
  std::vector<ThreadScratch> scratch_;
  // Thread split (balance()) and the near lists' shared state (vector kernel).
  std::vector<std::size_t> bounds_;
  std::uint64_t bounds_generation_ = ~std::uint64_t{0};
  std::size_t bounds_n_ = 0;
  bool bounds_vec_ = false;
  // Measured balance: each thread's busy time in the force pass (not the drift, not the waits) over the
  // passes with the current bounds, and the model's work of its range; the next
  // balance() scales the model by their ratio, per range (64-byte slots).
  std::vector<double> busy_s_;
  std::vector<double> model_work_;
  long long busy_passes_ = 0;
  double s_near_ = 0;                 ///< m, near-list margin (kNearOverD x smallest diameter)
  bool near_valid_ = false;           ///< every thread's near lists match bounds_ and the list
  double near_limit2_ = 0;            ///< m^2, largest displacement squared they stay valid for
  double near_shx_ = 0, near_shy_ = 0;
  std::vector<double> near_x_, near_y_, near_z_;  ///< positions when the near lists were made
  std::vector<double> shift2_;        ///< per-thread largest displacement^2 (64-byte slots)
  // Ghost choice (kAuto): which is faster depends on how fast the two cores pass cache lines,
  // and that changes while a VM runs. Each set of near lists (an epoch) is made with or
  // without ghosts; the wall time of its fastest pass is kept per choice, and the next epoch
  // takes the faster one (the other one every 16th epoch, to re-measure it).
  bool near_ghosts_ = false;          ///< the current near lists point to ghost slots
  double ghost_pass_s_[2] = {0, 0};   ///< s, near-list pass without [0] / with [1] ghosts (0: not measured)
  double epoch_s_ = 0;                ///< s, fastest near-list pass of the current epoch
  long long epoch_passes_ = 0;
  long long epochs_ = 0;
  bool choose_ghosts(int team) const;
};

}  // namespace granrt::dem
