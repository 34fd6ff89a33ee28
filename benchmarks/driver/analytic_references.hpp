#pragma once
// The analytic references a benchmark can name in tolerances.toml (reference = { analytic = NAME }):
// each is a function of the resolved case, with its code in the benchmark's own folder.
//   rt_linear_growth_rate   benchmarks/rt_linear_equal_viscosity/growth_rate_reference.hpp
#include <string>

#include "granrt/case.hpp"

namespace granrt::benchmarks {

/// The analytic reference `name` for the case `c`; throws granrt::InputError for an unknown name.
double analytic_reference(const std::string& name, const Case& c);

}  // namespace granrt::benchmarks
