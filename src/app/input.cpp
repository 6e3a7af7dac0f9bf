#include "src/app/input.h"

#include "src/core/error.h"
#include "src/core/output_dir.h"
#include "viewsets/poses.h"

#include <chrono>
#include <fstream>
#include <filesystem>
#include <set>

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

JobInput LoadInput(const InputOptions& a) {
  JobInput in;
  const auto t0 = std::chrono::steady_clock::now();
  if (!a.mesh.empty()) {
    MeshImportOptions o;
    o.allow_missing_textures = a.allow_missing_textures;
    o.allow_outside_textures = a.allow_outside_textures;
    o.repair = a.repair;
    in.path = a.mesh;
    in.meshed = ImportMesh(a.mesh, o);
  } else {
    in.path = a.dem;
    in.dem_options = a.dem_options;
    in.dem = ImportDem(a.dem, a.dem_options);
  }
  in.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return in;
}

DemOptions RecordedDemOptions(const json& in) {
  DemOptions o;
  if (!in.is_object()) return o;
  if (in.contains("band") && in["band"].is_number_integer()) o.band = in["band"].get<int>();
  if (in.contains("z_scale") && in["z_scale"].is_number()) o.z_scale = in["z_scale"].get<double>();
  if (in.value("nodata_given", false) && in.contains("nodata") && in["nodata"].is_number()) {
    o.nodata = in["nodata"].get<double>();
  }
  return o;
}

std::string JobInput::Describe() const {
  const Mesh& m = mesh();
  std::string s = std::to_string(m.NumTriangles()) + " triangles (";
  if (dem) {
    s += std::to_string(dem->grid.width) + "×" + std::to_string(dem->grid.height) + " cells";
  } else {
    s += meshed->format_detail;
    if (!meshed->materials.empty())
      s += ", " + std::to_string(meshed->materials.size()) + " materials";
    s += ", orientation " + meshed->orientation.Status();
  }
  return s + ", " + m.frame.Describe() + ")";
}

namespace {

json MaterialsJson(const ImportedMesh& m) {
  std::vector<size_t> count(m.materials.size(), 0);
  for (const uint32_t k : m.triangle_material) {
    if (k != ImportedMesh::kNone) ++count[k];
  }
  json list = json::array();
  for (size_t k = 0; k < m.materials.size(); ++k) {
    const MeshMaterial& x = m.materials[k];
    list.push_back({{"name", x.name},
                    {"defined", x.defined},
                    {"diffuse", {x.diffuse[0], x.diffuse[1], x.diffuse[2]}},
                    {"texture", x.texture},
                    {"texture_path", x.texture_path},
                    {"texture_found", x.texture_found},
                    {"texture_outside", x.texture_outside},
                    {"triangles", count[k]}});
  }
  return list;
}

json OrientationJson(const OrientationReport& o) {
  return {{"status", o.Status()},
          {"shared_edges", o.shared_edges},
          {"inconsistent_edges", o.inconsistent_edges},
          {"boundary_edges", o.boundary_edges},
          {"non_manifold_edges", o.non_manifold_edges},
          {"components", o.components},
          {"up_area_fraction", o.up_area_fraction},
          {"repair", o.repair_requested},
          {"repaired", o.repaired},
          {"flipped_triangles", o.flipped_triangles},
          {"inconsistent_edges_before_repair", o.inconsistent_before}};
}

}  // namespace

json JobInput::DemReadJson() const {
  if (!dem) return json::object();
  return {{"band", dem_options.band},
          {"z_scale", dem_options.z_scale},
          {"nodata", dem->has_nodata ? json(dem->nodata) : json(nullptr)},
          {"nodata_given", dem_options.nodata.has_value()}};
}

json JobInput::Json() const {
  const Frame& f = mesh().frame;
  if (dem) {
    json j = {{"dem", fs::absolute(path).string()},
              {"width", dem->grid.width},
              {"height", dem->grid.height},
              {"valid_cells", dem->valid_cells}};
    j.update(DemReadJson());
    j.update({{"geographic", dem->geographic}, {"crs_name", f.crs_name}, {"crs_wkt", f.crs_wkt}});
    return j;
  }
  const ImportedMesh& m = *meshed;
  std::set<std::string> textures;
  for (const MeshMaterial& x : m.materials) {
    if (x.texture_found) textures.insert(x.texture_path);
  }
  return {{"mesh", fs::absolute(path).string()},
          {"format", MeshFormatName(m.format)},
          {"format_detail", m.format_detail},
          {"polygons", m.polygons},
          {"triangles", m.mesh.NumTriangles()},
          {"degenerate_dropped", m.degenerate_dropped},
          {"vertices", m.mesh.NumVertices()},
          {"vertices_read", m.vertices_read},
          {"unused_vertices", m.unused_vertices},
          {"duplicate_vertices", m.duplicate_vertices},
          {"has_uvs", !m.triangle_uvs.empty()},
          {"has_vertex_colors", !m.vertex_colors.empty()},
          {"materials", MaterialsJson(m)},
          {"textures", textures},
          {"orientation", OrientationJson(m.orientation)},
          {"geographic", false},
          {"crs_name", f.crs_name},
          {"crs_wkt", f.crs_wkt}};
}

std::vector<std::string> JobInput::Warnings() const {
  return meshed ? meshed->warnings : std::vector<std::string>{};
}

std::string ViewSpecPath(const std::string& spec) {
  if (!IsPoseSpec(spec)) return "";
  std::error_code ec;
  if (std::filesystem::exists(spec, ec)) return spec;
  const size_t colon = spec.find(':');
  return colon == std::string::npos ? spec : spec.substr(colon + 1);
}

NamedInputs RecordedInputs(const std::string& flag, const std::string& dir) {
  NamedInputs out;
  std::error_code ec;
  const std::filesystem::path s = std::filesystem::path(dir) / "summary.json";
  if (dir.empty() || !std::filesystem::is_regular_file(s, ec)) return out;
  std::ifstream in(s);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("input") || !j["input"].is_object()) return out;
  const nlohmann::json& i = j["input"];
  for (const char* k : {"dem", "mesh"}) {
    if (i.contains(k) && i[k].is_string())
      out.emplace_back(flag + " " + dir + "'s input", i[k].get<std::string>());
  }
  if (i.contains("texture") && i["texture"].is_object() && i["texture"].contains("path") &&
      i["texture"]["path"].is_string()) {
    out.emplace_back(flag + " " + dir + "'s texture", i["texture"]["path"].get<std::string>());
  }
  return out;
}

void GuardOutput(const std::string& out, const NamedInputs& inputs) {
  if (out.empty()) return;  // the command's own check reports the missing --out
  std::vector<std::pair<std::string, std::filesystem::path>> named;
  for (const auto& [what, path] : inputs) {
    if (!path.empty()) named.emplace_back(what, path);
  }
  CheckOutputAgainstInputs(OptionName("out"), out, named);
  OutputDir::CheckDestination(out);
}

}  // namespace terrainfo::app
