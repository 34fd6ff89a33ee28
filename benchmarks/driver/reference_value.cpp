// Reference values of benchmark quantities (reference_value.hpp).
#include "reference_value.hpp"

#include <fstream>

#include "analytic_references.hpp"
#include "granrt/errors.hpp"
#include "run_measures.hpp"

namespace granrt::benchmarks {

namespace {

// The row `quantity` of a CSV with header quantity,value,source (the source may contain commas).
ReferenceValue csv_row(const std::filesystem::path& file, const std::string& quantity) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read");
  std::string line;
  std::getline(in, line);
  if (line.rfind("quantity,value", 0) != 0) throw InputError(file.string() + ": header must be quantity,value,source");
  while (std::getline(in, line)) {
    const auto a = line.find(',');
    if (a == std::string::npos || line.substr(0, a) != quantity) continue;
    const auto b = line.find(',', a + 1);
    const std::string v = line.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
    return {std::stod(v), b == std::string::npos ? file.filename().string() : line.substr(b + 1)};
  }
  throw InputError(file.string() + ": no row '" + quantity + "'");
}

}  // namespace

ReferenceValue reference_value(const BenchmarkSpec& b, const QuantitySpec& q, const Case& resolved_case) {
  const ReferenceSpec& r = q.reference;
  switch (r.kind) {
    case ReferenceSpec::Kind::value: return {r.value, r.source};
    case ReferenceSpec::Kind::csv: return csv_row(b.dir / r.name, q.name);
    case ReferenceSpec::Kind::series: {
      const auto v = series_measure(q.measure, read_series_csv(b.dir / r.name));
      if (!v) throw InputError(q.name + ": '" + q.measure + "' is not a series measure, cannot apply it to " + r.name);
      return {*v, "the same measure on " + r.name};
    }
    case ReferenceSpec::Kind::analytic: return {analytic_reference(r.name, resolved_case), "analytic: " + r.name};
  }
  throw InputError(q.name + ": unknown reference kind");
}

}  // namespace granrt::benchmarks
