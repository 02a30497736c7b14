// Tests of tag bundles (src/tag_bundle.cc): both placement forms of the file format
// (docs/bundles.md), their relation to the scenario bodies' tag poses (src/frames.h), the error
// messages, the single-tag bundle, coplanarity and the look-up by tag.

#include "vantage/model/tag_bundle.h"
#include "vantage/io/bundle_io.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/core/frames.h"
#include "vantage/model/body_frames.h"

namespace vantage {
namespace {

using test::InputErrorOf;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kTol = 1e-12;

// The largest entry-wise difference of two poses (rotation and translation in m).
double PoseDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

// Expects R to be a rotation: orthonormal and right-handed, to kTol.
void ExpectRotation(const Eigen::Matrix3d& R) {
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, kTol);
  EXPECT_NEAR(R.determinant(), 1.0, kTol);
}

TargetBody Box(double length, double width) {
  TargetBody body;
  body.length = length;
  body.width = width;
  return body;
}

// The message of ParseTagBundles(text, "b.yaml").
std::string ParseError(const std::string& text) {
  return InputErrorOf([&] { ParseTagBundles(text, "b.yaml"); });
}

// ---------------------------------------------------------------------------------------------
// Parsing

TEST(ParseTagBundlesTest, FacePlacementAndDefaults) {
  const std::vector<TagBundle> bundles = ParseTagBundles(
      "bundles:\n"
      "  - target: 7\n"
      "    tags:\n"
      "      - {id: 3, face: front, distance: 0.151, height: 1.2}\n"
      "      - {id: 4, size: 0.1, face: back, distance: 0.2, height: 1.0}\n",
      "b.yaml");
  ASSERT_EQ(bundles.size(), 1u);
  const TagBundle& b = bundles[0];
  EXPECT_EQ(b.target_id, 7);
  EXPECT_EQ(b.name, "target 7");    // default name
  EXPECT_EQ(b.family, "tag36h11");  // default family
  ASSERT_EQ(b.tags.size(), 2u);
  EXPECT_EQ(b.tags[0].id, 3);
  EXPECT_DOUBLE_EQ(b.tags[0].size, 0.2);  // the bundle's default size
  EXPECT_EQ(b.tags[1].id, 4);
  EXPECT_DOUBLE_EQ(b.tags[1].size, 0.1);
  // Front: centre at distance along +x_G at the height, z_T into the body, y_T down.
  EXPECT_NEAR((b.tags[0].X_GT.translation() - Eigen::Vector3d(0.151, 0.0, 1.2)).norm(), 0.0, kTol);
  EXPECT_NEAR((b.tags[0].X_GT.linear().col(2) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((b.tags[0].X_GT.linear().col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, kTol);
  EXPECT_NEAR((b.tags[0].X_GT.linear().col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, kTol);
  // Back: centre along -x_G.
  EXPECT_NEAR((b.tags[1].X_GT.translation() - Eigen::Vector3d(-0.2, 0.0, 1.0)).norm(), 0.0, kTol);
  EXPECT_NEAR((b.tags[1].X_GT.linear().col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, kTol);
}

TEST(ParseTagBundlesTest, NameFamilyAndSize) {
  const std::vector<TagBundle> bundles = ParseTagBundles(
      "bundles:\n"
      "  - {target: 2, name: cart, family: tag25h9, size: 0.15,\n"
      "     tags: [{id: 34, face: left, distance: 0.3, height: 0.8}]}\n"
      "  - {target: 1, tags: [{id: 34, face: right, distance: 0.3, height: 0.8}]}\n",
      "b.yaml");
  ASSERT_EQ(bundles.size(), 2u);
  EXPECT_EQ(bundles[0].target_id, 2);  // in the file's order
  EXPECT_EQ(bundles[0].name, "cart");
  EXPECT_EQ(bundles[0].family, "tag25h9");
  EXPECT_DOUBLE_EQ(bundles[0].tags[0].size, 0.15);
  // The same id in another family is another tag.
  EXPECT_EQ(bundles[1].family, "tag36h11");
  EXPECT_EQ(bundles[1].tags[0].id, 34);
}

// A face placement at `distance` is the scenario body's tag on a box whose half-extent along the
// face's normal is distance - 0.001 m: TagPoseInTarget puts the tag's face 1 mm outside the body,
// the file gives the tag's own distance from G's z axis.
TEST(ParseTagBundlesTest, FacePlacementIsTagPoseInTargetOfABoxOneMillimetreSmaller) {
  const std::vector<TagBundle> bundles = ParseTagBundles(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 0, face: front, distance: 0.151, height: 1.2}\n"
      "      - {id: 1, face: left, distance: 0.251, height: 1.1}\n"
      "      - {id: 2, face: right, distance: 0.251, height: 1.3}\n"
      "      - {id: 3, face: back, distance: 0.151, height: 0.9}\n",
      "b.yaml");
  ASSERT_EQ(bundles.size(), 1u);
  ASSERT_EQ(bundles[0].tags.size(), 4u);
  // Half-extents 0.151 - 0.001 = 0.15 (x) and 0.251 - 0.001 = 0.25 (y).
  const TargetBody body = Box(2 * 0.15, 2 * 0.25);
  const Face faces[] = {Face::kFront, Face::kLeft, Face::kRight, Face::kBack};
  const double heights[] = {1.2, 1.1, 1.3, 0.9};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Isometry3d expected = TagPoseInTarget(body, TagSpec{i, faces[i], 0.2, heights[i]});
    EXPECT_LT(PoseDifference(bundles[0].tags[i].X_GT, expected), kTol) << "tag " << i;
  }
  // Without the millimetre the poses differ by exactly it.
  const Eigen::Isometry3d flush =
      TagPoseInTarget(Box(2 * 0.151, 0.5), TagSpec{0, Face::kFront, 0.2, 1.2});
  EXPECT_NEAR((flush.translation() - bundles[0].tags[0].X_GT.translation()).x(), 0.001, kTol);
}

TEST(ParseTagBundlesTest, PositionNormalPlacementIsUpright) {
  const std::vector<TagBundle> bundles = ParseTagBundles(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 5, position: [0.1, -0.2, 1.4], normal: [2, 1, 0.5]}\n"
      "      - {id: 6, position: [0, 0.3, 1.0], normal: [0, 3, 0]}\n",
      "b.yaml");
  ASSERT_EQ(bundles.size(), 1u);
  ASSERT_EQ(bundles[0].tags.size(), 2u);
  const Eigen::Isometry3d& X_GT = bundles[0].tags[0].X_GT;
  const Eigen::Vector3d n = Eigen::Vector3d(2, 1, 0.5).normalized();
  EXPECT_NEAR((X_GT.translation() - Eigen::Vector3d(0.1, -0.2, 1.4)).norm(), 0.0, kTol);
  EXPECT_NEAR((X_GT.linear().col(2) + n).norm(), 0.0, kTol);  // z_T = -normal
  ExpectRotation(X_GT.linear());
  // y_T is the unit vector of the tag's plane pointing down the most: -z_G projected on the
  // plane, so x_T is horizontal and y_T . z_G = -sqrt(1 - (n . z_G)^2).
  const Eigen::Vector3d y_T = X_GT.linear().col(1);
  const Eigen::Vector3d down = (-Eigen::Vector3d::UnitZ() + n.z() * n).normalized();
  EXPECT_NEAR((y_T - down).norm(), 0.0, kTol);
  EXPECT_NEAR(y_T.z(), -std::sqrt(1.0 - n.z() * n.z()), kTol);
  EXPECT_NEAR(X_GT.linear().col(0).z(), 0.0, kTol);
  // A horizontal normal along +y_G is the left face's tag of TagPoseInTarget.
  const Eigen::Isometry3d left =
      TagPoseInTarget(Box(0.3, 2 * 0.299), TagSpec{6, Face::kLeft, 0.2, 1.0});
  EXPECT_LT(PoseDifference(bundles[0].tags[1].X_GT, left), kTol);
}

TEST(ParseTagBundlesTest, ReadsTheExampleFile) {
  const std::vector<TagBundle> bundles =
      LoadTagBundles(std::string(VANTAGE_SOURCE_DIR) + "/data/bundles/person_box.yaml");
  ASSERT_EQ(bundles.size(), 1u);
  const TagBundle& b = bundles[0];
  EXPECT_EQ(b.target_id, 1);
  EXPECT_EQ(b.name, "person");
  EXPECT_EQ(b.family, "tag36h11");
  // The evaluation's body: a 0.3 m x 0.5 m box, 0.2 m tags at 1.2 m on front, left and right.
  TargetSpec target;
  target.id = 1;
  target.body = Box(0.3, 0.5);
  target.body.tags = {TagSpec{0, Face::kFront, 0.2, 1.2}, TagSpec{1, Face::kLeft, 0.2, 1.2},
                      TagSpec{2, Face::kRight, 0.2, 1.2}};
  const TagBundle expected = BundleFromTarget(target);
  ASSERT_EQ(b.tags.size(), expected.tags.size());
  for (size_t i = 0; i < b.tags.size(); ++i) {
    EXPECT_EQ(b.tags[i].id, expected.tags[i].id);
    EXPECT_DOUBLE_EQ(b.tags[i].size, 0.2);
    EXPECT_LT(PoseDifference(b.tags[i].X_GT, expected.tags[i].X_GT), kTol) << "tag " << i;
  }
  EXPECT_FALSE(IsCoplanar(b));
}

// ---------------------------------------------------------------------------------------------
// Errors: source:line: key: what

TEST(ParseTagBundlesErrorTest, UnknownKey) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 0, face: front, distance: 0.15, height: 1.2, colour: red}\n");
  EXPECT_THAT(e, HasSubstr("b.yaml:4: bundles[0].tags[0].colour: unknown key"));
  EXPECT_THAT(ParseError("bundles:\n  - {target: 1, owner: me, tags: []}\n"),
              HasSubstr("b.yaml:2: bundles[0].owner: unknown key"));
  EXPECT_THAT(ParseError("bundle: []\n"), HasSubstr("b.yaml:1: bundle: unknown key"));
}

TEST(ParseTagBundlesErrorTest, MissingIdAndPlacement) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {face: front, distance: 0.15, height: 1.2}\n"
      "      - {id: 1}\n"
      "      - {id: 2, face: left, height: 1.2}\n"
      "      - {id: 0, face: back, distance: 0.15, height: 1.2}\n");
  EXPECT_THAT(e, HasSubstr("3 problems in b.yaml"));
  EXPECT_THAT(e, HasSubstr("b.yaml:4: bundles[0].tags[0].id: missing"));
  EXPECT_THAT(e, HasSubstr("b.yaml:5: bundles[0].tags[1]: missing a placement"));
  EXPECT_THAT(e, HasSubstr("b.yaml:6: bundles[0].tags[2].distance: missing"));
  // The tag without an id does not claim id 0: the last tag's id 0 is not a duplicate.
  EXPECT_THAT(e, Not(HasSubstr("already used")));
  // Nor does a tag with a bad id or a tag that is not a mapping.
  const std::string bad = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: -3, face: front, distance: 0.15, height: 1.2}\n"
      "      - 5\n"
      "      - {id: 0, face: left, distance: 0.15, height: 1.2}\n");
  EXPECT_THAT(bad, HasSubstr("2 problems in b.yaml"));
  EXPECT_THAT(bad, HasSubstr("b.yaml:5: bundles[0].tags[1]: expected a mapping"));
  EXPECT_THAT(bad, Not(HasSubstr("already used")));
}

