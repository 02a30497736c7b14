#include "footage_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli_util.h"
#include "frame_source.h"
#include "vantage/core/camera.h"
#include "vantage/core/error.h"
#include "vantage/core/numbers.h"
#include "vantage/io/bag_camera_trajectory.h"
#include "vantage/io/bundle_io.h"
#include "vantage/io/calibration_io.h"
#include "vantage/io/camera_trajectory_io.h"
#include "vantage/io/image_pattern.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/placement/evaluation.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/facing.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/target_pose.h"
#include "vantage/vision/tracker.h"

namespace vantage::cli {
namespace {

// Region-of-interest mode searches around the last detections (vision::RegionAroundDetection).

struct FootageFlags {
  std::vector<std::string> inputs;  // one or more, fused into one tracker
  // The flags below with a list are given once for all inputs or once per input (ForInput).
  std::vector<std::string> image_topics;        // a bag's; none: its only image topic
  std::vector<std::string> camera_info_topics;  // a bag's; none: beside the image topic
  bool list = false;                            // list the bag's topics and stop
  bool show = false;                            // show the annotated frames in a window
  std::vector<std::string> camera_poses;  // CSVs of X_WC over time, one per input; none: still
  bool json = false;                      // with list: as one JSON object
  std::vector<std::string> cameras;       // one for every input, or one per input; none: bags' own

  std::vector<std::string> camera_pose_topics;  // bags' pose topics, one per input
  std::vector<std::string> camera_frames;  // with camera_pose_topics; none: the images' frame_id
  std::vector<std::string> world_frames;   // with camera_pose_topics; none: the poses' frame_id
  std::vector<std::string> camera_mounts;  // x,y,z,qx,qy,qz,qw: X_BC; none: /tf_static's
  std::vector<std::string> camera_names;
  std::string image_topic;  // the first input's image topic once opened (a bag's), for summary
  bool rectified = false;
  double tag_size = 0.0;  // 0: not given
  bool tag_size_given = false;
  std::string tag_sizes;                 // "3=0.1,4=0.12": per id, beside tag_size
  std::map<int, double> tag_size_of_id;  // tag_sizes parsed
  std::string family = "tag36h11";
  int max_hamming = -1;  // -1: the largest of 0..2 whose decode table fits
  double blur = 0.0;
  bool refine_edges = true;
  double decode_sharpening = vision::DetectorConfig{}.decode_sharpening;
  double min_margin = vision::DetectorConfig{}.min_decision_margin;
  std::string bundle;
  std::string out;
  std::string annotate;
  double fps = 0.0;
  double decimate = 1.0;
  int threads = 1;
  bool roi = false;
  int full_every = 10;
  long limit = -1;
  bool no_track = false;
  double d_opt = EvaluationParams{}.d_opt;
  double sigma = EvaluationParams{}.sigma;
};

cv::Mat ToGrey(const cv::Mat& image) {
  cv::Mat grey;
  cv::Mat eight = image;
  if (image.depth() == CV_16U) image.convertTo(eight, CV_8U, 1.0 / 257.0);
  if (eight.channels() == 1) {
    grey = eight;
  } else if (eight.channels() == 3) {
    cv::cvtColor(eight, grey, cv::COLOR_BGR2GRAY);
  } else if (eight.channels() == 4) {
    cv::cvtColor(eight, grey, cv::COLOR_BGRA2GRAY);
  }
  return grey;
}

std::string QuaternionColumns(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one sign, so equal rotations print equally
  return FormatNumber(q.w(), 9) + "," + FormatNumber(q.x(), 9) + "," + FormatNumber(q.y(), 9) +
         "," + FormatNumber(q.z(), 9);
}

// The footage's world frame without --camera-poses: the camera's level frame, x forward (z_C),
// y left (-x_C), z up (-y_C), origin at the optical centre. The camera is assumed level and
// still.
Eigen::Isometry3d LevelCameraPose() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return X_WC;
}

void DrawAxes(cv::Mat& image, const Eigen::Isometry3d& X_CT, double length,
              const CameraModel& camera) {
  const Eigen::Vector3d points[] = {{0, 0, 0}, {length, 0, 0}, {0, length, 0}, {0, 0, -length}};
  cv::Point2d uv[4];
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p_C = X_CT * points[i];
    if (p_C.z() <= 1e-3) return;
    const Eigen::Vector2d q = Project(camera, p_C);
    uv[i] = cv::Point2d(q.x(), q.y());
  }
  const cv::Scalar colours[] = {{0, 0, 255}, {0, 200, 0}, {255, 80, 0}};  // x red, y green, -z blue
  for (int i = 0; i < 3; ++i) {
    cv::line(image, uv[0] * 16, uv[i + 1] * 16, colours[i], 2, cv::LINE_AA, 4);
  }
}

// ---- Setting up: the flags checked, the calibration, the detector, the bundles, E.

// "3=0.1,4=0.12" as id -> size (m).
std::map<int, double> ParseTagSizes(const std::string& text) {
  std::map<int, double> sizes;
  if (text.empty()) return sizes;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    const std::string id_text = eq == std::string::npos ? "" : item.substr(0, eq);
    const std::string size_text = eq == std::string::npos ? "" : item.substr(eq + 1);
    VANTAGE_THROW_UNLESS(eq != std::string::npos && IsDecimalNumber(id_text) &&
                             id_text.find_first_of(".eE") == std::string::npos &&
                             IsDecimalNumber(size_text),
                         "--tag-sizes '" << text << "': '" << item
                                         << "' is not ID=SIZE (a tag id and its size in m)");
    const long id = std::stol(id_text);
    const double size = std::stod(size_text);
    VANTAGE_THROW_UNLESS(id >= 0 && id <= 1'000'000, "--tag-sizes '" << text << "': tag id "
                                                                     << id_text
                                                                     << " is not 0 to 1000000");
    VANTAGE_THROW_UNLESS(std::isfinite(size) && size > 0.0,
                         "--tag-sizes '" << text << "': tag " << id << " size is " << size_text
                                         << " m, expected > 0");
    VANTAGE_THROW_UNLESS(sizes.emplace(static_cast<int>(id), size).second,
                         "--tag-sizes '" << text << "': tag " << id << " is given twice");
  }
  return sizes;
}

// The size (m) of tag `id` outside the bundles: its own from --tag-sizes, else --tag-size; 0
// when neither gives one (the tag is reported without a pose).
double TagSizeOf(const FootageFlags& f, int id) {
  const auto it = f.tag_size_of_id.find(id);
  return it != f.tag_size_of_id.end() ? it->second : f.tag_size;
}

