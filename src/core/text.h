#pragma once
// Locale-independent number formatting and parsing for every text format we read or write.
#include <optional>
#include <string>
#include <string_view>

namespace terrainfo {

// Shortest text that reads back to the same double with 17 significant digits ("%.17g" in the C
// locale); NaN prints as "nan", infinities as "inf"/"-inf".
std::string FormatDouble(double value);
// Appends FormatDouble(value) to out without allocating a temporary string.
void AppendDouble(std::string& out, double value);

// Whole-string parses (no leading/trailing junk), independent of the global locale.
std::optional<double> ParseDouble(std::string_view text);
std::optional<long long> ParseInt(std::string_view text);

}  // namespace terrainfo
