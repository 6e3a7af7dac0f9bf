// End-to-end tests of `terrainfo converge` through the real binary ($TERRAINFO_CLI): the CSV read
// back and checked against its contract (docs/cli.md), the reference compared with itself, the
// supersampled run against plain pixel counting, the plot and summary.json, progress, --help, and
// bad input (exit 3, one line, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kHeader =
    "area,resolution,ms_per_view,pixels_per_visible_triangle,mutual_information_bits,"
    "seen_triangles,spearman_i1,spearman_i2,spearman_i3,mad_i1,mad_i2,mad_i3";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A 40×30 DEM (10 m cells, UTM 33N) with hills, a ridge and a valley that hide one another.
constexpr int kWidth = 40, kHeight = 30;
void WriteDem(const std::string& path) {
  std::vector<float> z;
  for (int r = 0; r < kHeight; ++r) {
    for (int c = 0; c < kWidth; ++c) {
      const double h = 500 + 40 * std::sin(0.33 * c) * std::cos(0.27 * r) +
                       60 * std::exp(-((c - 25.0) * (c - 25.0) + (r - 12.0) * (r - 12.0)) / 18.0) -
                       25 * std::exp(-((c - 10.0) * (c - 10.0)) / 8.0);
      z.push_back(static_cast<float>(h));
    }
  }
  test::WriteRaster(path, kWidth, kHeight, z, {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633);
}

struct Row {
  std::vector<std::string> fields;
  std::string area() const { return fields.at(0); }
  int resolution() const { return std::stoi(fields.at(1)); }
  double Number(size_t column) const {  // the empty field: an undefined value, NaN
    const std::string& s = fields.at(column);
    if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << "not a number: " << s;
    return v;
  }
};
// Column indices of kHeader.
enum Column : size_t {
  kArea,
  kResolution,
  kMsPerView,
  kPixelsPerTriangle,
  kMutualInformation,
  kSeen,
  kSpearman1,
  kSpearman2,
  kSpearman3,
  kMad1,
  kMad2,
  kMad3,
  kColumns
};

struct Csv {
  std::string header;
  std::vector<Row> rows;
  const Row* Find(const std::string& area, int resolution) const {
    for (const Row& r : rows) {
      if (r.area() == area && r.resolution() == resolution) return &r;
    }
    ADD_FAILURE() << "no row " << area << " at " << resolution;
    return nullptr;
  }
};

Csv ReadCsv(const fs::path& p) {
  Csv csv;
  std::stringstream ss(ReadText(p));
  std::getline(ss, csv.header);
  for (std::string line; std::getline(ss, line);) {
    Row r;  // every field, the empty ones too (a trailing one included)
    for (size_t b = 0;;) {
      const size_t comma = line.find(',', b);
      r.fields.push_back(line.substr(b, comma == std::string::npos ? comma : comma - b));
      if (comma == std::string::npos) break;
      b = comma + 1;
    }
    EXPECT_EQ(r.fields.size(), static_cast<size_t>(kColumns)) << line;
    if (r.fields.size() == kColumns) csv.rows.push_back(std::move(r));
  }
  return csv;
}

// "%.17g" in the C locale, the empty field for NaN (docs/cli.md number format).
bool Is17Digits(const std::string& s, double v) {
  if (std::isnan(v)) return s.empty();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return s == buf;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::vector<std::string> Converge(const test::TempDir& tmp, std::vector<std::string> extra) {
  std::vector<std::string> args = {
      "converge", "--dem", tmp.File("dem.tif"), "--out", tmp.File("out"), "--threads", "2"};
  if (std::find(extra.begin(), extra.end(), "--views") == extra.end()) {
    args.push_back("--views");
    args.push_back("hemisphere:42");
  }
  for (auto& e : extra) args.push_back(std::move(e));
  return args;
}

// One run shared by the tests that read its outputs (the CLI is run once).
class ConvergeRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir;
    WriteDem(tmp_->File("dem.tif"));
    result_ = new test::CliResult(test::RunCli(
        Converge(*tmp_, {"--resolutions", "128,64", "--area", "pixels,supersample:2", "--quiet"})));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete tmp_;
  }
  static fs::path Out() { return tmp_->path() / "out"; }
  static test::TempDir* tmp_;
  static test::CliResult* result_;
};
test::TempDir* ConvergeRun::tmp_ = nullptr;
test::CliResult* ConvergeRun::result_ = nullptr;

