// End-to-end tests of the vantage binary: what a user types, what they see, the exit code.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/cli_runner.h"

namespace {

using vantage::test::CliResult;
using vantage::test::Slurp;

using ::testing::HasSubstr;
using ::testing::Not;

using CliTest = vantage::test::CliTest;

TEST_F(CliTest, Fig2JsonIsExactlyOneObject) {
  const CliResult r = Run("placement --target 0,0,1.5707963267948966 --d-opt 2 --sigma 0.4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws on trailing text
  EXPECT_NEAR(j.at("x").get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j.at("y").get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j.at("aim").get<double>(), -M_PI / 2, 1e-9);
  EXPECT_NEAR(j.at("value").get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(j.at("unique").get<bool>());
}

TEST_F(CliTest, NegativeValuesWorkInBothForms) {
  const CliResult spaced = Run("placement --target -1,2,0 --target=-1,-2,0.5 --json");
  ASSERT_EQ(spaced.exit_code, 0) << spaced.err;
  const CliResult joined = Run("placement --target=-1,2,0 --target -1,-2,0.5 --json");
  ASSERT_EQ(joined.exit_code, 0) << joined.err;
  const auto a = nlohmann::json::parse(spaced.out);
  const auto b = nlohmann::json::parse(joined.out);
  EXPECT_NEAR(a.at("value").get<double>(), b.at("value").get<double>(), 1e-12);
  ASSERT_EQ(a.at("targets").size(), 2u);
  EXPECT_EQ(a.at("targets")[0].at("x").get<double>(), -1.0);
  EXPECT_EQ(a.at("targets")[1].at("y").get<double>(), -2.0);
  const CliResult bounds =
      Run("placement --target -1,2,0 --bounds -6,-5,4,7 --view-angle -0.5 --json");
  ASSERT_EQ(bounds.exit_code, 0) << bounds.err;
  // With view angle -0.5 the camera stands at bearing -0.5 from the target's facing (+x).
  const auto c = nlohmann::json::parse(bounds.out);
  EXPECT_NEAR(c.at("x").get<double>(), -1.0 + 2.0 * std::cos(-0.5), 1e-9);
  EXPECT_NEAR(c.at("y").get<double>(), 2.0 + 2.0 * std::sin(-0.5), 1e-9);
}

TEST_F(CliTest, TextOutputNamesTheOptimum) {
  const CliResult r = Run("placement --target 0,0,1.5707963267948966");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("x = 0.0000 m, y = 2.0000 m"));
  EXPECT_THAT(r.out, HasSubstr("E = 1.0000"));
  EXPECT_THAT(r.out, HasSubstr("single global maximum: yes"));
}

TEST_F(CliTest, SymmetricCaseReportsNoSingleMaximum) {
  const CliResult r =
      Run("placement --target 0,0.5,1.5707963267948966 --target 0,-0.5,-1.5707963267948966 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("unique").get<bool>());
  EXPECT_EQ(j.at("maxima").size(), 2u);
}

TEST_F(CliTest, HeatmapIsWritten) {
  const std::string png = (dir_ / "fig2.png").string();
  const CliResult r =
      Run("placement --target 0,0,1.5707963267948966 --bounds -4,-4,4,4 --heatmap '" + png + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  EXPECT_EQ(Slurp(png).substr(1, 3), "PNG");
}

TEST_F(CliTest, ScenarioGivesObstaclesAndCamera) {
  const std::string scenario = (dir_ / "room.yaml").string();
  std::ofstream(scenario) << "region:\n"
                             "  boundary: [[-5, -5], [5, -5], [5, 5], [-5, 5]]\n"
                             "  obstacles:\n"
                             "    - polygon: [[-0.5, 1.5], [0.5, 1.5], [0.5, 2.5], [-0.5, 2.5]]\n"
                             "      height: 1.0\n"
                             "camera: {width: 640, height: 480, fx: 600, fy: 600}\n";
  const CliResult r =
      Run("placement --scenario '" + scenario + "' --target 0,0,1.5707963267948966 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j.at("value").get<double>(), 1.0);  // the pillar hides the frontal optimum
  EXPECT_GT(std::abs(j.at("x").get<double>()), 0.5);
  EXPECT_NEAR(j.at("parameters").at("fov").get<double>(), 2.0 * std::atan(320.0 / 600.0), 1e-9);

  const CliResult inside = Run("placement --scenario '" + scenario + "' --target 0,2,0");
  EXPECT_EQ(inside.exit_code, 2);
  EXPECT_THAT(inside.err, HasSubstr("target 1 at (0, 2) is inside obstacle 1"));
}

struct BadInput {
  const char* name;
  const char* args;
  const char* message;
};

void PrintTo(const BadInput& input, std::ostream* os) { *os << input.args; }

class CliBadInputTest : public CliTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(CliBadInputTest, OneLineErrorNamingTheParameterAndExitCode2) {
  const CliResult r = Run(GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_THAT(r.err, HasSubstr("error"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    Placement, CliBadInputTest,
    ::testing::Values(
        BadInput{"NegativeSigma", "placement --target 0,0,0 --sigma -1", "--sigma is -1"},
        BadInput{"ZeroSigma", "placement --target 0,0,0 --sigma 0", "--sigma is 0"},
        BadInput{"ZeroDOpt", "placement --target 0,0,0 --d-opt 0", "--d-opt is 0"},
        BadInput{"NegativeDOpt", "placement --target 0,0,0 --d-opt -3", "--d-opt is -3"},
        BadInput{"NanSigma", "placement --target 0,0,0 --sigma nan",
                 "--sigma: 'nan' is not a decimal number"},
        BadInput{"InfiniteDOpt", "placement --target 0,0,0 --d-opt inf",
                 "--d-opt: 'inf' is not a decimal number"},
        BadInput{"NanTarget", "placement --target 0,nan,0",
                 "--target '0,nan,0': 'nan' is not a decimal number"},
        BadInput{"ShortTarget", "placement --target 1,2",
                 "--target '1,2' has 2 numbers, expected 3"},
        BadInput{"NonNumericTarget", "placement --target 1,x,2",
                 "--target '1,x,2': 'x' is not a decimal number"},
        BadInput{"NoTarget", "placement", "the target list is empty"},
        BadInput{"HexTarget", "placement --target 0x10,0,0",
                 "--target '0x10,0,0': '0x10' is not a decimal number"},
        BadInput{"ZeroHeatmapStep", "placement --target 0,0,0 --heatmap h.png --heatmap-step 0",
                 "--heatmap-step: must be > 0, got 0"},
        BadInput{"NegativeHeatmapStep",
                 "placement --target 0,0,0 --heatmap h.png --heatmap-step -1",
                 "--heatmap-step: must be > 0, got -1"},
        BadInput{"InvertedBounds", "placement --target 0,0,0 --bounds 5,0,-5,4",
                 "--bounds '5,0,-5,4' is inverted"},
        BadInput{"TargetOutsideBounds", "placement --target 9,0,0 --bounds -5,-5,5,5",
                 "target 1 at (9, 0) is outside"},
        BadInput{"NanViewAngle", "placement --target 0,0,0 --view-angle nan",
                 "--view-angle: 'nan' is not a decimal number"},
        BadInput{"MissingScenario", "placement --target 0,0,0 --scenario /nonexistent/s.yaml",
                 "/nonexistent/s.yaml"},
        BadInput{"UnknownFlag", "placement --target 0,0,0 --bogus 1", "--bogus"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

}  // namespace
