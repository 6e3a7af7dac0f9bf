// QGIS styles, world files and GDAL PAM sidecars (terrain/gis_sidecars.h).
#include "terrain/gis_sidecars.h"

#include <cpl_string.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/gdal_scope.h"

namespace terrainfo {

namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw IoError(path + ": cannot write");
}

std::string Xml(const std::string& text) {
  char* escaped = CPLEscapeString(text.c_str(), -1, CPLES_XML);
  std::string s(escaped);
  CPLFree(escaped);
  return s;
}

// Viridis at 0, 0.25, 0.5, 0.75, 1 (matplotlib's table).
constexpr std::array<const char*, 5> kViridis = {"#440154", "#3b528b", "#21918c", "#5ec962",
                                                 "#fde725"};

// A legend label: 4 significant digits, locale-free.
std::string Label(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
  return std::string(buf, r.ptr);
}

}  // namespace

ValueRange FiniteRange(const std::vector<double>& values, bool as_float) {
  bool any = false;
  ValueRange r;
  for (double v : values) {
    if (as_float) v = static_cast<double>(static_cast<float>(v));
    if (!std::isfinite(v)) continue;
    if (!any) r.min = r.max = v, any = true;
    r.min = std::min(r.min, v);
    r.max = std::max(r.max, v);
  }
  return r;
}

void WriteQgisStyle(const std::string& path, const ValueRange& range, const std::string& label) {
  const std::string lo = FormatDouble(range.min), hi = FormatDouble(range.max);
  std::string items, stops;
  for (size_t k = 0; k < kViridis.size(); ++k) {
    const double f = static_cast<double>(k) / static_cast<double>(kViridis.size() - 1);
    const double value = range.min + f * (range.max - range.min);
    items += "            <item alpha=\"255\" value=\"" + FormatDouble(value) + "\" label=\"" +
             Label(value) + "\" color=\"" + kViridis[k] + "\"/>\n";
    if (k > 0 && k + 1 < kViridis.size()) {
      if (!stops.empty()) stops += ":";
      stops += FormatDouble(f) + ";" + kViridis[k];
    }
  }
  const std::string text =
      "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n"
      "<qgis version=\"3.22.0\" styleCategories=\"Symbology\">\n"
      "  <pipe>\n"
      "    <rasterrenderer type=\"singlebandpseudocolor\" band=\"1\" opacity=\"1\" "
      "alphaBand=\"-1\" nodataColor=\"\" classificationMin=\"" +
      lo + "\" classificationMax=\"" + hi +
      "\">\n"
      "      <rasterTransparency/>\n"
      "      <minMaxOrigin>\n"
      "        <limits>MinMax</limits>\n"
      "        <extent>WholeRaster</extent>\n"
      "        <statAccuracy>Exact</statAccuracy>\n"
      "        <cumulativeCutLower>0.02</cumulativeCutLower>\n"
      "        <cumulativeCutUpper>0.98</cumulativeCutUpper>\n"
      "        <stdDevFactor>2</stdDevFactor>\n"
      "      </minMaxOrigin>\n"
      "      <rastershader>\n"
      "        <colorrampshader colorRampType=\"INTERPOLATED\" classificationMode=\"1\" "
      "clip=\"0\" minimumValue=\"" +
      lo + "\" maximumValue=\"" + hi +
      "\" labelPrecision=\"4\">\n"
      "          <colorramp type=\"gradient\" name=\"[source]\">\n"
      "            <Option type=\"Map\">\n"
      "              <Option type=\"QString\" name=\"color1\" value=\"68,1,84,255\"/>\n"
      "              <Option type=\"QString\" name=\"color2\" value=\"253,231,37,255\"/>\n"
      "              <Option type=\"QString\" name=\"discrete\" value=\"0\"/>\n"
      "              <Option type=\"QString\" name=\"rampType\" value=\"gradient\"/>\n"
      "              <Option type=\"QString\" name=\"stops\" value=\"" +
      stops +
      "\"/>\n"
      "            </Option>\n"
      "          </colorramp>\n" +
      items +
      "        </colorrampshader>\n"
      "      </rastershader>\n"
      "    </rasterrenderer>\n"
      "    <brightnesscontrast brightness=\"0\" contrast=\"0\" gamma=\"1\"/>\n"
      "    <huesaturation saturation=\"0\" grayscaleMode=\"0\" colorizeOn=\"0\"/>\n"
      "    <rasterresampler maxOversampling=\"2\"/>\n"
      "  </pipe>\n"
      "  <noData>\n"
      "    <noDataList bandNo=\"1\" useSrcNoData=\"1\"/>\n"
      "  </noData>\n"
      "  <layerGeometryType>-1</layerGeometryType>\n"
      "  <customproperties>\n"
      "    <Option type=\"Map\">\n"
      "      <Option type=\"QString\" name=\"terrainfo:measure\" value=\"" +
      Xml(label) +
      "\"/>\n"
      "    </Option>\n"
      "  </customproperties>\n"
      "  <blendMode>0</blendMode>\n"
      "</qgis>\n";
  WriteText(path, text);
}

void WriteWorldFile(const std::string& path, const DemGrid& grid) {
  const std::array<double, 6>& gt = grid.geotransform;
  // GDAL's geotransform names the upper-left corner; a world file names the centre of that pixel.
  const double x = gt[0] + 0.5 * gt[1] + 0.5 * gt[2];
  const double y = gt[3] + 0.5 * gt[4] + 0.5 * gt[5];
  std::string text;
  for (double v : {gt[1], gt[4], gt[2], gt[5], x, y}) text += FormatDouble(v) + "\n";
  WriteText(path, text);
}

void WritePamAux(const std::string& path, const DemGrid& grid) {
  std::string text = "<PAMDataset>\n";
  if (!grid.crs_wkt.empty()) {
    gdal::EnsureRegistered();
    OGRSpatialReference srs;
    if (srs.importFromWkt(grid.crs_wkt.c_str()) != OGRERR_NONE) {
      throw IoError(path + ": the grid's CRS is not valid WKT");
    }
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // as the geotransform reads
    std::string mapping;
    for (int axis : srs.GetDataAxisToSRSAxisMapping())
      mapping += (mapping.empty() ? "" : ",") + std::to_string(axis);
    text += "  <SRS dataAxisToSRSAxisMapping=\"" + mapping + "\">" + Xml(grid.crs_wkt) + "</SRS>\n";
  }
  text += "</PAMDataset>\n";
  WriteText(path, text);
}

}  // namespace terrainfo
