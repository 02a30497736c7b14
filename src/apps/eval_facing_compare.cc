#include "eval_facing_compare.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_util.h"
#include "vantage/core/error.h"
#include "vantage/core/frames.h"
#include "vantage/core/numbers.h"
#include "vantage/core/random.h"
#include "vantage/model/body_frames.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/sim/visp_tag_renderer.h"
#include "vantage/vision/facing.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/pose.h"

namespace vantage::cli {
namespace {

// The target stands at the origin facing this way (rad), off the axes as in the tracked sweep.
constexpr double kFacing = 0.3;
constexpr double kTagHeight = 1.2;        // m; the camera's height too
constexpr double kPositionJitter = 0.02;  // m, uniform per axis, per frame
constexpr double kAimJitter = 1.5 * kRadPerDeg;

void Check(const CompareSettings& s) {
  VANTAGE_THROW_UNLESS(!s.distances.empty() && !s.angles.empty() && !s.noises.empty(),
                       "eval-facing comparison: distances, angles and noises must not be empty");
  for (double d : s.distances) {
    VANTAGE_THROW_UNLESS(d >= 0.3 && d <= 50.0, "--distances: " << d << " m is outside 0.3 .. 50");
  }
  for (double a : s.angles) {
    VANTAGE_THROW_UNLESS(std::abs(a) < 90.0, "--angles: " << a << " deg is not in (-90, 90)");
  }
  for (double n : s.noises) {
    VANTAGE_THROW_UNLESS(n >= 0.0 && n <= 100.0, "--noise: " << n << " is outside 0 .. 100");
  }
  for (const std::string& r : s.renderers) {
    VANTAGE_THROW_UNLESS(r == "osmesa" || r == "visp-point" || r == "visp-area",
                         "eval-facing comparison: renderer '" << r << "' is not one of osmesa, "
                                                              << "visp-point, visp-area");
  }
  VANTAGE_THROW_UNLESS(!s.renderers.empty(), "eval-facing comparison: no renderer");
  VANTAGE_THROW_UNLESS(s.frames >= 1 && s.frames <= 10000, "--frames is " << s.frames);
  VANTAGE_THROW_UNLESS(s.threads >= 1 && s.threads <= 64, "--threads is " << s.threads);
  VANTAGE_THROW_UNLESS(std::isfinite(s.tag_size) && s.tag_size > 0.0 && s.tag_size <= 0.24,
                       "--tag-size is " << s.tag_size << " m, expected > 0 and <= 0.24");
  VANTAGE_THROW_UNLESS(std::isfinite(s.tilt) && s.tilt >= 0.0 && s.tilt <= 30.0,
                       "--tilt is " << s.tilt << " deg, expected 0 .. 30");
  VANTAGE_THROW_UNLESS(s.area_samples >= 1 && s.area_samples <= 16,
                       "--area-samples is " << s.area_samples << ", expected 1 .. 16");
  VANTAGE_THROW_UNLESS(s.width >= 64 && s.width <= 4096 && s.width % 4 == 0,
                       "--width is " << s.width << ", expected a multiple of 4 in 64 .. 4096");
}

CameraModel CameraOf(int width) {
  CameraModel camera;
  CameraIntrinsics& k = camera.intrinsics;
  k.width = width;
  k.height = width * 3 / 4;
  k.fx = k.fy = 600.0 * width / 640.0;
  k.cx = 0.5 * (k.width - 1);
  k.cy = 0.5 * (k.height - 1);
  return camera;
}

TargetBody BodyOf(const CompareSettings& s) {
  TargetBody b;
  b.length = 0.3;
  b.width = 0.5;
  b.height = 1.7;
  b.family = s.family;
  b.tags.push_back(TagSpec{0, Face::kFront, s.tag_size, kTagHeight});
  return b;
}

// One frame's view: the camera in W (for OSMesa) and the tag in the camera (for ViSP and the
// truth), the same for every renderer and noise level of a geometry.
struct View {
  Eigen::Isometry3d X_WC;
  Eigen::Isometry3d X_CT;
  std::uint32_t noise_seed = 0;
};

View MakeView(const Eigen::Isometry3d& X_WT, double distance, double angle_deg, double tilt_deg,
              std::uint64_t& rng) {
  const Eigen::Vector3d p_WT = X_WT.translation();
  Vector2 p_WC = p_WT.head<2>() + distance * UnitVector(kFacing + angle_deg * kRadPerDeg);
  const double jx = 2.0 * NextUniform(rng) - 1.0;
  const double jy = 2.0 * NextUniform(rng) - 1.0;
  p_WC += kPositionJitter * Vector2{jx, jy};
  const Vector2 to_tag = p_WT.head<2>() - p_WC;
  const double aim =
      std::atan2(to_tag.y(), to_tag.x()) + kAimJitter * (2.0 * NextUniform(rng) - 1.0);
  const double roll = tilt_deg * kRadPerDeg * (2.0 * NextUniform(rng) - 1.0);
  const double pitch = tilt_deg * kRadPerDeg * (2.0 * NextUniform(rng) - 1.0);
  View view;
  view.X_WC = CameraPose(Pose2{p_WC.x(), p_WC.y(), aim}, 0.0, kTagHeight);
  // Rolled about the optical axis, pitched about the image x axis.
  view.X_WC.linear() = view.X_WC.linear() *
                       Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  view.X_CT = view.X_WC.inverse() * X_WT;
  view.noise_seed = static_cast<std::uint32_t>(NextUniform(rng) * 4294967295.0);
  return view;
}

// Each worker owns its renderer and its two detectors (libapriltag is not thread-safe).
struct CompareWorker {
  explicit CompareWorker(const std::string& family)
      : vantage(MakeConfig(family, true)), bare(MakeConfig(family, false)) {}
  static vision::DetectorConfig MakeConfig(const std::string& family, bool subpixel) {
    vision::DetectorConfig c;
    c.family = family;
    c.subpixel_corners = subpixel;
    return c;
  }
  std::unique_ptr<sim::Renderer> osmesa;
  vision::TagDetector vantage;
  vision::TagDetector bare;
};

std::optional<vision::TagDetection> FindTag(const std::vector<vision::TagDetection>& found) {
  for (const vision::TagDetection& d : found) {
    if (d.id == 0) return d;
  }
  return std::nullopt;
}

double YawErrorDeg(const Eigen::Isometry3d& X_CT, const Eigen::Isometry3d& X_CT_true) {
  return std::abs(WrapAngle(vision::RelativeYaw(X_CT) - vision::RelativeYaw(X_CT_true))) /
         kRadPerDeg;
}

void AddCorners(const vision::TagDetection& d, const std::array<Eigen::Vector2d, 4>& exact,
                MethodErrors& errors) {
  for (int c = 0; c < 4; ++c) errors.corner_px.push_back((d.corners_px[c] - exact[c]).norm());
}

cv::Mat RenderView(const std::string& renderer, const View& view, const CompareSettings& s,
                   const sim::RenderScene& scene, const CameraModel& camera,
                   CompareWorker& worker) {
  if (renderer == "osmesa") {
    if (!worker.osmesa) worker.osmesa = std::make_unique<sim::Renderer>(camera.intrinsics);
    return worker.osmesa->Render(scene, view.X_WC);
  }
  const sim::TagSampling sampling =
      renderer == "visp-area" ? sim::TagSampling::kArea : sim::TagSampling::kPoint;
  sim::VispTagLook look;
  look.area_samples = s.area_samples;
  return sim::RenderTagVisp(camera.intrinsics, s.family, 0, s.tag_size, view.X_CT, sampling, look);
}

CompareCell RunCell(const CompareCell& spec, size_t geometry, const CompareSettings& s,
                    CompareWorker& worker) {
  CompareCell cell = spec;
  const CameraModel camera = CameraOf(s.width);
  TargetSpec target;
  target.id = 1;
  target.body = BodyOf(s);
  const Eigen::Isometry3d X_WG = TargetPose(Pose2{0.0, 0.0, kFacing});
  const Eigen::Isometry3d X_WT = X_WG * TagPoseInTarget(target.body, target.body.tags[0]);
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-30.0, -30.0, 30.0, 30.0);
  scene.wall_height = 2.5;
  scene.targets.push_back(sim::RenderTarget{1, X_WG, target.body});
  // The pipeline's target is the tag itself (X_GT identity), so its X_CG is the tag's X_CT.
  TagBundle bundle;
  bundle.target_id = 1;
  bundle.family = s.family;
  bundle.tags.push_back(BundleTag{0, s.tag_size, Eigen::Isometry3d::Identity()});
  std::uint64_t rng = Mix64(s.seed * 0x9E3779B97F4A7C15ull + geometry);
  for (int f = 0; f < s.frames; ++f) {
    const View view = MakeView(X_WT, cell.distance, cell.angle, s.tilt, rng);
    cv::Mat image = RenderView(cell.renderer, view, s, scene, camera, worker);
    if (cell.noise > 0.0) {
      Degradations noise;
      noise.noise_sigma = cell.noise;
      image = sim::Degrade(image, noise, Eigen::Vector2d::Zero(), view.noise_seed);
    }
    ++cell.frames;
    const auto refined = FindTag(worker.vantage.Detect(image));
    const auto plain = FindTag(worker.bare.Detect(image));
    if (!refined || !plain) continue;
    const vision::FrameObservation seen =
        vision::ObserveDetections({*refined}, s.family, {bundle}, 0.0, camera);
    const std::vector<vision::TagPose> ippe = vision::EstimateTagPoses(*plain, s.tag_size, camera);
    if (seen.targets.empty() || ippe.empty()) continue;
    ++cell.detected;
    std::array<Eigen::Vector2d, 4> exact;
    const auto corners_T = TagCornersInTag(s.tag_size);
    for (int c = 0; c < 4; ++c) exact[c] = Project(camera, view.X_CT * corners_T[c]);
    AddCorners(*refined, exact, cell.vantage);
    AddCorners(*plain, exact, cell.bare);
    cell.vantage.yaw_deg.push_back(
        YawErrorDeg(seen.targets.front().hypotheses.front().X_CG, view.X_CT));
    cell.bare.yaw_deg.push_back(YawErrorDeg(ippe.front().X_CT, view.X_CT));
  }
  return cell;
}

}  // namespace

