// Tests of scenario files (src/scenario.cc, docs/scenario.md): parsing, defaults and the
// error messages, "<source>:<line>: <key path>: <problem>", all problems in one InputError.

#include "vantage/src/scenario.h"

#include <algorithm>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/src/error.h"
#include "vantage/src/geometry.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kTol = 1e-12;  // parsed numbers are exact decimal-to-double conversions

// A complete scenario; line numbers below refer to this text (line 1 is "region:").
const char* const kFullScenario =
    "region:\n"                                                                        // 1
    "  boundary: [[-5, -4], [5, -4], [5, 4], [-5, 4]]\n"                               // 2
    "  obstacles:\n"                                                                   // 3
    "    - polygon: [[-0.5, 1.5], [0.5, 1.5], [0.5, 2.5], [-0.5, 2.5]]\n"              // 4
    "      height: 2.5\n"                                                              // 5
    "    - polygon: [[2, -3], [4, -3], [4, -2.5], [2.5, -2.5], [2.5, -1], [2, -1]]\n"  // 6
    "      height: 1.8\n"                                                              // 7
    "camera:\n"                                                                        // 8
    "  width: 800\n"                                                                   // 9
    "  height: 600\n"                                                                  // 10
    "  fx: 700.5\n"                                                                    // 11
    "  fy: 701.25\n"                                                                   // 12
    "  cx: 400.25\n"                                                                   // 13
    "  cy: 290.75\n"                                                                   // 14
    "parameters:\n"                                                                    // 15
    "  d_opt: 2.5\n"                                                                   // 16
    "  sigma: 0.3\n"                                                                   // 17
    "  view_angle: 0.7854\n"                                                           // 18
    "  threshold: 0.65\n";                                                             // 19

// A minimal valid region, to prefix sections under test.
const char* const kRegion = "region:\n  boundary: [[0, 0], [4, 0], [4, 3], [0, 3]]\n";

// Returns the message of the InputError that ParseScenario throws, or fails the test.
std::string ParseError(const std::string& yaml, const std::string& source = "bad.yaml") {
  try {
    ParseScenario(yaml, source);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << yaml;
  return "";
}

TEST(ParseScenarioTest, FullScenarioParsesEveryValue) {
  const Scenario s = ParseScenario(kFullScenario, "full.yaml");
  EXPECT_EQ(s.source, "full.yaml");

  const auto& b = s.region.boundary.vertices;
  ASSERT_EQ(b.size(), 4u);
  EXPECT_NEAR(b[0].x(), -5.0, kTol);
  EXPECT_NEAR(b[0].y(), -4.0, kTol);
  EXPECT_NEAR(b[2].x(), 5.0, kTol);
  EXPECT_NEAR(b[2].y(), 4.0, kTol);
  EXPECT_NEAR(SignedArea(s.region.boundary), 80.0, kTol);

  ASSERT_EQ(s.region.obstacles.size(), 2u);
  const Obstacle& pillar = s.region.obstacles[0];
  ASSERT_EQ(pillar.polygon.vertices.size(), 4u);
  EXPECT_NEAR(pillar.polygon.vertices[0].x(), -0.5, kTol);
  EXPECT_NEAR(pillar.polygon.vertices[0].y(), 1.5, kTol);
  EXPECT_NEAR(pillar.polygon.vertices[2].x(), 0.5, kTol);
  EXPECT_NEAR(pillar.polygon.vertices[2].y(), 2.5, kTol);
  EXPECT_NEAR(pillar.height, 2.5, kTol);
  EXPECT_TRUE(pillar.convex);
  EXPECT_NEAR(pillar.bounds.min.x(), -0.5, kTol);
  EXPECT_NEAR(pillar.bounds.max.y(), 2.5, kTol);
  const Obstacle& shelf = s.region.obstacles[1];
  ASSERT_EQ(shelf.polygon.vertices.size(), 6u);
  EXPECT_NEAR(shelf.polygon.vertices[3].x(), 2.5, kTol);
  EXPECT_NEAR(shelf.polygon.vertices[3].y(), -2.5, kTol);
  EXPECT_NEAR(shelf.height, 1.8, kTol);
  EXPECT_FALSE(shelf.convex);
  EXPECT_NEAR(SignedArea(shelf.polygon), 2.0 * 0.5 + 0.5 * 1.5, kTol);

  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->width, 800);
  EXPECT_EQ(s.camera->height, 600);
  EXPECT_NEAR(s.camera->fx, 700.5, kTol);
  EXPECT_NEAR(s.camera->fy, 701.25, kTol);
  EXPECT_NEAR(s.camera->cx, 400.25, kTol);
  EXPECT_NEAR(s.camera->cy, 290.75, kTol);

  EXPECT_NEAR(s.parameters.evaluation.d_opt, 2.5, kTol);
  EXPECT_NEAR(s.parameters.evaluation.sigma, 0.3, kTol);
  EXPECT_NEAR(s.parameters.evaluation.view_angle, 0.7854, kTol);
  EXPECT_NEAR(s.parameters.evaluation.fov, 0.0, kTol);  // not a scenario key
  EXPECT_NEAR(s.parameters.threshold, 0.65, kTol);
}

