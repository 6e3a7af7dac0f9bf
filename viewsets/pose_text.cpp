#include "viewsets/pose_text.h"

#include <cmath>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo::poses {

std::vector<Line> SplitLines(std::string_view text) {
  std::vector<Line> lines;
  int number = 1;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    start = end + 1;
  }
  return lines;
}

std::string_view Trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitDelimited(std::string_view s, char delimiter) {
  std::vector<std::string_view> out;
  for (size_t start = 0;;) {
    const size_t at = s.find(delimiter, start);
    out.push_back(Trim(s.substr(start, at == std::string_view::npos ? at : at - start)));
    if (at == std::string_view::npos) return out;
    start = at + 1;
  }
}

std::vector<std::string> SplitCsvRecord(std::string_view s, char delimiter,
                                        const std::string& source, int line) {
  std::vector<std::string> out;
  size_t i = 0;
  for (;;) {
    while (i < s.size() && s[i] != delimiter && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::string field;
    if (i < s.size() && s[i] == '"') {
      const size_t open = i++;
      for (;;) {
        if (i >= s.size()) {
          Fail(source, line, "field " + std::to_string(out.size() + 1),
               "quote opened at character " + std::to_string(open + 1) +
                   " is not closed; expected a closing \" on the same line");
        }
        if (s[i] == '"') {
          if (i + 1 < s.size() && s[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += s[i++];
      }
      while (i < s.size() && s[i] != delimiter && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r'))
        ++i;
      if (i < s.size() && s[i] != delimiter) {
        Fail(source, line, "field " + std::to_string(out.size() + 1),
             "text after the closing quote; expected the delimiter '" +
                 std::string(delimiter == '\t' ? "tab" : std::string(1, delimiter)) + "'");
      }
    } else {
      const size_t at = s.find(delimiter, i);
      field = std::string(Trim(s.substr(i, at == std::string_view::npos ? at : at - i)));
      i = at == std::string_view::npos ? s.size() : at;
    }
    out.push_back(std::move(field));
    if (i >= s.size()) return out;
    ++i;  // the delimiter
  }
}

std::string_view StripBom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

std::vector<std::string_view> SplitWhitespace(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

void Fail(const std::string& source, int line, const std::string& field, const std::string& what) {
  std::string where = source;
  if (line > 0) where += ":" + std::to_string(line);
  ThrowInput(where, field.empty() ? what : field + ": " + what);
}

namespace {
// Field text for messages: at most 40 characters, so a binary file does not flood the terminal.
std::string Shown(std::string_view text) {
  std::string s(text.substr(0, 40));
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  }
  return "'" + s + (text.size() > 40 ? "...'" : "'");
}
}  // namespace

double Number(std::string_view text, const std::string& source, int line,
              const std::string& field) {
  if (text.empty()) Fail(source, line, field, "missing value; expected a number");
  const auto v = ParseDouble(text);
  if (!v) Fail(source, line, field, Shown(text) + " is not a number");
  if (!std::isfinite(*v)) Fail(source, line, field, Shown(text) + " is not a finite number");
  return *v;
}

long long Integer(std::string_view text, const std::string& source, int line,
                  const std::string& field, long long lo, long long hi) {
  if (text.empty()) Fail(source, line, field, "missing value; expected a whole number");
  const auto v = ParseInt(text);
  if (!v) Fail(source, line, field, Shown(text) + " is not a whole number");
  if (*v < lo || *v > hi) {
    Fail(source, line, field,
         std::to_string(*v) + " is out of range; expected " + std::to_string(lo) + " to " +
             std::to_string(hi));
  }
  return *v;
}

}  // namespace terrainfo::poses
