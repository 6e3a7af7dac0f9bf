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

// A number field of the CSV outputs: FormatDouble's text for a finite value, the empty field for
// an undefined one (NaN, and the infinities), which CSV readers (GDAL/OGR, QGIS, spreadsheets)
// take as a missing value of a numeric column, where "nan" or "inf" would make it a text column.
std::string CsvNumber(double value);
// Appends CsvNumber(value) to out without allocating a temporary string.
void AppendCsvNumber(std::string& out, double value);
// Reads such a field back: the empty field is NaN; anything else is ParseDouble's (which takes
// the "nan" of files written by earlier versions).
std::optional<double> ParseCsvNumber(std::string_view text);

// Whole-string parses (no leading/trailing junk), independent of the global locale.
std::optional<double> ParseDouble(std::string_view text);
std::optional<long long> ParseInt(std::string_view text);

}  // namespace terrainfo
