// The CSV outputs as other CSV readers take them: an undefined value is the empty field (CsvNumber,
// src/core/text.h), so that GDAL's CSV driver (and so QGIS) types the measure columns Real, with
// null fields where the value is undefined; the project's readers take the empty field, and the
// "nan" of files written by earlier versions, as undefined.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/channel_folder.h"
#include "src/app/channel_job.h"
#include "src/app/converge_outputs.h"
#include "src/app/outputs.h"
#include "src/app/render_scene.h"
#include "src/app/report_steps.h"
#include "src/core/error.h"
#include "src/core/text.h"
#include "tests/app/app_test_util.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

TEST(CsvNumber, EmptyForUndefinedValuesElseFormatDouble) {
  EXPECT_EQ(CsvNumber(kNaN), "");
  EXPECT_EQ(CsvNumber(kInf), "");
  EXPECT_EQ(CsvNumber(-kInf), "");
  for (double x : {0.0, -0.0, 0.1, -2.5e-300, 1.0 / 3.0, 6.02214076e23}) {
    EXPECT_EQ(CsvNumber(x), FormatDouble(x)) << x;
  }
  std::string s = "a,";
  AppendCsvNumber(s, kNaN);
  s += ',';
  AppendCsvNumber(s, 0.25);
  EXPECT_EQ(s, "a,,0.25");
}

TEST(CsvNumber, ParseTakesTheEmptyFieldAndAnEarlierNanAsUndefined) {
  ASSERT_TRUE(ParseCsvNumber(""));
  EXPECT_TRUE(std::isnan(*ParseCsvNumber("")));
  ASSERT_TRUE(ParseCsvNumber("nan"));
  EXPECT_TRUE(std::isnan(*ParseCsvNumber("nan")));
  EXPECT_EQ(ParseCsvNumber("0.1"), 0.1);
  EXPECT_EQ(ParseCsvNumber(FormatDouble(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_FALSE(ParseCsvNumber(" "));
  EXPECT_FALSE(ParseCsvNumber("x"));
  EXPECT_FALSE(ParseCsvNumber("1.5x"));
}

// A CSV file opened by GDAL's CSV driver with its types detected, as QGIS opens it.
GDALDatasetUniquePtr OpenWithOgr(const fs::path& path) {
  GDALAllRegister();
  EXPECT_NE(GetGDALDriverManager()->GetDriverByName("CSV"), nullptr) << "GDAL without CSV driver";
  const char* drivers[] = {"CSV", nullptr};
  const char* options[] = {"AUTODETECT_TYPE=YES", nullptr};
  GDALDatasetUniquePtr ds(GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, options, nullptr)));
  EXPECT_TRUE(ds) << "OGR cannot open " << path;
  return ds;
}

// The type OGR detected for each of `columns` of the layer.
std::vector<OGRFieldType> Types(OGRLayer& layer, const std::vector<std::string>& columns) {
  std::vector<OGRFieldType> types;
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  for (const std::string& c : columns) {
    const int i = defn->GetFieldIndex(c.c_str());
    EXPECT_GE(i, 0) << "no column " << c;
    types.push_back(i >= 0 ? defn->GetFieldDefn(i)->GetType() : OFTMaxType);
  }
  return types;
}

// One channel run whose outputs hold undefined values: eastern views from the nadir up to 35°,
// counting pixels at 64 px, leave triangles unseen, and the views from below see only back faces.
class CsvOutputsRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir;
    app::ChannelJobOptions o;
    o.input.dem = test::SmallDem(*tmp_);
    o.views = "cap:42:-90:35:0:120";
    o.area = "pixels";
    o.resolution_px = 64;
    o.threads = 2;
    o.quiet = true;
    o.out = tmp_->File("out");
    result_ = new app::ChannelJobResult(app::RunChannel(o, app::JobProgress(true)));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete tmp_;
  }
  static fs::path Out() { return tmp_->path() / "out"; }
  static test::TempDir* tmp_;
  static app::ChannelJobResult* result_;
};
test::TempDir* CsvOutputsRun::tmp_ = nullptr;
app::ChannelJobResult* CsvOutputsRun::result_ = nullptr;

