// The tiles job (app/tiles.h): the enhanced model read back from an enhance folder (or enhance
// run first, or the model alone), tiled into an OGC 3D Tiles tileset, checked, and the viewer
// page copied beside it.
#include "src/app/tiles.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>

#include "src/app/channel_folder.h"
#include "src/app/enhance_steps.h"
#include "src/app/input.h"
#include "src/app/outputs.h"
#include "src/core/error.h"
#include "src/core/install_paths.h"
#include "src/tiles/tileset_check.h"
#include "terrain/orthophoto.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// The viewer's files: $TERRAINFO_TILES_WEB, else share/terrainfo/tiles-web beside the binary.
fs::path TilesWebDir() {
  if (const char* env = std::getenv("TERRAINFO_TILES_WEB")) return env;
  return ShareDir() / "tiles-web";
}

// (source, name in the output folder) of every viewer file: index.html, viewer.js, vendor/* as
// lib/*, sorted.
std::vector<std::pair<fs::path, std::string>> ViewerFiles() {
  const fs::path web = TilesWebDir();
  if (!fs::exists(web / "index.html") || !fs::is_directory(web / "vendor")) {
    throw IoError(web.string() +
                  ": the tileset viewer's files are missing (index.html, vendor/); reinstall "
                  "terrainfo or set TERRAINFO_TILES_WEB");
  }
  std::vector<std::pair<fs::path, std::string>> files = {{web / "index.html", "index.html"},
                                                         {web / "viewer.js", "viewer.js"}};
  std::vector<std::pair<fs::path, std::string>> lib;
  for (const auto& e : fs::recursive_directory_iterator(web / "vendor")) {
    if (!e.is_regular_file()) continue;
    lib.push_back({e.path(), "lib/" + fs::relative(e.path(), web / "vendor").generic_string()});
  }
  std::sort(lib.begin(), lib.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  files.insert(files.end(), lib.begin(), lib.end());
  return files;
}

json ReadSummary(const fs::path& dir, const std::string& command) {
  const fs::path sj = dir / "summary.json";
  if (!fs::is_directory(dir)) ThrowInput(dir.string(), "enhance folder not found");
  if (!fs::exists(sj))
    ThrowInput(sj.string(), "not found; expected the output folder of terrainfo " + command);
  const json s = json::parse(ReadFileBytes(sj.string()), nullptr, false);
  if (s.is_discarded() || !s.is_object()) ThrowInput(sj.string(), "is not valid JSON");
  if (s.value("command", "") != command)
    ThrowInput(sj.string(), "records the command '" + s.value("command", "") +
                                "'; expected the output folder of terrainfo " + command);
  return s;
}

// What is tiled, kept together (the TileSource points into the input and the drape).
struct Model {
  JobInput input;
  std::optional<DrapedTexture> drape;
  tiles::TileSource source;
  json measure_ranges = json::object();
  std::string channel_folder;  // where the measures came from ("" none)
};

void AddMeasures(Model& m, const fs::path& channel_dir) {
  const Mesh& mesh = m.input.mesh();
  const fs::path csv = channel_dir / "polygonal.csv";
  for (const char* name : {"i1", "i2", "i3"}) {
    const std::vector<double> tri = ReadMeasureColumn(csv, name, mesh.NumTriangles());
    const std::vector<double> vert = VertexValues(mesh, tri);
    tiles::TileSource::Measure me;
    me.name = name;
    std::transform(me.name.begin(), me.name.end(), me.name.begin(), ::toupper);
    me.values.resize(vert.size());
    std::vector<float> finite;
    for (size_t v = 0; v < vert.size(); ++v) {
      me.values[v] = static_cast<float>(vert[v]);
      if (std::isfinite(vert[v])) finite.push_back(static_cast<float>(vert[v]));
    }
    std::sort(finite.begin(), finite.end());
    json range = json::array({0.0, 1.0});
    if (!finite.empty()) {
      const size_t n = finite.size();
      range = {finite[n / 100], finite[std::min(n - 1, n - 1 - n / 100)]};
    }
    m.measure_ranges["_" + me.name] = range;
    m.source.measures.push_back(std::move(me));
  }
  m.channel_folder = channel_dir.string();
}

// The model of an enhance output folder: its recorded input re-read, its enhanced textures, the
// measures of its channel run.
void LoadEnhanced(Model& m, const fs::path& dir, const json& summary) {
  m.input = LoadInput(InputOfChannelFolder(dir, summary));
  const Mesh& mesh = m.input.mesh();
  tiles::TileSource& s = m.source;
  s.mesh = &mesh;
  s.terrain = m.input.dem.has_value();
  if (m.input.dem) {
    if (summary["input"].contains("texture")) {
      DemUvs(m.input.dem->grid, mesh.NumTriangles(), s.uvs, s.triangle_uvs);
      s.triangle_material.assign(mesh.NumTriangles(), 0);
      const fs::path tex = dir / "texture_enhanced.png";
      if (!fs::exists(tex)) ThrowInput(tex.string(), "not found; the enhance folder is incomplete");
      s.materials.push_back({"orthophoto", tex.string(), nullptr, {1, 1, 1}});
    }
  } else {
    std::optional<DrapedTexture> none;
    enhance::Model planned = enhance::PlanModel(m.input, "", none);
    s.uvs = std::move(planned.exported.uvs);
    s.triangle_uvs = std::move(planned.exported.triangle_uvs);
    s.triangle_material = std::move(planned.exported.triangle_material);
    for (const ExportMaterial& em : planned.exported.materials) {
      std::string tex;
      if (!em.texture_file.empty()) {
        tex = (dir / em.texture_file).string();
        if (!fs::exists(tex)) ThrowInput(tex, "not found; the enhance folder is incomplete");
      }
      s.materials.push_back({em.name, tex, nullptr, em.diffuse});
    }
  }
  const json& ch = summary.value("channel", json());
  if (ch.is_object() && ch.contains("folder")) {
    fs::path folder = ch["folder"].get<std::string>();
    if (folder.is_relative()) folder = dir / folder;
    AddMeasures(m, folder);
  }
}

// The model alone: a DEM (with the orthophoto draped) or a mesh with its own textures.
void LoadDirect(Model& m, const EnhanceOptions& o, const JobProgress& progress) {
  m.input = LoadInput(o.channel_job.input);
  const Mesh& mesh = m.input.mesh();
  tiles::TileSource& s = m.source;
  s.mesh = &mesh;
  s.terrain = m.input.dem.has_value();
  if (m.input.dem) {
    if (!o.texture.empty()) {
      OrthoOptions oo;
      oo.max_texture_side = o.texture_size;
      oo.quiet = progress.quiet();
      m.drape = DrapeOrthophoto(o.texture, m.input.dem->grid, oo);
      FillWithoutData(m.drape->image);
      DemUvs(m.input.dem->grid, mesh.NumTriangles(), s.uvs, s.triangle_uvs);
      s.triangle_material.assign(mesh.NumTriangles(), 0);
      s.materials.push_back({"orthophoto", "", &m.drape->image, {1, 1, 1}});
    }
    return;
  }
  const ImportedMesh& im = *m.input.meshed;
  s.uvs = im.uvs;
  s.triangle_uvs = im.triangle_uvs;
  s.triangle_material = im.triangle_material;
  for (const MeshMaterial& mat : im.materials)
    s.materials.push_back(
        {mat.name, mat.texture_found ? mat.texture_path : std::string(), nullptr, mat.diffuse});
}

NamedInputs TilesInputs(const TilesOptions& o) {
  const EnhanceOptions& e = o.enhance;
  NamedInputs inputs = {{OptionName("enhanced"), o.enhanced},
                        {OptionName("dem"), e.channel_job.input.dem},
                        {OptionName("mesh"), e.channel_job.input.mesh},
                        {OptionName("views"), ViewSpecPath(e.channel_job.views)},
                        {OptionName("texture"), e.texture}};
  for (const auto& i : RecordedInputs(OptionName("enhanced"), o.enhanced)) inputs.push_back(i);
  return inputs;
}

}  // namespace

