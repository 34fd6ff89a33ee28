// The contact law (dem/include/granrt/dem/contact/contact_law.hpp) through its two lanes: random contacts
// evaluated one at a time with double and eight at a time with the AVX-512 lane must give
// the same forces, torques, overlaps and advanced springs bit for bit (memcmp, so that even
// the sign of a zero counts), for every contact model (hooke and hertz normal laws, each with
// linear_history and linear_nohistory). Sticking and slipping contacts, new springs (zero), springs
// along the normal (nothing left in the plane after the projection), k_t = 0 and mu = 0
// are all among them, and mixed within groups of eight. Skipped, saying so, on CPUs
// without AVX-512, where the vector lane cannot run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/dem/contact/contact_law.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/parameters.hpp"
#include "granrt/dem/tsuji_damping.hpp"

using namespace granrt::dem::contact;

namespace {

constexpr int kContacts = 8 * 1024;
constexpr double kDt = 2e-6;  // s

// Inputs of one set of contacts, one array per quantity (as the force pass's batches).
struct Inputs {
  std::vector<double> dx, dy, dz, r2, ri, rj, mi, mj, vr[3], rwi[3], rwj[3], h[3], w[2], kn, gn, kt, ikt, gt, mu;
};
// Outputs: the pair (force, c, overlap, torques, spring) and the floor seen by the first sphere.
struct Outputs {
  std::vector<double> f[3], c[3], delta, ti[3], tj[3], h[3];
  std::vector<double> floor_ft[3], floor_fn, floor_t[2], floor_h[3];
};

void resize(Outputs& o) {
  for (auto* v : {&o.delta, &o.floor_fn}) v->assign(kContacts, 0.0);
  for (int a = 0; a < 3; ++a)
    for (auto* v : {&o.f[a], &o.c[a], &o.ti[a], &o.tj[a], &o.h[a], &o.floor_ft[a], &o.floor_h[a]})
      v->assign(kContacts, 0.0);
  for (int a = 0; a < 2; ++a) o.floor_t[a].assign(kContacts, 0.0);
}

Inputs random_contacts(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  Inputs in;
  auto unit = [&](double e[3]) {
    double n2;
    do {
      for (int a = 0; a < 3; ++a) e[a] = s(rng);
      n2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    } while (n2 < 1e-4 || n2 > 1.0);
    for (int a = 0; a < 3; ++a) e[a] /= std::sqrt(n2);
  };
  for (int q = 0; q < kContacts; ++q) {
    const double ri = 0.5e-3 + 0.5e-3 * u(rng), rj = 0.5e-3 + 0.5e-3 * u(rng);  // m
    double e[3];
    unit(e);
    const double dist = (ri + rj) * (1.0 - 0.05 * u(rng) - 1e-9);
    const double d[3] = {dist * e[0], dist * e[1], dist * e[2]};
    in.dx.push_back(d[0]);
    in.dy.push_back(d[1]);
    in.dz.push_back(d[2]);
    in.r2.push_back(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    in.ri.push_back(ri);
    in.rj.push_back(rj);
    in.mi.push_back(1e-5 + 1e-4 * u(rng));  // kg
    in.mj.push_back(1e-5 + 1e-4 * u(rng));
    for (int a = 0; a < 3; ++a) {
      in.vr[a].push_back(s(rng));                // m/s
      in.rwi[a].push_back(ri * 200.0 * s(rng));  // R w, m/s
      in.rwj[a].push_back(rj * 200.0 * s(rng));
    }
    for (int a = 0; a < 2; ++a) in.w[a].push_back(200.0 * s(rng));  // rad/s, for the floor
    // Springs: none yet, along the normal, small (sticks) or large (slips).
    double h[3] = {0.0, 0.0, 0.0};
    switch (q % 4) {
      case 1:
        for (int a = 0; a < 3; ++a) h[a] = 1e-6 * e[a];
        break;
      case 2:
      case 3: {
        double t[3];
        unit(t);
        const double len = (q % 4 == 2 ? 1e-7 : 1e-4) * u(rng);
        for (int a = 0; a < 3; ++a) h[a] = len * t[a];
        break;
      }
      default:
        break;
    }
    for (int a = 0; a < 3; ++a) in.h[a].push_back(h[a]);
    // Coefficients: paper-like springs and damping; some pairs frictionless, some without k_t.
    const double kn = 1e3 * std::pow(100.0, u(rng)), gn = 0.01 + u(rng);
    const int kind = static_cast<int>(rng() % 8);
    const double kt = kind == 7 ? 0.0 : 2.0 / 7.0 * kn;
    in.kn.push_back(kn);
    in.gn.push_back(gn);
    in.kt.push_back(kt);
    in.ikt.push_back(kt > 0 ? 1.0 / kt : 0.0);
    in.gt.push_back(0.5 * gn);
    in.mu.push_back(kind == 6 ? 0.0 : 0.2 + 0.6 * u(rng));
  }
  return in;
}

// Coefficients of contact q for the model's normal law: hooke's k_n (N/m) as drawn, hertz's
// k_n (Pa) scaled so that the force is alike at an overlap of 1e-5 m (k_n sqrt(r_eff 1e-5)).
template <class Model>
double normal_stiffness(const Inputs& in, int q) {
  if constexpr (Model::normal == NormalModel::kHertz)
    return in.kn[q] / std::sqrt(in.ri[q] * in.rj[q] / (in.ri[q] + in.rj[q]) * 1e-5);
  else
    return in.kn[q];
}

template <bool update, class Model>
Outputs scalar_lane(const Inputs& in) {
  Outputs o;
  resize(o);
  for (int q = 0; q < kContacts; ++q) {
    const ContactCoefficients<double> k{normal_stiffness<Model>(in, q), in.gn[q], in.kt[q], in.ikt[q], in.gt[q],
                                        in.mu[q]};
    const double rsum = in.ri[q] + in.rj[q];
    const ContactPartners<double> pair{in.ri[q] * in.rj[q] / rsum, in.mi[q] * in.mj[q] / (in.mi[q] + in.mj[q])};
    const double vr[3] = {in.vr[0][q], in.vr[1][q], in.vr[2][q]};
    const double rwi[3] = {in.rwi[0][q], in.rwi[1][q], in.rwi[2][q]};
    const double rwj[3] = {in.rwj[0][q], in.rwj[1][q], in.rwj[2][q]};
    double h[3] = {in.h[0][q], in.h[1][q], in.h[2][q]};
    SphereContact<double> c;
    sphere_contact<update, Model>(in.dx[q], in.dy[q], in.dz[q], in.r2[q], rsum, vr, rwi, rwj, h, kDt, k, pair, c);
    const double li = lever_arm(in.ri[q], c.delta), lj = lever_arm(in.rj[q], c.delta);
    for (int a = 0; a < 3; ++a) {
      o.f[a][q] = c.f[a];
      o.c[a][q] = c.c[a];
      o.ti[a][q] = li * c.c[a];
      o.tj[a][q] = lj * c.c[a];
      o.h[a][q] = h[a];
    }
    o.delta[q] = c.delta;
    // The first sphere on the floor, as deep as in the pair.
    double hf[3] = {in.h[0][q], in.h[1][q], 0.0};
    FloorContact<double> fc;
    floor_contact<update, Model>(in.ri[q], c.delta, vr, in.w[0][q], in.w[1][q], hf, kDt, k,
                                 ContactPartners<double>{in.ri[q], in.mi[q]}, fc);
    for (int a = 0; a < 3; ++a) {
      o.floor_ft[a][q] = fc.f_t[a];
      o.floor_h[a][q] = hf[a];
    }
    o.floor_fn[q] = fc.f_n;
    o.floor_t[0][q] = fc.t[0];
    o.floor_t[1][q] = fc.t[1];
  }
  return o;
}

bool avx512_cpu() {
#if GRANRT_DEM_AVX512
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

#if GRANRT_DEM_AVX512
// Eight contacts [g, g + 8) of a quantity, in and out.
GRANRT_AVX512_INLINE Avx512Lane at(const std::vector<double>& v, int g) {
  return Avx512Lane(_mm512_loadu_pd(v.data() + g));
}
GRANRT_AVX512_INLINE void put(std::vector<double>& v, int g, Avx512Lane x) { _mm512_storeu_pd(v.data() + g, x.v); }

template <bool update, class Model>
GRANRT_AVX512_FN Outputs vector_lane(const Inputs& in) {
  using V = Avx512Lane;
  Outputs o;
  resize(o);
  const V dt(kDt), zero(0.0);
  std::vector<double> kn(kContacts);
  for (int q = 0; q < kContacts; ++q) kn[q] = normal_stiffness<Model>(in, q);
  for (int g = 0; g < kContacts; g += 8) {
    const ContactCoefficients<V> k{at(kn, g),  at(in.gn, g), at(in.kt, g),
                                   at(in.ikt, g), at(in.gt, g), at(in.mu, g)};
    const V vr[3] = {at(in.vr[0], g), at(in.vr[1], g), at(in.vr[2], g)};
    const V rwi[3] = {at(in.rwi[0], g), at(in.rwi[1], g), at(in.rwi[2], g)};
    const V rwj[3] = {at(in.rwj[0], g), at(in.rwj[1], g), at(in.rwj[2], g)};
    V h[3] = {at(in.h[0], g), at(in.h[1], g), at(in.h[2], g)};
    const V ri = at(in.ri, g), rj = at(in.rj, g), mi = at(in.mi, g), mj = at(in.mj, g);
    const V rsum = ri + rj;
    const ContactPartners<V> pair{ri * rj / rsum, mi * mj / (mi + mj)};
    avx512::SphereContact<V> c;
    avx512::sphere_contact<update, Model>(at(in.dx, g), at(in.dy, g), at(in.dz, g), at(in.r2, g), rsum, vr, rwi, rwj, h,
                                          dt, k, pair, c);
    const V li = avx512::lever_arm(ri, c.delta), lj = avx512::lever_arm(rj, c.delta);
    for (int a = 0; a < 3; ++a) {
      put(o.f[a], g, c.f[a]);
      put(o.c[a], g, c.c[a]);
      put(o.ti[a], g, li * c.c[a]);
      put(o.tj[a], g, lj * c.c[a]);
      put(o.h[a], g, h[a]);
    }
    put(o.delta, g, c.delta);
    V hf[3] = {at(in.h[0], g), at(in.h[1], g), zero};
    avx512::FloorContact<V> fc;
    avx512::floor_contact<update, Model>(ri, c.delta, vr, at(in.w[0], g), at(in.w[1], g), hf, dt, k,
                                         ContactPartners<V>{ri, mi}, fc);
    for (int a = 0; a < 3; ++a) {
      put(o.floor_ft[a], g, fc.f_t[a]);
      put(o.floor_h[a], g, hf[a]);
    }
    put(o.floor_fn, g, fc.f_n);
    put(o.floor_t[0], g, fc.t[0]);
    put(o.floor_t[1], g, fc.t[1]);
  }
  return o;
}

// a * b - c with a = b = 1 + 2^-30, c = 1 + 2^-29: 0 when the product is rounded first,
// 2^-60 when fused. Compiled where FMA is available, so a contracting compiler would fuse.
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,fma"))) void multiply_subtract(double a, double b, double c,
                                                                                      double out[9]) {
  out[0] = a * b - c;
  const Avx512Lane r = Avx512Lane(a) * Avx512Lane(b) - Avx512Lane(c);
  _mm512_storeu_pd(out + 1, r.v);
}
#endif

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The first contact where a and b differ, for the failure message.
std::string first_difference(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t q = 0; q < a.size(); ++q)
    if (std::memcmp(&a[q], &b[q], sizeof(double)) != 0) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "contact %zu: scalar %.17g, vector %.17g", q, a[q], b[q]);
      return buf;
    }
  return "";
}

