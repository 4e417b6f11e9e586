#pragma once
// The reference tables of docs/reference.md, generated from the field lists (setik/fields.hpp)
// of the configuration sections and of the summaries setik writes: every key with its type,
// default and meaning. `setik reference` prints them; a test checks that docs/reference.md is
// what it prints, so the manual cannot fall behind the code.
#include <string>

namespace setik {

// docs/reference.md (Markdown).
std::string referenceTables();

}  // namespace setik
