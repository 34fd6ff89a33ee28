// The registry of analytic references (analytic_references.hpp).
#include "analytic_references.hpp"

#include "granrt/errors.hpp"
#include "rt_linear_equal_viscosity/growth_rate_reference.hpp"

namespace granrt::benchmarks {

double analytic_reference(const std::string& name, const Case& c) {
  if (name == "rt_linear_growth_rate") return rt_linear_growth_rate(c);
  throw InputError("unknown analytic reference '" + name + "' (benchmarks/driver/analytic_references.hpp lists them)");
}

}  // namespace granrt::benchmarks