void CheckFrameFlags(const FootageFlags& f) {
  VANTAGE_THROW_UNLESS(f.tag_size_given || !f.tag_sizes.empty(),
                       "--tag-size or --tag-sizes is required (the tags' size in m)");
  VANTAGE_THROW_UNLESS(!f.tag_size_given || (std::isfinite(f.tag_size) && f.tag_size > 0.0),
                       "--tag-size is " << f.tag_size << " m, expected > 0");
  VANTAGE_THROW_UNLESS(f.fps >= 0.0 && std::isfinite(f.fps), "--fps is " << f.fps);
  VANTAGE_THROW_UNLESS(f.full_every >= 1, "--full-every is " << f.full_every << ", expected >= 1");
}

vision::TagDetector MakeDetector(const FootageFlags& f) {
  vision::DetectorConfig config;
  config.family = f.family;
  config.max_hamming =
      f.max_hamming >= 0 ? f.max_hamming : vision::FittingMaxHamming(f.family, config.max_hamming);
  config.decimate = f.decimate;
  config.threads = f.threads;
  config.blur_sigma = f.blur;
  config.refine_edges = f.refine_edges;
  config.decode_sharpening = f.decode_sharpening;
  config.min_decision_margin = f.min_margin;
  return vision::TagDetector(config);
}

// The bundles of --bundle in the detector's family; none without --bundle.
std::vector<TagBundle> LoadFamilyBundles(const FootageFlags& f) {
  std::vector<TagBundle> bundles;
  if (f.bundle.empty()) return bundles;
  bundles = LoadTagBundles(f.bundle);
  bundles.erase(std::remove_if(bundles.begin(), bundles.end(),
                               [&](const TagBundle& b) { return b.family != f.family; }),
                bundles.end());
  VANTAGE_THROW_UNLESS(!bundles.empty(), "--bundle '" << f.bundle << "' has no bundle of family "
                                                      << f.family << " (--family)");
  return bundles;
}

EvaluationParams EvaluationOf(const FootageFlags& f) {
  EvaluationParams evaluation;
  evaluation.d_opt = f.d_opt;
  evaluation.sigma = f.sigma;
  VANTAGE_THROW_UNLESS(std::isfinite(f.d_opt) && f.d_opt > 0.0, "--d-opt is " << f.d_opt);
  VANTAGE_THROW_UNLESS(std::isfinite(f.sigma) && f.sigma > 0.0, "--sigma is " << f.sigma);
  return evaluation;
}

// What every frame goes through, fixed for the whole footage.
struct FootagePipeline {
  const FootageFlags& flags;
  const vision::TagDetector& detector;
  const std::vector<TagBundle>& bundles;  // of the detector's family
  EvaluationParams evaluation;
  vision::TrackerConfig tracker_config;
};

// One input and its camera: the frames, the calibration, the recorded poses, and what its frames
// carry from one to the next.
struct FootageFeed {
  std::string input;
  std::unique_ptr<FrameSource> source;
  CameraModel camera;
  // The camera's recorded poses (--camera-poses or --camera-pose-topic); without them it stands
  // at LevelCameraPose.
  std::optional<CameraTrajectory> trajectory;
  double fps = 30.0;                   // for the times of frames without a recorded one
  long frame = -1;                     // the last frame read; -1 before the first
  double last_time = -1.0;             // the last processed frame's time_s
  std::optional<SourceFrame> pending;  // read ahead, to merge the feeds in time order
  bool ended = false;                  // no frame left (or damaged: FootageTally::corrupt)
  std::vector<cv::Rect> last_boxes;    // around the last frame's tags (region-of-interest)
  int since_full = 0;                  // frames since the last full-frame search

  // What the trajectory's clock reads at the footage's time 0: 0 for --camera-poses (the
  // footage's clock), the first frame's stamp for a bag's poses (s since the epoch).
  double trajectory_offset_s = 0.0;
  bool trajectory_absolute = false;                // a bag's poses, in s since the epoch
  std::string trajectory_flag = "--camera-poses";  // names the trajectory in messages
};

// What the pipeline carries from one frame to the next, over all feeds.
struct FootageState {
  vision::TrackerState tracker;
  std::map<int, TagBundle> single_tags;  // targets of tags in no bundle, one per id
};

// What the frames add up to, for the summary.
struct FootageTally {
  long frame = -1;  // the last frame read; -1 before the first
  long processed = 0, skipped = 0, tag_rows = 0, target_rows = 0;
  double detect_time = 0.0, pipeline_time = 0.0;  // s
  std::vector<std::string> problems;              // one line per skipped frame
  bool interrupted = false;                       // a signal ended the run early
  std::string corrupt;  // why the input ended early (a corrupt bag); empty when it did not
  std::optional<double> first_stamp_s;  // the first frame's recorded time (s since the epoch)
  bool live = false;                    // a live source
  long dropped = 0;                     // live frames replaced by newer ones before processing
};

// A frame's number (from 0) and time (s).
struct FrameStamp {
  int camera = 0;  // the input (feed) it comes from
  long frame = 0;
  double time = 0.0;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  // the camera in the footage's world
};

// ---- One frame

// A frame in grey, or why it cannot be processed (`error` set).
struct GreyFrame {
  cv::Mat grey;
  std::string error;
};

// `read_error`: the source's problem with the frame, if any.
GreyFrame ToCheckedGrey(const cv::Mat& image, const std::string& read_error,
                        const CameraIntrinsics& k) {
  GreyFrame frame;
  frame.error = read_error;
  frame.grey = frame.error.empty() ? ToGrey(image) : cv::Mat();
  if (frame.error.empty() && frame.grey.empty()) frame.error = "unsupported image type";
  if (frame.error.empty() && (frame.grey.cols != k.width || frame.grey.rows != k.height)) {
    frame.error = "image is " + std::to_string(frame.grey.cols) + "x" +
                  std::to_string(frame.grey.rows) + ", the calibration " + std::to_string(k.width) +
                  "x" + std::to_string(k.height);
  }
  return frame;
}

// Region-of-interest mode: search near the last detections, with a full pass now and then and
// whenever the last frame found nothing.
std::optional<vision::SearchRegions> NextSearchRegions(const FootageFlags& f, FootageFeed& feed) {
  if (f.roi && !feed.last_boxes.empty() && feed.since_full + 1 < f.full_every) {
    ++feed.since_full;
    return feed.last_boxes;
  }
  feed.since_full = 0;
  return std::nullopt;
}

