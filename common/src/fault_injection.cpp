// The fault-injection test hook (fault_injection.hpp).
#include "granrt/fault_injection.hpp"

#include <cstdlib>
#include <string>

#include "granrt/errors.hpp"
#include "granrt/launch.hpp"

namespace granrt {

namespace {
struct Fault {
  bool armed = false;
  std::string site;
  long pass = 1;
  long seen = 0;
};

Fault parse_fault() {
  Fault f;
  const char* e = std::getenv("GRANRT_FAULT");
  if (!e || !*e) return f;
  const std::string spec = e;
  const auto a = spec.find(':');
  if (a == std::string::npos) return f;
  const auto b = spec.find(':', a + 1);
  f.site = spec.substr(0, a);
  const std::string rank = spec.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  if (b != std::string::npos) f.pass = std::atol(spec.c_str() + b + 1);
  f.armed = rank == "*" || (!rank.empty() && std::atoi(rank.c_str()) == launch_info().rank);
  return f;
}
}  // namespace

void fault_point(const char* site) {
  static Fault fault = parse_fault();
  if (!fault.armed || fault.site != site) return;
  if (++fault.seen == fault.pass)
    throw RunError("injected fault at " + fault.site + " on rank " + std::to_string(launch_info().rank) + " (pass " +
                   std::to_string(fault.pass) + ", GRANRT_FAULT)");
}

}  // namespace granrt
