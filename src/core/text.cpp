#include "src/core/text.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "src/core/mesh.h"

namespace terrainfo {

void AppendDouble(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  char buf[40];
  auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, 17);
  out.append(buf, res.ptr);
}

std::string FormatDouble(double value) {
  std::string s;
  AppendDouble(s, value);
  return s;
}

void AppendCsvNumber(std::string& out, double value) {
  if (std::isfinite(value)) AppendDouble(out, value);
}

std::string CsvNumber(double value) {
  std::string s;
  AppendCsvNumber(s, value);
  return s;
}

// from_chars takes no '+'; one leading '+' is allowed here, but not a second sign after it.
static bool StripPlus(std::string_view& text) {
  if (text.empty() || text.front() != '+') return true;
  text.remove_prefix(1);
  return text.empty() || (text.front() != '+' && text.front() != '-');
}

std::optional<double> ParseDouble(std::string_view text) {
  double v = 0;
  if (!StripPlus(text)) return std::nullopt;
  auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || text.empty()) {
    return std::nullopt;
  }
  return v;
}

std::optional<double> ParseCsvNumber(std::string_view text) {
  if (text.empty()) return std::numeric_limits<double>::quiet_NaN();
  return ParseDouble(text);
}

std::optional<long long> ParseInt(std::string_view text) {
  long long v = 0;
  if (!StripPlus(text)) return std::nullopt;
  auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || text.empty()) {
    return std::nullopt;
  }
  return v;
}

std::string Frame::Describe() const {
  std::string s;
  if (local_enu) {
    s = "local east-north-up frame (metres) tangent to WGS84 at lat " + FormatDouble(enu_lat0_deg) +
        " lon " + FormatDouble(enu_lon0_deg) + " h " + FormatDouble(enu_h0_m) + "; input CRS " +
        (crs_name.empty() ? "geographic" : crs_name);
  } else {
    s = "CRS " + (crs_name.empty() ? std::string("unknown") : crs_name);
  }
  s += "; origin " + FormatDouble(origin.x) + " " + FormatDouble(origin.y) + " " +
       FormatDouble(origin.z);
  return s;
}

}  // namespace terrainfo
