// Frozen base state: the source -F(c_base) (see transport/frozen_base.hpp).
#include "granrt/continuum/transport/frozen_base.hpp"

#include <memory>
#include <stdexcept>

#include "granrt/continuum/transport/transport_operator.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

SourceFn frozen_base_source(const TransportProblem& pb, const std::vector<double>& c_base) {
  if (pb.source) throw std::logic_error("frozen_base_source: the problem already has a source");
  if (!pb.coefficients) throw std::logic_error("frozen_base_source: TransportProblem.coefficients is required");
  if (c_base.size() != pb.grid.size())
    throw InputError("frozen base: " + std::to_string(c_base.size()) + " values for " + std::to_string(pb.grid.size()) +
                     " cells");
  const TransportOperator op(pb.grid, pb.limiter);
  FaceVelocity uw(pb.grid);
  if (pb.velocity) pb.velocity(c_base, 0.0, uw);
  TransportCoefficients coef;
  pb.coefficients(c_base, 0.0, coef);
  std::vector<double> e, d;
  op.explicit_rhs(c_base, uw, coef.ws, e);
  if (pb.diffusion) {
    op.diffusion_rhs(c_base, coef.Dx, coef.Dz, d);
    for (size_t j = 0; j < e.size(); ++j) e[j] += d[j];
  }
  auto s = std::make_shared<std::vector<double>>(e.size());
  for (size_t j = 0; j < e.size(); ++j) (*s)[j] = -e[j];
  return [s](double, std::vector<double>& out) {
    for (size_t j = 0; j < out.size(); ++j) out[j] += (*s)[j];
  };
}

}  // namespace granrt::continuum
