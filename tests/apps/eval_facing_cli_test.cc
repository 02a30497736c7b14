// `vantage eval-facing` as a user runs it: a small sweep writes its CSV, summary and plot, meets
// the accuracy goal on the cells it covers, and rejects bad flags by name.

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

class EvalFacingCliTest : public test::CliTest {};

TEST_F(EvalFacingCliTest, SmallSweepMeetsTheGoal) {
  const auto r =
      Run("eval-facing --distances 1,3 --angles -70,0,40 --noise 2 --resolutions 640x480 "
          "--frames 8 --out '" +
          (dir_ / "e").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("goal (tracked RMS <= 1 deg"));
  const std::string csv = test::Slurp(dir_ / "e/facing_cells.csv");
  EXPECT_THAT(csv, HasSubstr("body,width_px,height_px,fx_px,noise_sigma,distance_m,angle_deg"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 2 * 3);  // header + cells
  const auto summary = nlohmann::json::parse(test::Slurp(dir_ / "e/facing_summary.json"));
  EXPECT_EQ(summary["goal"]["cells"], 12);
  EXPECT_TRUE(summary["goal"]["met"].get<bool>()) << summary.dump(2);
  EXPECT_LT(summary["goal"]["worst_tracked_rms_deg"].get<double>(), 1.0);
  EXPECT_EQ(summary["tracked_flips_total"], 0);
  EXPECT_TRUE(std::filesystem::file_size(dir_ / "e/facing_error.png") > 1000);
}

TEST_F(EvalFacingCliTest, AnInterruptWritesTheCellsDoneAndExits130) {
  const std::filesystem::path out = dir_ / "i";
  // 2 bodies x 6 distances x 7 angles x 3 noises: far more cells than the wait for 3 rows.
  const auto r = RunInterrupted(
      "eval-facing --distances 1,2,3,4,5,6 --angles -60,-40,-20,0,20,40,60 --noise 0,2,4 "
      "--resolutions 640x480 --frames 8 --threads 1 --out '" +
          out.string() + "'",
      out, "facing_cells.csv", "INT");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_THAT(r.err, HasSubstr("eval-facing interrupted: "));
  const auto summary = nlohmann::json::parse(test::Slurp(out / "facing_summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_EQ(summary["cells"], 2 * 6 * 7 * 3);
  const long done = summary["cells_done"].get<long>();
  EXPECT_GE(done, 3);
  EXPECT_LT(done, 2 * 6 * 7 * 3);
  const std::string csv = test::Slurp(out / "facing_cells.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + done);  // header + the cells done
  EXPECT_FALSE(summary["goal"]["met"].get<bool>());  // goal cells not run count as failed
  EXPECT_TRUE(std::filesystem::file_size(out / "facing_error.png") > 1000);
}

TEST_F(EvalFacingCliTest, BadFlagsAreNamed) {
  const std::string out = " --out '" + (dir_ / "x").string() + "'";
  struct Case {
    std::string flags, message;
  };
  for (const Case& c : {Case{"--angles 0,95", "--angles: 95 deg is not in (-90, 90)"},
                        Case{"--distances 0.1", "--distances: 0.1 m is outside 0.3 .. 50 m"},
                        Case{"--distances 1,x", "--distances '1,x': 'x' is not a decimal number"},
                        Case{"--resolutions 640by480", "'640by480' is not WIDTHxHEIGHT"},
                        Case{"--bodies single,cube", "'cube' is not one of single, bundle"},
                        Case{"--frames 0", "--frames is 0"},
                        Case{"--noise -1", "--noise: -1 is outside 0 .. 100"}}) {
    SCOPED_TRACE(c.flags);
    const auto r = Run("eval-facing " + c.flags + out);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr(c.message));
  }
}

}  // namespace
}  // namespace vantage
