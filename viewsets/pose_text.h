#pragma once
// Internal helpers of the pose readers: lines with their numbers, fields, numbers with the error
// "FILE:LINE: FIELD: what is wrong; expected ..." (every malformed-file error names all three).
#include <string>
#include <string_view>
#include <vector>

namespace terrainfo::poses {

struct Line {
  int number = 0;         // 1-based
  std::string_view text;  // without the line break (\n or \r\n), otherwise untouched
};

// All lines of a text, numbered from 1; a final line without a break is kept.
std::vector<Line> SplitLines(std::string_view text);

std::string_view Trim(std::string_view s);
// Fields separated by `delimiter`, each trimmed.
std::vector<std::string_view> SplitDelimited(std::string_view s, char delimiter);
// One CSV record (RFC 4180): fields separated by `delimiter`, a field in double quotes may hold
// the delimiter and "" for a quote; unquoted fields are trimmed, quoted ones kept as written
// inside the quotes. Fails naming the line for a quote left open or text after a closing quote
// (a record cannot span lines).
std::vector<std::string> SplitCsvRecord(std::string_view s, char delimiter,
                                        const std::string& source, int line);
// The text without a UTF-8 byte-order mark at its start.
std::string_view StripBom(std::string_view text);
// Fields separated by runs of spaces or tabs.
std::vector<std::string_view> SplitWhitespace(std::string_view s);
std::string Lower(std::string_view s);

// Throws InputError "SOURCE:LINE: FIELD: WHAT" (line 0 omits the line, empty field omits it).
[[noreturn]] void Fail(const std::string& source, int line, const std::string& field,
                       const std::string& what);

// A finite number, or Fail naming the field ("'abc' is not a number").
double Number(std::string_view text, const std::string& source, int line, const std::string& field);
// A whole number in [lo, hi], or Fail.
long long Integer(std::string_view text, const std::string& source, int line,
                  const std::string& field, long long lo, long long hi);

}  // namespace terrainfo::poses
