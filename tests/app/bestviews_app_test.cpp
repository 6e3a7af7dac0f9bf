// app::RunBestviews called in-process (src/app/bestviews.h) on a channel kept by app::RunChannel:
// options in, the selection's folder and result out, compare, chapter 5 and candidates, a
// distribution behind its seam, errors naming the field (never a flag) and writing nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/bestviews.h"
#include "src/app/channel_job.h"
#include "src/channel/channel_file.h"
#include "src/core/error.h"
#include "src/select/best_views.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

json ReadJson(const fs::path& path) { return json::parse(test::ReadFile(path)); }

// One kept channel (hemisphere:42 at 64 px on a 40 x 30 DEM in UTM 17N) for all the tests.
class BestviewsApp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir;
    const int w = 40, h = 30;
    std::vector<float> z(w * h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        z[y * w + x] = float(30 * std::sin(x * 0.3) * std::cos(y * 0.25) + 0.5 * x);
    }
    test::WriteRaster(tmp_->File("dem.tif"), w, h, z, {500000, 10, 0, 4100000, 0, -10}, 32617);
    app::ChannelJobOptions o;
    o.input.dem = tmp_->File("dem.tif");
    o.views = "hemisphere:42";
    o.resolution_px = 64;
    o.threads = 2;
    o.keep_channel = true;
    o.quiet = true;
    o.out = tmp_->File("ch");
    app::RunChannel(o, app::JobProgress(true));
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  void SetUp() override { out_ = std::make_unique<test::TempDir>(); }

  app::BestviewsOptions Options() const {
    app::BestviewsOptions o;
    o.channel = tmp_->File("ch");
    o.max_views = 3;
    o.quiet = true;
    o.out = out_->File("out");
    return o;
  }
  fs::path Out() const { return out_->path() / "out"; }

  static test::TempDir* tmp_;
  std::unique_ptr<test::TempDir> out_;
};

test::TempDir* BestviewsApp::tmp_ = nullptr;

TEST_F(BestviewsApp, SelectsAndWritesTheFolderItsSummaryLists) {
  const app::BestviewsResult r = app::RunBestviews(Options(), app::JobProgress(true));
  EXPECT_TRUE(r.wrote);
  EXPECT_FALSE(r.compared);
  EXPECT_EQ(r.out, out_->File("out"));
  EXPECT_GE(r.selected, 1u);
  EXPECT_LE(r.selected, 3u);
  EXPECT_FALSE(r.stop_reason.empty());
  EXPECT_GT(r.coverage, 0.0);
  EXPECT_LE(r.coverage, 1.0);
  json summary = ReadJson(Out() / "summary.json");
  std::vector<std::string> listed = summary.at("outputs").get<std::vector<std::string>>();
  ASSERT_GE(listed.size(), 10u);
  EXPECT_EQ(std::vector<std::string>(listed.begin(), listed.begin() + 10),
            (std::vector<std::string>{
                "summary.json", "bestviews.csv", "bestviews.svg", "bestviews.png", "assignment.ply",
                "assignment.vtp", "uncovered.ply", "uncovered.vtp", "frame.json", "coverage.tif"}));
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, test::ListFiles(Out()));
  EXPECT_FALSE(fs::exists(Out() / "footprints.geojson"));  // a generated set: no photos
  summary.erase("outputs");
  EXPECT_EQ(summary, r.summary);
  EXPECT_EQ(summary.at("command"), "bestviews");
  EXPECT_EQ(summary.at("selected"), r.selected);
  EXPECT_EQ(summary.at("views_in_channel"),
            ReadChannelFile(tmp_->File("ch/channel.tfc")).header.num_views);
  EXPECT_FALSE(summary.contains("mpi"));
  const std::string csv = test::ReadFile(Out() / "bestviews.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(r.selected) + 1);
}

TEST_F(BestviewsApp, CompareWritesBothCurves) {
  app::BestviewsOptions o = Options();
  o.channel.clear();
  o.compare = {tmp_->File("ch"), tmp_->File("ch")};
  const app::BestviewsResult r = app::RunBestviews(o, app::JobProgress(true));
  EXPECT_TRUE(r.compared);
  EXPECT_EQ(test::ListFiles(Out()), (std::vector<std::string>{"compare.csv", "compare.png",
                                                              "compare.svg", "summary.json"}));
  const json s = ReadJson(Out() / "summary.json");
  EXPECT_EQ(s.at("command"), "bestviews --compare");
  EXPECT_EQ(s.at("sets").size(), 2u);
  EXPECT_TRUE(s.at("same_mesh").get<bool>());
}

