#pragma once

/// @file
/// AprilTag detection with libapriltag (Olson 2011; Wang and Olson, "AprilTag 2", IROS 2016;
/// Krogius et al., "Flexible Layouts for Fiducial Tags", IROS 2019), Debian's libapriltag 3.3.
///
/// Pixel convention (docs/notation.md): the centre of the top-left pixel is (0, 0). libapriltag
/// puts it at (0.5, 0.5); TagDetector subtracts 0.5 from every coordinate it returns, and this is
/// the only place in vantage where that offset is handled.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace vantage::vision {

/// Detector settings. Plain copyable value; checked when a TagDetector is made.
struct DetectorConfig {
  /// The tag family, by libapriltag's name: tag36h11, tag25h9, tag16h5, tagCircle21h7,
  /// tagCircle49h12, tagStandard41h12, tagStandard52h13, tagCustom48h12 or tag36h10. Families with
  /// more bits give more ids and fewer false positives but need more pixels per tag to decode.
  std::string family = "tag36h11";
  /// Quad detection runs on the image shrunk by this factor (dimensionless, >= 1; 1.5 is
  /// special-cased by libapriltag). Decoding still uses the full image. Larger is faster (2: from
  /// 1.1 to 0.4 ms on a 640x480 render) but loses small or distant tags and moves corners (up to
  /// 0.3 px on the ViSP photo, even with refine_edges).
  double decimate = 1.0;
  /// Gaussian blur (standard deviation, px) of the image used for quad detection; 0 disables it,
  /// a negative value sharpens instead (libapriltag's quad_sigma). Blur (~0.8) helps very noisy
  /// images and costs detail on small tags. Any finite value. With decimate 1 libapriltag also
  /// decodes the blurred image; TagDetector blurs a copy, never the caller's image.
  double blur_sigma = 0.0;
  /// Worker threads (>= 1). More help only on large images: on a 2-core machine, 2 threads were
  /// slower than 1 on 640x480 images.
  int threads = 1;
  /// Snap each quad's edges to strong nearby gradients before decoding. Nearly free; recovers
  /// the corner accuracy that decimate > 1 loses, and on real photos (slightly blurred edges) it
  /// is what ViSP's reference corners use. It samples at truncated integer positions, so on
  /// perfectly sharp synthetic step edges it moves corners by up to 0.25 px (measured), where
  /// off they are exact to 0.02 px.
  bool refine_edges = true;
  /// Refine every corner to sub-pixel accuracy from straight lines fitted to the black border's
  /// edges (corner_refine.h), after libapriltag. Costs 10-30 us per tag (measured); on exact
  /// renders it brings the corners from up to 0.34 px to within 0.05 px, which is what keeps the
  /// facing error of a small head-on tag low. Tags with cells under 2.5 px keep libapriltag's
  /// corners. Turn it off to reproduce libapriltag's (and ViSP's) corners exactly.
  bool subpixel_corners = true;
  /// Sharpening of the sampled bit values before decoding, >= 0 (libapriltag's
  /// decode_sharpening). Helps small tags; may hurt in odd lighting.
  double decode_sharpening = 0.25;
  /// Most bit errors corrected when decoding, 0..3. More recovers damaged or blurred tags but
  /// raises the false-positive rate and the decode table's memory, which grows with the family:
  /// 2 bits need 36 MB for tag36h11 but 4.7-7.5 GB for tagCustom48h12, tagStandard52h13 and
  /// tagCircle49h12, which therefore need at most 1 (libapriltag ends the process when it cannot
  /// allocate the table; TagDetector refuses tables over 256 MiB instead).
  int max_hamming = 2;
  /// Detections whose decision margin (libapriltag's mean distance of the bit samples from the
  /// decision threshold, grey levels 0-255) is below this are dropped, >= 0. Higher rejects more
  /// false positives and more weak real tags; the margin is informative mostly for small tags.
  /// The twelve tags of the ViSP test photograph (about 40-90 px wide) score 74-119.
  double min_decision_margin = 20.0;
};

/// One detected tag, in the pixel-centre convention. Plain value.
struct TagDetection {
  int id = -1;  ///< the tag's id within the family
  /// The corners of the black border (px), in libapriltag's order: for the tag upright in its own
  /// frame T (x right, y down) they are (-s/2, +s/2), (+s/2, +s/2), (+s/2, -s/2), (-s/2, -s/2),
  /// i.e. bottom-left, bottom-right, top-right, top-left; counter-clockwise as seen in the image.
  std::array<Eigen::Vector2d, 4> corners_px{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                            Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  Eigen::Vector2d center_px{0.0, 0.0};  ///< the image of the tag centre (px), via the homography
  /// libapriltag's decision margin (grey levels): higher means a more confident decode.
  double decision_margin = 0.0;
  int hamming = 0;  ///< bit errors corrected to decode it (0 .. DetectorConfig::max_hamming)
  /// Whether corners_px are vantage's sub-pixel refinement (RefineTagCorners) rather than
  /// libapriltag's own corners (refinement off, or declined: a small, aliased or cluttered tag).
  bool corners_refined = false;
};

/// A libapriltag detector for one family: owns the apriltag_detector_t and the family (freed on
/// destruction). Movable, not copyable; a moved-from detector can only be destroyed or assigned.
/// The largest max_hamming, at most `wanted` (0..3), whose decode table for `family` stays within
/// the detector's 256 MiB: 2 for most families, 1 for tagCircle49h12, tagStandard52h13 and
/// tagCustom48h12 (whose 2-bit tables would take 4.5-7.2 GB).
/// @throws InputError for an unknown family (listing the known ones) or `wanted` outside 0..3.
int FittingMaxHamming(const std::string& family, int wanted = 2);

/// Not thread-safe: libapriltag keeps scratch state in the detector, so use one per thread.
class TagDetector {
 public:
  /// @throws InputError naming the field and its value when `config` is out of range (see
  /// DetectorConfig), for an unknown family (listing the known ones), or when the decode table
  /// would exceed 256 MiB (naming the family, max_hamming and the size). Building the table
  /// takes 0.1-0.2 s for tag36h11 and 0.8 s for tagStandard41h12 at 2 bits (measured), so make
  /// detectors once, not per frame.
  explicit TagDetector(const DetectorConfig& config = {});
  ~TagDetector();
  TagDetector(TagDetector&& other) noexcept;
  TagDetector& operator=(TagDetector&& other) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// The tags in `grey` (8-bit, one channel, any stride, not modified), sorted by id, then
  /// filtered by min_decision_margin. Each physical tag is reported once (libapriltag removes
  /// overlapping duplicates), but two distinct tags with the same id are both reported. An image
  /// under 8 * decimate px on a side cannot hold a tag (the smallest family is 8 cells wide) and
  /// gives none without calling libapriltag, which crashes on images under 3 px high.
  /// @throws InputError unless `grey` is non-empty and CV_8UC1, or when the detector was moved
  /// from.
  std::vector<TagDetection> Detect(const cv::Mat& grey) const;

  /// As Detect, with libapriltag's quad search at `decimate` (>= 1) for this call instead of
  /// DetectorConfig::decimate: one detector, and one decode table, serves full-resolution and
  /// decimated searches alike.
  /// @throws InputError as Detect, or for a `decimate` that is not finite and >= 1.
  std::vector<TagDetection> Detect(const cv::Mat& grey, double decimate) const;

  /// The configuration it was made with.
  const DetectorConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::vision