TEST_F(CsvOutputsRun, OgrTypesPolygonalMeasuresRealWithNullsForUnseenTriangles) {
  ASSERT_TRUE(result_->wrote);
  ASSERT_GT(result_->seen_triangles, 0u);
  ASSERT_LT(result_->seen_triangles, result_->triangles) << "the run must leave triangles unseen";
  const app::PolygonalTable t =
      app::ReadPolygonalCsv((Out() / "polygonal.csv").string(), result_->triangles);
  GDALDatasetUniquePtr ds = OpenWithOgr(Out() / "polygonal.csv");
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_NE(layer, nullptr);
  const std::vector<std::string> measures = {"p", "i1", "i2", "i3", "i1_tsallis", "i2_tsallis"};
  EXPECT_EQ(Types(*layer, {"triangle", "seen"}),
            (std::vector<OGRFieldType>{OFTInteger, OFTInteger}));
  EXPECT_EQ(Types(*layer, measures), std::vector<OGRFieldType>(measures.size(), OFTReal));
  const std::vector<const std::vector<double>*> want = {&t.p,  &t.i1,         &t.i2,
                                                        &t.i3, &t.i1_tsallis, &t.i2_tsallis};
  size_t rows = 0, unseen = 0;
  for (auto& f : *layer) {
    const size_t z = static_cast<size_t>(f->GetFieldAsInteger64("triangle"));
    ASSERT_EQ(z, rows++);
    const bool seen = f->GetFieldAsInteger("seen") == 1;
    EXPECT_EQ(seen, t.seen[z] != 0) << "triangle " << z;
    unseen += !seen;
    for (size_t k = 0; k < measures.size(); ++k) {
      const int i = f->GetFieldIndex(measures[k].c_str());
      if (!seen) {
        EXPECT_FALSE(f->IsFieldSetAndNotNull(i)) << measures[k] << " of unseen triangle " << z;
        EXPECT_TRUE(std::isnan((*want[k])[z])) << measures[k] << " of unseen triangle " << z;
      } else {
        ASSERT_TRUE(f->IsFieldSetAndNotNull(i)) << measures[k] << " of triangle " << z;
        EXPECT_EQ(f->GetFieldAsDouble(i), (*want[k])[z]) << measures[k] << " of triangle " << z;
      }
    }
  }
  EXPECT_EQ(rows, result_->triangles);
  EXPECT_EQ(unseen, result_->triangles - result_->seen_triangles);
}

TEST_F(CsvOutputsRun, OgrTypesViewpointMeasuresRealWithNullsForViewsThatSeeNothing) {
  const fs::path csv = Out() / "viewpoints.csv";
  GDALDatasetUniquePtr ds = OpenWithOgr(csv);
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_NE(layer, nullptr);
  const std::vector<std::string> numbers = {"x",  "y",  "z",   "p",   "vmi",
                                            "i2", "i3", "vq1", "vq2", "vq3"};
  EXPECT_EQ(Types(*layer, {"view"}), std::vector<OGRFieldType>{OFTInteger});
  EXPECT_EQ(Types(*layer, {"name"}), std::vector<OGRFieldType>{OFTString});
  EXPECT_EQ(Types(*layer, numbers), std::vector<OGRFieldType>(numbers.size(), OFTReal));
  size_t rows = 0, blind = 0;
  for (auto& f : *layer) {
    ++rows;
    for (size_t k = 0; k < 3; ++k) {  // every camera has a centre
      EXPECT_TRUE(f->IsFieldSetAndNotNull(f->GetFieldIndex(numbers[k].c_str()))) << numbers[k];
    }
    const bool saw = f->IsFieldSetAndNotNull(f->GetFieldIndex("p"));
    blind += !saw;
    for (size_t k = 3; k < numbers.size(); ++k) {
      EXPECT_EQ(f->IsFieldSetAndNotNull(f->GetFieldIndex(numbers[k].c_str())), saw)
          << numbers[k] << " of view " << f->GetFieldAsInteger("view");
    }
  }
  EXPECT_EQ(rows, result_->views);
  EXPECT_GT(blind, 0u) << "the views from below must see nothing";
  EXPECT_EQ(blind, result_->summary.at("views_dropped").get<size_t>());
}

