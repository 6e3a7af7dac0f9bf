#include "src/app/converge_outputs.h"

#include <filesystem>

#include "src/core/text.h"
#include "texture/svg_plot.h"

namespace terrainfo::app {

using json = nlohmann::json;

namespace {
constexpr const char* kCsvHeader =
    "area,resolution,ms_per_view,pixels_per_visible_triangle,mutual_information_bits,"
    "seen_triangles,spearman_i1,spearman_i2,spearman_i3,mad_i1,mad_i2,mad_i3";
}  // namespace

std::string ConvergeCsv(const std::vector<ConvergeRow>& rows) {
  std::string s = std::string(kCsvHeader) + "\n";
  for (const ConvergeRow& r : rows) {
    s += r.area;
    s += ',';
    s += std::to_string(r.resolution);
    s += ',';
    AppendCsvNumber(s, r.ms_per_view);
    s += ',';
    AppendCsvNumber(s, r.pixels_per_visible_triangle);
    s += ',';
    AppendCsvNumber(s, r.mutual_information_bits);
    s += ',';
    s += std::to_string(r.seen_triangles);
    for (const double v : r.spearman) {
      s += ',';
      AppendCsvNumber(s, v);
    }
    for (const double v : r.mad) {
      s += ',';
      AppendCsvNumber(s, v);
    }
    s += '\n';
  }
  return s;
}

json ConvergeRowJson(const ConvergeRow& r) {
  return {{"area", r.area},
          {"resolution", r.resolution},
          {"ms_per_view", r.ms_per_view},
          {"pixels_per_visible_triangle", r.pixels_per_visible_triangle},
          {"mutual_information_bits", NumberOrNull(r.mutual_information_bits)},
          {"seen_triangles", r.seen_triangles},
          {"views", r.views},
          {"spearman_i1", NumberOrNull(r.spearman[0])},
          {"spearman_i2", NumberOrNull(r.spearman[1])},
          {"spearman_i3", NumberOrNull(r.spearman[2])},
          {"mad_i1", NumberOrNull(r.mad[0])},
          {"mad_i2", NumberOrNull(r.mad[1])},
          {"mad_i3", NumberOrNull(r.mad[2])},
          {"seconds_pass1", r.seconds_pass1},
          {"seconds_pass2", r.seconds_pass2},
          {"second_pass", r.second_pass_from_store ? "sparse store" : "re-render"}};
}

json ConvergeInputJson(const JobInput& input) {
  const Mesh& mesh = input.mesh();
  if (input.dem) {
    return {{"dem", std::filesystem::absolute(input.path).string()},
            {"width", input.dem->grid.width},
            {"height", input.dem->grid.height},
            {"valid_cells", input.dem->valid_cells},
            {"triangles", mesh.NumTriangles()},
            {"geographic", input.dem->geographic},
            {"crs_name", mesh.frame.crs_name},
            {"frame", mesh.frame.Describe()}};
  }
  json j = input.Json();  // as in channel's summary.json, plus the frame line
  j["frame"] = mesh.frame.Describe();
  return j;
}

void WriteConvergePlot(const std::string& path, const std::vector<std::string>& areas,
                       const std::vector<int>& resolutions, const std::vector<ConvergeRow>& rows,
                       int reference_resolution, const std::string& reference_name,
                       const std::string& views_spec) {
  std::vector<Series> series;
  for (const std::string& name : areas) {
    for (size_t k = 0; k < 3; ++k) {
      Series s;
      s.name = name + " I" + std::to_string(k + 1);
      for (const ConvergeRow& r : rows) {
        if (r.area != name) continue;
        s.x.push_back(r.resolution);
        s.y.push_back(r.spearman[k]);
      }
      series.push_back(std::move(s));
    }
  }
  PlotOptions o;
  o.title = "Agreement with " + reference_name + " at " + std::to_string(reference_resolution) +
            " px (" + views_spec + ")";
  o.x_label = "resolution (image side, px; log2 scale)";
  o.y_label = "Spearman rank correlation of scaled I1, I2, I3";
  o.log2_x = true;
  o.y_max = 1.0;  // a correlation never exceeds 1
  o.x_ticks.assign(resolutions.begin(), resolutions.end());
  WriteSvgLinePlot(path, series, o);
}

}  // namespace terrainfo::app