void TilesOptions::Check() const {
  tileset.Check();
  const InputOptions& in = enhance.channel_job.input;
  if (!enhanced.empty() && (!in.dem.empty() || !in.mesh.empty())) {
    throw FieldError(
        "enhanced", enhanced,
        "reads an enhance folder; it excludes " + OptionName("dem") + " and " + OptionName("mesh"));
  }
  if (!enhanced.empty() && !enhance.texture.empty())
    throw FieldError(
        "texture", enhance.texture,
        "the enhance folder of " + OptionName("enhanced") + " brings its own textures");
  if (!enhanced.empty() && !enhance.channel_job.views.empty())
    throw FieldError(
        "views", enhance.channel_job.views,
        "the enhance folder of " + OptionName("enhanced") + " brings its own measures");
  if (enhanced.empty()) {
    if (in.dem.empty() == in.mesh.empty())
      throw FieldError("dem", in.dem, "expected one input: an enhance folder, a DEM or a mesh");
    if (!enhance.texture.empty() && in.dem.empty())
      throw FieldError("texture", enhance.texture,
                       "drapes an orthophoto on a DEM (" + OptionName("dem") +
                           "); a mesh brings its own textures (map_Kd)");
    EnhanceOptions e = enhance;
    e.out = out.empty() ? "-" : out;
    e.Check();
  }
  if (out.empty()) throw FieldError("out", "", "an output folder is required");
}