TEST(ParseScenarioTest, PrincipalPointDefaultsToImageCentre) {
  const Scenario s = ParseScenario(
      std::string(kRegion) + "camera: {width: 640, height: 480, fx: 600, fy: 610}\n", "c.yaml");
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_NEAR(s.camera->cx, 319.5, kTol);
  EXPECT_NEAR(s.camera->cy, 239.5, kTol);
  EXPECT_NEAR(s.camera->fy, 610.0, kTol);
  const Scenario odd = ParseScenario(
      std::string(kRegion) + "camera: {width: 101, height: 51, fx: 90, fy: 90}\n", "c.yaml");
  EXPECT_NEAR(odd.camera->cx, 50.0, kTol);
  EXPECT_NEAR(odd.camera->cy, 25.0, kTol);
}

TEST(ParseScenarioTest, OnlyRegionGivesDefaults) {
  const Scenario s = ParseScenario(kRegion, "r.yaml");
  EXPECT_FALSE(s.camera.has_value());
  EXPECT_TRUE(s.region.obstacles.empty());
  ASSERT_EQ(s.region.boundary.vertices.size(), 4u);
  EXPECT_NEAR(s.region.boundary.vertices[2].x(), 4.0, kTol);
  EXPECT_NEAR(s.region.boundary.vertices[2].y(), 3.0, kTol);
  EXPECT_NEAR(s.parameters.evaluation.d_opt, 2.0, kTol);
  EXPECT_NEAR(s.parameters.evaluation.sigma, 0.4, kTol);
  EXPECT_NEAR(s.parameters.evaluation.view_angle, 0.0, kTol);
  EXPECT_NEAR(s.parameters.threshold, 0.5, kTol);
}

TEST(ParseScenarioTest, ObstacleHeightDefaultsToOneMetre) {
  const Scenario s = ParseScenario(std::string(kRegion) +
                                       "  obstacles:\n"
                                       "    - polygon: [[1, 1], [2, 1], [2, 2]]\n",
                                   "h.yaml");
  ASSERT_EQ(s.region.obstacles.size(), 1u);
  EXPECT_NEAR(s.region.obstacles[0].height, 1.0, kTol);
}

TEST(ParseScenarioTest, UnknownTopLevelKey) {
  const std::string msg = ParseError(std::string(kRegion) +  // lines 1-2
                                         "parameters:\n"     // 3
                                         "  sigma: 0.5\n"    // 4
                                         "robots: 3\n",      // 5
                                     "room.yaml");
  EXPECT_THAT(msg, StartsWith("1 problem in room.yaml"));
  EXPECT_THAT(msg, HasSubstr("room.yaml:5: robots: unknown key"));
  EXPECT_THAT(msg, HasSubstr("known: camera, parameters, region"));
}