double MeanOf(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0.0;
  for (double x : v) s += x;
  return s / v.size();
}

double MaxOf(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

double RmsOf(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

bool VantageNotWorse(const CompareCell& c, double tolerance) {
  if (c.detected == 0) return true;
  return RmsOf(c.vantage.yaw_deg) <= RmsOf(c.bare.yaw_deg) + tolerance &&
         MaxOf(c.vantage.yaw_deg) <= MaxOf(c.bare.yaw_deg) + tolerance &&
         MeanOf(c.vantage.corner_px) <= MeanOf(c.bare.corner_px) + tolerance;
}

std::vector<CompareCell> RunComparison(const CompareSettings& s) {
  Check(s);
  std::vector<CompareCell> cells;
  std::vector<size_t> geometry;  // the index of a cell's poses: shared across renderers, noises
  for (const std::string& r : s.renderers) {
    for (double n : s.noises) {
      size_t g = 0;
      for (double d : s.distances) {
        for (double a : s.angles) {
          CompareCell c;
          c.renderer = r;
          c.noise = n;
          c.distance = d;
          c.angle = a;
          cells.push_back(c);
          geometry.push_back(g++);
        }
      }
    }
  }
  std::atomic<size_t> next{0};
  std::mutex failure_lock;
  std::string failure;
  const auto work = [&] {
    try {
      CompareWorker worker(s.family);
      for (size_t i = next++; i < cells.size(); i = next++) {
        cells[i] = RunCell(cells[i], geometry[i], s, worker);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(failure_lock);
      if (failure.empty()) failure = e.what();
      next = cells.size();
    }
  };
  const int threads = std::min<int>(s.threads, static_cast<int>(cells.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  VANTAGE_THROW_UNLESS(failure.empty(), "eval-facing comparison: " << failure);
  return cells;
}

const char* const kCompareHeader =
    "renderer,noise_sigma,distance_m,angle_deg,frames,detected,vantage_corner_mean_px,"
    "vantage_corner_max_px,bare_corner_mean_px,bare_corner_max_px,vantage_yaw_rms_deg,"
    "vantage_yaw_max_deg,bare_yaw_rms_deg,bare_yaw_max_deg,vantage_not_worse";

std::string CompareRow(const CompareCell& c) {
  const auto f = [](double x) { return FormatNumber(x, 4); };
  std::ostringstream row;
  row << c.renderer << "," << FormatNumber(c.noise) << "," << FormatNumber(c.distance) << ","
      << FormatNumber(c.angle) << "," << c.frames << "," << c.detected << ","
      << f(MeanOf(c.vantage.corner_px)) << "," << f(MaxOf(c.vantage.corner_px)) << ","
      << f(MeanOf(c.bare.corner_px)) << "," << f(MaxOf(c.bare.corner_px)) << ","
      << f(RmsOf(c.vantage.yaw_deg)) << "," << f(MaxOf(c.vantage.yaw_deg)) << ","
      << f(RmsOf(c.bare.yaw_deg)) << "," << f(MaxOf(c.bare.yaw_deg)) << ","
      << (VantageNotWorse(c) ? 1 : 0);
  return row.str();
}

int PrintComparison(const std::vector<CompareCell>& cells) {
  int worse = 0;
  std::string group;
  std::vector<double> all_v_corner, all_b_corner, all_v_yaw, all_b_yaw;
  const auto flush = [&] {
    if (group.empty()) return;
    std::printf(
        "  all cells: corners mean %.3f / %.3f px, max %.3f / %.3f px; yaw RMS %.3f / %.3f deg, "
        "max %.2f / %.2f deg (vantage / bare)\n",
        MeanOf(all_v_corner), MeanOf(all_b_corner), MaxOf(all_v_corner), MaxOf(all_b_corner),
        RmsOf(all_v_yaw), RmsOf(all_b_yaw), MaxOf(all_v_yaw), MaxOf(all_b_yaw));
    all_v_corner.clear();
    all_b_corner.clear();
    all_v_yaw.clear();
    all_b_yaw.clear();
  };
  for (const CompareCell& c : cells) {
    char key[96];
    std::snprintf(key, sizeof(key), "%s, noise %g", c.renderer.c_str(), c.noise);
    if (group != key) {
      flush();
      group = key;
      std::printf("%s: vantage / bare (libapriltag corners + IPPE, lower reprojection error)\n",
                  key);
      std::printf("  %5s %6s %4s  %-15s %-15s %-15s %-15s\n", "d m", "deg", "det", "corner mean px",
                  "corner max px", "yaw RMS deg", "yaw max deg");
    }
    const bool ok = VantageNotWorse(c);
    if (!ok) ++worse;
    std::printf("  %5.1f %6.0f %4d  %6.3f / %6.3f  %6.3f / %6.3f  %6.3f / %6.3f  %6.2f / %6.2f%s\n",
                c.distance, c.angle, c.detected, MeanOf(c.vantage.corner_px),
                MeanOf(c.bare.corner_px), MaxOf(c.vantage.corner_px), MaxOf(c.bare.corner_px),
                RmsOf(c.vantage.yaw_deg), RmsOf(c.bare.yaw_deg), MaxOf(c.vantage.yaw_deg),
                MaxOf(c.bare.yaw_deg), ok ? "" : "  WORSE");
    all_v_corner.insert(all_v_corner.end(), c.vantage.corner_px.begin(), c.vantage.corner_px.end());
    all_b_corner.insert(all_b_corner.end(), c.bare.corner_px.begin(), c.bare.corner_px.end());
    all_v_yaw.insert(all_v_yaw.end(), c.vantage.yaw_deg.begin(), c.vantage.yaw_deg.end());
    all_b_yaw.insert(all_b_yaw.end(), c.bare.yaw_deg.begin(), c.bare.yaw_deg.end());
  }
  flush();
  std::printf(
      "vantage at least as good as bare (yaw RMS, yaw max, corner mean) in %zu of %zu cells\n",
      cells.size() - worse, cells.size());
  return worse;
}

}  // namespace vantage::cli