TEST_F(CsvOutputsRun, ProjectReadersTakeTheEmptyFieldsAsUndefined) {
  const app::PolygonalTable t =
      app::ReadPolygonalCsv((Out() / "polygonal.csv").string(), result_->triangles);
  const std::vector<double> i2 =
      app::ReadMeasureColumn(Out() / "polygonal.csv", "i2", result_->triangles);
  ASSERT_EQ(i2.size(), t.i2.size());
  size_t undefined = 0;
  for (size_t z = 0; z < i2.size(); ++z) {
    EXPECT_EQ(std::isnan(i2[z]), !t.seen[z]) << "triangle " << z;
    if (t.seen[z]) {
      EXPECT_EQ(i2[z], t.i2[z]) << "triangle " << z;
    }
    undefined += std::isnan(i2[z]);
  }
  EXPECT_GT(undefined, 0u);
  // viewpoints.csv: the report's reader (null measures) and render's view-sphere markers (NaN).
  std::vector<float> centres;
  const nlohmann::json vp =
      app::report_job::ReadViewpoints(Out() / "viewpoints.csv", Vec3d{0, 0, 0}, centres);
  std::vector<double> values;
  app::ViewSphereMarkers(Out() / "viewpoints.csv", "vq3", Frame{}, 1.0, values);
  ASSERT_EQ(vp["names"].size(), result_->views);
  ASSERT_EQ(values.size(), result_->views);
  size_t blind = 0;
  for (size_t v = 0; v < values.size(); ++v) {
    EXPECT_EQ(vp["measures"]["vq3"][v].is_null(), std::isnan(values[v])) << "view " << v;
    EXPECT_EQ(vp["measures"]["p"][v].is_null(), std::isnan(values[v])) << "view " << v;
    blind += std::isnan(values[v]);
  }
  EXPECT_GT(blind, 0u);
}