void expect_same(const Outputs& s, const Outputs& v) {
  auto check = [](const std::vector<double>& a, const std::vector<double>& b, const std::string& name) {
    EXPECT_TRUE(same_bits(a, b)) << name << ": " << first_difference(a, b);
  };
  const char* xyz[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    check(s.f[a], v.f[a], std::string("force ") + xyz[a]);
    check(s.c[a], v.c[a], std::string("-(n x F_t) ") + xyz[a]);
    check(s.ti[a], v.ti[a], std::string("torque on the first ") + xyz[a]);
    check(s.tj[a], v.tj[a], std::string("torque on the second ") + xyz[a]);
    check(s.h[a], v.h[a], std::string("spring ") + xyz[a]);
    check(s.floor_ft[a], v.floor_ft[a], std::string("floor tangential force ") + xyz[a]);
    check(s.floor_h[a], v.floor_h[a], std::string("floor spring ") + xyz[a]);
  }
  check(s.delta, v.delta, "overlap");
  check(s.floor_fn, v.floor_fn, "floor normal force");
  check(s.floor_t[0], v.floor_t[0], "floor torque x");
  check(s.floor_t[1], v.floor_t[1], "floor torque y");
}

// How many contacts slip: |F_t| at the Coulomb limit mu |F_n| (F_n = F . n).
int slipping(const Inputs& in, const Outputs& o) {
  int n = 0;
  for (int q = 0; q < kContacts; ++q) {
    const double d = std::sqrt(in.r2[q]);
    const double e[3] = {in.dx[q] / d, in.dy[q] / d, in.dz[q] / d};
    const double fn = o.f[0][q] * e[0] + o.f[1][q] * e[1] + o.f[2][q] * e[2];
    double ft2 = 0;
    for (int a = 0; a < 3; ++a) ft2 += (o.f[a][q] - fn * e[a]) * (o.f[a][q] - fn * e[a]);
    const double lim = in.mu[q] * std::fabs(fn);
    n += std::sqrt(ft2) > lim * (1 - 1e-9) - 1e-12;
  }
  return n;
}

