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

#include "granrt/dem/contact/contact_law.hpp"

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
