// aerie-check-includes [ROOT [README]]: checks every #include "..." under ROOT (default: this
// source tree) against the layout table of README (default: ROOT/README.md); prints each violation
// with file and line and exits 1 when there is one, 2 when the table cannot be read.
#include <iostream>

#include "tests/layout/include_rule.hpp"

int main(int argc, char** argv) {
  const std::filesystem::path root = argc > 1 ? argv[1] : AERIE_SOURCE_DIR;
  try {
    const std::filesystem::path readme = argc > 2 ? argv[2] : root / "README.md";
    const auto rules = aerie::layout::read_rules(readme);
    const auto violations = aerie::layout::check_tree(root, rules);
    for (const auto& v : violations) std::cout << v.message << "\n";
    std::cout << violations.size() << " include(s) against the layout table of " << readme.string()
              << "\n";
    return violations.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "aerie-check-includes: " << e.what() << "\n";
    return 2;
  }
}