// f(ModelTag<N, T>{}) for every contact model.
template <class F>
void with_every_model(F&& f) {
  for (NormalModel n : {NormalModel::kHooke, NormalModel::kHertz})
    for (TangentialModel t : {TangentialModel::kLinearHistory, TangentialModel::kLinearNoHistory})
      with_model(ContactModel{n, t}, f);
}

}  // namespace

TEST(ContactLaw, ScalarAndAvx512LanesAreBitIdentical) {
  if (!avx512_cpu())
    GTEST_SKIP() << "this CPU has no AVX-512 (F, VL, BW, DQ) or the build has no AVX-512 lane: "
                    "the vector lane cannot run, so scalar and vector are not compared here";
#if GRANRT_DEM_AVX512
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Inputs in = random_contacts(seed);
    with_every_model([&](auto model) {
      using Model = decltype(model);
      SCOPED_TRACE(std::string("model ") + keyword(Model::normal) + " + " + keyword(Model::tangential));
      const Outputs s = scalar_lane<true, Model>(in), v = vector_lane<true, Model>(in);
      expect_same(s, v);
      // Both branches of the Coulomb limit are exercised, mixed within groups of eight.
      const int slips = slipping(in, s);
      EXPECT_GT(slips, kContacts / 10);
      EXPECT_LT(slips, kContacts - kContacts / 10);
      SCOPED_TRACE("without the spring update");
      expect_same(scalar_lane<false, Model>(in), vector_lane<false, Model>(in));
    });
  }
