// End-to-end tests of `vantage render`: files written, sizes, and bad input.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include "support/cli_runner.h"

namespace {

using vantage::test::CliResult;
using vantage::test::Slurp;

using ::testing::HasSubstr;

class RenderCliTest : public vantage::test::CliTest {
 protected:
  std::string Hallway() const {
    return std::string("'") + VANTAGE_SOURCE_DIR + "/data/scenarios/paper_fig6_hallway.yaml'";
  }
};

TEST_F(RenderCliTest, WritesTheCameraViewAtTheScenarioIntrinsics) {
  const std::string png = (dir_ / "view.png").string();
  const CliResult r = Run("render " + Hallway() + " --robot 2 --time 3 --out '" + png + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = cv::imread(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
  EXPECT_EQ(image.channels(), 1);
  EXPECT_THAT(r.out, HasSubstr("robot 2's camera at t = 3.000 s"));
  // Same scenario, same time: the same image, byte for byte.
  const std::string again = (dir_ / "again.png").string();
  ASSERT_EQ(Run("render " + Hallway() + " --robot 2 --time 3 --out '" + again + "'").exit_code, 0);
  const cv::Mat second = cv::imread(again, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(image, second, cv::NORM_INF), 0.0);
}

TEST_F(RenderCliTest, RgbAndTopDown) {
  const std::string rgb = (dir_ / "rgb.png").string();
  ASSERT_EQ(Run("render " + Hallway() + " --robot 1 --rgb --out '" + rgb + "'").exit_code, 0);
  EXPECT_EQ(cv::imread(rgb, cv::IMREAD_UNCHANGED).channels(), 3);
  const std::string map = (dir_ / "map.png").string();
  const CliResult r = Run("render " + Hallway() + " --topdown --time 2 --out '" + map + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(map), 10000u);
}

TEST_F(RenderCliTest, BadInputExitsWith2) {
  const std::string png = (dir_ / "x.png").string();
  CliResult r = Run("render " + Hallway() + " --robot 99 --out '" + png + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("has no robot 99"));
  r = Run("render " + Hallway() + " --out '" + png + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("exactly one of --robot N"));
  r = Run("render " + Hallway() + " --robot 1 --time -1 --out '" + png + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--time is -1"));
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST_F(RenderCliTest, AnInvalidScenarioListsEveryProblem) {
  const std::string scenario = (dir_ / "bad.yaml").string();
  std::ofstream(scenario) << "region:\n"
                             "  boundary: [[0, 0], [4, 0], [4, 4], [0, 4]]\n"
                             "camera: {width: 640, height: 480, fx: -600, fy: 600}\n"
                             "parameters: {sigma: -1, colour: red}\n";
  const CliResult r =
      Run("render '" + scenario + "' --topdown --out '" + (dir_ / "m.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:3: camera.fx"));
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:4: parameters.sigma"));
  EXPECT_THAT(r.err, HasSubstr("parameters.colour: unknown key"));
}

}  // namespace
