// Tests of the AprilTag detector (vision/detector.cc): the real ViSP photograph against ViSP's
// reference corners, synthetic tags of every family whose corners are known exactly (which pins
// the half-pixel correction and the corner order), configuration errors and the RAII wrapper.

#include "vantage/vision/detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "support/input_error.h"

#include "vantage/apriltag/families.h"
#include "vantage/core/error.h"

namespace vantage::vision {
namespace {

using ::testing::HasSubstr;

const std::string kDataDir = VANTAGE_TEST_DATA_DIR "/visp-apriltag";

using vantage::test::InputErrorOf;

// ---------------------------------------------------------------------------------------------
// The real photograph

// ViSP's reference corners, as `row column` per corner. ViSP's vpDetectorAprilTag copies
// libapriltag's corners unchanged (vpImagePoint(det->p[j][1], det->p[j][0])), so they are in
// libapriltag's convention, top-left pixel centre at (0.5, 0.5): converted here to ours.
std::map<int, std::array<Eigen::Vector2d, 4>> ReadReferenceCorners(const std::string& path) {
  std::ifstream in(path);
  std::map<int, std::array<Eigen::Vector2d, 4>> corners;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("36h11_id:_", 0) != 0) continue;
    const int id = std::stoi(line.substr(10));
    for (int c = 0; c < 4; ++c) {
      double row = 0.0, column = 0.0;
      in >> row >> column;
      corners[id][c] = {column - 0.5, row - 0.5};
    }
  }
  return corners;
}

cv::Mat ReadPhoto() { return cv::imread(kDataDir + "/AprilTag.png", cv::IMREAD_UNCHANGED); }

TEST(DetectorTest, RealPhotoFindsTheTwelveTagsAtViSPsCorners) {
  const std::string image_path = kDataDir + "/AprilTag.png";
  const std::string corners_path = kDataDir + "/ground_truth_detection.txt";
  ASSERT_TRUE(std::ifstream(image_path).good()) << "missing " << image_path;
  ASSERT_TRUE(std::ifstream(corners_path).good()) << "missing " << corners_path;
  const cv::Mat image = ReadPhoto();
  ASSERT_EQ(image.type(), CV_8UC1);
  const auto reference = ReadReferenceCorners(corners_path);
  ASSERT_EQ(reference.size(), 12u);

  // tag36h11, decimate 1, no blur, edges refined: ViSP's settings; libapriltag's own corners.
  DetectorConfig config;
  config.subpixel_corners = false;
  const TagDetector detector(config);
  const std::vector<TagDetection> detections = detector.Detect(image);
  std::vector<int> ids;
  for (const TagDetection& d : detections) ids.push_back(d.id);
  EXPECT_EQ(ids, (std::vector<int>{8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19}));

  double max_error = 0.0, sum_error = 0.0, min_margin = 1e9, max_margin = 0.0;
  int n = 0;
  for (const TagDetection& d : detections) {
    SCOPED_TRACE(testing::Message() << "tag " << d.id);
    EXPECT_EQ(d.hamming, 0);
    min_margin = std::min(min_margin, d.decision_margin);
    max_margin = std::max(max_margin, d.decision_margin);
    ASSERT_EQ(reference.count(d.id), 1u);
    for (int c = 0; c < 4; ++c) {
      const double error = (d.corners_px[c] - reference.at(d.id)[c]).norm();
      // Debian's libapriltag 3.3 and ViSP's bundled copy refine edges slightly differently.
      EXPECT_LT(error, 0.1) << "corner " << c;
      max_error = std::max(max_error, error);
      sum_error += error;
      ++n;
    }
  }
  EXPECT_LT(sum_error / n, 0.03);
  std::cout << "[ measured ] corners vs ViSP reference (after its +0.5 px): max " << max_error
            << " px, mean " << sum_error / n << " px over " << n << " corners; decision margins "
            << min_margin << " to " << max_margin << "\n";
}

TEST(DetectorTest, RealPhotoWithDecimationAndThreads) {
  const std::string image_path = kDataDir + "/AprilTag.png";
  ASSERT_TRUE(std::ifstream(image_path).good()) << "missing " << image_path;
  const cv::Mat image = ReadPhoto();
  const auto full = TagDetector().Detect(image);

  DetectorConfig config;
  config.decimate = 2.0;
  config.threads = 2;
  const auto decimated = TagDetector(config).Detect(image);
  ASSERT_EQ(decimated.size(), full.size());
  double max_error = 0.0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    EXPECT_EQ(decimated[i].id, full[i].id);
    for (int c = 0; c < 4; ++c) {
      max_error = std::max(max_error, (decimated[i].corners_px[c] - full[i].corners_px[c]).norm());
    }
  }
  // Edge refinement on the full image pulls decimated corners back to within a fraction of a px.
  EXPECT_LT(max_error, 0.5);
  std::cout << "[ measured ] decimate 2 vs 1: max corner difference " << max_error << " px\n";
}

