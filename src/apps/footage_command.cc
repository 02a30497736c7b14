#include "footage_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli_util.h"
#include "vantage/io/calibration_io.h"
#include "vantage/core/error.h"
#include "vantage/core/numbers.h"
#include "vantage/placement/evaluation.h"
#include "vantage/io/bundle_io.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/facing.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/target_pose.h"
#include "vantage/vision/tracker.h"

namespace vantage::cli {
namespace {

// A video whose reads keep failing for this many frames in a row has ended (or is beyond
// repair); isolated failures are reported and skipped.
constexpr int kMaxFailuresInRow = 25;
// Region-of-interest mode: the last detections' boxes grown by this much of their size, and at
// least this many pixels, and a full-frame pass every so many frames.
constexpr double kRoiGrowth = 0.6;
constexpr double kRoiMinMargin = 24.0;

struct FootageFlags {
  std::string input;
  std::string camera;
  double tag_size = 0.0;
  std::string family = "tag36h11";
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

bool IsImageFile(const std::filesystem::path& p) {
  static const std::set<std::string> kExtensions = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                    ".tiff", ".pgm", ".ppm",  ".pnm", ".webp"};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return kExtensions.count(ext) > 0;
}

// The frames of the input, one at a time: a video (OpenCV/FFmpeg), a printf pattern of images,
// or a folder of images in name order. Frames are numbered from 0 in input order.
class FrameSource {
 public:
  explicit FrameSource(const std::string& input) : input_(input) {
    namespace fs = std::filesystem;
    if (fs::is_directory(input)) {
      for (const auto& entry : fs::directory_iterator(input)) {
        if (entry.is_regular_file() && IsImageFile(entry.path())) {
          files_.push_back(entry.path().string());
        }
      }
      std::sort(files_.begin(), files_.end());
      VANTAGE_THROW_UNLESS(!files_.empty(), "INPUT '" << input << "' is a folder with no images");
      kind_ = Kind::kFiles;
    } else if (input.find('%') != std::string::npos) {
      // A printf pattern: frames from index 0 (or 1, if 0 is missing) until 25 in a row are
      // missing, so a gap of a few lost frames is reported, not taken for the end.
      int first = -1;
      for (int i = 0; i < 2 && first < 0; ++i) {
        if (fs::exists(Format(i))) first = i;
      }
      VANTAGE_THROW_UNLESS(
          first >= 0, "INPUT '" << input << "': no file for index 0 or 1 (" << Format(0) << ")");
      int missing = 0;
      for (int i = first; missing < kMaxFailuresInRow; ++i) {
        const std::string path = Format(i);
        if (fs::exists(path)) {
          for (; missing > 0; --missing) files_.push_back("");  // gaps become missing frames
          files_.push_back(path);
        } else {
          ++missing;
        }
      }
      kind_ = Kind::kFiles;
    } else {
      VANTAGE_THROW_UNLESS(fs::is_regular_file(input), "INPUT '" << input << "' does not exist");
      VANTAGE_THROW_UNLESS(!IsImageFile(input),
                           "INPUT '" << input
                                     << "' is one image; pass a video, a folder or a pattern "
                                        "such as img_%04d.png");
      video_.open(input, cv::CAP_FFMPEG);
      VANTAGE_THROW_UNLESS(video_.isOpened(),
                           "INPUT '" << input << "' cannot be opened as a video");
      kind_ = Kind::kVideo;
      const double count = video_.get(cv::CAP_PROP_FRAME_COUNT);
      expected_ = count > 0 ? static_cast<long>(count) : -1;
      fps_ = video_.get(cv::CAP_PROP_FPS);
    }
    if (kind_ == Kind::kFiles) expected_ = static_cast<long>(files_.size());
  }

  // The next frame, or nothing at the end. `error` is set (and the image empty) for a frame
  // that is missing or cannot be decoded.
  std::optional<cv::Mat> Next(std::string& error) {
    error.clear();
    if (kind_ == Kind::kFiles) {
      if (index_ >= files_.size()) return std::nullopt;
      const std::string path = files_[index_++];
      if (path.empty()) {
        error = "missing file for this index of '" + input_ + "'";
        return cv::Mat();
      }
      cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
      if (image.empty()) error = "cannot decode '" + path + "'";
      return image;
    }
    for (;;) {
      cv::Mat image;
      bool read = false;
      try {
        read = video_.read(image);
      } catch (const cv::Exception& e) {
        read = false;
      }
      if (read && !image.empty()) {
        failures_ = 0;
        ++index_;
        return image;
      }
      ++failures_;
      const bool past_end = expected_ >= 0 && static_cast<long>(index_) >= expected_;
      if (past_end || failures_ >= kMaxFailuresInRow) return std::nullopt;
      ++index_;
      error = "cannot decode frame of '" + input_ + "'";
      return cv::Mat();
    }
  }

