// Top-level keys of a case file.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_case_keys(Schema& s) {
  s.string("title", "", "Case name used in run-directory names and figure titles (empty: the file stem)");
  s.string("description", "", "Free text describing the case (copied to the run directory)");
}
}  // namespace granrt
