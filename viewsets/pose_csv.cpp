// Generic CSV camera poses (docs/viewsets.md, "CSV"): a header row names the columns; positions in
// a projected CRS or geographic lat/lon/h; omega/phi/kappa or yaw/pitch/roll; focal in pixels or
// mm. Spreadsheet exports too: a UTF-8 byte-order mark, RFC 4180 quoting, ';' as the separator.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/core/rotation.h"
#include "src/core/text.h"
#include "viewsets/orientation.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

using poses::Fail;
using poses::Line;

// Accepted spellings of each column (lower case); the first is the name used in messages.
const std::map<std::string, std::vector<std::string>>& Aliases() {
  static const std::map<std::string, std::vector<std::string>> aliases = {
      {"name", {"name", "image", "label", "photo", "filename", "image_name"}},
      {"x", {"x", "easting"}},
      {"y", {"y", "northing"}},
      {"z", {"z", "elevation"}},
      {"lat", {"lat", "latitude"}},
      {"lon", {"lon", "long", "longitude"}},
      {"h", {"h", "alt", "altitude", "ellipsoidal_height", "height_m"}},
      {"omega", {"omega"}},
      {"phi", {"phi"}},
      {"kappa", {"kappa"}},
      {"yaw", {"yaw", "heading"}},
      {"pitch", {"pitch"}},
      {"roll", {"roll"}},
      {"focal_px", {"focal_px", "f_px", "focal_length_px"}},
      {"focal_mm", {"focal_mm", "focal_length_mm"}},
      {"sensor_width_mm", {"sensor_width_mm"}},
      {"sensor_height_mm", {"sensor_height_mm"}},
      {"width", {"width", "image_width", "width_px"}},
      {"height", {"height", "image_height", "height_px"}},
      {"cx", {"cx", "cx_px"}},
      {"cy", {"cy", "cy_px"}},
      {"k1", {"k1"}},
      {"k2", {"k2"}},
      {"k3", {"k3"}},
      {"p1", {"p1"}},
      {"p2", {"p2"}},
  };
  return aliases;
}

struct Header {
  int line = 0;
  char delimiter = ',';
  std::map<std::string, size_t> column;  // canonical name → index
  size_t num_fields = 0;
  bool geographic = false, ypr = false, focal_mm = false;
  bool Has(const std::string& key) const { return column.count(key) != 0; }
};

// The separator of the header line: ',', ';' or tab, whichever occurs most often outside double
// quotes (',' first on a tie); ',' when there is none.
char DetectDelimiter(std::string_view header) {
  int count[3] = {0, 0, 0};
  const char kDelims[3] = {',', ';', '\t'};
  bool quoted = false;
  for (char c : header) {
    if (c == '"') quoted = !quoted;
    for (int d = 0; d < 3 && !quoted; ++d) count[d] += c == kDelims[d] ? 1 : 0;
  }
  int best = 0;
  for (int d = 1; d < 3; ++d) {
    if (count[d] > count[best]) best = d;
  }
  return kDelims[best];
}

void RequireAll(const Header& h, const std::vector<std::string>& keys, const std::string& source,
                const std::string& what) {
  for (const std::string& k : keys) {
    if (!h.Has(k)) Fail(source, h.line, "header", "missing column '" + k + "' (" + what + ")");
  }
}

bool HasAny(const Header& h, const std::vector<std::string>& keys) {
  for (const std::string& k : keys) {
    if (h.Has(k)) return true;
  }
  return false;
}