  long expected() const { return expected_; }  // -1 when unknown
  double fps() const { return fps_; }          // 0 when unknown

 private:
  enum class Kind { kVideo, kFiles };

  std::string Format(int i) const {
    char buffer[4096];
    std::snprintf(buffer, sizeof(buffer), input_.c_str(), i);
    return buffer;
  }

  std::string input_;
  Kind kind_ = Kind::kFiles;
  std::vector<std::string> files_;
  cv::VideoCapture video_;
  size_t index_ = 0;
  long expected_ = -1;
  double fps_ = 0.0;
  int failures_ = 0;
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

std::string Fmt(double v, int digits = 6) { return FormatNumber(v, digits); }

std::string QuaternionColumns(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one sign, so equal rotations print equally
  return Fmt(q.w(), 9) + "," + Fmt(q.x(), 9) + "," + Fmt(q.y(), 9) + "," + Fmt(q.z(), 9);
}

// The footage's world frame: the camera's level frame, x forward (z_C), y left (-x_C), z up
// (-y_C), origin at the optical centre. The camera is assumed level and still.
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

void Run(const FootageFlags& f) {
  VANTAGE_THROW_UNLESS(std::isfinite(f.tag_size) && f.tag_size > 0.0,
                       "--tag-size is " << f.tag_size << " m, expected > 0");
  VANTAGE_THROW_UNLESS(f.fps >= 0.0 && std::isfinite(f.fps), "--fps is " << f.fps);
  VANTAGE_THROW_UNLESS(f.full_every >= 1, "--full-every is " << f.full_every << ", expected >= 1");
  const CameraModel camera = LoadCalibration(f.camera);
  vision::DetectorConfig detector_config;
  detector_config.family = f.family;
  detector_config.decimate = f.decimate;
  detector_config.threads = f.threads;
  const vision::TagDetector detector(detector_config);
  std::vector<TagBundle> bundles;
  if (!f.bundle.empty()) {
    bundles = LoadTagBundles(f.bundle);
    bundles.erase(std::remove_if(bundles.begin(), bundles.end(),
                                 [&](const TagBundle& b) { return b.family != f.family; }),
                  bundles.end());
    VANTAGE_THROW_UNLESS(!bundles.empty(), "--bundle '" << f.bundle << "' has no bundle of family "
                                                        << f.family << " (--family)");
  }
  EvaluationParams evaluation;
  evaluation.d_opt = f.d_opt;
  evaluation.sigma = f.sigma;
  VANTAGE_THROW_UNLESS(std::isfinite(f.d_opt) && f.d_opt > 0.0, "--d-opt is " << f.d_opt);
  VANTAGE_THROW_UNLESS(std::isfinite(f.sigma) && f.sigma > 0.0, "--sigma is " << f.sigma);

  FrameSource source(f.input);
  const double fps = f.fps > 0.0 ? f.fps : (source.fps() > 0.0 ? source.fps() : 30.0);
  MakeOutputDir(f.out, "--out");
  CsvWriter detections_csv(
      f.out + "/detections.csv",
      "frame,time_s,tag_id,u0,v0,u1,v1,u2,v2,u3,v3,tx,ty,tz,qw,qx,qy,qz,yaw_deg,reproj_err_px,"
      "yaw2_deg,reproj_err2_px,decision_margin,hamming");
  CsvWriter targets_csv(
      f.out + "/targets.csv",
      "frame,time_s,target_id,name,tags,hypotheses,tx,ty,tz,qw,qx,qy,qz,reproj_err_px,"
      "distance_m,facing_rel_deg,facing_rel_tracked_deg,facing_sigma_deg,evaluation");
  std::unique_ptr<cv::VideoWriter> annotated;
  std::string annotate_temp;
  const Eigen::Isometry3d X_WC = LevelCameraPose();
  vision::TrackerState tracker;
  const vision::TrackerConfig tracker_config;
  std::map<int, TagBundle> single_tags;  // targets of tags in no bundle, one per id

  Progress progress("footage", source.expected() > 0 ? source.expected() : 1);
  long frame = -1, processed = 0, skipped = 0, tag_rows = 0, target_rows = 0;
  double detect_time = 0.0, pipeline_time = 0.0;
  std::vector<std::string> problems;
  std::optional<vision::SearchRegions> regions;
  std::vector<cv::Rect> last_boxes;
  int since_full = 0;
  for (;;) {
    if (f.limit >= 0 && frame + 1 >= f.limit) break;
    std::string error;
    const std::optional<cv::Mat> image = source.Next(error);
    if (!image) break;
    ++frame;
    const double time = frame / fps;
    cv::Mat grey = error.empty() ? ToGrey(*image) : cv::Mat();
    if (error.empty() && grey.empty()) error = "unsupported image type";
    if (error.empty() &&
        (grey.cols != camera.intrinsics.width || grey.rows != camera.intrinsics.height)) {
      error = "image is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
              ", the calibration " + std::to_string(camera.intrinsics.width) + "x" +
              std::to_string(camera.intrinsics.height);
    }
    if (!error.empty()) {
      ++skipped;
      const std::string line = "frame " + std::to_string(frame) + ": " + error + ", skipped";
      progress.Finish();
      std::fprintf(stderr, "vantage footage: %s\n", line.c_str());
      problems.push_back(line);
      continue;
    }
    // Region-of-interest mode: search near the last detections, with a full pass now and then
    // and whenever the last frame found nothing.
    regions.reset();
    if (f.roi && !last_boxes.empty() && since_full + 1 < f.full_every) {
      regions = last_boxes;
      ++since_full;
    } else {
      since_full = 0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<vision::TagDetection> detections =
        vision::DetectTags(detector, grey, regions);
    const auto t1 = std::chrono::steady_clock::now();
    for (const vision::TagDetection& d : detections) {
      if (!FindBundleOfTag(bundles, f.family, d.id) && !single_tags.count(d.id)) {
        single_tags.emplace(d.id, SingleTagBundle(d.id, f.tag_size, f.family));
      }
    }
    std::vector<TagBundle> all = bundles;
    for (const auto& [id, b] : single_tags) all.push_back(b);
    const vision::FrameObservation seen =
        vision::ObserveDetections(detections, f.family, all, f.tag_size, camera);
    std::vector<vision::TargetMeasurement> measurements;
    for (const vision::TargetObservation& t : seen.targets) {
      measurements.push_back(vision::MeasurementFromObservation(t, X_WC, time, 0));
    }
    if (!f.no_track) tracker = vision::UpdateTracker(tracker, measurements, tracker_config).state;
    const auto t2 = std::chrono::steady_clock::now();
    detect_time += std::chrono::duration<double>(t1 - t0).count();
    pipeline_time += std::chrono::duration<double>(t2 - t0).count();
    ++processed;

    last_boxes.clear();
    for (const vision::TagObservation& tag : seen.tags) {
      const vision::TagDetection& d = tag.detection;
      std::ostringstream row;
      row << frame << "," << Fmt(time) << "," << d.id;
      for (const Eigen::Vector2d& c : d.corners_px)
        row << "," << Fmt(c.x(), 8) << "," << Fmt(c.y(), 8);
      if (!tag.poses.empty()) {
        const Eigen::Isometry3d& X_CT = tag.poses[0].X_CT;
        row << "," << Fmt(X_CT.translation().x(), 8) << "," << Fmt(X_CT.translation().y(), 8) << ","
            << Fmt(X_CT.translation().z(), 8) << "," << QuaternionColumns(X_CT.linear()) << ","
            << Fmt(vision::RelativeYaw(X_CT) / kRadPerDeg, 6) << ","
            << Fmt(tag.poses[0].reprojection_error_px, 5);
      } else {
        row << ",,,,,,,,,";
      }
      if (tag.poses.size() >= 2) {
        row << "," << Fmt(vision::RelativeYaw(tag.poses[1].X_CT) / kRadPerDeg, 6) << ","
            << Fmt(tag.poses[1].reprojection_error_px, 5);
      } else {
        row << ",,";
      }
      row << "," << Fmt(d.decision_margin, 5) << "," << d.hamming;
      detections_csv.Row(row.str());
      ++tag_rows;
      double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
      for (const Eigen::Vector2d& c : d.corners_px) {
        u0 = std::min(u0, c.x());
        v0 = std::min(v0, c.y());
        u1 = std::max(u1, c.x());
        v1 = std::max(v1, c.y());
      }
      const double margin = std::max(kRoiMinMargin, kRoiGrowth * std::max(u1 - u0, v1 - v0));
      last_boxes.emplace_back(static_cast<int>(u0 - margin), static_cast<int>(v0 - margin),
                              static_cast<int>(u1 - u0 + 2 * margin),
                              static_cast<int>(v1 - v0 + 2 * margin));
    }
    const std::vector<vision::TrackedTarget> tracked =
        f.no_track ? std::vector<vision::TrackedTarget>{}
                   : vision::TrackedTargets(tracker, time, tracker_config);
    std::map<int, std::pair<double, double>> evaluation_of;  // target -> (E, relative facing)
    for (const vision::TargetObservation& t : seen.targets) {
      const vision::TargetPoseHypothesis& h = t.hypotheses[0];
      const vision::PlanarEstimate planar = vision::PlanarPoseInWorld(X_WC, h);
      // Relative facing: the target's facing against its bearing back toward the camera; 0 when
      // it faces the camera squarely (the same sense as the tags' yaw_deg).
      const Vector2 p = planar.X_WG.position();
      const double to_camera = std::atan2(-p.y(), -p.x());
      const double relative = WrapAngle(planar.X_WG.theta - to_camera);
      double tracked_relative = NAN;
      for (const vision::TrackedTarget& tt : tracked) {
        if (tt.target_id == t.target_id) {
          tracked_relative = WrapAngle(tt.pose.theta - std::atan2(-tt.pose.y, -tt.pose.x));
        }
      }
      const double e =
          vision::EvaluationFromEstimate(Vector2::Zero(), p, planar.X_WG.theta, evaluation);
      evaluation_of[t.target_id] = {e, relative};
      std::string name;
      for (const TagBundle& b : all) {
        if (b.target_id == t.target_id) name = b.name;
      }
      std::string tags;
      for (int id : t.tag_ids) tags += (tags.empty() ? "" : " ") + std::to_string(id);
      std::ostringstream row;
      row << frame << "," << Fmt(time) << "," << t.target_id << ",\"" << name << "\"," << tags
          << "," << t.hypotheses.size() << "," << Fmt(h.X_CG.translation().x(), 8) << ","
          << Fmt(h.X_CG.translation().y(), 8) << "," << Fmt(h.X_CG.translation().z(), 8) << ","
          << QuaternionColumns(h.X_CG.linear()) << "," << Fmt(h.reprojection_error_px, 5) << ","
          << Fmt(h.X_CG.translation().norm(), 6) << "," << Fmt(relative / kRadPerDeg, 6) << ","
          << (std::isnan(tracked_relative) ? "" : Fmt(tracked_relative / kRadPerDeg, 6)) << ","
          << Fmt(std::sqrt(std::max(0.0, planar.covariance(2, 2))) / kRadPerDeg, 4) << "," << Fmt(e, 6);
      targets_csv.Row(row.str());
      ++target_rows;
    }

    if (!f.annotate.empty()) {
      cv::Mat canvas;
      if (image->channels() == 3 && image->depth() == CV_8U) {
        canvas = image->clone();
      } else {
        cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
      }
      for (const vision::TagObservation& tag : seen.tags) {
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
          char text[64];
          std::snprintf(text, sizeof(text), "  E %.2f  %+.0f deg", evaluation_of[t.target_id].first,
                        evaluation_of[t.target_id].second / kRadPerDeg);
          label += text;
        }
        cv::putText(canvas, label,
                    cv::Point(static_cast<int>(c.x()) - 30, static_cast<int>(c.y()) - 8),
                    cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::putText(canvas, label,
                    cv::Point(static_cast<int>(c.x()) - 30, static_cast<int>(c.y()) - 8),
                    cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      }
      char stamp[64];
      std::snprintf(stamp, sizeof(stamp), "frame %ld  t = %.2f s", frame, time);
      cv::putText(canvas, stamp, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                  cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
      if (!annotated) {
        const std::filesystem::path p(f.annotate);
        annotate_temp =
            (p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string()))
                .string();
        annotated = std::make_unique<cv::VideoWriter>(annotate_temp, cv::CAP_FFMPEG,
                                                      cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                                                      fps, canvas.size(), true);
        VANTAGE_THROW_UNLESS(annotated->isOpened(),
                             "--annotate '" << f.annotate << "' cannot be written as a video");
      }
      annotated->write(canvas);
    }
    char note[64];
    std::snprintf(note, sizeof(note), "%ld tags", tag_rows);
    progress.Update(frame + 1, note);
  }
  progress.Finish();
  if (annotated) {
    annotated->release();
    annotated.reset();
    VANTAGE_THROW_UNLESS(std::rename(annotate_temp.c_str(), f.annotate.c_str()) == 0,
                         "--annotate: cannot move the video into '" << f.annotate << "'");
  }
  VANTAGE_THROW_UNLESS(frame >= 0, "INPUT '" << f.input << "' has no frames");
  const double processing_fps = pipeline_time > 0 ? processed / pipeline_time : 0.0;
  const double ratio = detect_time > 0 ? pipeline_time / detect_time : NAN;
  nlohmann::json summary = {
      {"input", f.input},
      {"frames", frame + 1},
      {"processed", processed},
      {"skipped", skipped},
      {"problems", problems},
      {"tag_detections", tag_rows},
      {"target_estimates", target_rows},
      {"frame_rate_hz", fps},
      {"roi", f.roi},
      {"detection_s", detect_time},
      {"pipeline_s", pipeline_time},
      {"frames_per_second", processing_fps},
      {"pipeline_over_detection",
       std::isfinite(ratio) ? nlohmann::json(ratio) : nlohmann::json(nullptr)},
  };
  WriteFileAtomically(f.out + "/summary.json", summary.dump(2) + "\n");
  std::printf(
      "footage: %ld frames (%ld processed, %ld skipped), %ld tag detections, %ld target "
      "estimates; %.1f frames/s through detection + pose + facing (%.3fx bare detection)\n",
      frame + 1, processed, skipped, tag_rows, target_rows, processing_fps, ratio);
  std::printf("wrote %s/detections.csv, targets.csv, summary.json%s%s\n", f.out.c_str(),
              f.annotate.empty() ? "" : ", ", f.annotate.c_str());
}

}  // namespace

void AddFootageCommand(CLI::App& app) {
  auto flags = std::make_shared<FootageFlags>();
  CLI::App* cmd = app.add_subcommand(
      "footage",
      "Run the vision pipeline over recorded footage: detect AprilTags, estimate each tag's and "
      "each target's pose and facing, track them; write detections.csv, targets.csv and "
      "summary.json (and an annotated video).");
  cmd->add_option("input", flags->input,
                  "A video file (mp4, avi, ...), an image pattern (img_%04d.png) or a folder of "
                  "images (name order)")
      ->required();
  cmd->add_option("--camera", flags->camera,
                  "Calibration: ViSP XML (.xml) or OpenCV/ROS YAML (camera_matrix, "
                  "distortion_coefficients)")
      ->required();
  cmd->add_option("--tag-size", flags->tag_size,
                  "Tag size across the black border (m), for tags in no bundle")
      ->required();
  cmd->add_option("--family", flags->family, "libapriltag family [default tag36h11]");
  cmd->add_option("--bundle", flags->bundle, "Tag bundle YAML (docs/bundles.md)");
  cmd->add_option("--out", flags->out, "Output folder")->required();
  cmd->add_option("--annotate", flags->annotate,
                  "Also write the footage with tag outlines, axes and E drawn (MP4)");
  cmd->add_option("--fps", flags->fps,
                  "Frame rate (Hz) for times; default the video's, or 30 for images");
  cmd->add_option("--decimate", flags->decimate, "libapriltag quad decimation [default 1]");
  cmd->add_option("--threads", flags->threads, "libapriltag threads [default 1]");
  cmd->add_flag("--roi", flags->roi,
                "Search only near the last frame's detections, with a full-frame pass every "
                "--full-every frames and whenever nothing was found");
  cmd->add_option("--full-every", flags->full_every, "With --roi: full-frame period [default 10]");
  cmd->add_option("--limit", flags->limit, "Stop after this many frames");
  cmd->add_flag("--no-track", flags->no_track, "Do not track (facing_rel_tracked_deg empty)");
  cmd->add_option("--d-opt", flags->d_opt, "d_opt of the evaluation E (m) [default 2]");
  cmd->add_option("--sigma", flags->sigma, "sigma of the evaluation E (m) [default 0.4]");
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace vantage::cli