TEST(ParseTagBundlesErrorTest, DuplicateIdWithinAFamilyAcrossBundles) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 4, face: front, distance: 0.15, height: 1.2}\n"
      "  - target: 2\n"
      "    tags:\n"
      "      - {id: 4, face: front, distance: 0.15, height: 1.2}\n"
      "  - target: 3\n"
      "    family: tag16h5\n"
      "    tags:\n"
      "      - {id: 4, face: front, distance: 0.15, height: 1.2}\n");
  EXPECT_THAT(e, HasSubstr("1 problem in b.yaml"));  // tag16h5 id 4 is another tag
  EXPECT_THAT(e, HasSubstr("b.yaml:7: bundles[1].tags[0].id: tag36h11 id 4 is already used by "
                           "bundles[0].tags[0]"));
}

TEST(ParseTagBundlesErrorTest, DuplicateTarget) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - {target: 5, tags: [{id: 0, face: front, distance: 0.15, height: 1.2}]}\n"
      "  - {target: 5, tags: [{id: 1, face: front, distance: 0.15, height: 1.2}]}\n");
  EXPECT_THAT(e, HasSubstr("b.yaml:3: bundles[1].target: target 5 already has a bundle at "
                           "bundles[0]"));
}

TEST(ParseTagBundlesErrorTest, VerticalOrZeroNormal) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 0, position: [0, 0, 1.7], normal: [0, 0, 1]}\n"
      "      - {id: 1, position: [0, 0, 1.7], normal: [0, 0, 0]}\n");
  EXPECT_THAT(e, HasSubstr("b.yaml:4: bundles[0].tags[0].normal: must be a non-zero direction "
                           "that is not vertical"));
  EXPECT_THAT(e, HasSubstr("b.yaml:5: bundles[0].tags[1].normal: must be a non-zero direction"));
}

