// The output policy on top of nlohmann's json: dotted-path reads and the finiteness check.
#include "granrt/json.hpp"

#include <cmath>
#include <stdexcept>

namespace granrt {

std::optional<double> json_number(const Json& j, const std::string& dotted_path) {
  const Json* at = &j;
  size_t begin = 0;
  while (true) {
    const size_t dot = dotted_path.find('.', begin);
    if (!at->is_object()) return std::nullopt;
    const auto it = at->find(dotted_path.substr(begin, dot - begin));
    if (it == at->end()) return std::nullopt;
    at = &*it;
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  if (at->is_number()) return at->get<double>();
  if (at->is_boolean()) return at->get<bool>() ? 1.0 : 0.0;
  return std::nullopt;
}

void check_finite(const Json& j, const std::string& path) {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) throw std::logic_error("non-finite value at '" + path + "'");
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) check_finite(v, path.empty() ? k : path + "." + k);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) check_finite(j[i], path + "[" + std::to_string(i) + "]");
  }
}

std::string json_text(const Json& j) { return j.dump(2) + "\n"; }

}  // namespace granrt
