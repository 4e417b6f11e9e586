// setik reference : the reference tables of configuration keys and output fields (Markdown),
// generated from the code's field lists; docs/reference.md is this output.
#include <iostream>

#include "commands.hpp"
#include "setik/report/reference_tables.hpp"

namespace setik::cli {

void addReference(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "reference", "print the reference tables of configuration keys and output fields (docs/reference.md)");
  sub->callback([] { std::cout << referenceTables(); });
}

}  // namespace setik::cli