TEST(ParseTagBundlesErrorTest, BothPlacementForms) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 0, face: front, distance: 0.15, height: 1.2, normal: [1, 0, 0]}\n"
      "      - {id: 1, position: [0.15, 0, 1], normal: [1, 0, 0], height: 1.2}\n"
      "      - {id: 2, distance: 0.15, height: 1.2}\n");
  EXPECT_THAT(e, HasSubstr("3 problems in b.yaml"));
  EXPECT_THAT(e, HasSubstr("b.yaml:4: bundles[0].tags[0]: give either face/distance/height or "
                           "position/normal, not both"));
  // A face-form key is not silently ignored next to position/normal.
  EXPECT_THAT(e, HasSubstr("b.yaml:5: bundles[0].tags[1]: give either face/distance/height or "
                           "position/normal, not both"));
  EXPECT_THAT(e, HasSubstr("b.yaml:6: bundles[0].tags[2].face: missing"));
}

TEST(ParseTagBundlesErrorTest, IdOutOfTheFamilysRange) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    family: tag16h5\n"
      "    tags:\n"
      "      - {id: 30, face: front, distance: 0.15, height: 1.2}\n"
      "      - {id: -1, face: left, distance: 0.15, height: 1.2}\n");
  EXPECT_THAT(e, HasSubstr("b.yaml:5: bundles[0].tags[0].id: must be <= 29 (tag16h5 has 30 "
                           "tags), got 30"));
  EXPECT_THAT(e, HasSubstr("b.yaml:6: bundles[0].tags[1].id: must be >= 0, got -1"));
}