#endif
}

TEST(ContactLaw, NoFusedMultiplyAddInEitherLane) {
  if (!avx512_cpu()) GTEST_SKIP() << "this CPU has no AVX-512: the vector lane cannot run";
#if GRANRT_DEM_AVX512
  volatile double a = 1.0 + 0x1p-30, b = 1.0 + 0x1p-30, c = 1.0 + 0x1p-29;
  double out[9];
  multiply_subtract(a, b, c, out);
  for (int l = 0; l < 9; ++l) EXPECT_EQ(out[l], 0.0) << (l == 0 ? "scalar" : "vector lane ") << l << ": fused";
#endif
}

// ---------------------------------------------------------------------------------------
// The physics of the sub-models beyond hooke + linear_history (contact/hertz_normal_law.hpp,
// contact/linear_nohistory_tangential_law.hpp, pair_coefficients.hpp, tsuji_damping.hpp).

namespace {

constexpr double kUnitRoundoff = 0x1p-53;

// A pair at rest but for the normal speed v_n: the normal force of the law.
template <NormalModel N>
double normal_force(const ContactCoefficients<double>& k, const ContactPartners<double>& p, double delta, double v_n,
                    double& gamma_t) {
  return NormalLaw<N>::force(k, p, delta, v_n, gamma_t);
}

}  // namespace

