// Minimal ordered JSON writer.
#include "granrt/json.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace granrt {

Json& Json::operator[](const std::string& key) {
  auto dot = key.find('.');
  if (dot != std::string::npos) return (*this)[key.substr(0, dot)][key.substr(dot + 1)];
  if (std::holds_alternative<std::nullptr_t>(v_)) v_ = Object{};
  auto* obj = std::get_if<Object>(&v_);
  if (!obj) throw std::logic_error("Json: member access on a non-object");
  for (auto& [k, v] : *obj)
    if (k == key) return *v;
  obj->emplace_back(key, std::make_shared<Json>());
  return *obj->back().second;
}

std::optional<double> Json::number(const std::string& key) const {
  const auto dot = key.find('.');
  const std::string head = key.substr(0, dot);
  const auto* obj = std::get_if<Object>(&v_);
  if (!obj) return std::nullopt;
  for (const auto& [k, v] : *obj) {
    if (k != head) continue;
    if (dot != std::string::npos) return v->number(key.substr(dot + 1));
    if (const auto* d = std::get_if<double>(&v->v_)) return *d;
    if (const auto* b = std::get_if<bool>(&v->v_)) return *b ? 1.0 : 0.0;
    return std::nullopt;
  }
  return std::nullopt;
}

void Json::push_back(Json j) {
  if (std::holds_alternative<std::nullptr_t>(v_)) v_ = Array{};
  auto* arr = std::get_if<Array>(&v_);
  if (!arr) throw std::logic_error("Json: push_back on a non-array");
  arr->push_back(std::make_shared<Json>(std::move(j)));
}

static void escape(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  const std::string pad(static_cast<size_t>(indent * (depth + 1)), ' ');
  const std::string pad0(static_cast<size_t>(indent * depth), ' ');
  const char* nl = indent > 0 ? "\n" : "";
  if (std::holds_alternative<std::nullptr_t>(v_)) {
    out += "null";
  } else if (auto b = std::get_if<bool>(&v_)) {
    out += *b ? "true" : "false";
  } else if (auto d = std::get_if<double>(&v_)) {
    if (!std::isfinite(*d)) {
      out += "null";  // never reached after check_finite()
    } else if (*d == std::floor(*d) && std::fabs(*d) < 1e15) {
      out += std::to_string(static_cast<long long>(*d));
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.15g", *d);
      out += buf;
    }
  } else if (auto s = std::get_if<std::string>(&v_)) {
    escape(out, *s);
  } else if (auto o = std::get_if<Object>(&v_)) {
    if (o->empty()) { out += "{}"; return; }
    out += "{";
    out += nl;
    for (size_t i = 0; i < o->size(); ++i) {
      out += pad;
      escape(out, (*o)[i].first);
      out += indent > 0 ? ": " : ":";
      (*o)[i].second->dump_to(out, indent, depth + 1);
      if (i + 1 < o->size()) out += ",";
      out += nl;
    }
    out += pad0 + "}";
  } else if (auto a = std::get_if<Array>(&v_)) {
    if (a->empty()) { out += "[]"; return; }
    out += "[";
    for (size_t i = 0; i < a->size(); ++i) {
      (*a)[i]->dump_to(out, 0, 0);
      if (i + 1 < a->size()) out += ", ";
    }
    out += "]";
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  out += "\n";
  return out;
}

void Json::check_finite(const std::string& path) const {
  if (auto d = std::get_if<double>(&v_)) {
    if (!std::isfinite(*d)) throw std::logic_error("non-finite value at '" + path + "'");
  } else if (auto o = std::get_if<Object>(&v_)) {
    for (auto& [k, v] : *o) v->check_finite(path.empty() ? k : path + "." + k);
  } else if (auto a = std::get_if<Array>(&v_)) {
    for (size_t i = 0; i < a->size(); ++i) (*a)[i]->check_finite(path + "[" + std::to_string(i) + "]");
  }
}

}  // namespace granrt