// One detector searches at any decimation per call, as a detector made with that decimation
// does (the decode table is shared, nothing carries over between calls).
TEST(DetectorTest, DecimationPerCallIsTheConfiguredDetectors) {
  const cv::Mat image = ReadPhoto();
  const TagDetector one;
  DetectorConfig config;
  config.decimate = 2.0;
  const auto configured = TagDetector(config).Detect(image);
  const auto per_call = one.Detect(image, 2.0);
  ASSERT_EQ(per_call.size(), configured.size());
  ASSERT_GE(per_call.size(), 12u);
  for (std::size_t i = 0; i < per_call.size(); ++i) {
    EXPECT_EQ(per_call[i].id, configured[i].id);
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(per_call[i].corners_px[c], configured[i].corners_px[c]) << "tag " << i;
    }
  }
  // And back at full resolution, the full-resolution detector's corners.
  const auto full = TagDetector().Detect(image);
  const auto again = one.Detect(image);
  ASSERT_EQ(again.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) EXPECT_EQ(again[i].corners_px, full[i].corners_px);
  EXPECT_THAT(InputErrorOf([&] { one.Detect(image, 0.5); }), HasSubstr("decimate is 0.5"));
}

// ---------------------------------------------------------------------------------------------
// Synthetic tags: libapriltag's own bitmap of a code, scaled up by an integer factor with
// nearest-neighbour sampling and pasted at an integer offset on white, so the black border's
// outer corners are known exactly. With `scale` px per cell and the bitmap's top-left pixel at
// column ox, row oy, the border spans cells [b, b + w] where b = (total_width - w) / 2 and w is
// width_at_border; in our convention pixel column j covers u in [j - 0.5, j + 0.5], so the border's
// left edge is at u = ox + scale * b - 0.5.

struct SyntheticTag {
  cv::Mat image;                              // CV_8UC1, white background
  std::array<Eigen::Vector2d, 4> corners_px;  // exact, libapriltag's order
  Eigen::Vector2d center_px;                  // exact
};

SyntheticTag MakeSyntheticTag(const AprilTagFamily& family, int id, int scale, int ox, int oy,
                              cv::Size size = {480, 360}) {
  apriltag_family_t* f = family.create();
  image_u8_t* bitmap = apriltag_to_image(f, id);
  const int b = (f->total_width - f->width_at_border) / 2;
  const int w = f->width_at_border;
  SyntheticTag tag;
  tag.image = cv::Mat(size, CV_8UC1, cv::Scalar(255));
  const cv::Mat cells(bitmap->height, bitmap->width, CV_8UC1, bitmap->buf, bitmap->stride);
  cv::Mat scaled;
  cv::resize(cells, scaled, cv::Size(), scale, scale, cv::INTER_NEAREST);
  scaled.copyTo(tag.image(cv::Rect(ox, oy, scaled.cols, scaled.rows)));
  const double left = ox + scale * b - 0.5, right = ox + scale * (b + w) - 0.5;
  const double top = oy + scale * b - 0.5, bottom = oy + scale * (b + w) - 0.5;
  tag.corners_px = {Eigen::Vector2d(left, bottom), Eigen::Vector2d(right, bottom),
                    Eigen::Vector2d(right, top), Eigen::Vector2d(left, top)};
  tag.center_px = {0.5 * (left + right), 0.5 * (top + bottom)};
  image_u8_destroy(bitmap);
  family.destroy(f);
  return tag;
}

// Edge refinement samples gradients at truncated integer positions: on these perfectly sharp
// step edges it moves corners by up to 0.25 px (measured), on the real photo it matches ViSP. The
// exact-geometry tests therefore turn it off, and one test bounds its effect.
DetectorConfig Unrefined() {
  DetectorConfig config;
  config.refine_edges = false;
  return config;
}

// The three large families need max_hamming <= 1 (their 2-bit tables take gigabytes).
DetectorConfig ConfigFor(const std::string& family) {
  DetectorConfig config = Unrefined();
  config.family = family;
  if (family == "tagCircle49h12" || family == "tagStandard52h13" || family == "tagCustom48h12") {
    config.max_hamming = 1;
  }
  return config;
}

