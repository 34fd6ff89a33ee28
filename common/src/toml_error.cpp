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

long long first_invalid_utf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    size_t len = 0;
    unsigned cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07;
    } else {
      return static_cast<long long>(i);
    }
    if (i + len > n) return static_cast<long long>(i);
    for (size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return static_cast<long long>(i);
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond U+10FFFF are invalid.
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return static_cast<long long>(i);
    i += len;
  }
  return -1;
}

}  // namespace granrt