TEST_F(ConvergeRun, SucceedsQuietlyAndWritesThreeFiles) {
  EXPECT_EQ(result_->exit_code, 0) << result_->stderr_text;
  EXPECT_EQ(result_->stderr_text, "");
  EXPECT_EQ(result_->stdout_text, "");
  EXPECT_EQ(test::ListFiles(Out()),
            (std::vector<std::string>{"converge.csv", "converge.svg", "summary.json"}));
}

TEST_F(ConvergeRun, CsvHasOneRowPerPairInOrderWith17Digits) {
  const Csv csv = ReadCsv(Out() / "converge.csv");
  EXPECT_EQ(csv.header, kHeader);
  ASSERT_EQ(csv.rows.size(), 4u);
  // --area order, then ascending resolution (given as 128,64).
  const std::vector<std::pair<std::string, int>> order = {
      {"pixels", 64}, {"pixels", 128}, {"supersample:2", 64}, {"supersample:2", 128}};
  const size_t triangles = 2u * kWidth * kHeight;  // every cell valid: two triangles each
  for (size_t k = 0; k < csv.rows.size(); ++k) {
    const Row& r = csv.rows[k];
    EXPECT_EQ(r.area(), order[k].first);
    EXPECT_EQ(r.resolution(), order[k].second);
    EXPECT_EQ(r.fields[kResolution], std::to_string(order[k].second));
    for (size_t c = kMsPerView; c < kColumns; ++c) {
      if (c == kSeen) continue;
      EXPECT_TRUE(Is17Digits(r.fields[c], r.Number(c))) << r.fields[c];
    }
    EXPECT_GT(r.Number(kMsPerView), 0.0);
    EXPECT_GT(r.Number(kPixelsPerTriangle), 0.0);
    EXPECT_GT(r.Number(kMutualInformation), 0.0);
    const long long seen = std::stoll(r.fields[kSeen]);
    EXPECT_GT(seen, 0);
    EXPECT_LE(static_cast<size_t>(seen), triangles);
    for (size_t c : {kSpearman1, kSpearman2, kSpearman3}) {
      const double s = r.Number(c);
      EXPECT_TRUE(std::isfinite(s)) << r.fields[c];
      EXPECT_GE(s, -1.0);
      EXPECT_LE(s, 1.0);
    }
    for (size_t c : {kMad1, kMad2, kMad3}) {  // scaled values lie in [0, 1]
      EXPECT_GE(r.Number(c), 0.0);
      EXPECT_LE(r.Number(c), 1.0);
    }
  }
}

TEST_F(ConvergeRun, ReferenceAgreesWithItselfAndSupersamplingConverges) {
  const Csv csv = ReadCsv(Out() / "converge.csv");
  const Row* ref = csv.Find("pixels", 128);
  const Row* px64 = csv.Find("pixels", 64);
  const Row* ss64 = csv.Find("supersample:2", 64);
  ASSERT_TRUE(ref && px64 && ss64);
  for (size_t c : {kSpearman1, kSpearman2, kSpearman3}) EXPECT_NEAR(ref->Number(c), 1.0, 1e-12);
  for (size_t c : {kMad1, kMad2, kMad3}) EXPECT_EQ(ref->Number(c), 0.0);
  // supersample:2 at 64 px samples the pixel centres of a 128 px image: it should be very close to
  // the reference, and at least as close as plain pixel counting at 64 px.
  EXPECT_GT(ss64->Number(kSpearman2), 0.9);
  EXPECT_GE(ss64->Number(kSpearman2), px64->Number(kSpearman2) - 1e-12);
  EXPECT_LE(ss64->Number(kMad2), px64->Number(kMad2) + 1e-12);
  // A_z(v) is divided by K² = 4: a quarter of the reference's pixels per visible triangle.
  EXPECT_NEAR(ss64->Number(kPixelsPerTriangle), ref->Number(kPixelsPerTriangle) / 4,
              0.02 * ref->Number(kPixelsPerTriangle));
}

