#pragma once

/// @file
/// One camera frame through the vision pipeline: detection (detector.h), each tag's pose
/// hypotheses (pose.h) and every bundle's joint pose hypotheses (target_pose.h). What the footage
/// command writes and the closed loop feeds the tracker (tracker.h).

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vantage/core/camera.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/pose.h"
#include "vantage/vision/target_pose.h"

namespace vantage::vision {

/// A detected tag with its pose hypotheses. Plain value.
struct TagObservation {
  TagDetection detection;  ///< corners (px), id, margin
  double size = 0.0;       ///< the tag size used for its pose (m)
  /// Both IPPE solutions, best first (EstimateTagPoses); empty when the corners are degenerate.
  std::vector<TagPose> poses;
};

/// Everything one frame says. Plain value.
struct FrameObservation {
  std::vector<TagObservation> tags;        ///< every detected tag, by id
  std::vector<TargetObservation> targets;  ///< every target with a visible bundle tag, by id
};

/// Pixel rectangles to search instead of the whole image (vision's region-of-interest mode).
/// Each is clipped to the image; empty after clipping means skipped. Overlapping rectangles are
/// searched separately, and a tag found in two is reported once (the one with the larger margin).
using SearchRegions = std::vector<cv::Rect>;

/// The tags in `grey` (TagDetector::Detect), or only those inside `regions` when given.
/// @throws InputError as TagDetector::Detect.
std::vector<TagDetection> DetectTags(const TagDetector& detector, const cv::Mat& grey,
                                     const std::optional<SearchRegions>& regions = std::nullopt);

/// Where, and how finely, to search a frame (DetectTagsIn): shrinking the image libapriltag
/// searches for quads (its quad_decimate) makes a search several times cheaper and loses small
/// and distant tags; edges, decoding and vantage's corners are refined at full resolution
/// either way. Plain value.
struct SearchPlan {
  bool whole = false;     ///< search the whole frame, at `decimate`
  double decimate = 1.0;  ///< the whole frame's and the coarse regions' decimation, >= 1
  SearchRegions fine;     ///< searched at full resolution (small or uncertain tags)
  SearchRegions coarse;   ///< searched at `decimate` (tags large enough to find shrunk)
};

/// The tags `plan` finds in `grey`, each reported once (the one with the larger margin).
/// Decimation 2 makes the search of a 640x480 render 2-4x cheaper (docs/benchmarks.md).
/// @throws InputError as TagDetector::Detect.
std::vector<TagDetection> DetectTagsIn(const TagDetector& detector, const cv::Mat& grey,
                                       const SearchPlan& plan);

/// The poses of detected tags of `family`: each tag's pose with the size its bundle gives it (or
/// `default_tag_size` (m) for ids in no bundle; 0 skips their poses), and the joint pose of every
/// target in `bundles` of that family.
/// @throws InputError as EstimateTargetPoses, or when default_tag_size is negative or not finite.
FrameObservation ObserveDetections(const std::vector<TagDetection>& detections,
                                   const std::string& family, const std::vector<TagBundle>& bundles,
                                   double default_tag_size, const CameraModel& camera,
                                   const TargetPoseConfig& config = {});

/// DetectTags then ObserveDetections with the detector's family.
/// @throws InputError as those.
FrameObservation ObserveFrame(const TagDetector& detector, const cv::Mat& grey,
                              const std::vector<TagBundle>& bundles, double default_tag_size,
                              const CameraModel& camera, const TargetPoseConfig& config = {},
                              const std::optional<SearchRegions>& regions = std::nullopt);

/// Region-of-interest growth of a tag seen in the last frame, for the next frame's search: the
/// margin is this fraction of the tag's larger side in the image (a tag moving by up to that
/// between frames stays inside), and at least kRegionMinMarginPx. Larger finds faster motion and
/// searches more pixels.
inline constexpr double kRegionGrowth = 0.6;
/// The smallest margin (px) of a region around a detection, for small, distant tags.
inline constexpr double kRegionMinMarginPx = 24.0;

/// The pixel rectangle to search in the next frame for a tag detected at `detection`: its
/// corners' bounding box grown on each side by max(kRegionMinMarginPx, kRegionGrowth * its larger
/// side) (px, pixel-centre convention; not clipped to the image).
cv::Rect RegionAroundDetection(const TagDetection& detection);

/// The pixel rectangle around the projections of a bundle's tags (with their white borders)
/// for a target predicted at X_CG, grown by `margin` (px on each side), or an empty rectangle
/// when no tag is in front of the camera. For SearchRegions.
cv::Rect PredictedRegion(const TagBundle& bundle, const Eigen::Isometry3d& X_CG,
                         const CameraModel& camera, double margin);

}  // namespace vantage::vision