TilesResult RunTiles(const TilesOptions& o, const JobProgress& progress) {
  const Stopwatch clock;
  GuardOutput(o.out, TilesInputs(o));
  o.Check();
  json esum;
  if (!o.enhanced.empty()) esum = ReadSummary(o.enhanced, "enhance");
  const auto viewer = ViewerFiles();
  OutputDir::CheckDestination(o.out);

  OutputDir out(o.out);
  fs::path edir = o.enhanced;
  bool ran_enhance = false;
  if (o.enhanced.empty() && !o.enhance.channel_job.views.empty()) {
    EnhanceOptions eo = o.enhance;
    eo.out = out.File("enhanced").string();
    eo.channel_job.quiet = progress.quiet();
    const EnhanceResult er = RunEnhance(eo, progress);
    progress.Note("enhanced %s (%s), %zu triangles, %.1f s", er.measure.c_str(), er.mode.c_str(),
                  er.triangles, er.seconds);
    edir = eo.out;
    esum = ReadSummary(edir, "enhance");
    ran_enhance = true;
  }
  auto model = std::make_unique<Model>();
  if (edir.empty()) {
    LoadDirect(*model, o.enhance, progress);
  } else {
    LoadEnhanced(*model, edir, esum);
  }
  const Mesh& mesh = model->input.mesh();

  // The files: tileset.json, tiles/, the viewer, summary.json.
  const fs::path tileset_json = out.File("tileset.json");
  out.File("tiles");
  for (const auto& f : viewer) fs::create_directories(out.File(f.second).parent_path());
  json extras = {{"measure_ranges", model->measure_ranges},
                 {"source", edir.empty() ? "model" : "enhanced"}};
  tiles::TilesetOptions to = o.tileset;
  to.quiet = progress.quiet();
  to.threads = o.enhance.channel_job.threads;
  const Stopwatch tiling;
  const tiles::TilesetStats stats =
      tiles::WriteTileset(model->source, to, tileset_json.parent_path().string(), extras.dump());
  const double tiling_seconds = tiling.Seconds();
  for (const auto& f : viewer) fs::copy_file(f.first, out.File(f.second));

  // The tileset read back and checked: a failure here is this program's bug, not the input's.
  const Stopwatch checking;
  const tiles::TilesetCheck check =
      tiles::CheckTileset(tileset_json.parent_path().string(), to.leaf_triangles);
  if (!check.problems.empty()) {
    throw Error(o.out + ": the tileset written fails its own check: " + check.problems.front());
  }
  if (check.leaf_triangles != mesh.NumTriangles()) {
    throw Error(o.out + ": the leaves hold " + std::to_string(check.leaf_triangles) +
                " triangles, the model " + std::to_string(mesh.NumTriangles()));
  }

  json j = NewSummary("tiles");
  j["input"] = model->input.Json();
  if (!edir.empty())
    j["enhanced"] = ran_enhance ? std::string("enhanced") : RecordedPath(edir).string();
  if (!model->channel_folder.empty())
    j["measures_from"] = RecordedPath(model->channel_folder).string();
  j["measures"] = json::array();
  for (const auto& me : model->source.measures) j["measures"].push_back("_" + me.name);
  j["measure_ranges"] = model->measure_ranges;
  j["triangles"] = mesh.NumTriangles();
  j["tileset"] = {{"tiles", stats.tiles},
                  {"leaves", stats.leaves},
                  {"levels", stats.levels},
                  {"split", stats.split},
                  {"leaf_budget", to.leaf_triangles},
                  {"root_triangles", stats.root_triangles},
                  {"max_tile_triangles", stats.max_tile_triangles},
                  {"written_triangles", stats.written_triangles},
                  {"unlocked_tiles", stats.unlocked_tiles},
                  {"glb_bytes", stats.bytes},
                  {"root_geometric_error", stats.root_geometric_error},
                  {"tileset_geometric_error", stats.tileset_geometric_error},
                  {"georeferenced", stats.georeferenced},
                  {"tile_texture_size", to.texture_size},
                  {"image_format", to.image_format},
                  {"seconds", tiling_seconds}};
  j["check"] = {{"problems", 0}, {"seconds", checking.Seconds()}};
  j["warnings"] = model->input.Warnings();
  j["seconds"] = clock.Seconds();
  // summary.json's outputs: the files, with tiles/ and enhanced/ as one entry each.
  std::vector<std::string> outputs = {"summary.json"};
  for (const std::string& f : out.Files()) {
    if (f == "summary.json") continue;
    outputs.push_back(f == "tiles" || f == "enhanced" ? f + "/" : f);
  }
  j["outputs"] = outputs;
  WriteTextFile(out.File("summary.json").string(),
                j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  const std::set<std::string> listed(outputs.begin(), outputs.end());
  for (const std::string& f : out.StagedFiles()) {
    if (!listed.count(f) && f.rfind("tiles/", 0) != 0 && f.rfind("enhanced/", 0) != 0)
      throw IoError(out.destination().string() + ": " + f + " written but not listed");
  }
  out.Commit();

  TilesResult r;
  r.out = o.out;
  r.stats = stats;
  r.triangles = mesh.NumTriangles();
  r.ran_enhance = ran_enhance;
  r.measures = !model->source.measures.empty();
  for (const auto& mt : model->source.materials)
    r.textured = r.textured || !mt.texture.empty() || mt.image;
  r.seconds = clock.Seconds();
  r.summary = std::move(j);
  return r;
}

}  // namespace terrainfo::app