// Files written by earlier versions say "nan" where the value is undefined: still read.
TEST(CsvReaders, TakeTheNanOfEarlierVersionsAndRefuseOtherText) {
  test::TempDir tmp;
  const std::string header = "triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis\n";
  WriteText(tmp.path() / "polygonal.csv", header + "0,1,0.5,1,2,3,4,5\n1,0,,,,,,\n" +
                                              "2,0,nan,nan,nan,nan,nan,nan\n3,1,0.5,1,2,3,4,5\n");
  const app::PolygonalTable t = app::ReadPolygonalCsv(tmp.File("polygonal.csv"), 4);
  EXPECT_EQ(t.i2[0], 2.0);
  EXPECT_EQ(t.i2_tsallis[3], 5.0);
  for (size_t z : {1, 2}) {
    for (const auto* c : {&t.p, &t.i1, &t.i2, &t.i3, &t.i1_tsallis, &t.i2_tsallis}) {
      EXPECT_TRUE(std::isnan((*c)[z])) << "triangle " << z;
    }
  }
  const std::vector<double> i2 = app::ReadMeasureColumn(tmp.path() / "polygonal.csv", "i2", 4);
  EXPECT_EQ(i2[0], 2.0);
  EXPECT_TRUE(std::isnan(i2[1]) && std::isnan(i2[2]));
  const std::vector<double> last =
      app::ReadMeasureColumn(tmp.path() / "polygonal.csv", "i2_tsallis", 4);
  EXPECT_TRUE(std::isnan(last[1]) && std::isnan(last[2]));  // the line's last field, empty

  WriteText(tmp.path() / "bad.csv", header + "0,1,0.5,1,2,3,4,5\n1,0,,,x,,,\n");
  try {
    app::ReadPolygonalCsv(tmp.File("bad.csv"), 2);
    ADD_FAILURE() << "no error for a field 'x'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: field i2 'x'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(app::ReadMeasureColumn(tmp.path() / "bad.csv", "i2", 2), InputError);

  const std::string vp_header = "view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3\n";
  WriteText(tmp.path() / "viewpoints.csv", vp_header +
                                               "0,a,1,2,3,0.5,1,2,3,4,5,6\n1,b,1,2,3,,,,,,,\n" +
                                               "2,c,1,2,3,nan,nan,nan,nan,nan,nan,nan\n");
  std::vector<float> centres;
  const nlohmann::json vp =
      app::report_job::ReadViewpoints(tmp.path() / "viewpoints.csv", Vec3d{0, 0, 0}, centres);
  EXPECT_EQ(vp["measures"]["vq3"], (nlohmann::json{6.0, nullptr, nullptr}));
  EXPECT_EQ(vp["measures"]["p"], (nlohmann::json{0.5, nullptr, nullptr}));
  std::vector<double> values;
  app::ViewSphereMarkers(tmp.path() / "viewpoints.csv", "vq3", Frame{}, 1.0, values);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0], 6.0);
  EXPECT_TRUE(std::isnan(values[1]) && std::isnan(values[2]));
  WriteText(tmp.path() / "bad_vp.csv", vp_header + "0,a,1,2,3,0.5,1,2,3,4,5,x\n");
  EXPECT_THROW(app::ViewSphereMarkers(tmp.path() / "bad_vp.csv", "vq3", Frame{}, 1.0, values),
               InputError);
}

TEST(CsvWriters, ConvergeCsvLeavesUndefinedAgreementEmptyAndOgrTypesItReal) {
  app::ConvergeRow a, b;
  a.area = b.area = "pixels";
  a.resolution = 64;
  b.resolution = 128;
  a.ms_per_view = b.ms_per_view = 1.5;
  a.pixels_per_visible_triangle = b.pixels_per_visible_triangle = 3.25;
  a.mutual_information_bits = 0.75;
  b.mutual_information_bits = kNaN;
  a.seen_triangles = b.seen_triangles = 10;
  a.spearman = {0.5, 0.25, 0.125};
  a.mad = {0.1, 0.2, 0.3};
  b.spearman = {kNaN, kNaN, kNaN};  // too few triangles to rank
  b.mad = {kNaN, kNaN, kNaN};
  const std::string text = app::ConvergeCsv({a, b});
  EXPECT_EQ(text.substr(text.find('\n') + 1),
            "pixels,64,1.5,3.25,0.75,10,0.5,0.25,0.125,0.10000000000000001,0.20000000000000001,"
            "0.29999999999999999\npixels,128,1.5,3.25,,10,,,,,,\n");
  test::TempDir tmp;
  WriteText(tmp.path() / "converge.csv", text);
  GDALDatasetUniquePtr ds = OpenWithOgr(tmp.path() / "converge.csv");
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_NE(layer, nullptr);
  const std::vector<std::string> reals = {"mutual_information_bits",
                                          "spearman_i1",
                                          "spearman_i2",
                                          "spearman_i3",
                                          "mad_i1",
                                          "mad_i2",
                                          "mad_i3"};
  EXPECT_EQ(Types(*layer, reals), std::vector<OGRFieldType>(reals.size(), OFTReal));
  layer->ResetReading();
  OGRFeatureUniquePtr second;
  for (int k = 0; k < 2; ++k) second.reset(layer->GetNextFeature());
  ASSERT_TRUE(second);
  for (const std::string& c : reals) {
    EXPECT_FALSE(second->IsFieldSetAndNotNull(second->GetFieldIndex(c.c_str()))) << c;
  }
}

}  // namespace
}  // namespace terrainfo
