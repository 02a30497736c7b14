#include "vantage/vision/observe.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "vantage/core/error.h"
#include "vantage/core/frames.h"

namespace vantage::vision {
namespace {

// The printed tag, white border included, is this much wider than its black border for the
// families vantage renders (tag36h11: 10 cells against 8); regions use it as a safe bound.
constexpr double kPrintedOverBorder = 10.0 / 8.0;

// Adds `d` to `best`, one detection per id: the one with the larger margin.
void KeepBest(const TagDetection& d, std::map<int, TagDetection>& best) {
  auto [it, inserted] = best.emplace(d.id, d);
  if (!inserted && d.decision_margin > it->second.decision_margin) it->second = d;
}

// The tags inside `regions`, searched at `decimate`, into `best`.
void DetectInRegions(const TagDetector& detector, const cv::Mat& grey, const SearchRegions& regions,
                     double decimate, std::map<int, TagDetection>& best) {
  const cv::Rect image(0, 0, grey.cols, grey.rows);
  for (const cv::Rect& region : regions) {
    const cv::Rect r = region & image;
    if (r.empty()) continue;
    for (TagDetection d : detector.Detect(grey(r), decimate)) {
      const Eigen::Vector2d offset(r.x, r.y);
      for (Eigen::Vector2d& c : d.corners_px) c += offset;
      d.center_px += offset;
      KeepBest(d, best);
    }
  }
}

std::vector<TagDetection> Values(const std::map<int, TagDetection>& best) {
  std::vector<TagDetection> out;
  for (const auto& [id, d] : best) out.push_back(d);
  return out;
}

}  // namespace

std::vector<TagDetection> DetectTags(const TagDetector& detector, const cv::Mat& grey,
                                     const std::optional<SearchRegions>& regions) {
  if (!regions) return detector.Detect(grey);
  std::map<int, TagDetection> best;
  DetectInRegions(detector, grey, *regions, 1.0, best);
  return Values(best);
}

std::vector<TagDetection> DetectTagsIn(const TagDetector& detector, const cv::Mat& grey,
                                       const SearchPlan& plan) {
  std::map<int, TagDetection> best;
  if (plan.whole) {
    for (const TagDetection& d : detector.Detect(grey, plan.decimate)) KeepBest(d, best);
  }
  DetectInRegions(detector, grey, plan.fine, 1.0, best);
  DetectInRegions(detector, grey, plan.coarse, plan.decimate, best);
  return Values(best);
}

FrameObservation ObserveDetections(const std::vector<TagDetection>& detections,
                                   const std::string& family, const std::vector<TagBundle>& bundles,
                                   double default_tag_size, const CameraModel& camera,
                                   const TargetPoseConfig& config) {
  VANTAGE_THROW_UNLESS(std::isfinite(default_tag_size) && default_tag_size >= 0.0,
                       "default tag size is " << default_tag_size << " m");
  FrameObservation frame;
  for (const TagDetection& d : detections) {
    TagObservation tag;
    tag.detection = d;
    tag.size = default_tag_size;
    if (const TagBundle* bundle = FindBundleOfTag(bundles, family, d.id)) {
      for (const BundleTag& t : bundle->tags) {
        if (t.id == d.id) tag.size = t.size;
      }
    }
    if (tag.size > 0.0) {
      try {
        tag.poses = EstimateTagPoses(d, tag.size, camera);
      } catch (const InputError&) {
        // A degenerate quad (libapriltag can return a sliver at grazing angles) has no pose;
        // the detection is still reported.
      }
    }
    frame.tags.push_back(std::move(tag));
  }
  frame.targets = EstimateTargetPoses(detections, family, bundles, camera, config);
  return frame;
}

FrameObservation ObserveFrame(const TagDetector& detector, const cv::Mat& grey,
                              const std::vector<TagBundle>& bundles, double default_tag_size,
                              const CameraModel& camera, const TargetPoseConfig& config,
                              const std::optional<SearchRegions>& regions) {
  return ObserveDetections(DetectTags(detector, grey, regions), detector.config().family, bundles,
                           default_tag_size, camera, config);
}

cv::Rect PredictedRegion(const TagBundle& bundle, const Eigen::Isometry3d& X_CG,
                         const CameraModel& camera, double margin) {
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  for (const BundleTag& tag : bundle.tags) {
    for (const Eigen::Vector3d& corner_T : TagCornersInTag(tag.size * kPrintedOverBorder)) {
      const Eigen::Vector3d p_C = X_CG * tag.X_GT * corner_T;
      if (!(p_C.z() > 1e-3)) continue;
      const Eigen::Vector2d uv = Project(camera, p_C);
      if (!uv.allFinite()) continue;
      u0 = std::min(u0, uv.x());
      v0 = std::min(v0, uv.y());
      u1 = std::max(u1, uv.x());
      v1 = std::max(v1, uv.y());
    }
  }
  if (!(u1 >= u0)) return {};
  // Clamp before converting so a target far off-image cannot overflow int.
  const auto clamp = [](double x) { return std::clamp(x, -1e6, 1e6); };
  const int x0 = static_cast<int>(std::floor(clamp(u0 - margin)));
  const int y0 = static_cast<int>(std::floor(clamp(v0 - margin)));
  const int x1 = static_cast<int>(std::ceil(clamp(u1 + margin)));
  const int y1 = static_cast<int>(std::ceil(clamp(v1 + margin)));
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

cv::Rect RegionAroundDetection(const TagDetection& d) {
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const Eigen::Vector2d& c : d.corners_px) {
    u0 = std::min(u0, c.x());
    v0 = std::min(v0, c.y());
    u1 = std::max(u1, c.x());
    v1 = std::max(v1, c.y());
  }
  const double margin = std::max(kRegionMinMarginPx, kRegionGrowth * std::max(u1 - u0, v1 - v0));
  return cv::Rect(static_cast<int>(u0 - margin), static_cast<int>(v0 - margin),
                  static_cast<int>(u1 - u0 + 2 * margin), static_cast<int>(v1 - v0 + 2 * margin));
}

}  // namespace vantage::vision
