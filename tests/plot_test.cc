#include "vantage/src/plot.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/src/error.h"
#include "vantage/src/evaluation.h"
#include "vantage/src/geometry.h"
#include "vantage/src/placement.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

std::vector<unsigned char> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

uint32_t BigEndian32(const std::vector<unsigned char>& bytes, size_t at) {
  return (uint32_t{bytes[at]} << 24) | (uint32_t{bytes[at + 1]} << 16) |
         (uint32_t{bytes[at + 2]} << 8) | uint32_t{bytes[at + 3]};
}

// The checks a PNG decoder would make first: the signature, then the IHDR chunk (always first)
// with the image size. Size > 20 kB stands in for "not a blank page": a white 1000 x 800 PNG
// compresses to a few kB.
void ExpectPng(const fs::path& path, int width, int height) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::vector<unsigned char> bytes = ReadBytes(path);
  ASSERT_GE(bytes.size(), 24u);
  const std::vector<unsigned char> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::vector<unsigned char>(bytes.begin(), bytes.begin() + 8), signature);
  EXPECT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "IHDR");
  EXPECT_EQ(BigEndian32(bytes, 16), static_cast<uint32_t>(width));
  EXPECT_EQ(BigEndian32(bytes, 20), static_cast<uint32_t>(height));
  EXPECT_GT(bytes.size(), 20u * 1024u);
}

// Fig. 2 of the paper: one target at the origin facing +y, d_opt 2 m, sigma 0.4 m. Built once:
// sampling the 161 x 161 grid dominates the test time.
const HeatmapFigure& Fig2() {
  static const HeatmapFigure figure = [] {
    const std::vector<Pose2> targets = {{0.0, 0.0, M_PI / 2}};
    const EvaluationParams params;  // d_opt 2, sigma 0.4
    HeatmapFigure f;
    f.region = MakeBoxRegion(-4.0, -4.0, 4.0, 4.0);
    f.targets = targets;
    f.grid = SampleEvaluation(targets, params, f.region, {{-4.0, -4.0}, {4.0, 4.0}}, 0.05);
    f.optimum = OptimalPlacement(targets, params, f.region);
    return f;
  }();
  return figure;
}

// Fig. 3 style: two targets and an obstacle, so the obstacle, its shadow and eq. 5 are drawn.
HeatmapFigure TwoTargetsWithObstacle() {
  const std::vector<Pose2> targets = {{-1.0, 0.0, M_PI / 2}, {1.0, 0.5, 2.0}};
  const EvaluationParams params;
  HeatmapFigure figure;
  figure.region = MakeBoxRegion(-4.0, -4.0, 4.0, 4.0);
  figure.region.obstacles.push_back(
      MakeObstacle(Polygon{{{-0.5, 1.5}, {0.5, 1.5}, {0.5, 2.5}, {-0.5, 2.5}}}, 1.0, "obstacle 1"));
  figure.targets = targets;
  figure.grid = SampleEvaluation(targets, params, figure.region, {{-4.0, -4.0}, {4.0, 4.0}}, 0.05);
  figure.optimum = OptimalPlacement(targets, params, figure.region);
  return figure;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = std::string("vantage_plot_test_") + std::to_string(::getpid()) + "_" +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every file in the directory, so a test can check no temporary was left behind.
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename());
    }
    return names;
  }

  fs::path dir_;
};

TEST_F(PlotTest, WritesFig2AsPngOfTheRequestedSize) {
  const fs::path png = dir_ / "fig2.png";
  WriteHeatmapPng(Fig2(), png);
  ExpectPng(png, 1000, 800);
  EXPECT_EQ(Files(), std::vector<std::string>{"fig2.png"});
}

TEST_F(PlotTest, CanBeCalledRepeatedlyWithOtherSizes) {
  HeatmapFigure figure = Fig2();
  WriteHeatmapPng(figure, dir_ / "a.png");
  figure.width_px = 1200;
  figure.height_px = 900;
  figure.title = "Fig. 2 #1, again";  // '#' is a PLplot escape; must be drawn literally
  WriteHeatmapPng(figure, dir_ / "b.png");
  ExpectPng(dir_ / "a.png", 1000, 800);
  ExpectPng(dir_ / "b.png", 1200, 900);
}

TEST_F(PlotTest, WritesTwoTargetsWithObstacle) {
  const fs::path png = dir_ / "fig3.png";
  WriteHeatmapPng(TwoTargetsWithObstacle(), png);
  ExpectPng(png, 1000, 800);
}

TEST_F(PlotTest, OverwritesAnExistingFile) {
  const fs::path png = dir_ / "fig2.png";
  std::ofstream(png) << "stale";
  WriteHeatmapPng(Fig2(), png);
  ExpectPng(png, 1000, 800);
}

TEST_F(PlotTest, EmptyGridThrowsAndWritesNothing) {
  HeatmapFigure figure = Fig2();
  figure.grid = EvaluationGrid{};
  EXPECT_THROW(WriteHeatmapPng(figure, dir_ / "empty.png"), InputError);
  EXPECT_TRUE(Files().empty());
}

TEST_F(PlotTest, GridWithTooFewValuesThrows) {
  HeatmapFigure figure = Fig2();
  figure.grid.values.pop_back();
  EXPECT_THROW(WriteHeatmapPng(figure, dir_ / "short.png"), InputError);
}

TEST_F(PlotTest, UnwritablePathThrowsNamingThePath) {
  const std::string path = "/nonexistent_dir/x.png";
  try {
    WriteHeatmapPng(Fig2(), path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

// The temporary file can be created beside `path` but the rename onto a directory fails: the
// error names the path and the temporary is removed.
TEST_F(PlotTest, FailedRenameThrowsAndRemovesTheTemporary) {
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "child");
  try {
    WriteHeatmapPng(Fig2(), target);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Files(), std::vector<std::string>{"occupied"});
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

MapFigure Hallway() {
  MapFigure f;
  f.region = MakeBoxRegion(-8, -2, 10, 4);
  f.region.obstacles.push_back(
      MakeObstacle(Polygon{{{2, 1}, {3, 1}, {3, 2}, {2, 2}}}, 1.0, "obstacle 1"));
  for (int i = 0; i < 8; ++i) {
    f.robots.push_back({i + 1, {-6.0 + 2 * i, 3.0}, -M_PI / 2, 0.98, i != 3});
  }
  f.targets = {{1, {-6, 0, 0}}, {2, {-5.5, 0.3, 0}}};
  f.paths.push_back({MapPath::Kind::kTarget, {{-6, 0}, {-3, 0}, {0, 0.2}}});
  return f;
}

TEST_F(PlotTest, WritesATopDownMap) {
  const fs::path png = dir_ / "map.png";
  MapFigure figure = Hallway();
  figure.width_px = 900;
  figure.height_px = 500;
  WriteMapPng(figure, png);
  ExpectPng(png, 900, 500);
  EXPECT_EQ(Files(), std::vector<std::string>{"map.png"});
}

TEST_F(PlotTest, MapNeedsARegion) {
  MapFigure figure = Hallway();
  figure.region.boundary.vertices.clear();
  try {
    WriteMapPng(figure, dir_ / "map.png");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("map region boundary has 0 vertices"));
  }
  EXPECT_TRUE(Files().empty());
}

}  // namespace
}  // namespace vantage