TEST(ParseTagBundlesErrorTest, CountsAreBounded) {
  std::string tags;
  for (int i = 0; i < 65; ++i)
    tags += "      - {id: " + std::to_string(i) + ", face: front, distance: 0.15, height: 1}\n";
  EXPECT_THAT(ParseError("bundles:\n  - target: 1\n    family: tag36h11\n    tags:\n" + tags),
              HasSubstr("b.yaml:5: bundles[0].tags: has 65 tags, at most 64 (docs/limits.md)"));
  std::string bundles = "bundles:\n";
  for (int i = 0; i < 257; ++i)
    bundles += "  - {target: " + std::to_string(i) +
               ", tags: [{id: 0, face: front, distance: 0.1, height: 1}]}\n";
  EXPECT_THAT(ParseError(bundles),
              HasSubstr("bundles: has 257 bundles, at most 256 (docs/limits.md)"));
  EXPECT_THAT(ParseError("bundles:\n  - target: 1\n    tags:\n      - {id: 0, position: [1e9, "
                         "0, 1], normal: [1, 0, 0]}\n"),
              HasSubstr("bundles[0].tags[0].position: each value must be within +-100 m"));
}

TEST(ParseTagBundlesErrorTest, ValuesOutOfRange) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    family: tag99\n"
      "    size: 0\n"
      "    tags:\n"
      "      - {id: 0, face: top, distance: -0.1, height: 1.2}\n"
      "      - {id: 1, position: [0, 0], normal: [1, 0, 0]}\n");
  EXPECT_THAT(e, HasSubstr("b.yaml:3: bundles[0].family: expected one of tag36h11"));
  EXPECT_THAT(e, HasSubstr("b.yaml:4: bundles[0].size: must be in [0.001, 100] m, got 0"));
  EXPECT_THAT(e, HasSubstr("b.yaml:6: bundles[0].tags[0].face: expected one of front, back, "
                           "left, right, got 'top'"));
  EXPECT_THAT(e,
              HasSubstr("b.yaml:6: bundles[0].tags[0].distance: must be in [0, 100] m, got -0.1"));
  EXPECT_THAT(e, HasSubstr("b.yaml:7: bundles[0].tags[1].position: expected [x, y, z] in metres"));
}

