#include "vantage/vision/detector.h"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

#include <apriltag/apriltag.h>
#include <Eigen/LU>

#include "vantage/apriltag/families.h"
#include "vantage/core/error.h"
#include "vantage/vision/corner_refine.h"

namespace vantage::vision {
namespace {

// The smallest family (tag16h5) is 8 cells wide with its white border: an image (after
// decimation) narrower than 8 px cannot hold a tag at even 1 px per cell.
constexpr double kMinTagCells = 8.0;

// libapriltag's quick_decode_init calls exit(-1) when it cannot allocate its table, and
// overcommitting systems hand out the memory and then kill the process while it fills it.
constexpr double kMaxDecodeTableBytes = 256.0 * 1024.0 * 1024.0;

// The table quick_decode_init allocates (apriltag.c): 3 slots per entry, one entry per code and
// per code with up to max_hamming of its bits flipped, each slot a 16-byte quick_decode_entry.
// Computed in double because libapriltag's own int overflows for the large families at 3 bits.
double DecodeTableBytes(const apriltag_family_t& family, int max_hamming) {
  const double n = family.ncodes;
  const double b = family.nbits;
  double entries = n;
  if (max_hamming >= 1) entries += n * b;
  if (max_hamming >= 2) entries += n * b * (b - 1.0);
  if (max_hamming >= 3) entries += n * b * (b - 1.0) * (b - 2.0);
  return 3.0 * entries * 16.0;
}

void Validate(const DetectorConfig& c) {
  VANTAGE_THROW_UNLESS(std::isfinite(c.decimate) && c.decimate >= 1.0,
                       "detector decimate is " << c.decimate);
  VANTAGE_THROW_UNLESS(std::isfinite(c.blur_sigma), "detector blur_sigma is " << c.blur_sigma);
  VANTAGE_THROW_UNLESS(c.threads >= 1, "detector threads is " << c.threads);
  VANTAGE_THROW_UNLESS(std::isfinite(c.decode_sharpening) && c.decode_sharpening >= 0.0,
                       "detector decode_sharpening is " << c.decode_sharpening);
  VANTAGE_THROW_UNLESS(c.max_hamming >= 0 && c.max_hamming <= 3,
                       "detector max_hamming is " << c.max_hamming);
  VANTAGE_THROW_UNLESS(std::isfinite(c.min_decision_margin) && c.min_decision_margin >= 0.0,
                       "detector min_decision_margin is " << c.min_decision_margin);
}

}  // namespace

struct TagDetector::Impl {
  DetectorConfig config;
  const AprilTagFamily* functions = nullptr;
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;

  ~Impl() {
    // The detector frees the family's decode table (clear_families), so it goes first.
    if (detector != nullptr) apriltag_detector_destroy(detector);
    if (family != nullptr) functions->destroy(family);
  }
};

int FittingMaxHamming(const std::string& family, int wanted) {
  VANTAGE_THROW_UNLESS(wanted >= 0 && wanted <= 3, "max_hamming is " << wanted);
  const AprilTagFamily* functions = FindAprilTagFamily(family);
  VANTAGE_THROW_UNLESS(functions != nullptr, "detector family is \""
                                                 << family
                                                 << "\"; known families: " << AprilTagFamilyList());
  apriltag_family_t* f = functions->create();
  VANTAGE_DEMAND(f != nullptr);
  int h = wanted;
  while (h > 0 && DecodeTableBytes(*f, h) > kMaxDecodeTableBytes) --h;
  functions->destroy(f);
  return h;
}

TagDetector::TagDetector(const DetectorConfig& config) : impl_(std::make_unique<Impl>()) {
  Validate(config);
  impl_->config = config;
  impl_->functions = FindAprilTagFamily(config.family);
  VANTAGE_THROW_UNLESS(
      impl_->functions != nullptr,
      "detector family is \"" << config.family << "\"; known families: " << AprilTagFamilyList());
  impl_->family = impl_->functions->create();
  VANTAGE_DEMAND(impl_->family != nullptr);
  const double table_bytes = DecodeTableBytes(*impl_->family, config.max_hamming);
  VANTAGE_THROW_UNLESS(table_bytes <= kMaxDecodeTableBytes,
                       "detector max_hamming is " << config.max_hamming << " for family "
                                                  << config.family << ", whose decode table would "
                                                  << "take " << table_bytes / (1024.0 * 1024.0)
                                                  << " MiB; lower max_hamming");

  impl_->detector = apriltag_detector_create();
  VANTAGE_DEMAND(impl_->detector != nullptr);
  apriltag_detector_t& td = *impl_->detector;
  td.quad_decimate = static_cast<float>(config.decimate);
  td.quad_sigma = static_cast<float>(config.blur_sigma);
  td.nthreads = config.threads;
  td.refine_edges = config.refine_edges;
  td.decode_sharpening = config.decode_sharpening;
  td.debug = false;
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, config.max_hamming);
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&& other) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&& other) noexcept = default;

