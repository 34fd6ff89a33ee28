#pragma once
// JSON of the run outputs (summary.json, compare.json, fits.json): nlohmann's ordered json, so
// members stay in the order the writers give them (the files read top-down like the tables),
// plus the output policy: a NaN/Inf is refused (a NaN in an output is a bug), an absent
// optional value is null, and a file is indented and ends with a newline.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace granrt {

using Json = nlohmann::ordered_json;

/// The number at a dotted member path ("si.t_max_s"); nullopt when absent, null or not a number
/// (booleans read as 0 / 1, as the comparison tables treat yes/no quantities).
std::optional<double> json_number(const Json& j, const std::string& dotted_path);

/// Throws std::logic_error naming the dotted path of any NaN/Inf value.
void check_finite(const Json& j, const std::string& path = "");

/// The text of an output file: indented by 2, newline-terminated.
std::string json_text(const Json& j);

}  // namespace granrt

namespace nlohmann {
// A quantity that could not be measured is written as null.
template <class T>
struct adl_serializer<std::optional<T>> {
  template <class BasicJson>
  static void to_json(BasicJson& j, const std::optional<T>& o) {
    if (o) j = *o; else j = nullptr;
  }
};
}  // namespace nlohmann