TEST(DetectorTest, SyntheticCornersAreExactInThePixelCentreConvention) {
  const TagDetector detector(Unrefined());
  const TagDetector refined;
  double max_error = 0.0, max_refined_error = 0.0;
  for (int id : {0, 7, 123, 586}) {
    for (auto offset : {std::pair{40, 30}, std::pair{101, 77}, std::pair{250, 150}}) {
      SCOPED_TRACE(testing::Message()
                   << "id " << id << " at " << offset.first << ", " << offset.second);
      const SyntheticTag tag =
          MakeSyntheticTag(kAprilTagFamilies[0], id, 20, offset.first, offset.second);
      const auto detections = detector.Detect(tag.image);
      ASSERT_EQ(detections.size(), 1u);
      EXPECT_EQ(detections[0].id, id);
      EXPECT_EQ(detections[0].hamming, 0);
      const auto refined_detections = refined.Detect(tag.image);
      ASSERT_EQ(refined_detections.size(), 1u);
      for (int c = 0; c < 4; ++c) {
        // Without the -0.5 correction every corner would be 0.71 px off.
        const double error = (detections[0].corners_px[c] - tag.corners_px[c]).norm();
        EXPECT_LT(error, 0.02) << c;
        max_error = std::max(max_error, error);
        const double refined_error =
            (refined_detections[0].corners_px[c] - tag.corners_px[c]).norm();
        EXPECT_LT(refined_error, 0.35) << c;
        max_refined_error = std::max(max_refined_error, refined_error);
      }
      EXPECT_LT((detections[0].center_px - tag.center_px).norm(), 0.02);
    }
  }
  std::cout << "[ measured ] synthetic tag36h11 corners: max error " << max_error
            << " px without edge refinement, " << max_refined_error << " px with it\n";
}

TEST(DetectorTest, EveryFamilyIsSelectableByName) {
  for (const AprilTagFamily& family : kAprilTagFamilies) {
    SCOPED_TRACE(family.name);
    const TagDetector detector(ConfigFor(family.name));
    EXPECT_EQ(detector.config().family, family.name);
    const SyntheticTag tag = MakeSyntheticTag(family, 5, 20, 60, 50);
    const auto detections = detector.Detect(tag.image);
    ASSERT_EQ(detections.size(), 1u);
    EXPECT_EQ(detections[0].id, 5);
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT((detections[0].corners_px[c] - tag.corners_px[c]).norm(), 0.02) << c;
    }
  }
}

TEST(DetectorTest, OtherFamiliesAreNotDetected) {
  const SyntheticTag tag = MakeSyntheticTag(kAprilTagFamilies[0], 5, 20, 60, 50);  // tag36h11
  DetectorConfig config;
  config.family = "tag25h9";
  EXPECT_TRUE(TagDetector(config).Detect(tag.image).empty());
}

TEST(DetectorTest, UnknownFamilyListsTheKnownOnes) {
  DetectorConfig config;
  config.family = "tag36h12";
  const std::string message = InputErrorOf([&] { TagDetector detector(config); });
  EXPECT_THAT(message, HasSubstr("\"tag36h12\""));
  for (const AprilTagFamily& family : kAprilTagFamilies) {
    EXPECT_THAT(message, HasSubstr(family.name));
  }
}

TEST(DetectorTest, OversizedDecodeTableIsRefused) {
  DetectorConfig config;
  config.family = "tagStandard52h13";  // 2 bits: 48714 codes x 2705 variants x 3 slots x 16 B
  const std::string message = InputErrorOf([&] { TagDetector detector(config); });
  EXPECT_THAT(message, HasSubstr("max_hamming is 2 for family tagStandard52h13"));
  EXPECT_THAT(message, HasSubstr("6032"));  // MiB
  // FittingMaxHamming picks what fits: 2 where the table is small, 1 for the three large ones.
  EXPECT_EQ(FittingMaxHamming("tag36h11"), 2);
  EXPECT_EQ(FittingMaxHamming("tagStandard41h12"), 2);
  for (const char* large : {"tagCircle49h12", "tagStandard52h13", "tagCustom48h12"}) {
    EXPECT_EQ(FittingMaxHamming(large), 1) << large;
    DetectorConfig fitted;
    fitted.family = large;
    fitted.max_hamming = FittingMaxHamming(large);
    EXPECT_NO_THROW(TagDetector{fitted}) << large;
  }
  EXPECT_EQ(FittingMaxHamming("tag36h11", 0), 0);
  EXPECT_THROW(FittingMaxHamming("tag99h99"), InputError);
}

TEST(DetectorTest, ConfigErrorsNameTheField) {
  struct Case {
    DetectorConfig config;
    const char* expected;
  };
  std::vector<Case> cases(7);
  cases[0].config.decimate = 0.5;
  cases[0].expected = "detector decimate is 0.5";
  cases[1].config.decimate = NAN;
  cases[1].expected = "detector decimate is nan";
  cases[2].config.blur_sigma = INFINITY;
  cases[2].expected = "detector blur_sigma is inf";
  cases[3].config.threads = 0;
  cases[3].expected = "detector threads is 0";
  cases[4].config.max_hamming = 4;
  cases[4].expected = "detector max_hamming is 4";
  cases[5].config.min_decision_margin = -1.0;
  cases[5].expected = "detector min_decision_margin is -1";
  cases[6].config.decode_sharpening = -0.25;
  cases[6].expected = "detector decode_sharpening is -0.25";
  for (const Case& c : cases) {
    EXPECT_THAT(InputErrorOf([&] { TagDetector detector(c.config); }), HasSubstr(c.expected));
  }
}