TEST_F(ConvergeRun, PlotHasOnePolylinePerModeAndMeasure) {
  const std::string svg = ReadText(Out() / "converge.svg");
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(Count(svg, "<polyline"), 6u);
  for (const char* mode : {"pixels", "supersample:2"}) {
    for (const char* m : {" I1", " I2", " I3"}) {
      EXPECT_NE(svg.find(std::string(">") + mode + m + "</text>"), std::string::npos) << mode << m;
    }
  }
  EXPECT_NE(svg.find(">64</text>"), std::string::npos);  // ticks at the resolutions
  EXPECT_NE(svg.find(">128</text>"), std::string::npos);
}

TEST_F(ConvergeRun, SummaryRecordsInputsReferenceAndRows) {
  const json j = json::parse(ReadText(Out() / "summary.json"));
  EXPECT_EQ(j.at("command"), "converge");
  EXPECT_EQ(j.at("input").at("dem"), fs::absolute(tmp_->File("dem.tif")).string());
  EXPECT_EQ(j.at("input").at("triangles"), 2 * kWidth * kHeight);
  EXPECT_EQ(j.at("view_set").at("spec"), "hemisphere:42");
  EXPECT_EQ(j.at("view_set").at("views_in_set"), 26);
  EXPECT_EQ(j.at("resolutions"), json::array({64, 128}));
  EXPECT_EQ(j.at("area_modes"), json::array({"pixels", "supersample:2"}));
  EXPECT_EQ(j.at("reference").at("area"), "pixels");
  EXPECT_EQ(j.at("reference").at("resolution"), 128);
  EXPECT_EQ(j.at("runs"), 4);
  ASSERT_EQ(j.at("rows").size(), 4u);
  const Csv csv = ReadCsv(Out() / "converge.csv");
  for (size_t k = 0; k < 4; ++k) {
    const json& r = j.at("rows")[k];
    EXPECT_EQ(r.at("area"), csv.rows[k].area());
    EXPECT_EQ(r.at("resolution"), csv.rows[k].resolution());
    EXPECT_EQ(r.at("spearman_i2").get<double>(), csv.rows[k].Number(kSpearman2));
    EXPECT_EQ(r.at("mad_i3").get<double>(), csv.rows[k].Number(kMad3));
  }
  EXPECT_GT(j.at("seconds").get<double>(), 0.0);
}

TEST(ConvergeCli, ReferenceRunsEvenWithoutPixelsInTheList) {
  test::TempDir tmp;
  WriteDem(tmp.File("dem.tif"));
  const test::CliResult r =
      test::RunCli(Converge(tmp, {"--resolutions", "32,64", "--area", "supersample:2"}));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  // Progress: every run announced, the channel's own passes too.
  for (const char* s : {"converge: run 1/3 pixels at 64 px (reference) ...",
                        "converge: run 2/3 supersample:2 at 32 px ...",
                        "converge: run 3/3 supersample:2 at 64 px ...", "channel pass 1/2"}) {
    EXPECT_NE(r.stderr_text.find(s), std::string::npos) << s << " in:\n" << r.stderr_text;
  }
  const Csv csv = ReadCsv(tmp.path() / "out" / "converge.csv");
  ASSERT_EQ(csv.rows.size(), 3u);
  EXPECT_EQ(csv.rows[0].area(), "pixels");  // the reference row comes first
  EXPECT_EQ(csv.rows[0].resolution(), 64);
  EXPECT_NEAR(csv.rows[0].Number(kSpearman1), 1.0, 1e-12);
  EXPECT_EQ(csv.rows[1].area(), "supersample:2");
  EXPECT_EQ(Count(ReadText(tmp.path() / "out" / "converge.svg"), "<polyline"), 3u);
}