Header ParseHeader(const Line& line, const std::string& source) {
  Header h;
  h.line = line.number;
  h.delimiter = DetectDelimiter(line.text);
  const auto fields = poses::SplitCsvRecord(line.text, h.delimiter, source, line.number);
  h.num_fields = fields.size();
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string name = poses::Lower(fields[i]);
    for (const auto& [key, spellings] : Aliases()) {
      for (const std::string& s : spellings) {
        if (s != name) continue;
        if (h.Has(key)) Fail(source, h.line, "header", "column '" + key + "' appears twice");
        h.column[key] = i;
      }
    }
  }
  const std::string expect =
      "expected name, x, y, z (or lat, lon, h), omega, phi, kappa (or yaw, "
      "pitch, roll), focal_px (or focal_mm and sensor_width_mm), width, height";
  if (!h.Has("name")) Fail(source, h.line, "header", "missing column 'name'; " + expect);
  h.geographic = HasAny(h, {"lat", "lon", "h"});
  if (h.geographic && HasAny(h, {"x", "y", "z"})) {
    Fail(source, h.line, "header", "both x/y/z and lat/lon/h columns; expected one position");
  }
  RequireAll(h,
             h.geographic ? std::vector<std::string>{"lat", "lon", "h"}
                          : std::vector<std::string>{"x", "y", "z"},
             source, "camera position; " + expect);
  h.ypr = HasAny(h, {"yaw", "pitch", "roll"});
  if (h.ypr && HasAny(h, {"omega", "phi", "kappa"})) {
    Fail(source, h.line, "header",
         "both omega/phi/kappa and yaw/pitch/roll columns; expected one orientation");
  }
  RequireAll(h,
             h.ypr ? std::vector<std::string>{"yaw", "pitch", "roll"}
                   : std::vector<std::string>{"omega", "phi", "kappa"},
             source, "camera orientation; " + expect);
  h.focal_mm = !h.Has("focal_px");
  if (h.focal_mm) RequireAll(h, {"focal_mm", "sensor_width_mm"}, source, "focal length; " + expect);
  RequireAll(h, {"width", "height"}, source, "image size in pixels; " + expect);
  return h;
}

// "# crs: EPSG:32617" (or "crs = ..."): the CRS of x, y, z.
std::optional<std::string> CrsComment(std::string_view text) {
  std::string_view body = poses::Trim(text.substr(1));
  const std::string lower = poses::Lower(body);
  if (lower.rfind("crs", 0) != 0) return std::nullopt;
  body = poses::Trim(body.substr(3));
  if (body.empty() || (body.front() != ':' && body.front() != '=')) return std::nullopt;
  return std::string(poses::Trim(body.substr(1)));
}

// "123,45": a number written with a decimal comma (a spreadsheet in a comma-decimal locale).
bool DecimalComma(std::string_view t) {
  const size_t comma = t.find(',');
  if (comma == std::string_view::npos || t.find(',', comma + 1) != std::string_view::npos) {
    return false;
  }
  std::string dotted(t);
  dotted[comma] = '.';
  return comma > 0 && comma + 1 < t.size() && ParseDouble(dotted).has_value();
}

struct CsvRow {
  const Header& h;
  const std::vector<std::string>& fields;
  const std::string& source;
  int line;
  const std::string& Text(const std::string& key) const {
    const size_t col = h.column.at(key);
    const std::string& t = fields[col];
    if (DecimalComma(t)) {
      std::string dotted = t;
      dotted[dotted.find(',')] = '.';
      Fail(source, line, key + " (column " + std::to_string(col + 1) + ")",
           "'" + t + "' has a decimal comma; expected a decimal point (" + dotted + ")");
    }
    return t;
  }
  double Get(const std::string& key) const { return poses::Number(Text(key), source, line, key); }
  std::optional<double> Optional(const std::string& key) const {
    if (!h.Has(key) || fields[h.column.at(key)].empty()) return std::nullopt;
    return Get(key);
  }
  double Positive(const std::string& key) const {
    const double v = Get(key);
    if (!(v > 0)) Fail(source, line, key, FormatDouble(v) + " must be positive");
    return v;
  }
};

