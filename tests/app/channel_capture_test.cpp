// ChannelJobOptions::capture and loaded_input (src/app/channel_job.h), the hooks of in-process
// front ends (the Python module): the channel computed in memory, with nothing written, gives the
// measures of the run that writes its folder, bit for bit, and its rows are channel.tfc's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>

#include "src/app/channel_job.h"
#include "src/app/outputs.h"
#include "src/channel/channel_file.h"
#include "src/core/error.h"
#include "tests/app/app_test_util.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

// The names in `dir` itself (not recursive), sorted.
std::vector<std::string> Entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ChannelCapture, InMemoryEqualsTheWrittenRunAndWritesNothing) {
  test::TempDir dir;
  app::ChannelJobOptions written = test::SmallChannelJob(dir);
  written.out = dir.File("out");
  written.keep_channel = true;
  app::ChannelCapture kept;
  written.capture = &kept;
  const app::ChannelJobResult a = app::RunChannel(written, app::JobProgress(true));
  ASSERT_TRUE(a.wrote);

  app::ChannelJobOptions memory = test::SmallChannelJob(dir);
  memory.loaded_input = std::make_shared<const app::JobInput>(app::LoadInput(memory.input));
  app::ChannelCapture c;
  c.rows = true;
  size_t views_announced = 0, views_seen = 0;
  c.on_views = [&](size_t n) { views_announced = n; };
  memory.fault_hook = [&](int, size_t) { ++views_seen; };
  memory.capture = &c;
  const app::ChannelJobResult b = app::RunChannel(memory, app::JobProgress(true));
  EXPECT_FALSE(b.wrote);
  EXPECT_EQ(Entries(dir.path()), (std::vector<std::string>{"dem.tif", "out"}));
  EXPECT_EQ(views_announced, 26u);
  EXPECT_EQ(views_seen, 26u);
  EXPECT_EQ(c.input, memory.loaded_input);  // the terrain given, not read again
  EXPECT_EQ(c.views.cameras.size(), 26u);
  EXPECT_FALSE(c.summary.contains("outputs"));
  EXPECT_EQ(c.summary["nonzeros"], a.summary["nonzeros"]);
  EXPECT_EQ(c.summary["mutual_information_bits"], a.summary["mutual_information_bits"]);

  const PolygonalMeasures& pm = c.result.polygonal;
  EXPECT_TRUE(SameBits(pm.i1, kept.result.polygonal.i1));
  EXPECT_TRUE(SameBits(pm.i2, kept.result.polygonal.i2));
  EXPECT_TRUE(SameBits(pm.i3, kept.result.polygonal.i3));
  EXPECT_TRUE(SameBits(c.result.viewpoints.vq1, kept.result.viewpoints.vq1));
  // The captured measures are the written polygonal.csv's.
  const app::PolygonalTable csv =
      app::ReadPolygonalCsv(dir.File("out/polygonal.csv"), pm.i2.size());
  EXPECT_TRUE(SameBits(csv.i2, pm.i2));

  // The captured rows and header are channel.tfc's.
  const ChannelFile f = ReadChannelFile(dir.File("out/channel.tfc"));
  EXPECT_EQ(c.header.mesh_fingerprint, f.header.mesh_fingerprint);
  EXPECT_EQ(c.header.metadata_json, f.header.metadata_json);
  EXPECT_EQ(c.channel.num_triangles, f.channel.num_triangles);
  EXPECT_EQ(c.channel.row_begin, f.channel.row_begin);
  EXPECT_EQ(c.channel.ids, f.channel.ids);
  EXPECT_TRUE(SameBits(c.channel.areas, f.channel.areas));
  EXPECT_TRUE(SameBits(c.channel.totals, f.channel.totals));
}

TEST(ChannelCapture, WithoutACaptureAnOutputFolderIsStillRequired) {
  test::TempDir dir;
  const app::ChannelJobOptions o = test::SmallChannelJob(dir);
  test::ExpectFieldError([&] { app::RunChannel(o, app::JobProgress(true)); }, dir.File("out"),
                         "out", "output folder");
}

TEST(ChannelCapture, AThrowingViewHookStopsTheJobAndWritesNothing) {
  test::TempDir dir;
  app::ChannelJobOptions o = test::SmallChannelJob(dir);
  o.out = dir.File("out");
  app::ChannelCapture c;
  o.capture = &c;
  o.fault_hook = [](int, size_t v) {
    if (v == 3) throw Error("stopped");
  };
  EXPECT_THROW(app::RunChannel(o, app::JobProgress(true)), Error);
  EXPECT_EQ(Entries(dir.path()), (std::vector<std::string>{"dem.tif"}));
}

}  // namespace
}  // namespace terrainfo
