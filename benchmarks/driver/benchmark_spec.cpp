// Reader of benchmarks/<name>/tolerances.toml (benchmark_spec.hpp).
#include "benchmark_spec.hpp"

#include <toml.hpp>

#include "granrt/errors.hpp"

namespace granrt::benchmarks {

namespace fs = std::filesystem;

double QuantitySpec::tolerance(double reference_value) const {
  return absolute + relative * std::abs(reference_value);
}

namespace {

ReferenceSpec read_reference(const toml::value& q, const std::string& where) {
  if (!q.contains("reference")) throw InputError(where + ": no 'reference'");
  const toml::value& r = q.at("reference");
  ReferenceSpec s;
  if (r.contains("value")) {
    s.kind = ReferenceSpec::Kind::value;
    s.value = toml::get<double>(r.at("value"));
    s.source = toml::find_or<std::string>(r, "source", "");
  } else if (r.contains("csv")) {
    s.kind = ReferenceSpec::Kind::csv;
    s.name = toml::find<std::string>(r, "csv");
  } else if (r.contains("series")) {
    s.kind = ReferenceSpec::Kind::series;
    s.name = toml::find<std::string>(r, "series");
  } else if (r.contains("analytic")) {
    s.kind = ReferenceSpec::Kind::analytic;
    s.name = toml::find<std::string>(r, "analytic");
  } else {
    throw InputError(where + ".reference: needs one of value, csv, series, analytic");
  }
  return s;
}

}  // namespace

BenchmarkSpec read_benchmark_spec(const fs::path& dir) {
  const fs::path file = dir / "tolerances.toml";
  if (!fs::exists(file)) throw InputError(file.string() + ": no such file");
  const toml::value root = toml::parse(file.string());
  BenchmarkSpec b;
  b.dir = dir;
  b.name = fs::weakly_canonical(dir).filename().string();
  b.command = toml::find_or<std::string>(root, "command", "continuum");
  b.args = toml::find_or<std::vector<std::string>>(root, "args", {});
  b.known_failing = toml::find_or<std::string>(root, "known_failing", "");
  for (const toml::value& q : toml::find<toml::array>(root, "quantity")) {
    QuantitySpec s;
    s.name = toml::find<std::string>(q, "name");
    const std::string where = file.string() + " quantity '" + s.name + "'";
    s.measure = toml::find<std::string>(q, "measure");
    s.input = toml::find_or<std::string>(q, "input", "");
    s.reference = read_reference(q, where);
    s.absolute = toml::find_or<double>(q, "absolute", 0.0);
    s.relative = toml::find_or<double>(q, "relative", 0.0);
    if (s.absolute < 0 || s.relative < 0 || (s.absolute == 0 && s.relative == 0))
      throw InputError(where + ": needs a positive 'absolute' or 'relative' tolerance");
    s.why = toml::find_or<std::string>(q, "why", "");
    if (s.why.empty()) throw InputError(where + ": a tolerance needs its justification ('why')");
    b.quantities.push_back(std::move(s));
  }
  if (b.quantities.empty()) throw InputError(file.string() + ": no [[quantity]]");
  return b;
}

}  // namespace granrt::benchmarks