// A frame through detection, pose and tracking.
struct FrameObserved {
  vision::FrameObservation seen;
  std::vector<TagBundle> bundles;  // the bundles and the single tags seen so far
  double detect_time = 0.0;        // s, detection alone
  double pipeline_time = 0.0;      // s, detection, poses and tracking
};

FrameObserved ObserveAndTrack(const FootagePipeline& p, FootageFeed& feed, FootageState& state,
                              const cv::Mat& grey, const FrameStamp& at) {
  const FootageFlags& f = p.flags;
  const std::optional<vision::SearchRegions> regions = NextSearchRegions(f, feed);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<vision::TagDetection> detections =
      vision::DetectTags(p.detector, grey, regions);
  const auto t1 = std::chrono::steady_clock::now();
  for (const vision::TagDetection& d : detections) {
    if (!FindBundleOfTag(p.bundles, f.family, d.id) && !state.single_tags.count(d.id)) {
      const double size = TagSizeOf(f, d.id);
      if (size > 0.0) state.single_tags.emplace(d.id, SingleTagBundle(d.id, size, f.family));
    }
  }
  FrameObserved out;
  out.bundles = p.bundles;
  for (const auto& [id, b] : state.single_tags) out.bundles.push_back(b);
  out.seen = vision::ObserveDetections(detections, f.family, out.bundles, f.tag_size, feed.camera);
  std::vector<vision::TargetObservation> upright;
  for (const vision::TargetObservation& t : out.seen.targets) {
    vision::TargetObservation standing = vision::UprightHypotheses(t, at.X_WC);
    if (!standing.hypotheses.empty()) upright.push_back(std::move(standing));
  }
  out.seen.targets = std::move(upright);
  std::vector<vision::TargetMeasurement> measurements;
  for (const vision::TargetObservation& t : out.seen.targets) {
    measurements.push_back(vision::MeasurementFromObservation(t, at.X_WC, at.time, at.camera));
  }
  if (!f.no_track) {
    state.tracker = vision::UpdateTracker(state.tracker, measurements, p.tracker_config).state;
  }
  const auto t2 = std::chrono::steady_clock::now();
  out.detect_time = std::chrono::duration<double>(t1 - t0).count();
  out.pipeline_time = std::chrono::duration<double>(t2 - t0).count();
  return out;
}

// A row of detections.csv.
std::string DetectionRow(const FrameStamp& at, const vision::TagObservation& tag) {
  const vision::TagDetection& d = tag.detection;
  std::ostringstream row;
  row << at.frame << "," << FormatNumber(at.time) << "," << d.id;
  for (const Eigen::Vector2d& c : d.corners_px)
    row << "," << FormatNumber(c.x(), 8) << "," << FormatNumber(c.y(), 8);
  if (!tag.poses.empty()) {
    const Eigen::Isometry3d& X_CT = tag.poses[0].X_CT;
    row << "," << FormatNumber(X_CT.translation().x(), 8) << ","
        << FormatNumber(X_CT.translation().y(), 8) << "," << FormatNumber(X_CT.translation().z(), 8)
        << "," << QuaternionColumns(X_CT.linear()) << ","
        << FormatNumber(vision::RelativeYaw(X_CT) / kRadPerDeg, 6) << ","
        << FormatNumber(tag.poses[0].reprojection_error_px, 5);
  } else {
    row << ",,,,,,,,,";
  }
  if (tag.poses.size() >= 2) {
    row << "," << FormatNumber(vision::RelativeYaw(tag.poses[1].X_CT) / kRadPerDeg, 6) << ","
        << FormatNumber(tag.poses[1].reprojection_error_px, 5);
  } else {
    row << ",,";
  }
  row << "," << FormatNumber(d.decision_margin, 5) << "," << d.hamming << "," << at.camera;
  return row.str();
}

// A target's evaluation E and its relative facing (rad), as the annotation labels it.
struct TargetFacing {
  double evaluation = 0.0;
  double relative = 0.0;
};

// A row of targets.csv and the target's facing.
struct TargetReport {
  std::string row;
  TargetFacing facing;
};

TargetReport ReportTarget(const FootagePipeline& p, const FrameStamp& at,
                          const vision::TargetObservation& t,
                          const std::vector<vision::TrackedTarget>& tracked,
                          const std::vector<TagBundle>& bundles) {
  const vision::TargetPoseHypothesis& h = t.hypotheses[0];
  const vision::PlanarEstimate planar = vision::PlanarPoseInWorld(at.X_WC, h);
  // Relative facing: the target's facing against its bearing back toward the camera; 0 when it
  // faces the camera squarely (the same sense as the tags' yaw_deg).
  const Vector2 p_WC = at.X_WC.translation().head<2>();
  const Vector2 position = planar.X_WG.position();
  const auto bearing_to_camera = [&](double x, double y) {
    return std::atan2(p_WC.y() - y, p_WC.x() - x);
  };
  const double relative =
      WrapAngle(planar.X_WG.theta - bearing_to_camera(position.x(), position.y()));
  double tracked_relative = NAN;
  for (const vision::TrackedTarget& tt : tracked) {
    if (tt.target_id == t.target_id) {
      tracked_relative = WrapAngle(tt.pose.theta - bearing_to_camera(tt.pose.x, tt.pose.y));
    }
  }
  const double e = vision::EvaluationFromEstimate(p_WC, position, planar.X_WG.theta, p.evaluation);
  std::string name;
  for (const TagBundle& b : bundles) {
    if (b.target_id == t.target_id) name = b.name;
  }
  std::string tags;
  for (int id : t.tag_ids) tags += (tags.empty() ? "" : " ") + std::to_string(id);
  std::ostringstream row;
  row << at.frame << "," << FormatNumber(at.time) << "," << t.target_id << ",\"" << name << "\","
      << tags << "," << t.hypotheses.size() << "," << FormatNumber(h.X_CG.translation().x(), 8)
      << "," << FormatNumber(h.X_CG.translation().y(), 8) << ","
      << FormatNumber(h.X_CG.translation().z(), 8) << "," << QuaternionColumns(h.X_CG.linear())
      << "," << FormatNumber(h.reprojection_error_px, 5) << ","
      << FormatNumber(h.X_CG.translation().norm(), 6) << ","
      << FormatNumber(relative / kRadPerDeg, 6) << ","
      << (std::isnan(tracked_relative) ? "" : FormatNumber(tracked_relative / kRadPerDeg, 6)) << ","
      << FormatNumber(std::sqrt(std::max(0.0, planar.covariance(2, 2))) / kRadPerDeg, 4) << ","
      << FormatNumber(e, 6) << "," << FormatNumber(position.x(), 8) << ","
      << FormatNumber(position.y(), 8) << "," << FormatNumber(planar.X_WG.theta / kRadPerDeg, 6)
      << "," << at.camera;
  return {row.str(), {e, relative}};
}

