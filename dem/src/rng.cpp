// Rng state serialisation (text form of std::mt19937_64).
#include "granrt/dem/rng.hpp"

#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::dem {

std::string Rng::state() const {
  std::ostringstream o;
  o << gen_;
  return o.str();
}

void Rng::set_state(const std::string& s) {
  std::istringstream i(s);
  std::mt19937_64 g;
  i >> g;
  if (i.fail()) throw RunError("dem: malformed random-number state in checkpoint");
  gen_ = g;
}

}  // namespace granrt::dem
