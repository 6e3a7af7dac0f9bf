// The report job (app/report.h): the run folders read back, the mesh decimated for the viewer,
// its fields, colours and obscurances embedded in data.js beside the page and its libraries.
#include "src/app/report.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include "src/app/input.h"
#include "src/app/report_steps.h"
#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/report/decimate.h"
#include "terrain/mesh_import.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace report_job;

void ReportOptions::Check() const {
  if (channel.empty())
    throw FieldError("channel", "", "required (a folder written by terrainfo channel)");
  if (out.empty()) throw FieldError("out", "", "required");
  if (max_triangles < 100 || max_triangles > 100'000'000)
    throw FieldError("max_triangles", std::to_string(max_triangles), "expected 100 to 100000000");
}

ReportResult RunReport(const ReportOptions& a, const JobProgress& progress) {
  const Stopwatch clock;
  a.Check();
  NamedInputs inputs = {{OptionName("channel"), a.channel},
                        {OptionName("enhance"), a.enhance},
                        {OptionName("bestviews"), a.bestviews},
                        {OptionName("texture"), a.texture}};
  for (const auto& i : RecordedInputs(OptionName("channel"), a.channel)) inputs.push_back(i);
  GuardOutput(a.out, inputs);
  const json channel = ReadSummary(a.channel, "channel", "channel");
  const json enhance = a.enhance.empty() ? json() : ReadSummary(a.enhance, "enhance", "enhance");
  const json bestviews =
      a.bestviews.empty() ? json() : ReadSummary(a.bestviews, "bestviews", "bestviews");
  DecimateOptions dopt;
  dopt.max_triangles = a.max_triangles;
  dopt.Check();

  const std::string ply = (fs::path(a.channel) / "polygonal.ply").string();
  if (!fs::exists(ply))
    throw FieldError("channel", a.channel,
                     "no polygonal.ply (expected a terrainfo channel output folder)");
  MeshImportOptions quiet_import;
  quiet_import.print_warnings = false;  // the channel run printed them
  const Mesh mesh = ImportMesh(ply, quiet_import).mesh;
  const PolygonalTable table =
      ReadPolygonalCsv((fs::path(a.channel) / "polygonal.csv").string(), mesh.NumTriangles());
  std::vector<float> centres;
  const json viewpoints =
      ReadViewpoints(fs::path(a.channel) / "viewpoints.csv", mesh.frame.origin, centres);
  const json best = bestviews.is_null() ? json() : ReadBestViews(a.bestviews, bestviews);
  if (!best.is_null() && !best["compare"].get<bool>())
    CheckSameChannel(a.bestviews, bestviews, best, channel, viewpoints);
  const report::WebAssets web = report::FindWebAssets();

  const std::optional<DemResult> dem = ReadChannelDem(channel, mesh.NumTriangles(), progress);
  const std::optional<BaseColours> colours =
      ReadBaseColours(a, channel, enhance, dem, mesh, progress);
  // Fields carried through decimation: I1-I3, then r, g, b.
  std::vector<std::vector<double>> fields = {table.i1, table.i2, table.i3};
  const size_t colour_field = fields.size();
  if (colours) fields.insert(fields.end(), colours->rgb.begin(), colours->rgb.end());
  const DecimateResult d = DecimateForViewer(mesh, fields, dopt);
  // Obscurances of the geometry the viewer draws (the model itself within the budget), so that
  // their cost is bounded by max_triangles.
  const std::optional<Obscurances> obscurance =
      ComputeReportObscurance(a, enhance, d.mesh, progress);
  // Within the budget a textured model keeps its UVs and shows its real textures; decimated, it
  // shows each triangle's mean colour per vertex (docs/report.md, "Original texture").
  std::optional<TexturedViewerMesh> split;
  if (colours && colours->textured && !d.decimated) {
    std::vector<bool> coloured(mesh.NumTriangles());
    for (size_t z = 0; z < coloured.size(); ++z) coloured[z] = std::isfinite(colours->rgb[0][z]);
    split = SplitForTextures(mesh, colours->sources, coloured);
  }
  // Per viewer vertex: the d.mesh vertex it shows.
  auto per_vertex = [&split](auto values, size_t width) {
    if (!split) return values;
    decltype(values) out;
    out.reserve(split->source_vertex.size() * width);
    for (uint32_t v : split->source_vertex) {
      for (size_t c = 0; c < width; ++c) out.push_back(values[v * width + c]);
    }
    return out;
  };
  std::vector<float> positions;
  positions.reserve(d.mesh.NumVertices() * 3);
  for (const Vec3f& v : d.mesh.vertices) positions.insert(positions.end(), {v.x, v.y, v.z});
  positions = per_vertex(positions, 3);
  std::vector<uint32_t> indices;
  indices.reserve(d.mesh.NumTriangles() * 3);
  for (const auto& t : split ? split->triangles : d.mesh.triangles)
    indices.insert(indices.end(), t.begin(), t.end());

  OutputDir out(a.out);
  json meta;
  meta["terrainfo_version"] = TERRAINFO_VERSION;
  meta["channel"] = channel;
  meta["channel_folder"] = RecordedPath(a.channel).string();
  meta["channel_files"] = FileLinks(a.channel, channel);
  meta["enhance"] = enhance;
  if (!enhance.is_null()) meta["enhance_files"] = FileLinks(a.enhance, enhance);
  meta["bestviews"] = best;
  if (!bestviews.is_null()) {
    meta["bestviews_files"] = FileLinks(a.bestviews, bestviews);
    meta["bestviews"]["renders"] = CopyRenders(out, a.bestviews, bestviews);
  }
  meta["viewpoints"] = viewpoints;
  meta["cameras"] =
      ReadCameras(fs::path(a.channel) / "cameras.json", mesh.frame.origin, viewpoints);
  meta["mesh"] = {{"triangles", mesh.NumTriangles()},
                  {"vertices", mesh.NumVertices()},
                  {"viewer_triangles", d.mesh.NumTriangles()},
                  {"viewer_vertices", d.mesh.NumVertices()},
                  {"decimated", d.decimated},
                  {"decimation", d.decimated ? "vertex clustering" : "none"},
                  {"cell_size_m", d.cell_size_m},
                  {"max_triangles", a.max_triangles}};
  meta["histograms"] = {{"i1", Histogram(table.i1, 40)},
                        {"i2", Histogram(table.i2, 40)},
                        {"i3", Histogram(table.i3, 40)},
                        {"p", Histogram(table.p, 40)}};
  meta["dem_images"] = dem ? WriteDemImages(out, *dem, table) : json();
  meta["base_colours"] = colours ? colours->source : json();
  meta["obscurance"] = obscurance ? obscurance->info : json();
  meta["libraries"] = web.libraries_found;
  std::vector<report::Buffer> buffers = {
      report::Float32Buffer("positions", positions),
      report::Uint32Buffer("indices", indices),
      report::Float32Buffer("s_i1", per_vertex(VertexScale(d.mesh, d.face_fields[0]), 1)),
      report::Float32Buffer("s_i2", per_vertex(VertexScale(d.mesh, d.face_fields[1]), 1)),
      report::Float32Buffer("s_i3", per_vertex(VertexScale(d.mesh, d.face_fields[2]), 1)),
      report::Float32Buffer("viewpoints", centres)};
  if (obscurance) {
    std::vector<double> inv(
        obscurance->w.size());  // 1 − W, scaled like the measures: bright = open
    for (size_t z = 0; z < inv.size(); ++z) inv[z] = 1.0 - obscurance->w[z];
    buffers.push_back(
        report::Float32Buffer("s_obscurance", per_vertex(VertexScale(d.mesh, inv), 1)));
  }
  if (colours && split) {
    // Colours averaged over each viewer vertex's own triangles, so that a vertex split between a
    // textured and a plain material takes the plain one's colour only.
    Mesh vm;
    for (uint32_t v : split->source_vertex) vm.vertices.push_back(d.mesh.vertices[v]);
    vm.triangles = split->triangles;
    std::array<std::vector<double>, 3> rgb;
    for (size_t c = 0; c < 3; ++c) {
      for (uint32_t z : split->source_triangle)
        rgb[c].push_back(d.face_fields[colour_field + c][z]);
    }
    buffers.push_back(report::Uint8Buffer("base_rgba", VertexRgba(vm, rgb[0], rgb[1], rgb[2])));
  } else if (colours) {
    buffers.push_back(report::Uint8Buffer(
        "base_rgba", VertexRgba(d.mesh, d.face_fields[colour_field],
                                d.face_fields[colour_field + 1], d.face_fields[colour_field + 2])));
  }
  if (split) {
    std::vector<float> uv;
    uv.reserve(split->uvs.size() * 2);
    for (const auto& t : split->uvs) uv.insert(uv.end(), {t[0], t[1]});
    buffers.push_back(report::Float32Buffer("uv", uv));
    buffers.push_back(report::Uint8Buffer("textured", split->textured));
    json groups = json::array();
    for (const auto& g : split->groups) groups.push_back({g.first_triangle, g.count, g.texture});
    meta["textured_mesh"] = {{"groups", groups},
                             {"textures", WriteViewerTextures(out, split->images, buffers)}};
  }
  const std::string meta_text = meta.dump(-1, ' ', false, json::error_handler_t::replace);
  WriteTextFile(out.File("data.js").string(), report::DataScript(meta_text, buffers));
  for (const char* f : {"index.html", "viewer.js", "report.css"}) CopyInto(out, web.dir / f, f);
  if (web.libraries_found) {
    for (const auto& [src, name] : web.library_files) CopyInto(out, src, name);
  } else {
    Warn("report: " + web.libraries_hint);  // not hidden by quiet: the report lacks its viewer
  }
  json rj = {{"command", "report"},
             {"terrainfo_version", TERRAINFO_VERSION},
             {"channel", RecordedPath(a.channel).string()},
             {"mesh", meta["mesh"]},
             {"libraries", web.libraries_found},
             {"seconds", clock.Seconds()}};
  if (!a.enhance.empty()) rj["enhance"] = RecordedPath(a.enhance).string();
  if (!a.bestviews.empty()) rj["bestviews"] = RecordedPath(a.bestviews).string();
  WriteTextFile(out.File("report.json").string(), rj.dump(2) + "\n");
  out.Commit();

  ReportResult r;
  r.out = a.out;
  r.index = RecordedPath(fs::path(a.out) / "index.html").string();
  r.triangles = mesh.NumTriangles();
  r.viewer_triangles = d.mesh.NumTriangles();
  r.decimated = d.decimated;
  r.libraries = web.libraries_found;
  r.report = std::move(rj);
  r.seconds = clock.Seconds();
  return r;
}

}  // namespace terrainfo::app