void ReadIntrinsics(const CsvRow& r, Camera& cam) {
  cam.width =
      static_cast<int>(poses::Integer(r.Text("width"), r.source, r.line, "width", 1, 1 << 20));
  cam.height =
      static_cast<int>(poses::Integer(r.Text("height"), r.source, r.line, "height", 1, 1 << 20));
  if (!r.h.focal_mm) {
    cam.fx = cam.fy = r.Positive("focal_px");
  } else {
    const double f_mm = r.Positive("focal_mm"), sw = r.Positive("sensor_width_mm");
    cam.fx = f_mm * cam.width / sw;
    const auto sh = r.Optional("sensor_height_mm");
    if (sh && !(*sh > 0)) Fail(r.source, r.line, "sensor_height_mm", "must be positive");
    cam.fy = sh ? f_mm * cam.height / *sh : cam.fx;  // square pixels unless both sizes are given
  }
  cam.cx = r.Optional("cx").value_or(0.5 * cam.width);
  cam.cy = r.Optional("cy").value_or(0.5 * cam.height);
  cam.distortion = {r.Optional("k1").value_or(0), r.Optional("k2").value_or(0),
                    r.Optional("k3").value_or(0), r.Optional("p1").value_or(0),
                    r.Optional("p2").value_or(0)};
}

Camera ReadRow(const CsvRow& r) {
  Camera cam;
  cam.name = std::string(r.fields[r.h.column.at("name")]);
  if (cam.name.empty()) Fail(r.source, r.line, "name", "empty view name");
  const Mat3 cam_from_enu = r.h.ypr
                                ? CamFromWorldYprNed(r.Get("yaw"), r.Get("pitch"), r.Get("roll"))
                                : CamFromWorldOpk(r.Get("omega"), r.Get("phi"), r.Get("kappa"));
  if (r.h.geographic) {
    const double lat = r.Get("lat"), lon = r.Get("lon"), h = r.Get("h");
    if (std::abs(lat) > 90)
      Fail(r.source, r.line, "lat", "out of range; expected -90 to 90 degrees");
    if (std::abs(lon) > 360) Fail(r.source, r.line, "lon", "out of range; expected degrees");
    cam.center = GeodeticToEcef(lat, lon, h);
    cam.cam_from_world = Multiply(cam_from_enu, EnuFromEcef(lat, lon));
  } else {
    cam.center = {r.Get("x"), r.Get("y"), r.Get("z")};
    cam.cam_from_world = cam_from_enu;
  }
  ReadIntrinsics(r, cam);
  return cam;
}

}  // namespace

PoseSet ParseCsvPoses(std::string_view text, const std::string& source) {
  PoseSet set;
  set.source = source;
  set.format = "csv";
  std::optional<Header> header;
  std::string crs;
  for (const Line& line : poses::SplitLines(poses::StripBom(text))) {
    const std::string_view t = poses::Trim(line.text);
    if (t.empty()) continue;
    if (t.front() == '#') {
      if (auto c = CrsComment(t)) crs = *c;
      continue;
    }
    if (!header) {
      header = ParseHeader(line, source);
      continue;
    }
    const auto fields = poses::SplitCsvRecord(line.text, header->delimiter, source, line.number);
    if (fields.size() != header->num_fields) {
      Fail(source, line.number, "row",
           std::to_string(fields.size()) + " fields; expected " +
               std::to_string(header->num_fields) + " as in the header (line " +
               std::to_string(header->line) + ")");
    }
    set.cameras.push_back(ReadRow(CsvRow{*header, fields, source, line.number}));
  }
  if (!header)
    Fail(source, 0, "", "no header row; expected a CSV with a header such as name,x,y,z,...");
  if (header->geographic) {
    if (!crs.empty()) set.notes.push_back(source + ": '# crs' ignored: lat/lon/h are WGS84");
    set.frame.kind = PoseFrameKind::kGeocentric;
  } else if (!crs.empty()) {
    set.frame = {PoseFrameKind::kProjected, crs};
  }
  if (set.cameras.empty()) Fail(source, 0, "", "no camera rows after the header");
  CheckViewNames(set.cameras, source);
  return set;
}

}  // namespace terrainfo
