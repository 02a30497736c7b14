// The independent accuracy check: vantage's single-frame pipeline against bare libapriltag +
// IPPE on one tag drawn by ViSP's vpImageSimulator, a small seeded sweep.

#include "eval_facing_compare.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "vantage/core/error.h"

namespace vantage::cli {
namespace {

CompareSettings SmallSweep() {
  CompareSettings s;
  s.distances = {1.0, 3.0};
  s.angles = {-45.0, 0.0, 45.0};
  s.noises = {0.0, 2.0};
  s.renderers = {"visp-point", "visp-area"};
  s.frames = 3;
  s.threads = 2;
  return s;
}

// Area-integrated pixels: vantage's refined corners and pose are at least as good as bare
// libapriltag + IPPE in every cell (yaw RMS and max, mean corner error), worst case included.
// Point-sampled (aliased) pixels: the refinement declines every tag, so vantage's corners are
// libapriltag's, exactly, and a single tag with them keeps IPPE's poses: the same yaw.
TEST(EvalFacingCompareTest, VantageIsNotWorseThanBareLibapriltag) {
  const std::vector<CompareCell> cells = RunComparison(SmallSweep());
  ASSERT_EQ(cells.size(), 24u);
  for (const CompareCell& c : cells) {
    SCOPED_TRACE(testing::Message() << c.renderer << ", noise " << c.noise << ", " << c.distance
                                    << " m, " << c.angle << " deg");
    ASSERT_EQ(c.detected, c.frames);
    std::printf(
        "%-10s noise %g %3.0f m %4.0f deg: corners %.3f / %.3f px, yaw RMS %.3f / %.3f, "
        "max %.3f / %.3f deg (vantage / bare)\n",
        c.renderer.c_str(), c.noise, c.distance, c.angle, MeanOf(c.vantage.corner_px),
        MeanOf(c.bare.corner_px), RmsOf(c.vantage.yaw_deg), RmsOf(c.bare.yaw_deg),
        MaxOf(c.vantage.yaw_deg), MaxOf(c.bare.yaw_deg));
    if (c.renderer == "visp-area") {
      EXPECT_TRUE(VantageNotWorse(c));
    } else {
      EXPECT_EQ(c.vantage.corner_px, c.bare.corner_px);
      for (std::size_t f = 0; f < c.vantage.yaw_deg.size(); ++f) {
        EXPECT_NEAR(c.vantage.yaw_deg[f], c.bare.yaw_deg[f], 1e-9) << "frame " << f;
      }
    }
  }
}

TEST(EvalFacingCompareTest, RejectsBadSettings) {
  CompareSettings s = SmallSweep();
  s.renderers = {"povray"};
  EXPECT_THROW(RunComparison(s), InputError);
  s = SmallSweep();
  s.angles = {90.0};
  EXPECT_THROW(RunComparison(s), InputError);
  s = SmallSweep();
  s.tilt = -1.0;
  EXPECT_THROW(RunComparison(s), InputError);
  s = SmallSweep();
  s.width = 642;
  EXPECT_THROW(RunComparison(s), InputError);
  s = SmallSweep();
  s.area_samples = 0;
  EXPECT_THROW(RunComparison(s), InputError);
}

}  // namespace
}  // namespace vantage::cli