TEST(ParseScenarioTest, UnknownNestedKey) {
  const std::string msg = ParseError(std::string(kRegion) +  // lines 1-2
                                     "camera:\n"             // 3
                                     "  width: 640\n"        // 4
                                     "  height: 480\n"       // 5
                                     "  fx: 600\n"           // 6
                                     "  fy: 600\n"           // 7
                                     "  focal: 600\n"        // 8
                                     "parameters:\n"         // 9
                                     "  sigmaa: 0.5\n");     // 10
  EXPECT_THAT(msg, StartsWith("2 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:8: camera.focal: unknown key"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:10: parameters.sigmaa: unknown key"));
  EXPECT_THAT(msg, HasSubstr("known: d_opt, sigma, threshold, view_angle"));
}

TEST(ParseScenarioTest, UnknownObstacleKey) {
  const std::string msg = ParseError(std::string(kRegion) +                       // 1-2
                                     "  obstacles:\n"                             // 3
                                     "    - polygon: [[1, 1], [2, 1], [2, 2]]\n"  // 4
                                     "      colour: red\n");                      // 5
  EXPECT_THAT(msg, HasSubstr("bad.yaml:5: region.obstacles[0].colour: unknown key"));
}

TEST(ParseScenarioTest, WrongType) {
  const std::string msg = ParseError(std::string(kRegion) +  // 1-2
                                     "parameters:\n"         // 3
                                     "  sigma: abc\n");      // 4
  EXPECT_THAT(msg, HasSubstr("bad.yaml:4: parameters.sigma: expected a number, got 'abc'"));
  const std::string width =
      ParseError(std::string(kRegion) + "camera: {width: 640.5, height: 480, fx: 600, fy: 600}\n");
  EXPECT_THAT(width, HasSubstr("bad.yaml:3: camera.width: expected an integer, got '640.5'"));
  const std::string vertex = ParseError("region:\n  boundary: [[0, 0], [4, x], [4, 3]]\n");
  EXPECT_THAT(vertex, HasSubstr("bad.yaml:2: region.boundary[1]: expected [x, y] in metres"));
  const std::string section = ParseError(std::string(kRegion) + "parameters: 3\n");
  EXPECT_THAT(section, HasSubstr("bad.yaml:3: parameters: expected a mapping"));
}

TEST(ParseScenarioTest, OutOfRange) {
  const std::string sigma = ParseError(std::string(kRegion) + "parameters:\n  sigma: -1\n");
  EXPECT_THAT(sigma, HasSubstr("bad.yaml:4: parameters.sigma: must be > 0, got -1"));
  const std::string threshold = ParseError(std::string(kRegion) + "parameters:\n  threshold: 2\n");
  EXPECT_THAT(threshold, HasSubstr("bad.yaml:4: parameters.threshold: must be in [0, 1], got 2"));
  const std::string d_opt = ParseError(std::string(kRegion) + "parameters:\n  d_opt: 0\n");
  EXPECT_THAT(d_opt, HasSubstr("bad.yaml:4: parameters.d_opt: must be > 0, got 0"));
  const std::string nan = ParseError(std::string(kRegion) + "parameters:\n  view_angle: .nan\n");
  EXPECT_THAT(nan, HasSubstr("bad.yaml:4: parameters.view_angle: must be finite"));
  const std::string height = ParseError(std::string(kRegion) +
                                        "  obstacles:\n"
                                        "    - polygon: [[1, 1], [2, 1], [2, 2]]\n"
                                        "      height: -0.5\n");
  EXPECT_THAT(height, HasSubstr("bad.yaml:5: region.obstacles[0].height: must be > 0, got -0.5"));
  const std::string cx = ParseError(std::string(kRegion) +
                                    "camera: {width: 640, height: 480, fx: 600, fy: 600, "
                                    "cx: 700}\n");
  EXPECT_THAT(cx, HasSubstr("bad.yaml:3: camera: camera cx is 700 px for width 640"));
  // The ends of the range are accepted.
  const Scenario edge =
      ParseScenario(std::string(kRegion) + "parameters: {threshold: 1, view_angle: -3.5}\n", "e");
  EXPECT_NEAR(edge.parameters.threshold, 1.0, kTol);
  EXPECT_NEAR(edge.parameters.evaluation.view_angle, -3.5, kTol);
}

TEST(ParseScenarioTest, NonSimpleObstaclePolygon) {
  const std::string msg = ParseError(std::string(kRegion) +                                   // 1-2
                                     "  obstacles:\n"                                         // 3
                                     "    - polygon: [[1, 1], [3, 2], [3, 1], [1, 1.5]]\n");  // 4
  EXPECT_THAT(msg, HasSubstr("bad.yaml:4: region.obstacles[0].polygon: "));
  EXPECT_THAT(msg, HasSubstr("edges 1 and 3 intersect"));
  const std::string two = ParseError(std::string(kRegion) +
                                     "  obstacles:\n"
                                     "    - polygon: [[1, 1], [2, 1]]\n");
  EXPECT_THAT(two, HasSubstr("bad.yaml:4: region.obstacles[0].polygon: "));
  EXPECT_THAT(two, HasSubstr("has 2 vertices"));
}

TEST(ParseScenarioTest, ObstacleOutsideBoundary) {
  const std::string msg = ParseError(std::string(kRegion) +                               // 1-2
                                     "  obstacles:\n"                                     // 3
                                     "    - polygon: [[1, 1], [2, 1], [2, 2]]\n"          // 4
                                     "    - polygon: [[3.5, 1], [4.5, 1], [4.5, 2]]\n");  // 5
  EXPECT_THAT(msg, StartsWith("1 problem in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:5: region.obstacles[1].polygon: a vertex lies outside "
                             "region.boundary"));
}

TEST(ParseScenarioTest, ObstacleBridgingNotchOfNonConvexBoundary) {
  // A U-shaped room; the obstacle's vertices are in the two arms, its edges cross the notch.
  const std::string msg = ParseError(
      "region:\n"
      "  boundary: [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]\n"
      "  obstacles:\n"
      "    - polygon: [[0.5, 2], [2.5, 2], [2.5, 2.5], [0.5, 2.5]]\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml:4: region.obstacles[0].polygon: an edge passes outside "
                             "region.boundary"));
}

TEST(ParseScenarioTest, MissingRegion) {
  const std::string msg = ParseError("parameters:\n  sigma: 0.5\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml:1: region: missing"));
  const std::string boundary = ParseError("region:\n  obstacles: []\n");
  EXPECT_THAT(boundary, HasSubstr("bad.yaml:2: region.boundary: missing"));
  const std::string empty = ParseError("");
  EXPECT_THAT(empty, HasSubstr("bad.yaml: (document): expected a mapping"));
}

