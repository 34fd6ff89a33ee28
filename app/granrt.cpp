// granrt command-line entry point (placeholder, replaced by the CLI driver).
#include <iostream>
#include "granrt/version.hpp"
int main() { std::cout << "granrt " << granrt::kVersionString << "\n"; return 0; }