// ---- The annotated video

// One tag on the annotated frame: its outline, its axes, its id and its targets' E and facing.
void DrawTag(cv::Mat& canvas, const vision::TagObservation& tag,
             const vision::FrameObservation& seen, const std::map<int, TargetFacing>& facing_of,
             const CameraModel& camera) {
  std::vector<cv::Point> outline;
  for (const Eigen::Vector2d& c : tag.detection.corners_px) {
    outline.emplace_back(static_cast<int>(std::lround(c.x() * 16)),
                         static_cast<int>(std::lround(c.y() * 16)));
  }
  cv::polylines(canvas, outline, true, cv::Scalar(0, 255, 255), 2, cv::LINE_AA, 4);
  if (!tag.poses.empty()) DrawAxes(canvas, tag.poses[0].X_CT, 0.5 * tag.size, camera);
  const Eigen::Vector2d c = tag.detection.center_px;
  std::string label = "id " + std::to_string(tag.detection.id);
  for (const auto& t : seen.targets) {
    if (std::find(t.tag_ids.begin(), t.tag_ids.end(), tag.detection.id) == t.tag_ids.end())
      continue;
    const TargetFacing& facing = facing_of.at(t.target_id);
    char text[64];
    std::snprintf(text, sizeof(text), "  E %.2f  %+.0f deg", facing.evaluation,
                  facing.relative / kRadPerDeg);
    label += text;
  }
  const cv::Point at(static_cast<int>(c.x()) - 30, static_cast<int>(c.y()) - 8);
  cv::putText(canvas, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(canvas, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

// The frame (in colour when it is 8-bit BGR, else its grey) with every tag drawn and stamped.
cv::Mat AnnotatedFrame(const cv::Mat& image, const cv::Mat& grey,
                       const vision::FrameObservation& seen,
                       const std::map<int, TargetFacing>& facing_of, const CameraModel& camera,
                       const FrameStamp& at) {
  cv::Mat canvas;
  if (image.channels() == 3 && image.depth() == CV_8U) {
    canvas = image.clone();
  } else {
    cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  }
  for (const vision::TagObservation& tag : seen.tags) DrawTag(canvas, tag, seen, facing_of, camera);
  char stamp[64];
  std::snprintf(stamp, sizeof(stamp), "frame %ld  t = %.2f s", at.frame, at.time);
  cv::putText(canvas, stamp, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
  return canvas;
}

// The --annotate video: written to a hidden partial file beside it, opened at the first frame
// (which gives its size) and moved into place by Finish.
class AnnotationVideo {
 public:
  AnnotationVideo(std::string path, double fps) : path_(std::move(path)), fps_(fps) {}

  void Write(const cv::Mat& canvas) {
    if (!writer_) {
      const std::filesystem::path p(path_);
      temp_ = (p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string()))
                  .string();
      writer_ = std::make_unique<cv::VideoWriter>(temp_, cv::CAP_FFMPEG,
                                                  cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_,
                                                  canvas.size(), true);
      VANTAGE_THROW_UNLESS(writer_->isOpened(),
                           "--annotate '" << path_ << "' cannot be written as a video");
    }
    writer_->write(canvas);
  }

  // Closes the video and moves it into place; nothing when no frame was written.
  void Finish() {
    if (!writer_) return;
    writer_->release();
    writer_.reset();
    VANTAGE_THROW_UNLESS(std::rename(temp_.c_str(), path_.c_str()) == 0,
                         "--annotate: cannot move the video into '" << path_ << "'");
  }

 private:
  std::string path_;
  double fps_;
  std::string temp_;
  std::unique_ptr<cv::VideoWriter> writer_;
};

// ---- The frames

// Where a frame's results go.
struct FootageOutputs {
  CsvWriter& detections;
  CsvWriter& targets;
  AnnotationVideo* video;  // null without --annotate
  bool show = false;       // --show: the annotated frames in a window
};

// A readable frame: observed, tracked, written to the CSVs (and the video), counted.
void ProcessFrame(const FootagePipeline& p, FootageFeed& feed, FootageState& state,
                  const FrameStamp& at, const cv::Mat& image, const cv::Mat& grey,
                  FootageOutputs& out, FootageTally& tally) {
  const FrameObserved observed = ObserveAndTrack(p, feed, state, grey, at);
  tally.detect_time += observed.detect_time;
  tally.pipeline_time += observed.pipeline_time;
  ++tally.processed;

  feed.last_boxes.clear();
  for (const vision::TagObservation& tag : observed.seen.tags) {
    out.detections.Row(DetectionRow(at, tag));
    ++tally.tag_rows;
    feed.last_boxes.push_back(vision::RegionAroundDetection(tag.detection));
  }
  const std::vector<vision::TrackedTarget> tracked =
      p.flags.no_track ? std::vector<vision::TrackedTarget>{}
                       : vision::TrackedTargets(state.tracker, at.time, p.tracker_config);
  std::map<int, TargetFacing> facing_of;
  for (const vision::TargetObservation& t : observed.seen.targets) {
    const TargetReport report = ReportTarget(p, at, t, tracked, observed.bundles);
    facing_of[t.target_id] = report.facing;
    out.targets.Row(report.row);
    ++tally.target_rows;
  }
  if (out.video || out.show) {
    const cv::Mat annotated =
        AnnotatedFrame(image, grey, observed.seen, facing_of, feed.camera, at);
    if (out.video) out.video->Write(annotated);
    if (out.show) {
      cv::imshow("vantage footage", annotated);
      cv::waitKey(1);  // lets the window draw; key presses are ignored
    }
  }
}

// Sets the camera's pose at the frame's time; returns why there is none (empty when there is).
std::string PlaceCamera(const FootageFeed& feed, FrameStamp& at) {
  if (!feed.trajectory) {
    at.X_WC = LevelCameraPose();
    return "";
  }
  // A bag's stamps minus the first and plus it again give the stamp back exactly (the
  // subtraction of nearby doubles is exact), so a frame finds the pose of its own stamp.
  const std::optional<Eigen::Isometry3d> X_WC =
      PoseAt(*feed.trajectory, at.time + feed.trajectory_offset_s);
  if (X_WC) {
    at.X_WC = *X_WC;
    return "";
  }
  const double offset = feed.trajectory_offset_s;
  return "no camera pose at " + FormatNumber(at.time, 9) + " s (" + feed.trajectory_flag +
         " covers " + FormatNumber(feed.trajectory->poses.front().time_s - offset, 9) + " to " +
         FormatNumber(feed.trajectory->poses.back().time_s - offset, 9) + " s)";
}

// Reads a feed's next frame into `pending`; a damaged input ends it (tally.corrupt says why).
void ReadAhead(FootageFeed& feed, FootageTally& tally) {
  try {
    feed.pending = feed.source->Next();
  } catch (const InputError& e) {
    feed.pending.reset();
    if (tally.corrupt.empty()) tally.corrupt = e.what();
  }
  feed.ended = !feed.pending.has_value();
}

// A frame's time (s): its recorded time from the earliest first recorded time of all feeds, or
// its number over its feed's rate.
double FrameTime(const FootageFeed& feed, const SourceFrame& frame, const FootageTally& tally) {
  if (!frame.stamp_s || !tally.first_stamp_s) return (feed.frame + 1) / feed.fps;
  return *frame.stamp_s - *tally.first_stamp_s;
}

// The feed whose pending frame comes first in time (ties to the first feed), or none.
std::optional<std::size_t> NextFeed(const std::vector<FootageFeed>& feeds,
                                    const FootageTally& tally) {
  std::optional<std::size_t> best;
  double best_time = 0.0;
  for (std::size_t i = 0; i < feeds.size(); ++i) {
    if (!feeds[i].pending) continue;
    const double t = FrameTime(feeds[i], *feeds[i].pending, tally);
    if (!best || t < best_time) best = i, best_time = t;
  }
  return best;
}

// Why the frame cannot be processed (empty when it can); sets its camera pose.
std::string CheckFrame(const FootageFeed& feed, const SourceFrame& read, FrameStamp& at) {
  std::string error = read.error;
  if (error.empty()) error = PlaceCamera(feed, at);
  // Recorded times that do not increase cannot be tracked (a republished or reordered frame).
  if (error.empty() && read.stamp_s && at.time <= feed.last_time) {
    error = "recorded at " + FormatNumber(at.time, 9) + " s, not after the frame before (" +
            FormatNumber(feed.last_time, 9) + " s)";
  }
  return error;
}

// Reads and processes every frame of every feed in time order (up to --limit frames in all); an
// unreadable frame is reported and skipped, a damaged input ends the frames (tally.corrupt).
FootageTally ProcessFrames(const FootagePipeline& p, std::vector<FootageFeed>& feeds,
                           FootageOutputs& out) {
  const FootageFlags& f = p.flags;
  FootageState state;
  FootageTally tally;
  long expected = 0;
  for (FootageFeed& feed : feeds) {
    expected += std::max(feed.source->expected(), 0L);
    ReadAhead(feed, tally);
    if (feed.pending && feed.pending->stamp_s) {
      tally.first_stamp_s =
          std::min(tally.first_stamp_s.value_or(*feed.pending->stamp_s), *feed.pending->stamp_s);
    }
  }
  for (FootageFeed& feed : feeds) {
    if (feed.trajectory_absolute) {
      feed.trajectory_offset_s = tally.first_stamp_s.value_or(0.0);
    }
  }
  Progress progress("footage", expected > 0 ? expected : 1);
  for (;;) {
    if (f.limit >= 0 && tally.frame + 1 >= f.limit) break;
    if (InterruptSignal() != 0) {
      tally.interrupted = true;
      break;
    }
    if (!tally.corrupt.empty()) break;
    const std::optional<std::size_t> next = NextFeed(feeds, tally);
    if (!next) break;
    FootageFeed& feed = feeds[*next];
    const SourceFrame read = std::move(*feed.pending);
    FrameStamp at{static_cast<int>(*next), feed.frame + 1, FrameTime(feed, read, tally)};
    ++feed.frame;
    ++tally.frame;
    ReadAhead(feed, tally);
    const GreyFrame frame =
        ToCheckedGrey(read.image, CheckFrame(feed, read, at), feed.camera.intrinsics);
    if (!frame.error.empty()) {
      ++tally.skipped;
      const std::string line =
          (feeds.size() > 1 ? "input " + std::to_string(at.camera) + " " : "") + "frame " +
          std::to_string(at.frame) + ": " + frame.error + ", skipped";
      progress.Finish();
      std::fprintf(stderr, "vantage footage: %s\n", line.c_str());
      tally.problems.push_back(line);
      continue;
    }
    feed.last_time = at.time;
    ProcessFrame(p, feed, state, at, read.image, frame.grey, out, tally);
    char note[64];
    std::snprintf(note, sizeof(note), "%ld tags", tally.tag_rows);
    progress.Update(tally.frame + 1, note);
  }
  progress.Finish();
  for (const FootageFeed& feed : feeds) {
    tally.live = tally.live || feed.source->is_live();
    tally.dropped += feed.source->dropped();
  }
  return tally;
}

// The value of a flag given once for all inputs or once per input, for input `i` ("" when the
// flag is absent).
const std::string& ForInput(const std::vector<std::string>& values, std::size_t i) {
  static const std::string kAbsent;
  if (values.empty()) return kAbsent;
  return values[values.size() == 1 ? 0 : i];
}

void CheckForInputs(const std::vector<std::string>& values, std::size_t n, const char* flag) {
  VANTAGE_THROW_UNLESS(
      values.size() <= 1 || values.size() == n,
      values.size() << " " << flag << " for " << n << " inputs: give one for all or one per input");
}

// ---- The summary

void WriteSummary(const FootageFlags& f, const FootageTally& tally, double fps,
                  const std::string& path) {
  const long frames = tally.frame + 1;
  const double processing_fps =
      tally.pipeline_time > 0 ? tally.processed / tally.pipeline_time : 0.0;
  const double ratio = tally.detect_time > 0 ? tally.pipeline_time / tally.detect_time : NAN;
  nlohmann::json summary = {
      {"input", f.inputs.front()},
      {"inputs", f.inputs},
      {"image_topic",
       f.image_topic.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.image_topic)},
      {"first_stamp_s",
       tally.first_stamp_s ? nlohmann::json(*tally.first_stamp_s) : nlohmann::json(nullptr)},
      {"corrupt", tally.corrupt.empty() ? nlohmann::json(nullptr) : nlohmann::json(tally.corrupt)},
      {"interrupted", tally.interrupted},
      {"frames", frames},
      {"processed", tally.processed},
      {"skipped", tally.skipped},
      {"problems", tally.problems},
      {"tag_detections", tally.tag_rows},
      {"target_estimates", tally.target_rows},
      {"frame_rate_hz", fps},
      {"roi", f.roi},
      {"live", tally.live},
      {"dropped", tally.dropped},
      {"detection_s", tally.detect_time},
      {"pipeline_s", tally.pipeline_time},
      {"frames_per_second", processing_fps},
      {"pipeline_over_detection",
       std::isfinite(ratio) ? nlohmann::json(ratio) : nlohmann::json(nullptr)},
  };
  WriteFileAtomically(path, summary.dump(2) + "\n");
  std::printf(
      "footage: %ld frames (%ld processed, %ld skipped), %ld tag detections, %ld target "
      "estimates",
      frames, tally.processed, tally.skipped, tally.tag_rows, tally.target_rows);
  if (tally.live) std::printf("; %ld live frames dropped behind processing", tally.dropped);
  if (std::isfinite(ratio)) {
    std::printf("; %.1f frames/s through detection + pose + facing (%.3fx bare detection)",
                processing_fps, ratio);
  }
  std::printf("\n");
  std::printf("wrote %s/detections.csv, targets.csv, summary.json%s%s\n", f.out.c_str(),
              f.annotate.empty() ? "" : ", ", f.annotate.c_str());
}

// The calibration: --camera, or a bag's CameraInfo (on --camera-info-topic, or beside the
// image topic; rectified by --rectified or by the topic's name).
CameraModel CameraOf(const FootageFlags& f, std::size_t i, const FrameSource& source) {
  const std::string& input = f.inputs[i];
  const std::string& calibration_file = ForInput(f.cameras, i);
  const std::string& info_topic = ForInput(f.camera_info_topics, i);
  if (calibration_file.empty()) {
    VANTAGE_THROW_UNLESS(source.is_bag(),
                         "--camera is required (a calibration file) for a video or images");
    const std::string topic =
        info_topic.empty() ? CameraInfoTopicBeside(source.image_topic()) : info_topic;
    return CameraFromBag(input, topic, f.rectified || IsRectifiedTopic(source.image_topic()));
  }
  VANTAGE_THROW_UNLESS(info_topic.empty(), "--camera-info-topic '"
                                               << info_topic
                                               << "' and --camera both give the calibration");
  CalibrationOptions calibration;
  calibration.camera_name = ForInput(f.camera_names, i);
  calibration.rectified = f.rectified;
  return LoadCalibration(calibration_file, calibration);
}

// --list: the bag's topics, types and message counts.
void ListBag(const FootageFlags& f) {
  VANTAGE_THROW_UNLESS(f.inputs.size() == 1, "--list takes one bag, not " << f.inputs.size());
  const std::string& input = f.inputs.front();
  VANTAGE_THROW_UNLESS(IsBagPath(input), "--list: INPUT '" << input << "' is not a ROS 2 bag");
  const BagInfo info = ReadBagInfo(input);
  VANTAGE_THROW_UNLESS(info.damage.empty(), info.damage);
  if (f.json) {
    nlohmann::json topics = nlohmann::json::array();
    for (const BagTopic& t : info.topics) {
      topics.push_back({{"name", t.name}, {"type", t.type}, {"count", t.count}});
    }
    std::printf("%s\n",
                nlohmann::json{{"storage", info.storage}, {"topics", topics}}.dump().c_str());
    return;
  }
  const std::string compressed =
      info.compression_mode == "NONE" ? "" : " (" + info.compression_mode + " compressed, zstd)";
  std::printf("%s bag%s, %ld messages\n", info.storage.c_str(), compressed.c_str(),
              info.message_count);
  for (const BagTopic& t : info.topics) {
    std::printf("%s  %s  %ld\n", t.name.c_str(), t.type.c_str(), t.count);
  }
}

// --camera-mount's x,y,z,qx,qy,qz,qw (static_transform_publisher's order): X_BC, m and a unit
// quaternion (normalised when within 1e-3 of unit norm, as the CSV poses are).
Eigen::Isometry3d ParseCameraMount(const std::string& text) {
  std::vector<double> values;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    VANTAGE_THROW_UNLESS(IsDecimalNumber(item),
                         "--camera-mount '" << text << "': '" << item << "' is not a number");
    values.push_back(std::stod(item));
  }
  VANTAGE_THROW_UNLESS(values.size() == 7 && text.back() != ',',
                       "--camera-mount '" << text << "': expected x,y,z,qx,qy,qz,qw (7 numbers)");
  const Eigen::Quaterniond q(values[6], values[3], values[4], values[5]);
  VANTAGE_THROW_UNLESS(
      std::isfinite(q.norm()) && std::abs(q.norm() - 1.0) <= 1e-3,
      "--camera-mount '" << text << "': the quaternion's norm is " << q.norm() << ", not 1");
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() = q.normalized().toRotationMatrix();
  X_BC.translation() = Eigen::Vector3d(values[0], values[1], values[2]);
  VANTAGE_THROW_UNLESS(X_BC.translation().allFinite(),
                       "--camera-mount '" << text << "': the position is not finite");
  return X_BC;
}

// The pose flags checked against each other and the inputs.
void CheckPoseFlags(const FootageFlags& f) {
  const std::size_t n = f.inputs.size();
  VANTAGE_THROW_UNLESS(f.camera_poses.empty() || f.camera_poses.size() == n,
                       f.camera_poses.size()
                           << " --camera-poses for " << n << " inputs: give one per input");
  VANTAGE_THROW_UNLESS(f.camera_pose_topics.empty() || f.camera_pose_topics.size() == n,
                       f.camera_pose_topics.size()
                           << " --camera-pose-topic for " << n << " inputs: give one per input");
  VANTAGE_THROW_UNLESS(f.camera_poses.empty() || f.camera_pose_topics.empty(),
                       "--camera-poses and --camera-pose-topic both give the camera's poses");
  const bool topics = !f.camera_pose_topics.empty();
  VANTAGE_THROW_UNLESS(topics || f.camera_frames.empty(), "--camera-frame '"
                                                              << f.camera_frames.front()
                                                              << "' needs --camera-pose-topic");
  VANTAGE_THROW_UNLESS(topics || f.world_frames.empty(), "--world-frame '"
                                                             << f.world_frames.front()
                                                             << "' needs --camera-pose-topic");
  VANTAGE_THROW_UNLESS(topics || f.camera_mounts.empty(), "--camera-mount '"
                                                              << f.camera_mounts.front()
                                                              << "' needs --camera-pose-topic");
  CheckForInputs(f.camera_frames, n, "--camera-frame");
  CheckForInputs(f.world_frames, n, "--world-frame");
  CheckForInputs(f.camera_mounts, n, "--camera-mount");
}

// The feed's recorded poses: its --camera-poses CSV or its bag's --camera-pose-topic.
void LoadTrajectory(const FootageFlags& f, std::size_t i, FootageFeed& feed) {
  if (!f.camera_poses.empty()) feed.trajectory = LoadCameraTrajectory(f.camera_poses[i]);
  if (f.camera_pose_topics.empty()) return;
  VANTAGE_THROW_UNLESS(feed.source->is_bag(), "--camera-pose-topic '" << f.camera_pose_topics[i]
                                                                      << "': INPUT '" << feed.input
                                                                      << "' is not a ROS 2 bag");
  BagPoseOptions options;
  options.pose_topic = f.camera_pose_topics[i];
  options.camera_frame = ForInput(f.camera_frames, i);
  options.image_topic = feed.source->image_topic();
  options.world_frame = ForInput(f.world_frames, i);
  const std::string& mount = ForInput(f.camera_mounts, i);
  if (!mount.empty()) options.X_BC = ParseCameraMount(mount);
  feed.trajectory = CameraTrajectoryFromBag(feed.input, options);
  feed.trajectory_flag = "--camera-pose-topic " + options.pose_topic;
  feed.trajectory_absolute = true;
}

// The inputs opened, each with its calibration and recorded poses (one --camera and
// --camera-poses or --camera-pose-topic per input, or one --camera for all).
std::vector<FootageFeed> OpenFeeds(FootageFlags& f) {
  const std::size_t n = f.inputs.size();
  CheckForInputs(f.cameras, n, "--camera");
  CheckForInputs(f.camera_names, n, "--camera-name");
  CheckForInputs(f.image_topics, n, "--image-topic");
  CheckForInputs(f.camera_info_topics, n, "--camera-info-topic");
  CheckPoseFlags(f);
  VANTAGE_THROW_UNLESS(n == 1 || f.camera_poses.size() == n || f.camera_pose_topics.size() == n,
                       n << " inputs need --camera-poses for each (or --camera-pose-topic: "
                            "where each camera stood), "
                            "to fuse what they see");
  VANTAGE_THROW_UNLESS(n == 1 || (f.annotate.empty() && !f.show),
                       "--annotate and --show take one input, not " << n);
  std::vector<FootageFeed> feeds(n);
  for (std::size_t i = 0; i < n; ++i) {
    FootageFeed& feed = feeds[i];
    feed.input = f.inputs[i];
    feed.source = std::make_unique<FrameSource>(feed.input, ForInput(f.image_topics, i));
    feed.camera = CameraOf(f, i, *feed.source);
    LoadTrajectory(f, i, feed);
    feed.fps = f.fps > 0.0 ? f.fps : (feed.source->fps() > 0.0 ? feed.source->fps() : 30.0);
  }
  f.image_topic = feeds.front().source->image_topic();
  return feeds;
}

void Run(FootageFlags f) {
  if (f.list) {
    ListBag(f);
    return;
  }
  VANTAGE_THROW_UNLESS(!f.json, "--json goes with --list");
  VANTAGE_THROW_UNLESS(
      !f.show || std::getenv("DISPLAY") != nullptr || std::getenv("WAYLAND_DISPLAY") != nullptr,
      "--show needs a display (DISPLAY and WAYLAND_DISPLAY are not set)");
  VANTAGE_THROW_UNLESS(!f.out.empty(), "--out is required (the output folder)");
  CheckFrameFlags(f);
  f.tag_size_of_id = ParseTagSizes(f.tag_sizes);
  InstallInterruptHandlers();
  std::vector<FootageFeed> feeds = OpenFeeds(f);
  const vision::TagDetector detector = MakeDetector(f);
  const std::vector<TagBundle> bundles = LoadFamilyBundles(f);
  const FootagePipeline pipeline{f, detector, bundles, EvaluationOf(f), vision::TrackerConfig{}};

  const double fps = feeds.front().fps;
  OutputFolder folder(f.out, "--out", {"detections.csv", "targets.csv", "summary.json"});
  CsvWriter detections_csv(
      folder.Path("detections.csv"),
      "frame,time_s,tag_id,u0,v0,u1,v1,u2,v2,u3,v3,tx,ty,tz,qw,qx,qy,qz,yaw_deg,reproj_err_px,"
      "yaw2_deg,reproj_err2_px,decision_margin,hamming,camera");
  CsvWriter targets_csv(
      folder.Path("targets.csv"),
      "frame,time_s,target_id,name,tags,hypotheses,tx,ty,tz,qw,qx,qy,qz,reproj_err_px,"
      "distance_m,facing_rel_deg,facing_rel_tracked_deg,facing_sigma_deg,evaluation,world_x,"
      "world_y,world_facing_deg,camera");
  std::optional<AnnotationVideo> video;
  if (!f.annotate.empty()) video.emplace(f.annotate, fps);
  FootageOutputs outputs{detections_csv, targets_csv, video ? &*video : nullptr, f.show};

  const FootageTally tally = ProcessFrames(pipeline, feeds, outputs);
  if (video) video->Finish();
  VANTAGE_THROW_UNLESS(tally.frame >= 0 || tally.interrupted,
                       "INPUT '" << f.inputs.front() << "' has no frames");
  WriteSummary(f, tally, fps, folder.Path("summary.json"));
  folder.Publish();
  VANTAGE_THROW_UNLESS(tally.corrupt.empty(), tally.corrupt << " (the " << tally.frame + 1
                                                            << " frames before it are written)");
  if (tally.interrupted) {
    throw Interrupted(InterruptSignal(), "footage interrupted after " +
                                             std::to_string(tally.frame + 1) +
                                             " frames; everything up to there is written");
  }
  // The summary says what happened to each frame; a run that used none of them failed.
  VANTAGE_THROW_UNLESS(tally.processed > 0,
                       "INPUT '" << f.inputs.front() << "': none of its " << tally.frame + 1
                                 << " frames could be used (" << tally.problems.front() << ")");
}

// An option given once per occurrence, as often as wanted (one value each: values may hold
// commas, as --camera-mount's do).
void AddRepeatable(CLI::App* cmd, const char* name, std::vector<std::string>& values,
                   const std::string& help) {
  cmd->add_option(name, values, help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace

void AddFootageCommand(CLI::App& app) {
  auto flags = std::make_shared<FootageFlags>();
  CLI::App* cmd = app.add_subcommand(
      "footage",
      "Run the vision pipeline over recorded footage: detect AprilTags, estimate each tag's and "
      "each target's pose and facing, track them; write detections.csv, targets.csv and "
      "summary.json (and an annotated video).");
  cmd->add_option("input", flags->inputs,
                  "A video file (mp4, avi, ...), an image pattern (img_%04d.png), a folder of "
                  "images (name order), a ROS 2 bag (folder, .db3 or .mcap), a V4L2 camera "
                  "(/dev/video0) or a GStreamer pipeline ending in appsink; several inputs "
                  "(one camera each, with --camera-poses) are fused into one tracker")
      ->required();
  AddRepeatable(cmd, "--image-topic", flags->image_topics,
                "A bag's sensor_msgs/msg/Image or CompressedImage topic; one for all inputs or "
                "one per input [default: its only one]");
  AddRepeatable(cmd, "--camera-info-topic", flags->camera_info_topics,
                "A bag's CameraInfo topic, the calibration when --camera is absent; one for all "
                "inputs or one per input [default: camera_info beside the image topic]");
  cmd->add_flag("--list", flags->list, "List a bag's topics, types and message counts, and stop");
  AddRepeatable(cmd, "--camera-poses", flags->camera_poses,
                "CSV of the camera's pose over time (time_s,x,y,z,qw,qx,qy,qz: X_WC, the camera "
                "in the world), for a moving camera; world_x, world_y in targets.csv are then "
                "in that world; one per input");
  AddRepeatable(cmd, "--camera-pose-topic", flags->camera_pose_topics,
                "A bag's topic of poses (nav_msgs/msg/Odometry, geometry_msgs/msg/PoseStamped, "
                "PoseWithCovarianceStamped, TransformStamped, tf2_msgs/msg/TFMessage), joined "
                "with its /tf_static to the camera's optical frame: the camera's poses as "
                "--camera-poses gives them (docs/rosbag.md); one per input");
  AddRepeatable(cmd, "--camera-frame", flags->camera_frames,
                "With --camera-pose-topic: the camera's optical frame; one for all inputs or "
                "one per input [default: the images' frame_id]");
  AddRepeatable(cmd, "--world-frame", flags->world_frames,
                "With --camera-pose-topic: the world frame; one for all inputs or one per "
                "input [default: the poses' frame_id, or for tf the root of the camera's tree]");
  AddRepeatable(cmd, "--camera-mount", flags->camera_mounts,
                "With --camera-pose-topic: x,y,z,qx,qy,qz,qw, the camera's optical frame on the "
                "body whose pose the topic gives (m, unit quaternion; in place of /tf_static); "
                "one for all inputs or one per input");
  cmd->add_flag("--show", flags->show,
                "Show the annotated frames in a window as they are processed");
  cmd->add_flag("--json", flags->json, "With --list: one JSON object {storage, topics}");
  AddRepeatable(cmd, "--camera", flags->cameras,
                "Calibration: ViSP XML (.xml), OpenCV/ROS YAML (camera_matrix, "
                "distortion_coefficients; plumb_bob, rational_polynomial or equidistant) or a "
                "Kalibr camchain (cam0, cam1, ...); a bag's CameraInfo when absent; one for "
                "all inputs or one per input");
  AddRepeatable(cmd, "--camera-name", flags->camera_names,
                "The camera to load from a calibration with several (a ViSP <name>, a Kalibr "
                "cam1); in a ROS YAML it must match camera_name; one for all inputs or one per "
                "input (one camchain, --camera-name cam0 --camera-name cam1)");
  cmd->add_flag("--rectified", flags->rectified,
                "The images are rectified (ROS image_rect): use the calibration's projection "
                "matrix P and no distortion");
  cmd->add_option("--tag-size", flags->tag_size,
                  "Tag size across the black border (m), for tags in no bundle")
      ->check(DecimalNumber());
  cmd->add_option("--tag-sizes", flags->tag_sizes,
                  "Sizes of single tags by id (m), as 3=0.1,4=0.12; others take --tag-size (or "
                  "get no pose without it)");
  cmd->add_option("--family", flags->family, "libapriltag family [default tag36h11]");
  cmd->add_option("--max-hamming", flags->max_hamming,
                  "Most bit errors corrected, 0..3 [default: 2, or 1 where 2 would not fit the "
                  "decode table in 256 MiB]")
      ->check(DecimalNumber(true) & Within(0, 3));
  cmd->add_option("--blur", flags->blur,
                  "Gaussian blur sigma (px) before quad detection; negative sharpens [default 0]")
      ->check(DecimalNumber());
  cmd->add_flag("--refine-edges,!--no-refine-edges", flags->refine_edges,
                "Snap quad edges to image gradients [default on]");
  cmd->add_option("--decode-sharpening", flags->decode_sharpening,
                  "Sharpening of the bit samples before decoding, >= 0 [default 0.25]")
      ->check(DecimalNumber());
  cmd->add_option("--min-margin", flags->min_margin,
                  "Drop detections whose decision margin is below this (grey levels) [default 20]")
      ->check(DecimalNumber());
  cmd->add_option("--bundle", flags->bundle, "Tag bundle YAML (docs/bundles.md)");
  cmd->add_option("--out", flags->out, "Output folder");
  cmd->add_option("--annotate", flags->annotate,
                  "Also write the footage with tag outlines, axes and E drawn (MP4)");
  cmd->add_option("--fps", flags->fps,
                  "Frame rate (Hz) for times; default the video's, or 30 for images")
      ->check(DecimalNumber());
  cmd->add_option("--decimate", flags->decimate, "libapriltag quad decimation [default 1]")
      ->check(DecimalNumber());
  cmd->add_option("--threads", flags->threads, "libapriltag threads [default 1]")
      ->check(DecimalNumber(true) & Within(1, 64));
  cmd->add_flag("--roi", flags->roi,
                "Search only near the last frame's detections, with a full-frame pass every "
                "--full-every frames and whenever nothing was found");
  cmd->add_option("--full-every", flags->full_every, "With --roi: full-frame period [default 10]")
      ->check(DecimalNumber(true));
  cmd->add_option("--limit", flags->limit, "Stop after this many frames")
      ->check(DecimalNumber(true) & Within(0, HUGE_VAL));
  cmd->add_flag("--no-track", flags->no_track, "Do not track (facing_rel_tracked_deg empty)");
  cmd->add_option("--d-opt", flags->d_opt, "d_opt of the evaluation E (m) [default 2]")
      ->check(DecimalNumber());
  cmd->add_option("--sigma", flags->sigma, "sigma of the evaluation E (m) [default 0.4]")
      ->check(DecimalNumber());
  cmd->callback([flags, cmd] {
    flags->tag_size_given = cmd->get_option("--tag-size")->count() > 0;
    Run(*flags);
  });
}

}  // namespace vantage::cli