TEST_F(BestviewsApp, ChapterFiveAndCandidates) {
  app::BestviewsOptions o = Options();
  o.chapter5 = true;
  o.candidates = "hemisphere:12";
  o.threads = 2;
  const app::BestviewsResult r = app::RunBestviews(o, app::JobProgress(true));
  for (const char* f :
       {"selection_i1.csv", "selection_ei1_i2.csv", "selection_ei1_i3.csv", "tour_ei1_i2.csv",
        "tour_ei1_i3.csv", "candidates.csv", "candidates.geojson"}) {
    EXPECT_TRUE(fs::exists(Out() / f)) << f;
  }
  EXPECT_EQ(r.summary.at("candidates").at("candidate_views"), 6u);
  EXPECT_DOUBLE_EQ(r.summary.at("chapter5").at("tour_stop_i2").get<double>(), 0.25);
}

// A distribution that selects in this process, as a stand-in for the MPI one.
class LocalDistribution : public app::BestviewsDistribution {
 public:
  explicit LocalDistribution(bool leader) : leader_(leader) {}
  bool Spreads(const app::BestviewsOptions& o) const override { return !o.chapter5; }
  bool Leader() const override { return leader_; }
  ChannelFile Read(const std::string& path) override {
    file_ = ReadChannelFile(path);
    ChannelFile header_only;
    header_only.header = file_.header;
    header_only.file_bytes = file_.file_bytes;
    header_only.channel.num_triangles = file_.channel.num_triangles;
    return header_only;
  }
  app::DistributedSelection Select(const BestViewsOptions& o) override {
    app::DistributedSelection s;
    s.stats = ComputeTriangleStats(file_.channel);
    s.importance = ScaledImportance(s.stats, o.score);
    s.result = SelectBestViews(file_.channel, s.stats, s.importance, o);
    s.views_in_channel = file_.channel.NumViews();
    s.nonzeros = file_.channel.NumNonzeros();
    s.mpi = {{"ranks", 1}};
    return s;
  }

 private:
  bool leader_;
  ChannelFile file_;
};

TEST_F(BestviewsApp, ADistributionsLeaderAloneWritesTheSameSelection) {
  const app::BestviewsResult local = app::RunBestviews(Options(), app::JobProgress(true));
  const std::string local_csv = test::ReadFile(Out() / "bestviews.csv");

  app::BestviewsOptions o = Options();
  o.out = out_->File("leader");
  o.distribution = std::make_shared<LocalDistribution>(true);
  const app::BestviewsResult leader = app::RunBestviews(o, app::JobProgress(true));
  EXPECT_TRUE(leader.wrote);
  EXPECT_EQ(test::ReadFile(out_->path() / "leader" / "bestviews.csv"), local_csv);
  EXPECT_EQ(leader.summary.at("mpi").at("ranks"), 1);
  EXPECT_EQ(leader.summary.at("nonzeros"), local.summary.at("nonzeros"));
  EXPECT_EQ(leader.summary.at("views_in_channel"), local.summary.at("views_in_channel"));

  o.out = out_->File("follower");
  o.distribution = std::make_shared<LocalDistribution>(false);
  const app::BestviewsResult follower = app::RunBestviews(o, app::JobProgress(true));
  EXPECT_FALSE(follower.wrote);
  EXPECT_EQ(follower.selected, local.selected);
  EXPECT_FALSE(fs::exists(out_->path() / "follower"));
}

// The error of RunBestviews, and that nothing was written; the FieldError's field ("" for an
// InputError that names several options).
std::string FieldOfError(const app::BestviewsOptions& o, const fs::path& out) {
  std::string field = "(none)";
  try {
    app::RunBestviews(o, app::JobProgress(true));
    ADD_FAILURE() << "no error";
  } catch (const FieldError& e) {
    field = e.field();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  } catch (const InputError& e) {
    field = "";
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  return field;
}

TEST_F(BestviewsApp, BadOptionsNameTheirFieldAndWriteNothing) {
  app::BestviewsOptions o = Options();
  o.score = "vq9";
  EXPECT_THROW(o.Check(), FieldError);
  EXPECT_EQ(FieldOfError(o, Out()), "score");
  o = Options();
  o.max_views = 0;
  EXPECT_EQ(FieldOfError(o, Out()), "max_views");
  o = Options();
  o.coverage_target = 1.5;
  EXPECT_EQ(FieldOfError(o, Out()), "coverage_target");
  o = Options();
  o.criterion = "quality:2";
  EXPECT_EQ(FieldOfError(o, Out()), "criterion");
  o = Options();
  o.tour_stop = 1.5;
  EXPECT_THROW(o.Check(), FieldError);
  EXPECT_EQ(FieldOfError(o, Out()), "tour_stop");
  o = Options();
  o.candidates = "sphere:7";  // found once the channel is read: still nothing written
  EXPECT_EQ(FieldOfError(o, Out()), "candidates");
  o = Options();
  o.channel.clear();  // neither channel nor compare
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_EQ(FieldOfError(o, Out()), "");
  o = Options();
  o.out = tmp_->File("ch");  // the output folder would replace the channel
  EXPECT_EQ(FieldOfError(o, out_->path() / "nothing"), "");
  EXPECT_TRUE(fs::exists(tmp_->path() / "ch" / "channel.tfc"));
}

}  // namespace
}  // namespace terrainfo