TEST(DetectorTest, RejectsImagesThatAreNotGrey8) {
  const TagDetector detector;
  EXPECT_THAT(InputErrorOf([&] { detector.Detect(cv::Mat()); }), HasSubstr("size 0x0"));
  EXPECT_THAT(InputErrorOf([&] { detector.Detect(cv::Mat(48, 64, CV_8UC3)); }),
              HasSubstr("type CV_8UC3 and size 64x48"));
  EXPECT_THAT(InputErrorOf([&] { detector.Detect(cv::Mat(48, 64, CV_16UC1)); }),
              HasSubstr("CV_16UC1"));
}

TEST(DetectorTest, ImageViewsWithAStrideWork) {
  const SyntheticTag tag = MakeSyntheticTag(kAprilTagFamilies[0], 42, 16, 150, 100);
  const cv::Rect roi(101, 67, 300, 250);  // odd offsets; rows keep the parent's stride
  const cv::Mat view = tag.image(roi);
  ASSERT_FALSE(view.isContinuous());
  const auto detections = TagDetector(Unrefined()).Detect(view);
  ASSERT_EQ(detections.size(), 1u);
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector2d expected = tag.corners_px[c] - Eigen::Vector2d(roi.x, roi.y);
    EXPECT_LT((detections[0].corners_px[c] - expected).norm(), 0.02) << c;
  }
}

TEST(DetectorTest, BlurDoesNotTouchTheCallersImage) {
  const SyntheticTag tag = MakeSyntheticTag(kAprilTagFamilies[0], 3, 20, 60, 50);
  const cv::Mat before = tag.image.clone();
  for (double sigma : {0.8, -0.8}) {
    DetectorConfig config;
    config.blur_sigma = sigma;
    const auto detections = TagDetector(config).Detect(tag.image);
    ASSERT_EQ(detections.size(), 1u) << sigma;
    EXPECT_EQ(detections[0].id, 3);
    EXPECT_EQ(cv::norm(tag.image, before, cv::NORM_INF), 0.0) << sigma;
  }
}

TEST(DetectorTest, MinDecisionMarginFilters) {
  const SyntheticTag tag = MakeSyntheticTag(kAprilTagFamilies[0], 3, 20, 60, 50);
  const auto all = TagDetector().Detect(tag.image);
  ASSERT_EQ(all.size(), 1u);
  DetectorConfig config;
  config.min_decision_margin = all[0].decision_margin + 1.0;
  EXPECT_TRUE(TagDetector(config).Detect(tag.image).empty());
  config.min_decision_margin = all[0].decision_margin - 1.0;
  EXPECT_EQ(TagDetector(config).Detect(tag.image).size(), 1u);
}

TEST(DetectorTest, BlankImageHasNoTags) {
  EXPECT_TRUE(TagDetector().Detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(128))).empty());
  // libapriltag itself crashes on these (under 3 px high after decimation).
  for (double decimate : {1.0, 1.5, 2.0, 4.0}) {
    DetectorConfig config;
    config.decimate = decimate;
    const TagDetector detector(config);
    for (auto [width, height] : {std::pair{1, 1}, std::pair{100, 1}, std::pair{100, 2},
                                 std::pair{2, 100}, std::pair{64, 15}, std::pair{31, 31}}) {
      EXPECT_TRUE(detector.Detect(cv::Mat(height, width, CV_8UC1, cv::Scalar(0))).empty())
          << width << "x" << height << " at decimate " << decimate;
    }
  }
}

TEST(DetectorTest, MovesOwnership) {
  const SyntheticTag tag = MakeSyntheticTag(kAprilTagFamilies[0], 9, 20, 60, 50);
  DetectorConfig config;
  config.family = "tag36h11";
  config.decimate = 1.5;
  TagDetector a(config);
  TagDetector b(std::move(a));
  EXPECT_EQ(b.config().decimate, 1.5);
  ASSERT_EQ(b.Detect(tag.image).size(), 1u);
  EXPECT_THAT(InputErrorOf([&] { a.Detect(tag.image); }), HasSubstr("moved from"));  // NOLINT

  TagDetector c;
  c = std::move(b);
  ASSERT_EQ(c.Detect(tag.image).size(), 1u);
  EXPECT_EQ(c.Detect(tag.image)[0].id, 9);
  a = std::move(c);  // a moved-from detector can be assigned again
  EXPECT_EQ(a.Detect(tag.image).size(), 1u);
}

}  // namespace
}  // namespace vantage::vision