// F_n = k_n a delta - eta sqrt(m_eff k_n a) v_n with a = sqrt(r_eff delta): the value against the
// formula in long double (7 roundings of terms of one sign: relative error below 7 u), and the
// elastic part's delta^{3/2}: quadrupling delta multiplies it by exactly 8 (sqrt(4 x) = 2 sqrt(x) in
// IEEE arithmetic), doubling it by 2^{3/2} to the rounding of the ratio (4 u).
TEST(HertzNormalLaw, ForceValueAndThreeHalvesPowerScaling) {
  const ContactCoefficients<double> k{2.5e8, 0.23, 0.0, 0.0, 0.4, 0.5};  // k_n Pa, eta, -, -, x_gamma_t, mu
  const ContactPartners<double> p{1.5e-3, 7.4e-5};                        // r_eff m, m_eff kg
  const double delta = 1.3e-5, v_n = -0.21;
  double gamma_t = 0;
  const double f = normal_force<NormalModel::kHertz>(k, p, delta, v_n, gamma_t);
  const long double a = std::sqrt(static_cast<long double>(p.r_eff) * delta);
  const long double damping = static_cast<long double>(k.gamma_n) * std::sqrt(p.m_eff * k.k_n * a);
  const long double expected = k.k_n * a * delta - damping * v_n;
  EXPECT_NEAR(f, static_cast<double>(expected), 7 * kUnitRoundoff * static_cast<double>(expected));
  EXPECT_NEAR(gamma_t, static_cast<double>(k.gamma_t * damping), 6 * kUnitRoundoff * static_cast<double>(k.gamma_t * damping))
      << "tangential damping = x_gamma_t times the contact's normal damping";
  double g;
  const double f1 = normal_force<NormalModel::kHertz>(k, p, delta, 0.0, g);
  EXPECT_EQ(normal_force<NormalModel::kHertz>(k, p, 4 * delta, 0.0, g), 8 * f1);
  EXPECT_NEAR(normal_force<NormalModel::kHertz>(k, p, 2 * delta, 0.0, g) / f1, std::sqrt(8.0), 4 * kUnitRoundoff * std::sqrt(8.0));
  // hooke for comparison: linear in delta, constant tangential damping
  EXPECT_EQ(normal_force<NormalModel::kHooke>(k, p, 4 * delta, 0.0, g), 4 * normal_force<NormalModel::kHooke>(k, p, delta, 0.0, g));
  EXPECT_EQ(g, k.gamma_t);
}

