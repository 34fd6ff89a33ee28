// granrt keys: the case-file reference, generated from the schema.
#include <iostream>

#include "commands.hpp"
#include "granrt/case_schema.hpp"

namespace granrt::cmd {

int keys(const cli::Args& a) {
  const Schema& s = Schema::granrt();
  if (a.method == "markdown") {
    std::cout << s.markdown();
    return 0;
  }
  for (const auto& k : s.keys()) {
    std::cout << k.name << " (" << type_name(k.type) << ", " << k.unit << ") default "
              << (k.derived_default ? "derived: " + k.derived_doc : k.default_value ? format_value(*k.default_value) : "unset")
              << " — " << k.doc << "\n";
  }
  return 0;
}

}  // namespace granrt::cmd