TEST(ParseTagBundlesErrorTest, EmptyOrMissingLists) {
  EXPECT_THAT(ParseError("bundles: []\n"),
              HasSubstr("b.yaml:1: bundles: expected a non-empty list of bundles"));
  EXPECT_THAT(ParseError("bundles:\n  - {target: 1, tags: []}\n"),
              HasSubstr("b.yaml:2: bundles[0].tags: expected a non-empty list of tags"));
  EXPECT_THAT(ParseError("bundles:\n  - {target: 1}\n"),
              HasSubstr("b.yaml:2: bundles[0].tags: missing"));
  EXPECT_THAT(ParseError("bundles:\n  - {tags: [{id: 0, face: front, distance: 0.1, "
                         "height: 1}]}\n"),
              HasSubstr("b.yaml:2: bundles[0].target: missing"));
}

TEST(ParseTagBundlesErrorTest, YamlSyntaxErrorWithItsLine) {
  const std::string e = ParseError(
      "bundles:\n"
      "  - target: 1\n"
      "    tags:\n"
      "      - {id: 0, face: front, distance: 0.15, height: 1.2}}\n"
      "  - target: 2\n");
  EXPECT_THAT(e, HasSubstr("b.yaml:4: YAML syntax error: "));
}

TEST(LoadTagBundlesTest, MissingFile) {
  const std::string e = InputErrorOf([] { LoadTagBundles("/nonexistent/bundles.yaml"); });
  EXPECT_THAT(e, HasSubstr("bundle file '/nonexistent/bundles.yaml' does not exist"));
}

// ---------------------------------------------------------------------------------------------
// Bundles from scenarios, single tags, coplanarity, look-up