namespace {

struct Collision {
  double restitution = 0, duration = 0;
};

// A head-on collision of two small grains of nominal size at relative speed v (m/s), centre of
// mass at rest, in an engine of the case's hertz contact, measured as tests/dem/test_collision.cpp
// does: the free-flight lines of the surface gap before and after the contact give the speeds in
// and out and, by their zero crossings, the contact's start and end.
Collision hertz_collision(const granrt::dem::DemParameters& par, double v) {
  using namespace granrt::dem;
  Engine e(par);
  const double r = 0.5 * par.species[kSmall].diameter;
  const double c = 10 * par.species[kSmall].diameter;
  const double sep = 2 * r + 0.3 * v * par.dt;  // contact within the first step
  e.add_particle(kSmall, r, {c + 0.5 * sep, c, c}, {-0.5 * v, 0, 0});
  e.add_particle(kSmall, r, {c - 0.5 * sep, c, c}, {0.5 * v, 0, 0});
  const Particles& p = e.particles();
  auto gap = [&] { return std::fabs(p.x[0] - p.x[1]) - p.radius[0] - p.radius[1]; };
  std::vector<double> t{0.0}, s{gap()};
  std::size_t first_free_out = 0;
  while (first_free_out == 0 || t.size() < first_free_out + 2) {
    e.step(1);
    t.push_back(e.time());
    s.push_back(gap());
    if (first_free_out == 0 && s.size() > 2 && s.back() > 0) first_free_out = s.size() - 1;
    if (t.size() > 1000000) {
      ADD_FAILURE() << "collision never ended";
      return {};
    }
  }
  const std::size_t m = first_free_out;
  const double vout = (s[m + 1] - s[m]) / (t[m + 1] - t[m]);
  const double t_in = -s[0] / (-v), t_out = t[m] - s[m] / vout;
  return {vout / v, t_out - t_in};
}

granrt::dem::DemParameters hertz_pair(double dt_over_contact_time) {
  granrt::Case c;
  c.set("geometry.W", 20.0);
  c.set("geometry.L", 20.0);
  c.set("dem.threads", 1LL);
  c.set("dem.contact.normal", std::string("hertz"));
  c.set("dem.dt_over_contact_time", dt_over_contact_time);
  granrt::dem::DemParameters p = granrt::dem::DemParameters::from_case(c);
  p.rough_base = false;
  p.floor = false;
  return p;
}

}  // namespace

// Tsuji damping makes the restitution independent of the impact speed, and the contact time
// scale as v^{-1/5} (tsuji_damping.hpp): at v_ref = dem.contact.reference_speed the collision lasts
// dem.contact_time, at v_ref / 10 it lasts 10^{1/5} = 1.585 times longer, both with e = material.restitution.
// Discretisation bound (velocity Verlet, as the engine): the elastic and damping forces both vanish at
// delta = 0, so there is no dashpot jump as with hooke; the step straddling the start and the one
// straddling the end apply at most F(v dt) for a whole step: in the scaled collision (tsuji_damping.hpp,
// step h = dt / T) an impulse error of h^{5/2} + eta h^{5/4} each, relative to the speed; plus the
// Verlet phase error (pi dt / t_c)^2 / 24 of the oscillation. The duration: the force of the straddling
// steps misplaces the start and the end of the contact by less than one step each, |d t_c| < dt, plus
// the phase error.
TEST(HertzCollision, RestitutionIndependentOfImpactSpeedAndDurationScalesAsSpeedToMinusOneFifth) {
  const double dt_over_tc = 0.02;  // the case default: t_c(v_ref) / 50
  const granrt::dem::DemParameters par = hertz_pair(dt_over_tc);
  const double e_req = par.restitution, t_ref = par.contact_time, v_ref = 1.0;
  const double eta = par.coefficients(granrt::dem::kSmall, granrt::dem::kSmall).gamma_n;
  const granrt::dem::TsujiCollision scaled = granrt::dem::tsuji_collision(eta);
  for (double v : {v_ref, 0.1 * v_ref}) {
    SCOPED_TRACE("impact speed " + std::to_string(v) + " m/s");
    const Collision c = hertz_collision(par, v);
    const double t_expected = t_ref * std::pow(v / v_ref, -0.2);
    const double h = par.dt / (t_expected / scaled.duration);
    const double bound = 2 * (std::pow(h, 2.5) + eta * std::pow(h, 1.25)) + std::pow(M_PI * par.dt / t_expected, 2) / 24;
    std::printf("[hertz collision] v = %.3g m/s: e = %.6f (requested %.6f, rel. err %+.2e; bound %.2e), t_c = %.6e s "
                "(expected %.6e, rel. err %+.2e)\n",
                v, c.restitution, e_req, c.restitution / e_req - 1, bound, c.duration, t_expected,
                c.duration / t_expected - 1);
    EXPECT_LE(std::fabs(c.restitution / e_req - 1), bound);
    EXPECT_LE(std::fabs(c.duration / t_expected - 1), par.dt / t_expected + std::pow(M_PI * par.dt / t_expected, 2) / 24);
  }
}

