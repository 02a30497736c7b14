// Tests of scenario files (src/scenario.cc, docs/scenario.md): parsing, defaults and the
// error messages, "<source>:<line>: <key path>: <problem>", all problems in one InputError.

#include "vantage/io/scenario_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/core/geometry.h"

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
                                         "cameras: 3\n",     // 5
                                     "room.yaml");
  EXPECT_THAT(msg, StartsWith("1 problem in room.yaml"));
  EXPECT_THAT(msg, HasSubstr("room.yaml:5: cameras: unknown key"));
  EXPECT_THAT(
      msg,
      HasSubstr("known: camera, degradations, localization, parameters, region, robots, targets"));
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
  EXPECT_THAT(
      msg, HasSubstr("known: d_opt, duration, period, rate, seed, sigma, threshold, view_angle"));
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
  EXPECT_THAT(sigma, HasSubstr("bad.yaml:4: parameters.sigma: must be in [0.01, 100] m, got -1"));
  const std::string threshold = ParseError(std::string(kRegion) + "parameters:\n  threshold: 2\n");
  EXPECT_THAT(threshold, HasSubstr("bad.yaml:4: parameters.threshold: must be in [0, 1], got 2"));
  const std::string d_opt = ParseError(std::string(kRegion) + "parameters:\n  d_opt: 0\n");
  EXPECT_THAT(d_opt, HasSubstr("bad.yaml:4: parameters.d_opt: must be in [0.05, 100] m, got 0"));
  const std::string nan = ParseError(std::string(kRegion) + "parameters:\n  view_angle: .nan\n");
  EXPECT_THAT(nan, HasSubstr("bad.yaml:4: parameters.view_angle: expected a number, got '.nan'"));
  const std::string height = ParseError(std::string(kRegion) +
                                        "  obstacles:\n"
                                        "    - polygon: [[1, 1], [2, 1], [2, 2]]\n"
                                        "      height: -0.5\n");
  EXPECT_THAT(
      height,
      HasSubstr("bad.yaml:5: region.obstacles[0].height: must be in [0.001, 100] m, got -0.5"));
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

TEST(ParseScenarioTest, NumbersAreDecimal) {
  // yaml-cpp reads 0x267 as 615 and 0o17 as 15: in a scenario those are typing mistakes.
  EXPECT_THAT(ParseError(std::string(kRegion) + "parameters:\n  d_opt: 0x2\n"),
              HasSubstr("bad.yaml:4: parameters.d_opt: expected a number, got '0x2'"));
  EXPECT_THAT(ParseError(std::string(kRegion) + "parameters:\n  seed: 0x10\n"),
              HasSubstr("bad.yaml:4: parameters.seed: expected an integer, got '0x10'"));
  EXPECT_THAT(ParseError("region:\n  boundary: [[0, 0], [0x4, 0], [4, 3], [0, 3]]\n"),
              HasSubstr("region.boundary[1]: expected [x, y] in metres"));
  const Scenario ok = ParseScenario(
      std::string(kRegion) + "parameters: {d_opt: 2., sigma: .5, threshold: 5e-1, seed: +7}\n",
      "ok.yaml");
  EXPECT_NEAR(ok.parameters.evaluation.d_opt, 2.0, kTol);
  EXPECT_NEAR(ok.parameters.evaluation.sigma, 0.5, kTol);
  EXPECT_NEAR(ok.parameters.threshold, 0.5, kTol);
  EXPECT_EQ(ok.parameters.seed, 7u);
}

TEST(ParseScenarioTest, SizesAndRatesAreBounded) {
  // Counted before anything is read or allocated for them.
  std::string boundary = "region:\n  boundary: [";
  for (int i = 0; i < 600; ++i) {
    const double a = 2.0 * M_PI * i / 600;
    boundary += (i ? ", [" : "[") + std::to_string(5 * std::cos(a)) + ", " +
                std::to_string(5 * std::sin(a)) + "]";
  }
  boundary += "]\n";
  EXPECT_THAT(ParseError(boundary),
              HasSubstr("bad.yaml:2: region: has 600 vertices, at most 512 (docs/limits.md)"));
  std::string targets = std::string(kRegion) + "targets:\n";
  for (int i = 0; i < 300; ++i) targets += "  - {id: " + std::to_string(i) + "}\n";
  EXPECT_THAT(ParseError(targets),
              HasSubstr("bad.yaml:4: targets: has 300 entries, at most 256 (docs/limits.md)"));
  std::string entrances =
      std::string(kRegion).substr(0, std::string(kRegion).size() - 1) + "\n  entrances: [";
  for (int i = 0; i < 600; ++i) entrances += (i ? ", " : "") + std::string("[[0, 0], [1, 0]]");
  entrances += "]\n";
  EXPECT_THAT(ParseError(entrances),
              HasSubstr("region.entrances: has 600 entrances, at most 512 (docs/limits.md)"));
  std::string points;
  for (int i = 0; i < 5000; ++i) points += (i ? ", " : "") + std::string("[1, 1]");
  EXPECT_THAT(ParseError(std::string(kRegion) +
                         "targets:\n  - id: 1\n    tags: {front: 0}\n    trajectory: {type: "
                         "waypoints, start: [1, 1], speed: 1, points: [" +
                         points + "]}\n"),
              HasSubstr("targets[0].trajectory.points: has 5000 points, at most 4096"));
  // A decision period shorter than a step, a run of more steps than the limit.
  EXPECT_THAT(ParseError(std::string(kRegion) + "parameters: {rate: 30, period: 1e-9}\n"),
              HasSubstr("parameters.period: must be >= 1 / parameters.rate = 0.0333333 s"));
  EXPECT_THAT(ParseError(std::string(kRegion) + "parameters: {rate: 1000, duration: 86400}\n"),
              HasSubstr("parameters.duration: times parameters.rate is more than 8640000 steps"));
  EXPECT_THAT(ParseError(std::string(kRegion) + "parameters: {sigma: 1e-308}\n"),
              HasSubstr("parameters.sigma: must be in [0.01, 100] m, got 1e-308"));
  EXPECT_THAT(ParseError(std::string(kRegion) + "parameters: {rate: 1e9}\n"),
              HasSubstr("parameters.rate: must be in [1, 1000] Hz, got 1e9"));
  EXPECT_THAT(ParseError(std::string(kRegion) + "degradations: {defocus_sigma_px: 5000}\n"),
              HasSubstr("degradations.defocus_sigma_px: must be in [0, 50] px, got 5000"));
  EXPECT_THAT(
      ParseError(std::string(kRegion) + "camera: {width: 100000, height: 480, fx: 600, fy: 600}\n"),
      HasSubstr("bad.yaml:3: camera.width: must be <= 16384, got 100000"));
  EXPECT_THAT(ParseError(std::string(kRegion) +
                         "camera: {width: 16000, height: 16000, fx: 600, fy: 600}\n"),
              HasSubstr("camera is 16000 x 16000 px, more than 40000000 pixels"));
}

TEST(ParseScenarioTest, ManyProblemsAreListedUpToACap) {
  std::string yaml = std::string(kRegion) + "targets:\n";
  for (int i = 0; i < 30; ++i) yaml += "  - {id: " + std::to_string(i) + ", colour: red}\n";
  const std::string message = ParseError(yaml);
  // Three each (the unknown key, no tags, no trajectory): 20 listed, 70 counted.
  EXPECT_THAT(message, ::testing::StartsWith("90 problems in bad.yaml"));
  EXPECT_THAT(message, ::testing::EndsWith("\n  and 70 more"));
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 21);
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
  EXPECT_THAT(
      msg,
      HasSubstr("\n  many.yaml:6: region.obstacles[1].height: must be in [0.001, 100] m, got 0"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:5: region.obstacles[1].polygon: a vertex lies"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:12: camera.lens: unknown key"));
  EXPECT_THAT(msg, HasSubstr("\n  many.yaml:10: camera.fx: must be in [1, 1e+06] px, got -600"));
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
    EXPECT_THAT(std::string(e.what()), HasSubstr("does not exist"));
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