TEST(ParseScenarioTest, MissingCameraKeys) {
  const std::string msg = ParseError(std::string(kRegion) + "camera:\n  width: 640\n  fx: 600\n");
  EXPECT_THAT(msg, StartsWith("2 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:4: camera.height: missing"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:4: camera.fy: missing"));
}

TEST(ParseScenarioTest, YamlSyntaxErrorReportsLine) {
  const std::string msg = ParseError(std::string(kRegion) +  // 1-2
                                         "parameters:\n"     // 3
                                         "  sigma: [0.5\n"   // 4
                                         "  d_opt: 2\n",     // 5
                                     "syntax.yaml");
  EXPECT_THAT(msg, HasSubstr("YAML syntax error"));
  // yaml-cpp reports an unclosed flow sequence where it gives up (line 5, at the end).
  EXPECT_THAT(msg, HasSubstr("syntax.yaml:5: "));
  const std::string indent =
      ParseError("region:\n  boundary: [[0, 0], [1, 0], [1, 1]]\n bad: - x\n", "indent.yaml");
  EXPECT_THAT(indent, HasSubstr("indent.yaml:3: YAML syntax error"));
}

TEST(ParseScenarioTest, DuplicateAndNonScalarKeys) {
  const std::string msg = ParseError(std::string(kRegion) +  // 1-2
                                     "parameters:\n"         // 3
                                     "  sigma: 0.5\n"        // 4
                                     "  sigma: 0.7\n"        // 5
                                     "[1, 2]: 3\n");         // 6
  EXPECT_THAT(msg, StartsWith("2 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:5: parameters.sigma: duplicate key"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:6: (document): expected a plain key, got '[1, 2]'"));
}

TEST(ParseScenarioTest, SeveralProblemsAllListed) {
  const std::string msg = ParseError(
      "region:\n"                                            // 1
      "  boundary: [[0, 0], [4, 0], [4, 3], [0, 3]]\n"       // 2
      "  obstacles:\n"                                       // 3
      "    - polygon: [[1, 1], [3, 2], [3, 1], [1, 1.5]]\n"  // 4 bow-tie
      "    - polygon: [[3.5, 1], [4.5, 1], [4.5, 2]]\n"      // 5 outside
      "      height: 0\n"                                    // 6 out of range
      "camera:\n"                                            // 7
      "  width: 640\n"                                       // 8
      "  height: 480\n"                                      // 9
      "  fx: -600\n"                                         // 10 out of range
      "  fy: 600\n"                                          // 11
      "  lens: wide\n"                                       // 12 unknown
      "parameters:\n"                                        // 13
      "  sigma: abc\n"                                       // 14 wrong type
      "  threshold: 2\n"                                     // 15 out of range
      "trajectories: []\n",                                  // 16 unknown
      "many.yaml");
  EXPECT_THAT(msg, StartsWith("8 problems in many.yaml\n"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:16: trajectories: unknown key"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:4: region.obstacles[0].polygon: "));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:6: region.obstacles[1].height: must be > 0, got 0"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:5: region.obstacles[1].polygon: a vertex lies"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:12: camera.lens: unknown key"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:10: camera.fx: must be > 0, got -600"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:14: parameters.sigma: expected a number, got 'abc'"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:15: parameters.threshold: must be in [0, 1], got 2"));
  // The summary, then one line per problem: 9 lines, 8 line breaks.
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 8);
}

TEST(LoadScenarioTest, MissingFileNamesPath) {
  const std::string path = "/nonexistent/vantage/no_such_scenario.yaml";
  try {
    LoadScenario(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(path));
    EXPECT_THAT(std::string(e.what()), HasSubstr("cannot be read"));
  }
}

TEST(LoadScenarioTest, ShippedObstaclesExample) {
  const std::string path = VANTAGE_SOURCE_DIR "/data/placement/obstacles.yaml";
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.source, path);

  // The 10 m x 8 m room.
  const Box2 room = BoundingBox(s.region.boundary);
  EXPECT_NEAR(room.min.x(), -5.0, kTol);
  EXPECT_NEAR(room.min.y(), -4.0, kTol);
  EXPECT_NEAR(room.max.x(), 5.0, kTol);
  EXPECT_NEAR(room.max.y(), 4.0, kTol);
  EXPECT_NEAR(SignedArea(s.region.boundary), 80.0, kTol);

  // A 1 m pillar centred at (0, 2), a 2 m x 0.1 m wall segment and an L-shaped shelf.
  ASSERT_EQ(s.region.obstacles.size(), 3u);
  const Obstacle& pillar = s.region.obstacles[0];
  EXPECT_NEAR(pillar.bounds.center().x(), 0.0, kTol);
  EXPECT_NEAR(pillar.bounds.center().y(), 2.0, kTol);
  EXPECT_NEAR(pillar.bounds.width(), 1.0, kTol);
  EXPECT_NEAR(pillar.bounds.height(), 1.0, kTol);
  EXPECT_NEAR(pillar.height, 2.5, kTol);
  EXPECT_TRUE(pillar.convex);
  const Obstacle& wall = s.region.obstacles[1];
  EXPECT_NEAR(wall.bounds.width(), 2.0, kTol);
  EXPECT_NEAR(wall.bounds.height(), 0.1, 1e-9);
  EXPECT_NEAR(wall.height, 2.0, kTol);
  const Obstacle& shelf = s.region.obstacles[2];
  EXPECT_FALSE(shelf.convex);
  EXPECT_EQ(shelf.polygon.vertices.size(), 6u);
  EXPECT_NEAR(shelf.height, 1.8, kTol);

  // The pillar hides the frontal view of the target at the origin facing +y from 2 m...
  EXPECT_EQ(ObstacleAt(s.region, {0.0, 2.0}), 0);
  EXPECT_FALSE(HasLineOfSight(s.region, {0.0, 3.5}, {0.0, 0.0}));
  // ...and the targets of the example command stand in free space.
  EXPECT_TRUE(IsFree(s.region, {0.0, 0.0}));
  EXPECT_TRUE(IsFree(s.region, {1.5, 0.5}));

  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->width, 640);
  EXPECT_EQ(s.camera->height, 480);
  EXPECT_NEAR(s.camera->fx, 600.0, kTol);
  EXPECT_NEAR(s.camera->fy, 600.0, kTol);
  EXPECT_NEAR(s.camera->cx, 319.5, kTol);
  EXPECT_NEAR(s.camera->cy, 239.5, kTol);
  EXPECT_NEAR(s.parameters.evaluation.d_opt, 2.0, kTol);
  EXPECT_NEAR(s.parameters.evaluation.sigma, 0.4, kTol);
  EXPECT_NEAR(s.parameters.evaluation.view_angle, 0.0, kTol);
  EXPECT_NEAR(s.parameters.threshold, 0.5, kTol);
}

}  // namespace
}  // namespace vantage