// A pose file as the view set: the photos are read once and rendered at each resolution as their
// long side (the sample's synthetic helicopter survey over the sample DEM).
TEST(ConvergeCli, PoseFileViewsAtEachResolution) {
  test::TempDir tmp;
  const std::string samples = TERRAINFO_SAMPLES_DIR;
  const test::CliResult r =
      test::RunCli({"converge", "--dem", samples + "/jacksboro_fault_dem.tif", "--views",
                    samples + "/helicopter_survey/poses.csv", "--resolutions", "64,128", "--area",
                    "analytic", "--quiet", "--out", tmp.File("out")});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const Csv csv = ReadCsv(tmp.path() / "out" / "converge.csv");
  ASSERT_EQ(csv.rows.size(), 3u);  // the pixel reference at 128, analytic at 64 and 128
  EXPECT_EQ(csv.rows[0].resolution(), 128);
  EXPECT_EQ(csv.rows[1].resolution(), 64);
  // Finer renders give more pixels per visible triangle.
  EXPECT_LT(csv.rows[1].Number(kPixelsPerTriangle), csv.rows[2].Number(kPixelsPerTriangle));
  const nlohmann::json s = nlohmann::json::parse(ReadText(tmp.path() / "out" / "summary.json"));
  EXPECT_NE(s.dump().find("poses.csv"), std::string::npos);
}

TEST(ConvergeCli, HelpDocumentsEveryOption) {
  const test::CliResult top = test::RunCli({"--help"});
  EXPECT_NE(top.stdout_text.find("converge"), std::string::npos);
  const test::CliResult r = test::RunCli({"converge", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s :
       {"--dem", "--views", "--resolutions", "--area", "--out", "--cull", "--alpha", "--distance",
        "--near", "--threads", "--store-mb", "--quiet", "320,640,1280,2560", "pixels,analytic"}) {
    EXPECT_NE(r.stdout_text.find(s), std::string::npos) << s;
  }
}

// Bad input: exit 3, exactly one line "terrainfo: error: SUBJECT: ...", nothing written.
void ExpectBadInput(const test::TempDir& tmp, const std::vector<std::string>& extra,
                    const std::string& subject) {
  const std::vector<std::string> before = test::ListFiles(tmp.path());
  const test::CliResult r = test::RunCli(Converge(tmp, extra));
  SCOPED_TRACE(subject);
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_EQ(r.stdout_text, "");
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.rfind("terrainfo: error: " + subject + ": ", 0), 0u) << r.stderr_text;
  EXPECT_EQ(test::ListFiles(tmp.path()), before) << "a failed run changed the folder";
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(ConvergeCli, BadInputExitsThreeAndWritesNothing) {
  test::TempDir tmp;
  WriteDem(tmp.File("dem.tif"));
  ExpectBadInput(tmp, {"--resolutions", "64,abc"}, "--resolutions 64,abc");
  ExpectBadInput(tmp, {"--resolutions", ""}, "--resolutions ''");
  ExpectBadInput(tmp, {"--resolutions", "8"}, "--resolutions 8");
  ExpectBadInput(tmp, {"--resolutions", "64,20000"}, "--resolutions 64,20000");
  ExpectBadInput(tmp, {"--resolutions", "64,,128"}, "--resolutions 64,,128");
  ExpectBadInput(tmp, {"--resolutions", "64,64"}, "--resolutions 64,64");
  ExpectBadInput(tmp, {"--resolutions", "64", "--area", "pixels,bogus"}, "--area pixels,bogus");
  ExpectBadInput(tmp, {"--resolutions", "64", "--area", "supersample:99"}, "--area supersample:99");
  ExpectBadInput(tmp, {"--resolutions", "64", "--area", ""}, "--area ''");
  ExpectBadInput(tmp, {"--resolutions", "64", "--cull", "front"}, "--cull front");
  ExpectBadInput(tmp, {"--resolutions", "64", "--alpha", "1"}, "--alpha 1");
  const test::CliResult missing =
      test::RunCli({"converge", "--dem", tmp.File("nope.tif"), "--out", tmp.File("out"), "--views",
                    "hemisphere:42", "--resolutions", "64", "--area", "pixels"});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_EQ(std::count(missing.stderr_text.begin(), missing.stderr_text.end(), '\n'), 1);
  EXPECT_NE(missing.stderr_text.find("nope.tif"), std::string::npos) << missing.stderr_text;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
  ExpectBadInput(tmp, {"--resolutions", "64", "--area", "pixels", "--views", "sphere:100"},
                 "--views sphere:100");
}

}  // namespace
}  // namespace terrainfo