// --- The simulator's sections ----------------------------------------------------------------

// A 6 m x 4 m room with a box obstacle at x in [2, 3], y in [1, 2] and a door in the left wall;
// line numbers below count from line 1 = "region:".
const char* const kRoom =
    "region:\n"                                          // 1
    "  boundary: [[0, 0], [6, 0], [6, 4], [0, 4]]\n"     // 2
    "  obstacles:\n"                                     // 3
    "    - polygon: [[2, 1], [3, 1], [3, 2], [2, 2]]\n"  // 4
    "  entrances:\n"                                     // 5
    "    - [[0, 1], [0, 3]]\n";                          // 6

TEST(ParseScenarioTest, SimulatorSectionsParseEveryValue) {
  const Scenario s = ParseScenario(
      std::string(kRoom) +
          "  wall_height: 3.0\n"
          "camera: {width: 320, height: 240, fx: 300, fy: 300, frame_rate: 15}\n"
          "parameters: {period: 0.5, rate: 20, duration: 12.5, seed: 4294967295}\n"
          "degradations: {noise_sigma: 2.5, defocus_sigma_px: 1.25, exposure_time: 0.02, "
          "gain: 1.5}\n"
          "targets:\n"
          "  - id: 5\n"
          "    body: {shape: cylinder, width: 0.6, height: 1.8}\n"
          "    tags: {family: tagStandard41h12, size: 0.25, height: 1.0, front: 11, back: 12,\n"
          "           left: 13, right: 2114}\n"
          "    trajectory: {type: random, start: [1, 3], speed: 0.7, heading: -1.25,\n"
          "                 manoeuvre_index: 0.35}\n"
          "    facing: 0.5\n"
          "  - id: -2\n"
          "    tags: {front: 0}\n"
          "    trajectory: {type: waypoints, start: [0.5, 0.5], points: [[1.5, 0.5], [1.5, 3.5]],\n"
          "                 speeds: [0.25, 0.5]}\n"
          "robots:\n"
          "  - id: 3\n"
          "    start: [5, 3, -1.5]\n"
          "    kinematics: unicycle\n"
          "    max_speed: 0.4\n"
          "    max_acceleration: 0.75\n"
          "    max_turn_rate: 1.25\n"
          "    mount_height: 0.8\n"
          "    pan: {start: -0.5, min: -1.0, max: 2.0, max_rate: 0.9}\n"
          "    battery: {capacity: 1000, charge: 750, per_metre: 12, per_radian: 0.25,\n"
          "              idle_power: 0.1, camera_power: 0.75}\n",
      "sim.yaml");
  EXPECT_NEAR(s.wall_height, 3.0, kTol);
  ASSERT_EQ(s.entrances.size(), 1u);
  EXPECT_NEAR(s.entrances[0].first.y(), 1.0, kTol);
  EXPECT_NEAR(s.entrances[0].second.y(), 3.0, kTol);
  EXPECT_NEAR(s.frame_rate, 15.0, kTol);
  EXPECT_NEAR(s.parameters.period, 0.5, kTol);
  EXPECT_NEAR(s.parameters.rate, 20.0, kTol);
  EXPECT_NEAR(s.parameters.duration, 12.5, kTol);
  EXPECT_EQ(s.parameters.seed, 4294967295u);
  EXPECT_NEAR(s.degradations.noise_sigma, 2.5, kTol);
  EXPECT_NEAR(s.degradations.defocus_sigma_px, 1.25, kTol);
  EXPECT_NEAR(s.degradations.exposure_time, 0.02, kTol);
  EXPECT_NEAR(s.degradations.gain, 1.5, kTol);

  ASSERT_EQ(s.targets.size(), 2u);
  const TargetSpec& person = s.targets[0];
  EXPECT_EQ(person.id, 5);
  EXPECT_EQ(person.body.shape, BodyShape::kCylinder);
  EXPECT_NEAR(person.body.width, 0.6, kTol);
  EXPECT_NEAR(person.body.height, 1.8, kTol);
  EXPECT_EQ(person.body.family, "tagStandard41h12");
  ASSERT_EQ(person.body.tags.size(), 4u);
  EXPECT_EQ(person.body.tags[0].face, Face::kFront);
  EXPECT_EQ(person.body.tags[0].id, 11);
  EXPECT_EQ(person.body.tags[1].face, Face::kBack);
  EXPECT_EQ(person.body.tags[1].id, 12);
  EXPECT_EQ(person.body.tags[2].face, Face::kLeft);
  EXPECT_EQ(person.body.tags[3].face, Face::kRight);
  EXPECT_EQ(person.body.tags[3].id, 2114);
  EXPECT_NEAR(person.body.tags[2].size, 0.25, kTol);
  EXPECT_NEAR(person.body.tags[2].center_height, 1.0, kTol);
  EXPECT_EQ(person.trajectory.kind, TrajectoryKind::kRandom);
  EXPECT_NEAR(person.trajectory.start.x(), 1.0, kTol);
  EXPECT_NEAR(person.trajectory.speed, 0.7, kTol);
  EXPECT_NEAR(person.trajectory.heading, -1.25, kTol);
  EXPECT_NEAR(person.trajectory.manoeuvre_index, 0.35, kTol);
  ASSERT_TRUE(person.trajectory.facing.has_value());
  EXPECT_NEAR(*person.trajectory.facing, 0.5, kTol);

  const TargetSpec& walker = s.targets[1];
  EXPECT_EQ(walker.id, -2);
  EXPECT_EQ(walker.body.shape, BodyShape::kBox);  // defaults
  EXPECT_NEAR(walker.body.length, 0.3, kTol);
  EXPECT_EQ(walker.body.family, "tag36h11");
  ASSERT_EQ(walker.body.tags.size(), 1u);
  EXPECT_NEAR(walker.body.tags[0].size, 0.2, kTol);
  EXPECT_NEAR(walker.body.tags[0].center_height, 1.2, kTol);
  EXPECT_EQ(walker.trajectory.kind, TrajectoryKind::kWaypoints);
  ASSERT_EQ(walker.trajectory.waypoints.size(), 2u);
  EXPECT_NEAR(walker.trajectory.waypoints[1].y(), 3.5, kTol);
  ASSERT_EQ(walker.trajectory.speeds.size(), 2u);
  EXPECT_NEAR(walker.trajectory.speeds[0], 0.25, kTol);
  EXPECT_FALSE(walker.trajectory.facing.has_value());

  ASSERT_EQ(s.robots.size(), 1u);
  const RobotSpec& r = s.robots[0];
  EXPECT_EQ(r.id, 3);
  EXPECT_NEAR(r.start.x, 5.0, kTol);
  EXPECT_NEAR(r.start.theta, -1.5, kTol);
  EXPECT_EQ(r.kinematics, Kinematics::kUnicycle);
  EXPECT_NEAR(r.max_speed, 0.4, kTol);
  EXPECT_NEAR(r.max_acceleration, 0.75, kTol);
  EXPECT_NEAR(r.max_turn_rate, 1.25, kTol);
  EXPECT_NEAR(r.mount_height, 0.8, kTol);
  EXPECT_NEAR(r.pan_start, -0.5, kTol);
  EXPECT_NEAR(r.pan_min, -1.0, kTol);
  EXPECT_NEAR(r.pan_max, 2.0, kTol);
  EXPECT_NEAR(r.pan_max_rate, 0.9, kTol);
  EXPECT_NEAR(r.energy.capacity, 1000.0, kTol);
  EXPECT_NEAR(r.charge, 750.0, kTol);
  EXPECT_NEAR(r.energy.per_metre, 12.0, kTol);
  EXPECT_NEAR(r.energy.per_radian, 0.25, kTol);
  EXPECT_NEAR(r.energy.idle_power, 0.1, kTol);
  EXPECT_NEAR(r.energy.camera_power, 0.75, kTol);
}

