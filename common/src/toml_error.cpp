// One-line TOML parse errors (see toml_error.hpp).
#include "granrt/toml_error.hpp"

#include <sstream>

namespace granrt {

std::string toml_error_one_line(const std::string& msg) {
  std::string first, lineno;
  std::istringstream ls(msg);
  for (std::string l; std::getline(ls, l);) {
    if (first.empty() && !l.empty()) first = l;
    // The excerpt's source lines look like " N | text".
    auto bar = l.find(" | ");
    if (lineno.empty() && bar != std::string::npos && bar > 0) {
      std::string num = l.substr(0, bar);
      num.erase(0, num.find_first_not_of(' '));
      if (!num.empty() && num.find_first_not_of("0123456789") == std::string::npos) lineno = num;
    }
  }
  if (first.rfind("[error] ", 0) == 0) first = first.substr(8);
  return (lineno.empty() ? std::string() : " line " + lineno) + ": " + first;
}

}  // namespace granrt
