// The report job's inputs (app/report_steps.h): the channel, enhance and bestviews folders read
// back, and the obscurances of the viewer's mesh.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "src/app/input.h"
#include "src/app/report_steps.h"
#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/dem.h"
#include "texture/obscurance.h"
#include "viewsets/raycast.h"

namespace terrainfo::app::report_job {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// A CSV file as rows of fields (no quoted commas in the files read here: names are plain).
std::vector<std::vector<std::string>> ReadCsv(const fs::path& path, const std::string& header) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != header) {
    throw InputError(path.string() + ":1: expected the header '" + header + "'");
  }
  const size_t columns = std::count(header.begin(), header.end(), ',') + 1;
  std::vector<std::vector<std::string>> rows;
  for (size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;  // every field, the empty ones too (a trailing one included)
    for (size_t b = 0;;) {
      const size_t comma = line.find(',', b);
      f.push_back(line.substr(b, comma == std::string::npos ? std::string::npos : comma - b));
      if (comma == std::string::npos) break;
      b = comma + 1;
    }
    if (f.size() != columns) {
      throw InputError(path.string() + ":" + std::to_string(n) + ": expected " +
                       std::to_string(columns) + " fields");
    }
    rows.push_back(std::move(f));
  }
  return rows;
}

double Number(const std::vector<std::string>& row, size_t k, const fs::path& path) {
  // The empty field (or an earlier version's nan) is an undefined value.
  if (const auto v = ParseCsvNumber(row[k])) return *v;
  throw InputError(path.string() + ": field '" + row[k] + "' is not a number");
}

}  // namespace

json ReadSummary(const std::string& dir, const std::string& field, const std::string& command) {
  const fs::path path = fs::path(dir) / "summary.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw FieldError(field, dir,
                     "no summary.json (expected a folder written by terrainfo " + command + ")");
  }
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  // "bestviews --compare" is a bestviews folder too (compare.csv instead of bestviews.csv).
  const bool ok = j.is_object() && j.contains("command") && j["command"].is_string() &&
                  (j["command"] == command || j["command"] == command + " --compare");
  if (!ok) {
    throw InputError(path.string() + ": field command: expected \"" + command + "\" (" +
                     OptionName(field) + " takes a folder written by terrainfo " + command + ")");
  }
  return j;
}

json Histogram(const std::vector<double>& v, int bins) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  std::vector<uint64_t> counts(bins, 0);
  if (!(lo <= hi)) return {{"lo", nullptr}, {"hi", nullptr}, {"counts", counts}};
  const double w = hi > lo ? (hi - lo) / bins : 1.0;
  for (double x : v) {
    if (std::isfinite(x)) counts[std::min(bins - 1, static_cast<int>((x - lo) / w))]++;
  }
  return {{"lo", lo}, {"hi", hi}, {"counts", counts}};
}

json ReadViewpoints(const fs::path& path, const Vec3d& origin, std::vector<float>& centres) {
  const auto rows = ReadCsv(path, "view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3");
  static const char* kMeasures[] = {"p", "vmi", "i2", "i3", "vq1", "vq2", "vq3"};
  json measures = json::object(), names = json::array();
  for (const char* m : kMeasures) measures[m] = json::array();
  for (const auto& r : rows) {
    names.push_back(r[1]);
    const double o[3] = {origin.x, origin.y, origin.z};
    for (int c = 0; c < 3; ++c)
      centres.push_back(static_cast<float>(Number(r, 2 + c, path) - o[c]));
    for (int m = 0; m < 7; ++m) {
      const double v = Number(r, 5 + m, path);
      measures[kMeasures[m]].push_back(std::isfinite(v) ? json(v) : json(nullptr));
    }
  }
  return {{"names", names}, {"measures", measures}};
}

json ReadBestViews(const std::string& dir, const json& summary) {
  json out = {{"summary", summary}, {"sets", json::array()}};
  const fs::path compare = fs::path(dir) / "compare.csv";
  if (fs::exists(compare) && !fs::exists(fs::path(dir) / "bestviews.csv")) {
    const auto rows = ReadCsv(compare, "set,rank,view,name,gain,cumulative_gain,coverage");
    for (const char* set : {"A", "B"}) {
      json s = {{"label", set}, {"views", json::array()}};
      for (const auto& r : rows) {
        if (r[0] != set) continue;
        s["views"].push_back({{"rank", Number(r, 1, compare)},
                              {"view", Number(r, 2, compare)},
                              {"name", r[3]},
                              {"gain", Number(r, 4, compare)},
                              {"coverage", Number(r, 6, compare)}});
      }
      out["sets"].push_back(s);
    }
    out["compare"] = true;
    return out;
  }
  const fs::path path = fs::path(dir) / "bestviews.csv";
  const auto rows = ReadCsv(path, "rank,view,name,gain,cumulative_gain,coverage");
  json s = {{"label", summary.value("views", std::string("views"))}, {"views", json::array()}};
  for (const auto& r : rows) {
    s["views"].push_back({{"rank", Number(r, 0, path)},
                          {"view", Number(r, 1, path)},
                          {"name", r[2]},
                          {"gain", Number(r, 3, path)},
                          {"coverage", Number(r, 5, path)}});
  }
  out["sets"].push_back(s);
  out["compare"] = false;
  return out;
}