TEST(ParseScenarioTest, SimulatorSectionsDefaults) {
  const Scenario s = ParseScenario(std::string(kRoom) +
                                       "targets:\n"
                                       "  - {id: 1, tags: {front: 3}, trajectory: {type: "
                                       "constant_velocity, start: [1, 1], velocity: [0, 0]}}\n"
                                       "robots:\n"
                                       "  - {id: 1, start: [5, 1, 0]}\n",
                                   "d.yaml");
  EXPECT_NEAR(s.wall_height, 2.5, kTol);
  EXPECT_NEAR(s.frame_rate, 30.0, kTol);
  EXPECT_NEAR(s.parameters.period, 1.0, kTol);
  EXPECT_NEAR(s.parameters.rate, 30.0, kTol);
  EXPECT_NEAR(s.parameters.duration, 20.0, kTol);
  EXPECT_EQ(s.parameters.seed, 1u);
  EXPECT_EQ(s.degradations.noise_sigma, 0.0);
  EXPECT_EQ(s.degradations.defocus_sigma_px, 0.0);
  EXPECT_EQ(s.degradations.exposure_time, 0.0);
  EXPECT_EQ(s.degradations.gain, 1.0);
  ASSERT_EQ(s.targets.size(), 1u);
  EXPECT_EQ(s.targets[0].trajectory.kind, TrajectoryKind::kConstantVelocity);
  EXPECT_EQ(s.targets[0].body.tags[0].id, 3);
  ASSERT_EQ(s.robots.size(), 1u);
  const RobotSpec r = s.robots[0];
  const RobotSpec defaults;
  EXPECT_EQ(r.kinematics, Kinematics::kHolonomic);
  EXPECT_EQ(r.max_speed, defaults.max_speed);
  EXPECT_EQ(r.max_acceleration, defaults.max_acceleration);
  EXPECT_EQ(r.pan_min, defaults.pan_min);
  EXPECT_EQ(r.pan_max, defaults.pan_max);
  EXPECT_EQ(r.mount_height, defaults.mount_height);
  EXPECT_LT(r.charge, 0.0);  // full
  EXPECT_EQ(r.energy.capacity, EnergyModel().capacity);
  // A scenario without the new sections has no targets or robots.
  const Scenario bare = ParseScenario(kRegion, "r.yaml");
  EXPECT_TRUE(bare.targets.empty());
  EXPECT_TRUE(bare.robots.empty());
  EXPECT_TRUE(bare.entrances.empty());
}

TEST(ParseScenarioTest, EntrancesLieAlongTheBoundary) {
  const std::string msg = ParseError(
      "region:\n"                                       // 1
      "  boundary: [[0, 0], [6, 0], [6, 4], [0, 4]]\n"  // 2
      "  entrances:\n"                                  // 3
      "    - [[0, 1], [0.5, 2]]\n"                      // 4 off the boundary
      "    - [[3, 0], [3, 0]]\n"                        // 5 zero length
      "    - [[0, 3], [2, 4]]\n"                        // 6 across a corner
      "    - [[1, 0], [2]]\n"                           // 7 not a point
      "    - [[6, 0.5], [6.0000001, 3]]\n"              // 8 within 1e-6 m: fine
      "  wall_height: 0\n");                            // 9
  EXPECT_THAT(msg, StartsWith("5 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:4: region.entrances[0][1]: (0.5, 2) is 0.5 m from "
                             "region.boundary"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:5: region.entrances[1]: has zero length"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:6: region.entrances[2]: its ends lie on different edges"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:7: region.entrances[3][1]: expected [x, y] in metres"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:9: region.wall_height: must be in [0.001, 100] m, got 0"));
}

