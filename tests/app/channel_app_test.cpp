// app::RunChannel called in-process (src/app/channel_job.h): options in, result and the output
// folder out, the measures equal to ComputeChannel's, errors naming the field and writing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/app/channel_job.h"
#include "src/core/error.h"
#include "tests/app/app_test_util.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using json = nlohmann::json;

app::ChannelJobOptions SmallJob(const test::TempDir& dir) {
  return test::SmallChannelJob(dir, dir.File("out"));
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

TEST(ChannelApp, WritesTheFolderItsSummaryLists) {
  test::TempDir dir;
  const app::ChannelJobOptions o = SmallJob(dir);
  const app::ChannelJobResult r = app::RunChannel(o, app::JobProgress(true));
  ASSERT_TRUE(r.wrote);
  EXPECT_EQ(r.triangles, 2u * 40 * 30);
  EXPECT_GT(r.seen_triangles, r.triangles / 2);
  EXPECT_GT(r.mutual_information_bits, 0.0);
  EXPECT_EQ(r.views, 26u);  // hemisphere:42: the directions of sphere:42 with z >= 0
  EXPECT_EQ(r.resolution_px, 64);
  const json summary = ReadJson(dir.File("out/summary.json"));
  EXPECT_EQ(summary, r.summary);
  EXPECT_DOUBLE_EQ(summary["mutual_information_bits"].get<double>(), r.mutual_information_bits);
  // The listed outputs are exactly the folder's files, summary.json first.
  std::vector<std::string> listed = summary["outputs"].get<std::vector<std::string>>();
  ASSERT_FALSE(listed.empty());
  EXPECT_EQ(listed.front(), "summary.json");
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, test::ListFiles(dir.path() / "out"));
  EXPECT_EQ(listed.size(), 16u);  // polygonal.{csv,ply,vtp}, frame.json, viewpoints.csv,
                                  // cameras.json, i1-i3.{tif,qml}, i2_grey.{png,pgw,png.aux.xml},
                                  // summary.json
}

TEST(ChannelApp, KeepChannelListsTheChannelFileLast) {
  test::TempDir dir;
  app::ChannelJobOptions o = SmallJob(dir);
  o.keep_channel = true;
  const app::ChannelJobResult r = app::RunChannel(o, app::JobProgress(true));
  const std::vector<std::string> listed = r.summary["outputs"].get<std::vector<std::string>>();
  ASSERT_EQ(listed.size(), 17u);
  EXPECT_EQ(listed.back(), "channel.tfc");
  EXPECT_GT(r.summary["channel_file"]["bytes"].get<size_t>(), 0u);
}

TEST(ChannelApp, ABadOptionNamesItsFieldAndWritesNothing) {
  test::TempDir dir;
  app::ChannelJobOptions o = SmallJob(dir);
  o.area = "fancy";
  try {
    app::RunChannel(o, app::JobProgress(true));
    FAIL() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "area");
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  o = SmallJob(dir);
  o.store_mb = -7;
  EXPECT_THROW(app::RunChannel(o, app::JobProgress(true)), FieldError);
  o = SmallJob(dir);
  o.near_m = -1;
  EXPECT_THROW(app::RunChannel(o, app::JobProgress(true)), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.File("out")));
  EXPECT_EQ(test::ListFiles(dir.path()), std::vector<std::string>{"dem.tif"});
}

TEST(ChannelApp, AnOutputFolderHoldingTheInputIsRefusedBeforeAnyWork) {
  test::TempDir dir;
  app::ChannelJobOptions o = SmallJob(dir);
  o.out = dir.path().string();  // would replace the folder holding dem.tif
  try {
    app::RunChannel(o, app::JobProgress(true));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dem"), std::string::npos) << what;
    EXPECT_EQ(what.find("--"), std::string::npos) << what;
  }
  EXPECT_TRUE(std::filesystem::exists(dir.File("dem.tif")));
}

}  // namespace
}  // namespace terrainfo
