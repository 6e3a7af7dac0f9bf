#pragma once
// How the CLI reports a library's FieldError: under the flag the user typed, not the field name.
#include <string>

#include "src/core/error.h"

namespace terrainfo::cli {

// The flag of an options field: "near_m" -> "--near", "max_views" -> "--n"; a field with no entry
// in the table is "--" + the field with '_' as '-'.
std::string FlagOfField(const std::string& field);

// e.what() with the field replaced by its flag: "--area foo: expected pixels, analytic or ...".
std::string ReportedMessage(const FieldError& e);

}  // namespace terrainfo::cli
