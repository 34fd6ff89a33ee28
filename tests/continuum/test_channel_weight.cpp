// The pieces the steady channel adds to the shared transport machinery (channel/channel_carrier.hpp,
// transport/imex_integrator.hpp rate weight, transport/diffusion_preconditioner.hpp):
//  - the weighted line preconditioner solves (I - gamma diag(omega) L) x = r exactly when the
//    factorisation is exact (one column; or no vertical diffusion), for omega varying per cell;
//  - the weighted explicit step limit is the unweighted one with each cell's rate times omega;
//  - the carrier: uniform = the area mean of the base flow's v, profile = v itself, the flux
//    sum v c dx dz, the rate weight 1/v, and v <= 0 in a cell is an input error naming the slope key.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "granrt/continuum/channel/channel_carrier.hpp"
#include "granrt/continuum/transport/diffusion_preconditioner.hpp"
#include "granrt/continuum/transport/transport_operator.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {

std::vector<double> random_vector(size_t n, double lo, double hi, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (auto& x : v) x = u(gen);
  return v;
}

// max |x - gamma omega L x - r| / max |r| for x = P^{-1} r.
double weighted_residual(const Grid& g, const std::vector<double>& Dx, const std::vector<double>& Dz,
                         const std::vector<double>& omega, double gamma) {
  DiffusionPreconditioner P(g);
  P.setup(Dx, Dz, omega);
  const auto r = random_vector(g.size(), -1.0, 1.0, 7);
  std::vector<double> x(g.size()), Lx;
  P.solve(r.data(), x.data(), gamma);
  TransportOperator(g).diffusion_rhs(x, Dx, Dz, Lx);
  double worst = 0, scale = 0;
  for (size_t j = 0; j < g.size(); ++j) {
    worst = std::max(worst, std::fabs(x[j] - gamma * omega[j] * Lx[j] - r[j]));
    scale = std::max(scale, std::fabs(r[j]));
  }
  return worst / scale;
}

// A base flow that returns a prescribed v (and nothing else the carrier reads).
class PrescribedBaseFlow final : public BaseFlow {
 public:
  PrescribedBaseFlow(const Grid& g, std::vector<double> v) : g_(g), v_(std::move(v)) {}
  void compute(const std::vector<double>&, BaseFlowState& out) const override {
    out.grid = g_;
    out.v = v_;
  }
  const Grid& grid() const override { return g_; }
  std::string name() const override { return "prescribed"; }

 private:
  Grid g_;
  std::vector<double> v_;
};

}  // namespace

TEST(ChannelWeight, WeightedPreconditionerIsExactForOneColumn) {
  const Grid g{1, 24, 0.01, 0.12};
  const auto Dz = random_vector(g.size() + g.nx, 1e-5, 3e-5, 1);
  const auto omega = random_vector(g.size(), 2.0, 40.0, 2);  // 1/v from 0.5 m/s to 0.025 m/s
  const double r = weighted_residual(g, std::vector<double>(g.size(), 0.0), Dz, omega, 0.5);
  EXPECT_LE(r, 1e-12) << r;
}

TEST(ChannelWeight, WeightedPreconditionerIsExactForPeriodicRowsWithoutVerticalDiffusion) {
  const Grid g{20, 6, 0.48, 0.12};
  const auto Dx = random_vector(g.size(), 1e-5, 3e-5, 3);
  const auto omega = random_vector(g.size(), 2.0, 40.0, 4);
  const double r = weighted_residual(g, Dx, std::vector<double>(g.size() + g.nx, 0.0), omega, 0.5);
  EXPECT_LE(r, 1e-12) << r;
}

TEST(ChannelWeight, ExplicitStepLimitScalesEachCellsRateByItsWeight) {
  const Grid g{8, 6, 0.48, 0.12};
  const TransportOperator op(g);
  FaceVelocity uw(g);
  std::vector<double> ws(g.size() + g.nx, 0.0);
  for (int i = 0; i < g.nx; ++i) ws[static_cast<size_t>(i) + static_cast<size_t>(g.nx) * 3] = 0.01;  // face k = 3
  const double dt = op.explicit_stable_dt(uw, ws, 0.5);
  EXPECT_NEAR(dt, 0.5 * g.dz() / 0.01, 1e-15);
  // Weight 4 in the cells next to that face (k = 2, 3), 1 elsewhere: the limit is 4x smaller.
  std::vector<double> omega(g.size(), 1.0);
  for (int i = 0; i < g.nx; ++i) omega[g.index(i, 2)] = omega[g.index(i, 3)] = 4.0;
  EXPECT_NEAR(op.explicit_stable_dt(uw, ws, 0.5, omega), dt / 4.0, 1e-15);
  // Weight only away from the face: no change.
  std::vector<double> far(g.size(), 1.0);
  for (int i = 0; i < g.nx; ++i) far[g.index(i, 0)] = 100.0;
  EXPECT_NEAR(op.explicit_stable_dt(uw, ws, 0.5, far), dt, 1e-15);
}

TEST(ChannelWeight, CarrierProfileUniformFluxAndWeight) {
  const Grid g{3, 4, 0.3, 0.4};
  std::vector<double> v(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) v[g.index(i, k)] = 0.1 * (k + 1);  // 0.1 .. 0.4 m/s, mean 0.25
  const PrescribedBaseFlow base(g, v);
  const std::vector<double> c(g.size(), 0.5);
  const ChannelCarrier prof = channel_carrier(base, c, ChannelVelocity::profile);
  EXPECT_NEAR(prof.v_mean, 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(prof.v_min, 0.1);
  EXPECT_DOUBLE_EQ(prof.v_max, 0.4);
  EXPECT_NEAR(prof.large_flux(c), 0.5 * 0.25 * g.W * g.H, 1e-15);
  EXPECT_DOUBLE_EQ(prof.rate_weight()[g.index(1, 0)], 10.0);
  const ChannelCarrier uni = channel_carrier(base, c, ChannelVelocity::uniform);
  for (double x : uni.v) EXPECT_NEAR(x, 0.25, 1e-15);
  EXPECT_NEAR(uni.large_flux(c), prof.large_flux(c), 1e-15);  // the same volume flux
  EXPECT_EQ(channel_velocity_kind("uniform"), ChannelVelocity::uniform);
  EXPECT_THROW(channel_velocity_kind("plug"), granrt::InputError);
}

TEST(ChannelWeight, StagnantCellIsAnInputErrorNamingTheSlope) {
  const Grid g{3, 4, 0.3, 0.4};
  std::vector<double> v(g.size(), 0.2);
  v[g.index(2, 0)] = 0.0;  // a basal cell at rest
  const PrescribedBaseFlow base(g, v);
  try {
    (void)channel_carrier(base, std::vector<double>(g.size(), 0.5), ChannelVelocity::profile);
    FAIL() << "no error for v = 0";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.theta_deg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("i = 2, k = 0"), std::string::npos) << e.what();
  }
}