TEST(ParseScenarioTest, ParameterAndDegradationRanges) {
  const std::string msg =
      ParseError(std::string(kRegion) +                                                  // 1-2
                 "camera: {width: 640, height: 480, fx: 600, fy: 600, frame_rate: 0}\n"  // 3
                 "parameters:\n"                                                         // 4
                 "  period: 0\n"                                                         // 5
                 "  rate: -30\n"                                                         // 6
                 "  duration: abc\n"                                                     // 7
                 "  seed: -1\n"                                                          // 8
                 "degradations:\n"                                                       // 9
                 "  noise_sigma: -2\n"                                                   // 10
                 "  defocus_sigma_px: -0.5\n"                                            // 11
                 "  gain: 0\n"                                                           // 12
                 "  blur: 3\n");                                                         // 13
  EXPECT_THAT(msg, StartsWith("9 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:3: camera.frame_rate: must be in [0.01, 1000] Hz, got 0"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:5: parameters.period: must be in (0, 3600] s, got 0"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:6: parameters.rate: must be in [1, 1000] Hz, got -30"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:7: parameters.duration: expected a number, got 'abc'"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:8: parameters.seed: must be >= 0, got -1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:13: degradations.blur: unknown key (known: "
                             "defocus_sigma_px, exposure_time, gain, noise_sigma)"));
  EXPECT_THAT(
      msg,
      HasSubstr("bad.yaml:10: degradations.noise_sigma: must be in [0, 255] grey levels, got -2"));
  EXPECT_THAT(
      msg,
      HasSubstr("bad.yaml:11: degradations.defocus_sigma_px: must be in [0, 50] px, got -0.5"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: degradations.gain: must be in (0, 100], got 0"));
  const std::string seed = ParseError(std::string(kRegion) + "parameters: {seed: 4294967296}\n");
  EXPECT_THAT(seed, HasSubstr("bad.yaml:3: parameters.seed: must be <= 4294967295"));
  const std::string real = ParseError(std::string(kRegion) + "parameters: {seed: 1.5}\n");
  EXPECT_THAT(real, HasSubstr("bad.yaml:3: parameters.seed: expected an integer, got '1.5'"));
  // The exposure cannot outlast a frame.
  const std::string exposure =
      ParseError(std::string(kRegion) + "degradations: {exposure_time: 0.05}\n");
  EXPECT_THAT(exposure, HasSubstr("bad.yaml:3: degradations.exposure_time: must be <= 1 / "
                                  "camera.frame_rate = 0.0333333 s, got 0.05"));
}

TEST(ParseScenarioTest, TargetProblems) {
  const std::string msg = ParseError(
      std::string(kRoom) +                                                                // 1-6
      "targets:\n"                                                                        // 7
      "  - id: 1\n"                                                                       // 8
      "    body: {shape: cone, colour: red}\n"                                            // 9
      "    tags: {family: tag99h1, front: 0}\n"                                           // 10
      "    trajectory: {type: constant_velocity, start: [2.5, 1.5], velocity: [0, 0]}\n"  // 11
      "  - id: 1\n"                                                                       // 12
      "    tags: {back: 3, front: 600}\n"                                                 // 13
      "    trajectory: {type: walk, start: [7, 1]}\n"                                     // 14
      "    facing: north\n"                                                               // 15
      "  - tags: {front: 4, left: 4}\n"                                                   // 16
      "    trajectory: {type: random, start: [1, 3], velocity: [1, 0]}\n");               // 17
  EXPECT_THAT(msg, StartsWith("13 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:9: targets[0].body.colour: unknown key"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:9: targets[0].body.shape: expected one of box, cylinder, "
                             "got 'cone'"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:10: targets[0].tags.family: expected one of tag36h11, "
                             "tag25h9, tag16h5, tagCircle21h7, tagCircle49h12, tagStandard41h12, "
                             "tagStandard52h13, tagCustom48h12, got 'tag99h1'"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:11: targets[0].trajectory.start: (2.5, 1.5) lies in "
                             "region.obstacles[0] or on its edge"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: targets[1].id: duplicate target id 1 (also "
                             "targets[0])"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:13: targets[1].tags.front: must be <= 586 (tag36h11 has "
                             "587 tags), got 600"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: targets[1].trajectory.type: expected one of "
                             "constant_velocity, waypoints, random, got 'walk'"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: targets[1].trajectory.start: (7, 1) lies outside "
                             "region.boundary"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:15: targets[1].facing: expected a number, got 'north'"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:16: targets[2].id: missing"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:16: targets[2].tags.left: tag36h11 id 4 is already used "
                             "by targets[2].tags.front"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:17: targets[2].trajectory.velocity: unknown key"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:17: targets[2].trajectory.speed: missing"));
  // A random trajectory knows no velocity, and needs a speed.
  const std::string random =
      ParseError(std::string(kRoom) +
                 "targets:\n"                                                             // 7
                 "  - id: 1\n"                                                            // 8
                 "    tags: {front: 0}\n"                                                 // 9
                 "    trajectory: {type: random, start: [1, 3], velocity: [1, 0],\n"      // 10
                 "                 manoeuvre_index: -0.1}\n"                              // 11
                 "  - {id: 2, trajectory: {type: constant_velocity, start: [1, 3]}}\n");  // 12
  EXPECT_THAT(random, StartsWith("5 problems in bad.yaml"));
  EXPECT_THAT(random,
              HasSubstr("bad.yaml:10: targets[0].trajectory.velocity: unknown key "
                        "(known: enter_time, heading, manoeuvre_index, speed, start, type)"));
  EXPECT_THAT(random, HasSubstr("bad.yaml:10: targets[0].trajectory.speed: missing"));
  EXPECT_THAT(random,
              HasSubstr("bad.yaml:11: targets[0].trajectory.manoeuvre_index: must be in [0, 100] "
                        "rad/s^0.5, got -0.1"));
  EXPECT_THAT(random, HasSubstr("bad.yaml:12: targets[1].tags: missing"));
  EXPECT_THAT(random, HasSubstr("bad.yaml:12: targets[1].trajectory.velocity: missing"));
  const std::string front = ParseError(std::string(kRoom) +
                                       "targets:\n"
                                       "  - id: 1\n"
                                       "    tags: {back: 0}\n"  // 9
                                       "    trajectory: {type: random, start: [1, 3], speed: 0}\n");
  EXPECT_THAT(front, HasSubstr("bad.yaml:9: targets[0].tags.front: missing"));
  EXPECT_THAT(
      front, HasSubstr("bad.yaml:10: targets[0].trajectory.speed: must be in (0, 100] m/s, got 0"));
}

TEST(ParseScenarioTest, TagsMustFitOnTheirFaces) {
  const std::string msg =
      ParseError(std::string(kRoom) +                                           // 1-6
                 "targets:\n"                                                   // 7
                 "  - id: 1\n"                                                  // 8
                 "    body: {length: 0.2, width: 0.5, height: 1.0}\n"           // 9
                 "    tags: {size: 0.2, height: 0.9, front: 0, left: 1}\n"      // 10
                 "    trajectory: {type: random, start: [1, 3], speed: 1}\n"    // 11
                 "  - id: 2\n"                                                  // 12
                 "    body: {shape: cylinder, length: 0.3, width: 0.3}\n"       // 13
                 "    tags: {family: tagStandard41h12, size: 0.2, front: 2}\n"  // 14
                 "    trajectory: {type: random, start: [1, 3], speed: 1}\n");  // 15
  EXPECT_THAT(msg, StartsWith("4 problems in bad.yaml"));
  // tag36h11: 10 cells printed for 8 across the black border.
  EXPECT_THAT(msg, HasSubstr("bad.yaml:10: targets[0].tags.size: a 0.2 m tag36h11 tag is 0.25 m "
                             "wide with its white border, wider than the 0.2 m left face"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:10: targets[0].tags.height: a 0.2 m tag36h11 tag is 0.25 "
                             "m wide with its white border, so centred at 0.9 m it spans 0.775 to "
                             "1.025 m, outside the body (0 to 1 m)"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:13: targets[1].body.length: not used by a cylinder"));
  // tagStandard41h12: 9 cells printed for 5 across the black border.
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: targets[1].tags.size: a 0.2 m tagStandard41h12 tag is "
                             "0.36 m wide with its white border, wider than the 0.3 m front face"));
  // The same tag fits a wider face, and the front face of a box is its width.
  EXPECT_NO_THROW(ParseScenario(std::string(kRoom) +
                                    "targets:\n"
                                    "  - id: 1\n"
                                    "    body: {length: 0.25, width: 0.25, height: 0.25}\n"
                                    "    tags: {size: 0.2, height: 0.125, front: 0, back: 1, "
                                    "left: 2, right: 3}\n"
                                    "    trajectory: {type: random, start: [1, 3], speed: 1}\n",
                                "fit.yaml"));
}

TEST(ParseScenarioTest, TrajectoriesMustStayClear) {
  const std::string msg = ParseError(
      std::string(kRoom) +                                                                  // 1-6
      "parameters: {duration: 10}\n"                                                        // 7
      "targets:\n"                                                                          // 8
      "  - id: 1\n"                                                                         // 9
      "    tags: {front: 0}\n"                                                              // 10
      "    trajectory: {type: constant_velocity, start: [1, 1.5], velocity: [0.5, 0]}\n"    // 11
      "  - id: 2\n"                                                                         // 12
      "    tags: {front: 1}\n"                                                              // 13
      "    trajectory: {type: constant_velocity, start: [4, 3], velocity: [0, 0.2]}\n"      // 14
      "  - id: 3\n"                                                                         // 15
      "    tags: {front: 2}\n"                                                              // 16
      "    trajectory:\n"                                                                   // 17
      "      type: waypoints\n"                                                             // 18
      "      start: [1, 0.5]\n"                                                             // 19
      "      points: [[1, 3], [1, 3], [4, 1.5], [7, 1]]\n"                                  // 20
      "      speeds: [1, 1]\n"                                                              // 21
      "  - id: 4\n"                                                                         // 22
      "    tags: {front: 3}\n"                                                              // 23
      "    trajectory: {type: waypoints, start: [1, 0.5], points: [[5, 0.5]], speed: 1,\n"  // 24
      "                 speeds: [1]}\n"                                                     // 25
      "  - id: 5\n"                                                                         // 26
      "    tags: {front: 4}\n"                                                              // 27
      "    trajectory: {type: waypoints, start: [1, 0.5], points: []}\n");                  // 28
  EXPECT_THAT(msg, StartsWith("9 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:11: targets[0].trajectory.velocity: the target meets "
                             "region.obstacles[0] at t = 2 s, (2, 1.5) (before "
                             "parameters.duration = 10 s)"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: targets[1].trajectory.velocity: the target leaves "
                             "region.boundary at t = 5 s, (4, 4), not through an entrance"));
  // A last point outside is allowed only beyond an entrance; this room has none.
  EXPECT_THAT(msg, HasSubstr("bad.yaml:20: targets[2].trajectory.points[3]: the last leg: the "
                             "target leaves region.boundary at (6, 1.16667), not through an "
                             "entrance"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:20: targets[2].trajectory.points[2]: the leg from (1, 3) "
                             "to (4, 1.5) meets an obstacle or leaves the region"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:21: targets[2].trajectory.speeds: has 2 speeds for 4 legs "
                             "(one per leg, or use speed)"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:25: targets[3].trajectory.speeds: give speed or speeds, "
                             "not both"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:28: targets[4].trajectory.points: expected a non-empty "
                             "list of [x, y] points"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:28: targets[4].trajectory.speed: missing (give speed, or "
                             "speeds: one per leg)"));
  // With every point inside, the legs are checked: a repeated point and a leg through the box.
  const std::string legs =
      ParseError(std::string(kRoom) +
                 "targets:\n"                                                      // 7
                 "  - id: 3\n"                                                     // 8
                 "    tags: {front: 2}\n"                                          // 9
                 "    trajectory: {type: waypoints, start: [1, 0.5], speed: 1,\n"  // 10
                 "                 points: [[1, 3], [1, 3], [4, 1.5]]}\n");        // 11
  EXPECT_THAT(legs, StartsWith("2 problems in bad.yaml"));
  EXPECT_THAT(legs, HasSubstr("bad.yaml:11: targets[0].trajectory.points[1]: (1, 3) repeats the "
                              "previous point (a leg of zero length)"));
  EXPECT_THAT(legs, HasSubstr("bad.yaml:11: targets[0].trajectory.points[2]: the leg from (1, 3) "
                              "to (4, 1.5) meets an obstacle or leaves the region"));
  // Leaving through the door is fine; and the check uses the scenario's duration.
  EXPECT_NO_THROW(ParseScenario(
      std::string(kRoom) +
          "targets:\n"
          "  - {id: 1, tags: {front: 0},\n"
          "     trajectory: {type: constant_velocity, start: [1, 2], velocity: [-0.5, 0]}}\n"
          "  - {id: 2, tags: {front: 1},\n"
          "     trajectory: {type: constant_velocity, start: [4, 3], velocity: [0, 0.2]}}\n"
          "parameters: {duration: 5}\n",
      "door.yaml"));
}

TEST(ParseScenarioTest, EnterTimeIsReadAndChecked) {
  // kRoom's door is the left wall's y in [1, 3].
  const Scenario s = ParseScenario(
      std::string(kRoom) +
          "targets:\n"
          "  - {id: 1, tags: {front: 0},\n"
          "     trajectory: {type: constant_velocity, start: [0, 2.5], velocity: [0.1, 0],\n"
          "                  enter_time: 2.5}}\n"
          "  - {id: 2, tags: {front: 1},\n"
          "     trajectory: {type: waypoints, start: [0, 1.5], points: [[1, 1.5]], speed: 1,\n"
          "                  enter_time: 7}}\n"
          "  - {id: 3, tags: {front: 2},\n"
          "     trajectory: {type: random, start: [1, 3], speed: 1, enter_time: 0.25}}\n"
          "  - {id: 4, tags: {front: 3},\n"
          "     trajectory: {type: random, start: [1, 3], speed: 1}}\n",
      "enter.yaml");
  ASSERT_EQ(s.targets.size(), 4u);
  EXPECT_NEAR(s.targets[0].trajectory.enter_time, 2.5, kTol);
  EXPECT_NEAR(s.targets[1].trajectory.enter_time, 7.0, kTol);
  EXPECT_NEAR(s.targets[2].trajectory.enter_time, 0.25, kTol);
  EXPECT_EQ(s.targets[3].trajectory.enter_time, 0.0);  // present from the start

  // Negative, or not a number: file, line and key.
  const std::string msg = ParseError(std::string(kRoom) +                                // 1-6
                                     "targets:\n"                                        // 7
                                     "  - id: 1\n"                                       // 8
                                     "    tags: {front: 0}\n"                            // 9
                                     "    trajectory:\n"                                 // 10
                                     "      type: random\n"                              // 11
                                     "      start: [1, 3]\n"                             // 12
                                     "      speed: 1\n"                                  // 13
                                     "      enter_time: -1\n"                            // 14
                                     "  - id: 2\n"                                       // 15
                                     "    tags: {front: 1}\n"                            // 16
                                     "    trajectory: {type: random, start: [1, 3],\n"   // 17
                                     "                 speed: 1, enter_time: soon}\n");  // 18
  EXPECT_THAT(msg, StartsWith("2 problems in bad.yaml"));
  EXPECT_THAT(
      msg,
      HasSubstr("bad.yaml:14: targets[0].trajectory.enter_time: must be in [0, 86400] s, got -1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:18: targets[1].trajectory.enter_time: expected a number, "
                             "got 'soon'"));
}

TEST(ParseScenarioTest, StraightPathsAreCheckedFromTheirEntry) {
  // 0.3 m/s along y = 3.5 from x = 0: over the whole 20 s it would leave through the right wall
  // at t = 20 s; entering at 5 s it gets only 4.5 m, inside.
  const std::string late =
      std::string(kRoom) +
      "targets:\n"
      "  - {id: 1, tags: {front: 0},\n"
      "     trajectory: {type: constant_velocity, start: [0.1, 3.5], velocity: [0.3, 0],\n"
      "                  enter_time: 5}}\n";
  const Scenario s = ParseScenario(late, "late.yaml");
  EXPECT_NEAR(s.targets[0].trajectory.enter_time, 5.0, kTol);
  std::string early = late;
  early.replace(early.find("enter_time: 5"), 13, "enter_time: 0");
  EXPECT_THAT(ParseError(early), HasSubstr("targets[0].trajectory.velocity: the target leaves "
                                           "region.boundary at t = 19.6667 s, (6, 3.5)"));
  // The time of a problem counts from the start of the run, not from the entry.
  const std::string msg = ParseError(
      std::string(kRoom) +                                                               // 1-6
      "targets:\n"                                                                       // 7
      "  - {id: 1, tags: {front: 0},\n"                                                  // 8
      "     trajectory: {type: constant_velocity, start: [0, 3.5], velocity: [1, 0],\n"  // 9
      "                  enter_time: 10}}\n");                                           // 10
  EXPECT_THAT(msg, HasSubstr("bad.yaml:9: targets[0].trajectory.velocity: the target leaves "
                             "region.boundary at t = 16 s, (6, 3.5), not through an entrance "
                             "(before parameters.duration = 20 s)"));
}

TEST(ParseScenarioTest, ALastWaypointMayLieBeyondAnEntrance) {
  // The last leg leaves through the left door (x = 0, y in [1, 3]) at y = 2.5.
  const Scenario s = ParseScenario(
      std::string(kRoom) +
          "targets:\n"
          "  - {id: 1, tags: {front: 0},\n"
          "     trajectory: {type: waypoints, start: [1, 3.5], points: [[1, 2.5], [-1, 2.5]],\n"
          "                  speed: 0.5}}\n",
      "exit.yaml");
  ASSERT_EQ(s.targets[0].trajectory.waypoints.size(), 2u);
  EXPECT_NEAR(s.targets[0].trajectory.waypoints[1].x(), -1.0, kTol);
  EXPECT_NEAR(s.targets[0].trajectory.waypoints[1].y(), 2.5, kTol);
  // Beside the door, through the wall, it is refused; and only the last point may lie outside.
  const std::string msg = ParseError(
      std::string(kRoom) +                                                                  // 1-6
      "targets:\n"                                                                          // 7
      "  - {id: 1, tags: {front: 0},\n"                                                     // 8
      "     trajectory: {type: waypoints, start: [1, 3.5], points: [[-1, 3.5]],\n"          // 9
      "                  speed: 0.5}}\n"                                                    // 10
      "  - {id: 2, tags: {front: 1},\n"                                                     // 11
      "     trajectory: {type: waypoints, start: [1, 2.5], points: [[-1, 2.5], [1, 2]],\n"  // 12
      "                  speed: 0.5}}\n");                                                  // 13
  EXPECT_THAT(msg, StartsWith("2 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:9: targets[0].trajectory.points[0]: the last leg: the "
                             "target leaves region.boundary at (0, 3.5), not through an "
                             "entrance"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: targets[1].trajectory.points[0]: (-1, 2.5) lies "
                             "outside region.boundary"));
}

TEST(ParseScenarioTest, RobotProblems) {
  const std::string msg =
      ParseError(std::string(kRoom) +                                          // 1-6
                 "robots:\n"                                                   // 7
                 "  - id: 1\n"                                                 // 8
                 "    start: [2.5, 1.5]\n"                                     // 9
                 "    kinematics: omni\n"                                      // 10
                 "    max_speed: 0\n"                                          // 11
                 "    pan: {min: 1, max: 0.5}\n"                               // 12
                 "    battery: {capacity: 100, charge: 200, per_metre: -1}\n"  // 13
                 "    wheels: 4\n"                                             // 14
                 "  - id: 1\n"                                                 // 15
                 "    start: [2.5, 1.5, 0]\n"                                  // 16
                 "    pan: {min: 0.5, max: 1}\n"                               // 17
                 "  - id: 2\n"                                                 // 18
                 "    start: [1, 1, 0]\n"                                      // 19
                 "    pan: {start: 2, min: -1, max: 1}\n"                      // 20
                 "    mount_height: -0.5\n");                                  // 21
  EXPECT_THAT(msg, StartsWith("12 problems in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: robots[0].wheels: unknown key (known: battery, id, "
                             "kinematics, max_acceleration, max_speed, max_turn_rate, "
                             "mount_height, pan, start)"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:9: robots[0].start: expected [x, y, theta] (m, m, rad), "
                             "got [2.5, 1.5]"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:10: robots[0].kinematics: expected one of holonomic, "
                             "unicycle, got 'omni'"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:11: robots[0].max_speed: must be in (0, 100] m/s, got 0"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: robots[0].pan.max: must be > pan.min = 1, got 0.5"));
  EXPECT_THAT(
      msg,
      HasSubstr("bad.yaml:13: robots[0].battery.per_metre: must be in [0, 1e+06] J/m, got -1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:13: robots[0].battery.charge: must be in [0, "
                             "battery.capacity] = [0, 100], got 200"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:15: robots[1].id: duplicate robot id 1 (also robots[0])"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:16: robots[1].start: (2.5, 1.5) lies in "
                             "region.obstacles[0] or on its edge"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:17: robots[1].pan.start: the default 0 is outside "
                             "[pan.min, pan.max] = [0.5, 1]; give start"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:20: robots[2].pan.start: must be in [pan.min, pan.max] = "
                             "[-1, 1], got 2"));
  EXPECT_THAT(
      msg, HasSubstr("bad.yaml:21: robots[2].mount_height: must be in [0.001, 100] m, got -0.5"));
  const std::string list = ParseError(std::string(kRoom) + "robots: {id: 1}\ntargets: 3\n");
  EXPECT_THAT(list, HasSubstr("bad.yaml:7: robots: expected a list"));
  EXPECT_THAT(list, HasSubstr("bad.yaml:8: targets: expected a list"));
}

TEST(ParseScenarioTest, LocalizationParsesEveryValue) {
  const Scenario s =
      ParseScenario(std::string(kRoom) +
                        "robots:\n"
                        "  - {id: 4, start: [1, 1, 0]}\n"
                        "  - {id: 7, start: [5, 3, 0]}\n"
                        "localization:\n"
                        "  period: 0.5\n"
                        "  odometry: {translation_sigma: 0.03, heading_sigma_per_metre: "
                        "0.02, heading_sigma_per_radian: 0.04, scale_bias: -0.01, "
                        "heading_bias: 0.002}\n"
                        "  ranging: {sigma: 0.05, pings: 2, max_range: 6, "
                        "speed_of_sound: 340, slot_margin: 0.005}\n"
                        "  beacons:\n"
                        "    - {name: door, position: [0.5, 2]}\n"
                        "    - {position: [5.5, 0.5]}\n"
                        "  beacon_robots: [7]\n"
                        "  heading: odometry\n",
                    "loc.yaml");
  const LocalizationSpec& l = s.localization;
  EXPECT_TRUE(l.enabled);
  EXPECT_EQ(l.period, 0.5);
  EXPECT_EQ(l.odometry.translation_sigma, 0.03);
  EXPECT_EQ(l.odometry.heading_sigma_per_metre, 0.02);
  EXPECT_EQ(l.odometry.heading_sigma_per_radian, 0.04);
  EXPECT_EQ(l.odometry.scale_bias, -0.01);
  EXPECT_EQ(l.odometry.heading_bias, 0.002);
  EXPECT_EQ(l.ranging.sigma, 0.05);
  EXPECT_EQ(l.ranging.pings, 2);
  EXPECT_EQ(l.ranging.max_range, 6.0);
  EXPECT_EQ(l.ranging.speed_of_sound, 340.0);
  EXPECT_EQ(l.ranging.slot_margin, 0.005);
  ASSERT_EQ(l.beacons.size(), 2u);
  EXPECT_EQ(l.beacons[0].name, "door");
  EXPECT_EQ(l.beacons[0].p_WU, Vector2(0.5, 2.0));
  EXPECT_EQ(l.beacons[1].name, "beacon 2");
  EXPECT_THAT(l.beacon_robots, ::testing::ElementsAre(7));
  EXPECT_FALSE(l.heading_from_track);
  EXPECT_TRUE(ParseScenario(std::string(kRoom) + "localization:\n  period: 1\n", "l.yaml")
                  .localization.heading_from_track);
  // Without the section, robots know their poses.
  EXPECT_FALSE(ParseScenario(kRoom, "room.yaml").localization.enabled);
}

TEST(ParseScenarioTest, LocalizationProblems) {
  const std::string msg = ParseError(std::string(kRoom) +               // 1-6
                                     "robots:\n"                        // 7
                                     "  - {id: 4, start: [1, 1, 0]}\n"  // 8
                                     "localization:\n"                  // 9
                                     "  period: 0\n"                    // 10
                                     "  odometry: {translation_sigma: -0.1, scale_bias: 1}\n"  // 11
                                     "  ranging: {pings: 0, sigma: -1}\n"                      // 12
                                     "  beacons:\n"                                            // 13
                                     "    - {name: in_box, position: [2.5, 1.5]}\n"            // 14
                                     "    - {position: [9, 9]}\n"                              // 15
                                     "  beacon_robots: [4, 5, 4]\n"                            // 16
                                     "  heading: compass\n");                                  // 17
  EXPECT_THAT(msg,
              HasSubstr("bad.yaml:10: localization.period: must be in [0.001, 3600] s, got 0"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:11: localization.odometry.translation_sigma: must be >= 0, "
                             "got -0.1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:11: localization.odometry.scale_bias: must be in (-1, 1), "
                             "got 1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: localization.ranging.pings: must be >= 1, got 0"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: localization.ranging.sigma: must be >= 0, got -1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: localization.beacons[0].position: (2.5, 1.5) lies in "
                             "region.obstacles[0] or on its edge"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:15: localization.beacons[1].position: (9, 9) lies outside "
                             "region.boundary"));
  EXPECT_THAT(msg,
              HasSubstr("bad.yaml:16: localization.beacon_robots[1]: robot 5 is not in robots"));
  EXPECT_THAT(msg,
              HasSubstr("bad.yaml:16: localization.beacon_robots[2]: robot 4 is listed twice"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:17: localization.heading: expected one of odometry, "
                             "track, got 'compass'"));
  // A schedule that does not fit: 12 beacons x 3 pings x 33.3 ms = 1.2 s in a 1 s period.
  std::string many = std::string(kRoom) + "localization:\n  beacons:\n";
  for (int b = 0; b < 12; ++b)
    many += "    - {position: [0.5, " + std::to_string(0.25 * (b + 1)) + "]}\n";
  EXPECT_THAT(ParseError(many), HasSubstr("bad.yaml:8: localization.ranging: the ping schedule (12 "
                                          "beacons x 3 pings x 0.0333236 s slots = 1.19965 s) is "
                                          "longer than localization.period, 1 s"));
}

TEST(ParseScenarioTest, WallTagsParseAndNameTheirProblems) {
  const std::string target =
      "targets:\n"
      "  - {id: 1, tags: {front: 5}, trajectory: {type: constant_velocity, start: [1, 3], "
      "velocity: [0, 0]}}\n";
  const Scenario s = ParseScenario(std::string(kRoom) + target +
                                       "localization:\n"
                                       "  wall_tags:\n"
                                       "    - {name: door, id: 7, size: 0.3, position: [5.98, 2], "
                                       "facing: 3.1416, height: 1.5}\n"
                                       "    - {family: tag25h9, id: 5, position: [1, 0.02], "
                                       "facing: 1.5708}\n",
                                   "walls.yaml");
  const std::vector<WallTagSpec>& w = s.localization.wall_tags;
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].name, "door");
  EXPECT_EQ(w[0].family, "tag36h11");
  EXPECT_EQ(w[0].id, 7);
  EXPECT_EQ(w[0].size, 0.3);
  EXPECT_EQ(w[0].p_W, Vector2(5.98, 2.0));
  EXPECT_EQ(w[0].facing, 3.1416);
  EXPECT_EQ(w[0].center_height, 1.5);
  EXPECT_EQ(w[1].name, "wall tag 2");
  EXPECT_EQ(w[1].family, "tag25h9");  // id 5 of another family than the target's tag 5
  EXPECT_EQ(w[1].size, 0.2);
  EXPECT_EQ(w[1].center_height, 1.2);

  const std::string msg =
      ParseError(std::string(kRoom) + target +                                       // 1-8
                 "localization:\n"                                                   // 9
                 "  wall_tags:\n"                                                    // 10
                 "    - {id: 5, position: [1, 0.1], facing: 0}\n"                    // 11
                 "    - {id: 8, position: [2.5, 1.5], facing: 0}\n"                  // 12
                 "    - {id: 9, position: [1, 0.1]}\n"                               // 13
                 "    - {id: 600, position: [1, 0.1], facing: 0}\n"                  // 14
                 "    - {id: 10, size: -1, position: [1, 0.1], facing: 0}\n"         // 15
                 "    - {id: 11, family: tag99, position: [1, 0.1], facing: 0}\n");  // 16
  EXPECT_THAT(msg, HasSubstr("bad.yaml:11: localization.wall_tags[0].id: tag36h11 id 5 is "
                             "already used by target 1"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:12: localization.wall_tags[1].position: (2.5, 1.5) lies "
                             "in region.obstacles[0]"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:13: localization.wall_tags[2].facing: missing"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:14: localization.wall_tags[3].id: must be <= 586, got 600"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:15: localization.wall_tags[4].size: must be"));
  EXPECT_THAT(msg, HasSubstr("bad.yaml:16: localization.wall_tags[5].family: expected one of"));
}

TEST(ParseScenarioTest, SpatialChecksWaitForAValidRegion) {
  // An invalid obstacle: robots and targets are not checked against a half-read region, so only
  // the obstacle is reported.
  const std::string msg = ParseError(
      "region:\n"
      "  boundary: [[0, 0], [6, 0], [6, 4], [0, 4]]\n"
      "  obstacles:\n"
      "    - polygon: [[2, 1], [3, 1]]\n"
      "robots:\n"
      "  - {id: 1, start: [2.5, 1.5, 0]}\n"
      "targets:\n"
      "  - {id: 1, tags: {front: 0}, trajectory: {type: random, start: [9, 9], speed: 1}}\n");
  EXPECT_THAT(msg, StartsWith("1 problem in bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("region.obstacles[0].polygon"));
}

TEST(LoadScenarioTest, ShippedPaperFig4) {
  const Scenario s = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig4.yaml");
  const Box2 box = BoundingBox(s.region.boundary);
  EXPECT_NEAR(box.min.x(), -8.0, kTol);
  EXPECT_NEAR(box.min.y(), -4.0, kTol);
  EXPECT_NEAR(box.max.x(), 8.0, kTol);
  EXPECT_NEAR(box.max.y(), 12.0, kTol);
  EXPECT_TRUE(s.region.obstacles.empty());
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->width, 640);
  EXPECT_EQ(s.camera->height, 480);
  EXPECT_NEAR(s.camera->fx, 600.0, kTol);
  EXPECT_NEAR(s.camera->fy, 600.0, kTol);
  EXPECT_NEAR(s.parameters.evaluation.d_opt, 2.0, kTol);
  EXPECT_NEAR(s.parameters.evaluation.sigma, 0.4, kTol);
  EXPECT_NEAR(s.parameters.threshold, 0.5, kTol);
  EXPECT_NEAR(s.parameters.period, 0.25, kTol);
  EXPECT_NEAR(s.parameters.duration, 10.0, kTol);
  EXPECT_NEAR(s.parameters.rate, 30.0, kTol);

  ASSERT_EQ(s.targets.size(), 2u);
  const double speeds[] = {0.5, 0.25};
  const double angles[] = {1.0, 1.9};
  const Vector2 starts[] = {{-4.0, 0.0}, {2.0, 0.0}};
  for (int i = 0; i < 2; ++i) {
    const TargetSpec& t = s.targets[i];
    EXPECT_EQ(t.id, i + 1);
    EXPECT_EQ(t.trajectory.kind, TrajectoryKind::kConstantVelocity);
    EXPECT_NEAR((t.trajectory.start - starts[i]).norm(), 0.0, kTol);
    EXPECT_NEAR((t.trajectory.velocity - speeds[i] * UnitVector(angles[i])).norm(), 0.0, 1e-15);
    EXPECT_FALSE(t.trajectory.facing.has_value());  // faces its direction of travel
    EXPECT_EQ(t.body.shape, BodyShape::kBox);
    EXPECT_NEAR(t.body.length, 0.3, kTol);
    EXPECT_NEAR(t.body.width, 0.5, kTol);
    EXPECT_NEAR(t.body.height, 1.7, kTol);
    EXPECT_EQ(t.body.family, "tag36h11");
    ASSERT_EQ(t.body.tags.size(), 1u);
    EXPECT_EQ(t.body.tags[0].face, Face::kFront);
    EXPECT_EQ(t.body.tags[0].id, i);
    EXPECT_NEAR(t.body.tags[0].size, 0.2, kTol);
    EXPECT_NEAR(t.body.tags[0].center_height, 0.5, kTol);
  }
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].id, 1);
  EXPECT_NEAR(s.robots[0].start.x, 1.5, kTol);
  EXPECT_NEAR(s.robots[0].start.y, 2.5, kTol);
  EXPECT_EQ(s.robots[1].id, 2);
  EXPECT_NEAR(s.robots[1].start.x, -3.5, kTol);
  EXPECT_NEAR(s.robots[1].start.y, 2.0, kTol);
  for (const RobotSpec& r : s.robots) {
    EXPECT_NEAR(r.start.theta, -M_PI / 2, 1e-12);  // facing the targets
    EXPECT_EQ(r.kinematics, Kinematics::kHolonomic);
    EXPECT_NEAR(r.max_speed, 0.6, kTol);
    EXPECT_NEAR(r.mount_height, 0.5, kTol);
    // The tags are at the camera's height.
    EXPECT_NEAR(r.mount_height, s.targets[0].body.tags[0].center_height, kTol);
  }
}

TEST(LoadScenarioTest, ShippedPaperFig6Hallway) {
  const Scenario s = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig6_hallway.yaml");
  const Box2 box = BoundingBox(s.region.boundary);
  EXPECT_NEAR(box.min.x(), -8.0, kTol);
  EXPECT_NEAR(box.min.y(), -2.0, kTol);
  EXPECT_NEAR(box.max.x(), 10.0, kTol);
  EXPECT_NEAR(box.max.y(), 4.0, kTol);
  EXPECT_NEAR(s.parameters.duration, 15.0, kTol);
  EXPECT_NEAR(s.parameters.period, 0.25, kTol);
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_NEAR(s.camera->fx, 600.0, kTol);
  ASSERT_EQ(s.robots.size(), 8u);
  for (int i = 1; i <= 8; ++i) {
    const RobotSpec& r = s.robots[i - 1];
    EXPECT_EQ(r.id, i);
    EXPECT_NEAR(r.start.x, -6.0 + 2.0 * (i - 1), kTol);
    EXPECT_NEAR(r.start.y, 3.0, kTol);
    EXPECT_NEAR(r.start.theta, -M_PI / 2, 1e-15);
    EXPECT_NEAR(r.max_speed, 0.6, kTol);
    EXPECT_EQ(r.kinematics, Kinematics::kHolonomic);
  }
  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_NEAR((s.targets[0].trajectory.start - Vector2(-6.0, 0.0)).norm(), 0.0, kTol);
  EXPECT_NEAR((s.targets[0].trajectory.velocity - Vector2(0.6, 0.0)).norm(), 0.0, kTol);
  EXPECT_NEAR((s.targets[1].trajectory.start - Vector2(-5.5, 0.3)).norm(), 0.0, kTol);
  EXPECT_NEAR((s.targets[1].trajectory.velocity - Vector2(0.3, 0.0)).norm(), 0.0, kTol);
  EXPECT_EQ(s.targets[0].body.tags[0].id, 0);
  EXPECT_EQ(s.targets[1].body.tags[0].id, 1);
  EXPECT_NEAR(s.targets[1].body.width, 0.5, kTol);
}

TEST(LoadScenarioTest, ShippedObstaclesFourTargets) {
  const Scenario s = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/obstacles_four_targets.yaml");
  const Box2 room = BoundingBox(s.region.boundary);
  EXPECT_NEAR(room.width(), 16.0, kTol);
  EXPECT_NEAR(room.height(), 12.0, kTol);
  ASSERT_EQ(s.region.obstacles.size(), 4u);
  EXPECT_NEAR(s.region.obstacles[0].height, 2.8, kTol);
  EXPECT_NEAR(s.region.obstacles[2].height, 0.75, kTol);
  EXPECT_FALSE(s.region.obstacles[3].convex);  // the L-shaped shelf
  EXPECT_EQ(s.entrances.size(), 2u);
  EXPECT_NEAR(s.wall_height, 2.8, kTol);
  EXPECT_NEAR(s.degradations.noise_sigma, 2.0, kTol);
  EXPECT_GT(s.degradations.defocus_sigma_px, 0.0);
  EXPECT_EQ(s.parameters.seed, 7u);

  ASSERT_EQ(s.targets.size(), 4u);
  EXPECT_EQ(s.targets[0].trajectory.kind, TrajectoryKind::kConstantVelocity);
  EXPECT_EQ(s.targets[1].trajectory.kind, TrajectoryKind::kWaypoints);
  EXPECT_EQ(s.targets[1].trajectory.waypoints.size(), 4u);
  EXPECT_EQ(s.targets[1].trajectory.speeds.size(), 4u);
  EXPECT_EQ(s.targets[2].trajectory.kind, TrajectoryKind::kRandom);
  EXPECT_NEAR(s.targets[2].trajectory.manoeuvre_index, 0.3, kTol);
  const TargetSpec& person = s.targets[3];
  EXPECT_EQ(person.body.shape, BodyShape::kCylinder);
  ASSERT_EQ(person.body.tags.size(), 4u);
  std::vector<Face> faces;
  for (const TagSpec& tag : person.body.tags) faces.push_back(tag.face);
  EXPECT_EQ(faces, (std::vector<Face>{Face::kFront, Face::kBack, Face::kLeft, Face::kRight}));
  ASSERT_TRUE(person.trajectory.facing.has_value());
  EXPECT_NEAR(*person.trajectory.facing, M_PI, 1e-15);
  // Every tag id is distinct.
  std::vector<int> ids;
  for (const TargetSpec& t : s.targets) {
    for (const TagSpec& tag : t.body.tags) ids.push_back(tag.id);
  }
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());

  ASSERT_EQ(s.robots.size(), 4u);
  EXPECT_EQ(s.robots[2].kinematics, Kinematics::kUnicycle);
  EXPECT_NEAR(s.robots[2].pan_max, 2.5, kTol);
  EXPECT_NEAR(s.robots[1].energy.capacity, 1500.0, kTol);
  EXPECT_NEAR(s.robots[1].charge, 1200.0, kTol);
  EXPECT_NEAR(s.robots[3].energy.per_metre, 25.0, kTol);
  for (const RobotSpec& r : s.robots) EXPECT_TRUE(IsFree(s.region, r.start.position()));
}

TEST(LoadScenarioTest, DocumentedSimulationExampleParses) {
  // The full example of docs/scenario.md stays valid.
  std::ifstream file(VANTAGE_SOURCE_DIR "/docs/scenario.md");
  ASSERT_TRUE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  const std::string doc = text.str();
  const size_t intro = doc.find("A simulation with every section");
  ASSERT_NE(intro, std::string::npos);
  const size_t begin = doc.find("```yaml\n", intro);
  ASSERT_NE(begin, std::string::npos);
  const size_t end = doc.find("```\n", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const Scenario s = ParseScenario(doc.substr(begin + 8, end - begin - 8), "scenario.md");
  EXPECT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.entrances.size(), 1u);
  EXPECT_EQ(s.parameters.seed, 42u);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

// A camera named by a calibration file beside the scenario: ROS YAML with distortion.
TEST(ParseScenarioTest, CameraFromACalibrationFileBesideTheScenario) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("vantage_scenario_calib_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cam.yaml") << "image_width: 800\nimage_height: 600\n"
                                     "camera_matrix: {rows: 3, cols: 3, data: [700, 0, 401.5, 0, "
                                     "710, 298.5, 0, 0, 1]}\n"
                                     "distortion_coefficients: {rows: 1, cols: 5, data: [-0.1, "
                                     "0.02, 0.001, -0.002, 0]}\n";
  const std::string yaml =
      std::string(kRegion) + "camera: {calibration: cam.yaml, frame_rate: 15}\n";
  const Scenario s = ParseScenario(yaml, (dir / "room.yaml").string());
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->width, 800);
  EXPECT_EQ(s.camera->height, 600);
  EXPECT_DOUBLE_EQ(s.camera->fx, 700.0);
  EXPECT_DOUBLE_EQ(s.camera->fy, 710.0);
  EXPECT_DOUBLE_EQ(s.camera->cx, 401.5);
  EXPECT_DOUBLE_EQ(s.camera->cy, 298.5);
  EXPECT_DOUBLE_EQ(s.frame_rate, 15.0);
  ASSERT_EQ(s.camera_distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(s.camera_distortion[0], -0.1);
  EXPECT_DOUBLE_EQ(s.camera_distortion[3], -0.002);

  const std::string both =
      ParseError(std::string(kRegion) + "camera: {calibration: cam.yaml, fx: 600}\n",
                 (dir / "both.yaml").string());
  EXPECT_THAT(both, ::testing::HasSubstr("camera.fx: give either camera.calibration"));
  const std::string missing = ParseError(
      std::string(kRegion) + "camera: {calibration: nope.yaml}\n", (dir / "missing.yaml").string());
  EXPECT_THAT(missing, ::testing::HasSubstr("camera.calibration"));
  EXPECT_THAT(missing, ::testing::HasSubstr("nope.yaml"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage
