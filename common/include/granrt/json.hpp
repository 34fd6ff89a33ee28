#pragma once
// Minimal JSON writer for summary.json (ordered keys, nested objects, null for
// missing values, NaN/Inf refused: a NaN in an output is a bug).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace granrt {

class Json {
 public:
  Json() : v_(nullptr) {}
  Json(std::nullptr_t) : v_(nullptr) {}
  Json(bool b) : v_(b) {}
  Json(int i) : v_(static_cast<double>(i)) {}
  Json(long long i) : v_(static_cast<double>(i)) {}
  Json(double d) : v_(d) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  static Json object() { Json j; j.v_ = Object{}; return j; }
  static Json array() { Json j; j.v_ = Array{}; return j; }
  template <class T> static Json opt(const std::optional<T>& o) { return o ? Json(*o) : Json(nullptr); }

  /// Object member (created on first use, insertion order kept). Dotted names nest.
  Json& operator[](const std::string& key);
  void push_back(Json j);
  /// The number at a (dotted) member path; nullopt when absent, null or not a number
  /// (booleans read as 0 / 1). Reads without creating members.
  std::optional<double> number(const std::string& key) const;
  std::string dump(int indent = 2) const;
  /// Throws std::logic_error naming the path of any NaN/Inf value.
  void check_finite(const std::string& path = "") const;

 private:
  using Object = std::vector<std::pair<std::string, std::shared_ptr<Json>>>;
  using Array = std::vector<std::shared_ptr<Json>>;
  std::variant<std::nullptr_t, bool, double, std::string, Object, Array> v_;
  void dump_to(std::string& out, int indent, int depth) const;
};

}  // namespace granrt
