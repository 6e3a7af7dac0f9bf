#include "src/app/channel_folder.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/orthophoto.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

json CheckDrapedTexture(const std::string& texture, const JobInput& input) {
  if (!input.dem) {
    throw FieldError("texture", texture,
                     "drapes an orthophoto on a DEM (" + OptionName("dem") +
                         "); a mesh brings its own textures (map_Kd)");
  }
  const DrapedTexture d = DrapeOrthophoto(texture, input.dem->grid);
  return {{"path", fs::absolute(texture).string()},
          {"width", d.ortho_width},
          {"height", d.ortho_height},
          {"bands", d.ortho_bands},
          {"crs_name", d.ortho_crs_name},
          {"reprojected", d.reprojected},
          {"coverage", d.coverage}};
}

InputOptions InputOfChannelFolder(const fs::path& dir, const json& summary) {
  const fs::path where = dir / "summary.json";
  if (!summary.contains("input") || !summary["input"].is_object()) {
    ThrowInput(where.string(), "has no 'input' object; expected the summary of terrainfo channel");
  }
  const json& in = summary["input"];
  InputOptions a;
  if (in.contains("dem") && in["dem"].is_string()) {
    a.dem = in["dem"].get<std::string>();
    a.dem_options = RecordedDemOptions(in);
  } else if (in.contains("mesh") && in["mesh"].is_string()) {
    a.mesh = in["mesh"].get<std::string>();
    a.repair = in.value("orientation", json::object()).value("repair", false);
    for (const json& m : in.value("materials", json::array())) {
      if (!m.value("texture", std::string()).empty() && !m.value("texture_found", true)) {
        a.allow_missing_textures = true;
      }
      if (m.value("texture_outside", false)) a.allow_outside_textures = true;
    }
    for (const json& w : summary.value("warnings", json::array())) {
      if (w.is_string() && w.get<std::string>().find("not found") != std::string::npos) {
        a.allow_missing_textures = true;
      }
    }
  } else {
    ThrowInput(where.string(), "input records neither a DEM nor a mesh");
  }
  const std::string path = a.dem.empty() ? a.mesh : a.dem;
  if (!fs::exists(path)) {
    ThrowInput(where.string(), "its input " + path + " no longer exists; re-run terrainfo channel");
  }
  return a;
}

std::vector<double> ReadMeasureColumn(const fs::path& csv, const std::string& column,
                                      size_t triangles) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) ThrowInput(csv.string(), "not found; expected the polygonal.csv of terrainfo channel");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string h; std::getline(ss, h, ',');) header.push_back(h);
  }
  const auto it = std::find(header.begin(), header.end(), column);
  if (it == header.end()) ThrowInput(csv.string() + ":1", "has no column '" + column + "'");
  const size_t col = static_cast<size_t>(it - header.begin());
  std::vector<double> values;
  values.reserve(triangles);
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    size_t start = 0;
    for (size_t k = 0; k < col && start != std::string::npos; ++k) {
      start = line.find(',', start);
      if (start != std::string::npos) ++start;
    }
    if (start == std::string::npos)
      ThrowInput(csv.string() + ":" + std::to_string(line_no), "too few columns");
    const size_t end = line.find(',', start);
    const std::string_view field(line.data() + start,
                                 (end == std::string::npos ? line.size() : end) - start);
    const auto v = ParseCsvNumber(field);  // empty (or an earlier version's nan): undefined
    if (!v)
      ThrowInput(csv.string() + ":" + std::to_string(line_no),
                 "'" + std::string(field) + "' is not a number");
    values.push_back(*v);
  }
  if (values.size() != triangles) {
    ThrowInput(csv.string(),
               std::to_string(values.size()) + " rows for a model of " + std::to_string(triangles) +
                   " triangles: the folder does not match its input (re-run terrainfo channel)");
  }
  return values;
}

}  // namespace terrainfo::app