// linear_nohistory has no memory: F_t = -min(mu |F_n|, gamma_t |v_t|) v_t / |v_t| from this instant's
// v_t alone, and the spring is neither read nor written. A contact sliding for a step and then at
// rest carries no tangential force, where linear_history keeps its spring's -k_t xi.
TEST(LinearNoHistoryTangentialLaw, NoTangentialForceMemory) {
  const double n[3] = {0.0, 0.0, 1.0}, dt = 2e-6;
  const double k_t = 2e4, gamma_t = 0.05, f_crit = 0.3;  // N/m, kg/s, N
  const double sliding[3] = {0.4, -0.3, 0.0}, at_rest[3] = {0.0, 0.0, 0.0};  // m/s
  double xi[3] = {0.0, 0.0, 0.0}, f[3];
  LinearNoHistoryTangentialLaw::apply<true>(n, sliding, xi, dt, k_t, 1 / k_t, gamma_t, f_crit, f);
  // below the Coulomb limit (gamma_t |v_t| = 0.025 N): purely viscous
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(f[a], -gamma_t * sliding[a]);
  EXPECT_EQ(xi[0], 0.0);
  EXPECT_EQ(xi[1], 0.0);
  EXPECT_EQ(xi[2], 0.0);
  LinearNoHistoryTangentialLaw::apply<true>(n, at_rest, xi, dt, k_t, 1 / k_t, gamma_t, f_crit, f);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(f[a], 0.0) << "component " << a;
  // a fast slide: capped at mu |F_n|, along -v_t
  const double fast[3] = {40.0, -30.0, 0.0};
  LinearNoHistoryTangentialLaw::apply<true>(n, fast, xi, dt, k_t, 1 / k_t, gamma_t, f_crit, f);
  EXPECT_DOUBLE_EQ(std::hypot(f[0], f[1], f[2]), f_crit);
  EXPECT_DOUBLE_EQ(f[0] / f[1], fast[0] / fast[1]);
  EXPECT_LT(f[0] * fast[0], 0.0);
  // linear_history, same sequence: the spring stretched by the slide still pulls back at rest
  double h[3] = {0.0, 0.0, 0.0}, g[3];
  LinearHistoryTangentialLaw::apply<true>(n, sliding, h, dt, k_t, 1 / k_t, gamma_t, f_crit, g);
  LinearHistoryTangentialLaw::apply<true>(n, at_rest, h, dt, k_t, 1 / k_t, gamma_t, f_crit, g);
  for (int a = 0; a < 2; ++a) EXPECT_DOUBLE_EQ(g[a], -k_t * sliding[a] * dt) << "component " << a;
}