void CheckSameChannel(const std::string& dir, const json& summary, const json& best,
                      const json& channel, const json& viewpoints) {
  if (summary.contains("triangles") && channel.contains("triangles") &&
      summary["triangles"] != channel["triangles"]) {
    throw FieldError("bestviews", dir,
                     "summary.json field triangles: " + summary["triangles"].dump() +
                         ", the channel has " + channel["triangles"].dump() +
                         " (a different channel's best views?)");
  }
  const size_t n = viewpoints["names"].size();
  for (const auto& v : best["sets"][0]["views"]) {
    const double k = v["view"].get<double>();
    if (k < 0 || k >= static_cast<double>(n) ||
        viewpoints["names"][static_cast<size_t>(k)] != v["name"]) {
      throw FieldError("bestviews", dir,
                       "bestviews.csv view " + v["view"].dump() + " (" +
                           v["name"].get<std::string>() + ") is not that view of " +
                           OptionName("channel") + "'s viewpoints.csv (" + std::to_string(n) +
                           " views; best views of another channel?)");
    }
  }
}

json ReadCameras(const fs::path& path, const Vec3d& origin, const json& viewpoints) {
  if (!fs::exists(path)) return nullptr;
  json cams;
  try {
    cams = json::parse(ReadFileBytes(path.string()));
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  const size_t n = viewpoints["names"].size();
  if (!cams.is_array() || cams.size() != n) {
    throw InputError(path.string() + ": expected an array of " + std::to_string(n) +
                     " cameras (one per line of viewpoints.csv)");
  }
  json out = json::array();
  for (size_t k = 0; k < n; ++k) {
    const json& c = cams[k];
    for (const char* f : {"center", "R", "fx", "fy", "cx", "cy", "width", "height"}) {
      if (!c.contains(f))
        throw InputError(path.string() + ": camera " + std::to_string(k) + ": no field " + f);
    }
    const double o[3] = {origin.x, origin.y, origin.z};
    json centre = json::array();
    for (size_t i = 0; i < 3; ++i) centre.push_back(c["center"][i].get<double>() - o[i]);
    out.push_back({{"center", centre},
                   {"R", c["R"]},
                   {"fx", c["fx"]},
                   {"fy", c["fy"]},
                   {"cx", c["cx"]},
                   {"cy", c["cy"]},
                   {"width", c["width"]},
                   {"height", c["height"]}});
  }
  return out;
}

json FileLinks(const std::string& dir, const json& summary) {
  json links = json::array();
  if (!summary.contains("outputs")) return links;
  for (const auto& f : summary["outputs"]) {
    if (!f.is_string()) continue;
    const fs::path p = RecordedPath(fs::path(dir) / f.get<std::string>());
    links.push_back({{"name", f.get<std::string>()}, {"href", "file://" + p.string()}});
  }
  return links;
}

std::optional<DemResult> ReadChannelDem(const json& summary, size_t triangles,
                                        const JobProgress& progress) {
  if (!summary.contains("input") || !summary["input"].contains("dem")) return std::nullopt;
  const std::string path = summary["input"]["dem"].get<std::string>();
  if (!fs::exists(path)) {
    progress.Print("terrainfo report: warning: %s: DEM no longer there; no rasters", path.c_str());
    return std::nullopt;
  }
  DemResult dem = ImportDem(path, RecordedDemOptions(summary["input"]));
  if (dem.mesh.NumTriangles() != triangles) {
    throw InputError(path + ": the DEM gives " + std::to_string(dem.mesh.NumTriangles()) +
                     " triangles, the channel " + std::to_string(triangles) + " (was it changed?)");
  }
  return dem;
}

std::optional<Obscurances> ComputeReportObscurance(const ReportOptions& a, const json& enhance,
                                                   const Mesh& mesh, const JobProgress& progress) {
  ObscuranceOptions oo;
  oo.rays = a.obscurance_rays;
  oo.max_distance_fraction = a.obscurance_distance;
  oo.threads = a.threads;
  const bool from_enhance = enhance.is_object() &&
                            enhance.value("measure", std::string()) == "obscurance" &&
                            enhance.contains("obscurance");
  if (from_enhance) {
    oo.rays = enhance["obscurance"].value("rays_per_triangle", oo.rays);
    oo.max_distance_fraction =
        enhance["obscurance"].value("max_distance_fraction", oo.max_distance_fraction);
  }
  if (oo.rays == 0) return std::nullopt;
  try {
    oo.Check();
  } catch (const FieldError& e) {  // under the report's own fields
    if (e.field() == "rays") throw FieldError("obscurance_rays", e.value(), e.expected());
    if (e.field() == "max_distance_fraction")
      throw FieldError("obscurance_distance", e.value(), e.expected());
    throw;
  }
  const Stopwatch clock;
  const RayCaster caster(mesh);
  ObscuranceResult r =
      ComputeObscurance(mesh, oo, [&caster](const Vec3d& o, const Vec3d& d, double t_max) {
        const auto hit = caster.Cast(o, d, 0.0);
        return hit && hit->t <= t_max ? std::optional<double>(hit->t) : std::nullopt;
      });
  const double seconds = clock.Seconds();
  progress.Print("terrainfo report: obscurances of %zu triangles (%d rays each) in %.1f s",
                 mesh.NumTriangles(), oo.rays, seconds);
  return Obscurances{std::move(r.obscurance),
                     {{"rays_per_triangle", oo.rays},
                      {"max_distance_fraction", oo.max_distance_fraction},
                      {"max_distance_m", r.max_distance_m},
                      {"settings_from", from_enhance ? "enhance" : "report"},
                      {"seconds", seconds}}};
}

}  // namespace terrainfo::app::report_job
