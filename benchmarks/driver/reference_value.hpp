#pragma once
// The reference value of a benchmark quantity, from the kind its tolerances.toml declares: a number
// with its source, a row of the folder's reference CSV (quantity,value,source), the same measure
// applied to a reference series in the folder (a DEM column's SI(t)), or an analytic function of
// the resolved case.
#include <string>

#include "benchmark_spec.hpp"
#include "granrt/case.hpp"

namespace granrt::benchmarks {

struct ReferenceValue {
  double value = 0;
  std::string source;  ///< printed with the result
};

ReferenceValue reference_value(const BenchmarkSpec& b, const QuantitySpec& q, const Case& resolved_case);

}  // namespace granrt::benchmarks