const DetectorConfig& TagDetector::config() const {
  VANTAGE_THROW_UNLESS(impl_ != nullptr, "TagDetector was moved from");
  return impl_->config;
}

std::vector<TagDetection> TagDetector::Detect(const cv::Mat& grey) const {
  VANTAGE_THROW_UNLESS(impl_ != nullptr, "TagDetector was moved from");
  return Detect(grey, impl_->config.decimate);
}

std::vector<TagDetection> TagDetector::Detect(const cv::Mat& grey, double decimate) const {
  VANTAGE_THROW_UNLESS(impl_ != nullptr, "TagDetector was moved from");
  VANTAGE_THROW_UNLESS(std::isfinite(decimate) && decimate >= 1.0,
                       "detector decimate is " << decimate);
  VANTAGE_THROW_UNLESS(!grey.empty() && grey.type() == CV_8UC1, "image to detect tags in has type "
                                                                    << cv::typeToString(grey.type())
                                                                    << " and size " << grey.cols
                                                                    << "x" << grey.rows);
  // libapriltag 3.3 crashes on images under 3 px high after decimation (and under 3 px wide at
  // decimate 1.5); the smallest family is 8 cells wide, so anything under 8 px cannot hold a tag.
  const double min_side_px = kMinTagCells * decimate;
  if (grey.cols < min_side_px || grey.rows < min_side_px) return {};

  // With decimate 1 libapriltag blurs (or sharpens) the image it was given in place; it never
  // writes to it otherwise, so only then does it get a private copy.
  const bool writes_input = impl_->config.blur_sigma != 0.0 && decimate <= 1.0;
  cv::Mat pixels = writes_input ? grey.clone() : grey;
  image_u8_t image{pixels.cols, pixels.rows, static_cast<int32_t>(pixels.step[0]), pixels.data};

  impl_->detector->quad_decimate = static_cast<float>(decimate);
  zarray_t* found = apriltag_detector_detect(impl_->detector, &image);
  std::vector<TagDetection> detections;
  detections.reserve(zarray_size(found));
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->decision_margin < impl_->config.min_decision_margin) continue;
    TagDetection detection;
    detection.id = d->id;
    // libapriltag puts the top-left pixel's centre at (0.5, 0.5), vantage at (0, 0)
    // (docs/notation.md). This is the one place the offset is removed.
    for (int c = 0; c < 4; ++c) detection.corners_px[c] = {d->p[c][0] - 0.5, d->p[c][1] - 0.5};
    detection.center_px = {d->c[0] - 0.5, d->c[1] - 0.5};
    if (impl_->config.subpixel_corners) {
      CornerRefineConfig refine;
      refine.border_cells = impl_->family->width_at_border;
      if (const auto refined = RefineTagCorners(grey, detection.corners_px, refine)) {
        detection.corners_px = *refined;
        detection.corners_refined = true;
        // The centre's image is where the diagonals cross (a projective invariant).
        const Eigen::Vector2d& p0 = detection.corners_px[0];
        const Eigen::Vector2d& p1 = detection.corners_px[1];
        const Eigen::Vector2d& p2 = detection.corners_px[2];
        const Eigen::Vector2d& p3 = detection.corners_px[3];
        Eigen::Matrix2d m;
        m.col(0) = p2 - p0;
        m.col(1) = p3 - p1;
        if (std::abs(m.determinant()) > 1e-9) {
          const Eigen::Vector2d st = m.inverse() * (p3 - p0);
          detection.center_px = p0 + st(0) * (p2 - p0);
        }
      }
    }
    detection.decision_margin = d->decision_margin;
    detection.hamming = d->hamming;
    detections.push_back(detection);
  }
  apriltag_detections_destroy(found);
  return detections;
}

}  // namespace vantage::vision
