// Integrator failures are clear errors: a step collapsing below min_dt, a non-finite
// velocity and a failing velocity callback are RunErrors naming the time and the reason;
// a bad initial state is an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/errors.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
TransportProblem problem(VelocityFn v) {
  Grid g{16, 8, 2.0, 1.0};
  TransportProblem pb;
  pb.grid = g;
  pb.coefficients = constant_coefficients(g, 0.2, 1e-3, 1e-3);
  pb.coefficients_depend_on_c = false;
  pb.velocity = std::move(v);
  return pb;
}
std::string run_error(TransportProblem pb, ImexOptions opt) {
  ImexIntegrator integ(std::move(pb), opt);
  std::vector<double> c0(integ.transport().grid().size());
  for (size_t j = 0; j < c0.size(); ++j) c0[j] = 0.5 + 0.3 * std::sin(0.7 * j);
  integ.initialize(0.0, c0);
  try {
    integ.advance(1.0);
  } catch (const granrt::RunError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(IntegratorErrors, StepCollapsingBelowMinDtIsARunErrorWithTimeAndReason) {
  // Velocity growing without bound in time: the CFL step shrinks below min_dt.
  auto pb = problem([](const std::vector<double>&, double t, FaceVelocity& uw) {
    const FaceVelocity f = FaceVelocity::from_streamfunction(uw.grid, [t](double x, double z) {
      return std::exp(20 * t) * 1e-3 * std::sin(std::numbers::pi * x) * std::sin(std::numbers::pi * z);
    });
    uw = f;
  });
  ImexOptions opt;
  opt.min_dt = 1e-4;
  const std::string err = run_error(pb, opt);
  std::printf("%s\n", err.c_str());
  EXPECT_NE(err.find("min_dt"), std::string::npos) << err;
  EXPECT_NE(err.find("t = "), std::string::npos) << err;
}

TEST(IntegratorErrors, NonFiniteVelocityIsARunError) {
  auto pb = problem([](const std::vector<double>&, double t, FaceVelocity& uw) {
    std::fill(uw.u.begin(), uw.u.end(), t > 0.3 ? std::numeric_limits<double>::quiet_NaN() : 0.0);
  });
  const std::string err = run_error(pb, ImexOptions{});
  EXPECT_NE(err.find("non-finite"), std::string::npos) << err;
}

TEST(IntegratorErrors, VelocityCallbackFailureIsReportedWithTheTime) {
  auto pb = problem([](const std::vector<double>&, double t, FaceVelocity&) {
    if (t > 0.2) throw std::runtime_error("Stokes solve diverged");
  });
  const std::string err = run_error(pb, ImexOptions{});
  EXPECT_NE(err.find("Stokes solve diverged"), std::string::npos) << err;
  EXPECT_NE(err.find("t = "), std::string::npos) << err;
}

TEST(IntegratorErrors, BadInitialStateIsAnInputError) {
  ImexIntegrator integ(problem({}), ImexOptions{});
  EXPECT_THROW(integ.initialize(0.0, std::vector<double>(3, 0.5)), granrt::InputError);
  std::vector<double> c(integ.transport().grid().size(), 0.5);
  c[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(integ.initialize(0.0, c), granrt::InputError);
}