TEST(BundleFromTargetTest, MatchesTagPoseInTarget) {
  Scenario scenario;
  for (int t = 0; t < 2; ++t) {
    TargetSpec target;
    target.id = 10 + t;
    target.body = Box(0.3 + 0.1 * t, 0.5);
    target.body.family = t == 0 ? "tag36h11" : "tag25h9";
    target.body.tags = {TagSpec{2 * t, Face::kFront, 0.2, 1.2},
                        TagSpec{2 * t + 1, Face::kBack, 0.15, 1.0}};
    scenario.targets.push_back(target);
  }
  scenario.targets[1].body.shape = BodyShape::kCylinder;
  const std::vector<TagBundle> bundles = BundlesFromScenario(scenario);
  ASSERT_EQ(bundles.size(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    const TargetSpec& target = scenario.targets[t];
    const TagBundle one = BundleFromTarget(target);
    EXPECT_EQ(bundles[t].target_id, target.id);
    EXPECT_EQ(one.target_id, target.id);
    EXPECT_EQ(bundles[t].family, target.body.family);
    EXPECT_EQ(bundles[t].name, "target " + std::to_string(target.id));
    ASSERT_EQ(bundles[t].tags.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      const TagSpec& spec = target.body.tags[i];
      EXPECT_EQ(bundles[t].tags[i].id, spec.id);
      EXPECT_DOUBLE_EQ(bundles[t].tags[i].size, spec.size);
      EXPECT_LT(PoseDifference(bundles[t].tags[i].X_GT, TagPoseInTarget(target.body, spec)), kTol);
      EXPECT_LT(PoseDifference(one.tags[i].X_GT, bundles[t].tags[i].X_GT), kTol);
    }
  }
}

TEST(SingleTagBundleTest, TargetFrameIsTheTagTurnedToG) {
  const TagBundle b = SingleTagBundle(17, 0.16, "tag25h9");
  EXPECT_EQ(b.target_id, 17);
  EXPECT_EQ(b.family, "tag25h9");
  ASSERT_EQ(b.tags.size(), 1u);
  EXPECT_EQ(b.tags[0].id, 17);
  EXPECT_DOUBLE_EQ(b.tags[0].size, 0.16);
  const Eigen::Isometry3d& X_GT = b.tags[0].X_GT;
  ExpectRotation(X_GT.linear());
  EXPECT_NEAR(X_GT.translation().norm(), 0.0, kTol);  // G's origin at the tag centre
  // G's x is the tag's outward normal -z_T; G's z (up) is -y_T; so x_T = y_T x z_T = +y_G.
  EXPECT_NEAR((X_GT.linear().col(2) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((X_GT.linear().col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, kTol);
  EXPECT_NEAR((X_GT.linear().col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, kTol);
  EXPECT_EQ(SingleTagBundle(3, 0.2).family, "tag36h11");
  EXPECT_THAT(InputErrorOf([] { SingleTagBundle(3, 0.0); }), HasSubstr("tag size is 0 m"));
}

TEST(IsCoplanarTest, OneTagOrOnePlane) {
  EXPECT_TRUE(IsCoplanar(SingleTagBundle(0, 0.2)));
  const std::vector<TagBundle> bundles = ParseTagBundles(
      "bundles:\n"
      "  - target: 1\n"  // two front tags side by side
      "    tags:\n"
      "      - {id: 0, face: front, distance: 0.151, height: 1.2}\n"
      "      - {id: 1, position: [0.1515, 0.2, 1.0], normal: [1, 0, 0]}\n"
      "  - target: 2\n"  // front and left
      "    tags:\n"
      "      - {id: 2, face: front, distance: 0.151, height: 1.2}\n"
      "      - {id: 3, face: left, distance: 0.251, height: 1.2}\n"
      "  - target: 3\n"  // parallel planes 5 mm apart
      "    tags:\n"
      "      - {id: 4, face: front, distance: 0.151, height: 1.2}\n"
      "      - {id: 5, position: [0.156, 0.2, 1.0], normal: [1, 0, 0]}\n"
      "  - target: 4\n"  // front and back: parallel but opposite normals
      "    tags:\n"
      "      - {id: 6, face: front, distance: 0.151, height: 1.2}\n"
      "      - {id: 7, face: back, distance: 0.151, height: 1.2}\n",
      "b.yaml");
  ASSERT_EQ(bundles.size(), 4u);
  EXPECT_TRUE(IsCoplanar(bundles[0]));  // 0.5 mm off the plane, within 1 mm
  EXPECT_FALSE(IsCoplanar(bundles[1]));
  EXPECT_FALSE(IsCoplanar(bundles[2]));
  EXPECT_FALSE(IsCoplanar(bundles[3]));
}

TEST(FindBundleOfTagTest, ByFamilyAndId) {
  const std::vector<TagBundle> bundles = ParseTagBundles(
      "bundles:\n"
      "  - {target: 1, tags: [{id: 0, face: front, distance: 0.15, height: 1.2},\n"
      "                       {id: 5, face: left, distance: 0.25, height: 1.2}]}\n"
      "  - {target: 2, family: tag16h5,\n"
      "     tags: [{id: 5, face: front, distance: 0.15, height: 1.2}]}\n",
      "b.yaml");
  ASSERT_EQ(bundles.size(), 2u);
  EXPECT_EQ(FindBundleOfTag(bundles, "tag36h11", 0), &bundles[0]);
  EXPECT_EQ(FindBundleOfTag(bundles, "tag36h11", 5), &bundles[0]);
  EXPECT_EQ(FindBundleOfTag(bundles, "tag16h5", 5), &bundles[1]);
  EXPECT_EQ(FindBundleOfTag(bundles, "tag16h5", 0), nullptr);  // id 0 is a tag36h11 one
  EXPECT_EQ(FindBundleOfTag(bundles, "tag25h9", 5), nullptr);
  EXPECT_EQ(FindBundleOfTag(bundles, "tag36h11", 1), nullptr);
}

}  // namespace
}  // namespace vantage
