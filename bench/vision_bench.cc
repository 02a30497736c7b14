// Vision pipeline speed: on one 640 x 480 frame rendered by vantage's own renderer (the
// hallway of render_bench with the camera 2.3-2.9 m from two targets carrying 0.2 m tag36h11
// tags, fx = 600), bare libapriltag detection (TagDetector without sub-pixel corners) against
// the whole per-frame pipeline of the closed loop (default detector + ObserveFrame +
// measurements + one tracker update + facing), and every extra stage alone so the split is
// visible. Goal: pipeline within 1.1x of bare detection, in the same run.
//
// Also region-of-interest detection on a 60-frame rendered sequence (targets walking at 1 m/s,
// camera still): full frame every frame against searching only near the previous detections
// (the rule of `vantage footage --roi`) or near the tracker's prediction, both with a full pass
// every 10 frames and whenever a target went missing; time per frame and recall relative to the
// full-frame run are counters.
//
// At the end the reporter prints the ratios of the medians (or single runs). Run with
// --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true so slow load drift on a
// shared machine hits every benchmark alike; BM_PairedPipelineOverBare measures the headline
// ratio within each iteration, which is the most robust figure on a noisy machine.

#include <benchmark/benchmark.h>

#include <time.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "vantage/core/camera.h"
#include "vantage/core/frames.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/vision/corner_refine.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/pose.h"
#include "vantage/vision/target_pose.h"
#include "vantage/vision/tracker.h"

// After Eigen (pulled in above), which OpenCV's Eigen bridge requires.
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace vantage {
namespace {

using Clock = std::chrono::steady_clock;

double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

constexpr double kFps = 30.0;
constexpr int kSequenceFrames = 60;
constexpr int kFullEvery = 10;

using bench::Cart;
using bench::Person;

// render_bench's hallway with the targets at the given poses.
sim::RenderScene Hallway(const Pose2& person, const Pose2& cart) {
  sim::RenderScene scene;
  scene.region = bench::HallwayRegion();
  scene.wall_height = 2.5;
  scene.targets.push_back({1, TargetPose(person), Person().body});
  scene.targets.push_back({2, TargetPose(cart), Cart().body});
  return scene;
}

// render_bench's camera moved 0.5 m closer, so the targets are 2.3 m (person) and 2.9 m (cart)
// away: the distances of the 1.1x goal. Still, looking along -y.
Eigen::Isometry3d ViewCamera() { return CameraPose(Pose2{1.8, 2.5, -M_PI / 2}, 0.0, 1.0); }

const Pose2 kPersonPose{1.0, 0.3, M_PI / 2 - 0.2};
const Pose2 kCartPose{2.9, -0.2, M_PI / 2 + 0.4};

// The sequence: the person walks +x and the cart -x at 1 m/s, both keeping their facing toward
// the camera's side, so they cross (the person briefly hides the cart's tags) mid-sequence.
Pose2 PersonAt(int frame) { return {0.8 + frame / kFps, 0.3, M_PI / 2 - 0.2}; }
Pose2 CartAt(int frame) { return {3.1 - frame / kFps, -0.2, M_PI / 2 + 0.4}; }

const CameraModel& Camera() {
  static const CameraModel camera = CameraModelFromIntrinsics(CameraIntrinsics{});
  return camera;
}

const std::vector<TagBundle>& Bundles() {
  static const std::vector<TagBundle> bundles = {BundleFromTarget(Person()),
                                                 BundleFromTarget(Cart())};
  return bundles;
}

sim::Renderer& SharedRenderer() {
  static sim::Renderer* renderer = new sim::Renderer(CameraIntrinsics{});
  return *renderer;
}

const cv::Mat& Frame() {
  static const cv::Mat grey =
      SharedRenderer().Render(Hallway(kPersonPose, kCartPose), ViewCamera());
  return grey;
}

const std::vector<cv::Mat>& Sequence() {
  static const std::vector<cv::Mat> frames = [] {
    std::vector<cv::Mat> out;
    for (int i = 0; i < kSequenceFrames; ++i) {
      out.push_back(SharedRenderer().Render(Hallway(PersonAt(i), CartAt(i)), ViewCamera()));
    }
    return out;
  }();
  return frames;
}

// Detectors are made once: building the tag36h11 decode table takes 0.1-0.2 s.
const vision::TagDetector& BareDetector() {
  static const vision::TagDetector* detector = [] {
    vision::DetectorConfig config;
    config.subpixel_corners = false;
    return new vision::TagDetector(config);
  }();
  return *detector;
}

const vision::TagDetector& DefaultDetector() {
  static const vision::TagDetector* detector = new vision::TagDetector();
  return *detector;
}

// The default detector's view of Frame(), the input of the stages after detection.
const std::vector<vision::TagDetection>& FrameDetections() {
  static const std::vector<vision::TagDetection> detections = DefaultDetector().Detect(Frame());
  return detections;
}

std::vector<vision::TargetMeasurement> Measurements(const vision::FrameObservation& seen,
                                                    double time) {
  std::vector<vision::TargetMeasurement> measurements;
  for (const vision::TargetObservation& t : seen.targets) {
    measurements.push_back(vision::MeasurementFromObservation(t, ViewCamera(), time, 0));
  }
  return measurements;
}

// A tracker that has seen Frame() once at t = 0, so each timed update at 1/30 s is the steady
// state (predict, gate, Gaussian-sum update), not a track start.
const vision::TrackerState& PriorTracker() {
  static const vision::TrackerState state = [] {
    const vision::FrameObservation seen =
        vision::ObserveDetections(FrameDetections(), "tag36h11", Bundles(), 0.0, Camera());
    return vision::UpdateTracker({}, Measurements(seen, 0.0), vision::TrackerConfig{}).state;
  }();
  return state;
}

// One frame of the closed loop: detection, tag and target poses, measurements, one tracker
// update and the facing of each target's best hypothesis.
double Pipeline(const cv::Mat& grey, const vision::TagDetector& detector,
                const vision::TrackerState& prior, vision::TrackerState* next,
                const std::optional<vision::SearchRegions>& regions, double time,
                vision::FrameObservation* seen_out = nullptr) {
  vision::FrameObservation seen =
      vision::ObserveFrame(detector, grey, Bundles(), 0.0, Camera(), {}, regions);
  vision::TrackerUpdateResult result =
      vision::UpdateTracker(prior, Measurements(seen, time), vision::TrackerConfig{});
  double facing_sum = 0.0;
  for (const vision::TargetObservation& t : seen.targets) {
    facing_sum += vision::FacingFromTarget(ViewCamera(), t.hypotheses[0].X_CG);
  }
  if (next != nullptr) *next = std::move(result.state);
  if (seen_out != nullptr) *seen_out = std::move(seen);
  return facing_sum;
}

void BM_BareDetection(benchmark::State& state) {
  const cv::Mat& grey = Frame();
  const vision::TagDetector& detector = BareDetector();
  size_t tags = 0;
  for (auto _ : state) {
    const std::vector<vision::TagDetection> d = detector.Detect(grey);
    tags = d.size();
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["tags"] = static_cast<double>(tags);
}
BENCHMARK(BM_BareDetection)->Unit(benchmark::kMillisecond);

void BM_DetectionPoseFacing(benchmark::State& state) {
  const cv::Mat& grey = Frame();
  const vision::TagDetector& detector = DefaultDetector();
  const vision::TrackerState& prior = PriorTracker();
  vision::FrameObservation seen;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        Pipeline(grey, detector, prior, nullptr, std::nullopt, 1.0 / kFps, &seen));
  }
  state.counters["tags"] = static_cast<double>(seen.tags.size());
  state.counters["targets"] = static_cast<double>(seen.targets.size());
}
BENCHMARK(BM_DetectionPoseFacing)->Unit(benchmark::kMillisecond);

// Bare detection and the pipeline timed back to back in each iteration, in thread CPU time: load
// that changes between benchmarks cancels out of this ratio, and time the thread spends
// descheduled by other processes does not count.
void BM_PairedPipelineOverBare(benchmark::State& state) {
  const cv::Mat& grey = Frame();
  const vision::TrackerState& prior = PriorTracker();
  double bare = 0.0, pipeline = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    benchmark::DoNotOptimize(BareDetector().Detect(grey).data());
    const double t1 = ThreadSeconds();
    benchmark::DoNotOptimize(
        Pipeline(grey, DefaultDetector(), prior, nullptr, std::nullopt, 1.0 / kFps));
    const double t2 = ThreadSeconds();
    bare += t1 - t0;
    pipeline += t2 - t1;
  }
  state.counters["ratio"] = pipeline / bare;
}
BENCHMARK(BM_PairedPipelineOverBare)->Unit(benchmark::kMillisecond);

// Stage: the default detector (libapriltag + sub-pixel corners) alone.
void BM_SubpixelDetection(benchmark::State& state) {
  const cv::Mat& grey = Frame();
  const vision::TagDetector& detector = DefaultDetector();
  for (auto _ : state) benchmark::DoNotOptimize(detector.Detect(grey).data());
  state.counters["tags"] = static_cast<double>(FrameDetections().size());
}
BENCHMARK(BM_SubpixelDetection)->Unit(benchmark::kMillisecond);

// Stage: RefineTagCorners on every detected tag, without libapriltag around it (us per frame;
// divide by the tag count for the cost per tag).
void BM_CornerRefine(benchmark::State& state) {
  const cv::Mat& grey = Frame();
  const std::vector<vision::TagDetection> bare = BareDetector().Detect(grey);
  for (auto _ : state) {
    for (const vision::TagDetection& d : bare) {
      benchmark::DoNotOptimize(vision::RefineTagCorners(grey, d.corners_px, {}));
    }
  }
  state.counters["tags"] = static_cast<double>(bare.size());
}
BENCHMARK(BM_CornerRefine)->Unit(benchmark::kMicrosecond);

// Stage: each tag's own IPPE pair, which ObserveDetections computes for every detection.
void BM_TagPoses(benchmark::State& state) {
  const std::vector<vision::TagDetection>& detections = FrameDetections();
  for (auto _ : state) {
    for (const vision::TagDetection& d : detections) {
      benchmark::DoNotOptimize(vision::EstimateTagPoses(d, 0.2, Camera()));
    }
  }
}
BENCHMARK(BM_TagPoses)->Unit(benchmark::kMicrosecond);

// What the joint fit would give without LM for these single-tag views: each front tag's IPPE
// solutions moved to G, facing error against the rendered truth (mrad), best and closest.
void BM_IppeOnlyFacing(benchmark::State& state) {
  FrameDetections();  // renders and detects outside the timed loop
  double best_error = 0.0, closest_error = 0.0;
  for (auto _ : state) {
    best_error = closest_error = 0.0;
    for (const vision::TagDetection& d : FrameDetections()) {
      const TagBundle* bundle = FindBundleOfTag(Bundles(), "tag36h11", d.id);
      if (bundle == nullptr) continue;
      const double truth = bundle->target_id == 1 ? kPersonPose.theta : kCartPose.theta;
      for (const BundleTag& tag : bundle->tags) {
        if (tag.id != d.id) continue;
        const std::vector<vision::TagPose> poses = vision::EstimateTagPoses(d, tag.size, Camera());
        double closest = INFINITY;
        for (size_t i = 0; i < poses.size(); ++i) {
          const Eigen::Isometry3d X_CG = poses[i].X_CT * tag.X_GT.inverse();
          const double e =
              std::abs(WrapAngle(vision::FacingFromTarget(ViewCamera(), X_CG) - truth));
          closest = std::min(closest, e);
          if (i == 0) best_error = std::max(best_error, e);
        }
        closest_error = std::max(closest_error, closest);
      }
    }
  }
  state.counters["facing_err_best_mrad"] = 1e3 * best_error;
  state.counters["facing_err_closest_mrad"] = 1e3 * closest_error;
}
BENCHMARK(BM_IppeOnlyFacing)->Unit(benchmark::kMicrosecond);

// Stage: the joint fit of every target (IPPE per tag again, then LM from each start).
void BM_EstimateTargetPoses(benchmark::State& state) {
  const std::vector<vision::TagDetection>& detections = FrameDetections();
  size_t hypotheses = 0;
  for (auto _ : state) {
    const std::vector<vision::TargetObservation> targets =
        vision::EstimateTargetPoses(detections, "tag36h11", Bundles(), Camera());
    hypotheses = 0;
    for (const auto& t : targets) hypotheses += t.hypotheses.size();
    benchmark::DoNotOptimize(targets.data());
  }
  state.counters["hypotheses"] = static_cast<double>(hypotheses);
}
BENCHMARK(BM_EstimateTargetPoses)->Unit(benchmark::kMicrosecond);

// What the LM iteration count buys: the joint fit with TargetPoseConfig::max_iterations = arg,
// and how far its hypotheses end from the default 20 iterations' (rotation in mrad,
// translation in mm, reprojection error in px). Informs a cheaper default.
void BM_EstimateTargetPosesIterations(benchmark::State& state) {
  const std::vector<vision::TagDetection>& detections = FrameDetections();
  vision::TargetPoseConfig config;
  config.max_iterations = static_cast<int>(state.range(0));
  const std::vector<vision::TargetObservation> reference =
      vision::EstimateTargetPoses(detections, "tag36h11", Bundles(), Camera());
  std::vector<vision::TargetObservation> targets;
  for (auto _ : state) {
    targets = vision::EstimateTargetPoses(detections, "tag36h11", Bundles(), Camera(), config);
    benchmark::DoNotOptimize(targets.data());
  }
  double rotation = 0.0, translation = 0.0, error = 0.0;
  bool same_count = targets.size() == reference.size();
  for (size_t t = 0; same_count && t < targets.size(); ++t) {
    same_count = targets[t].hypotheses.size() == reference[t].hypotheses.size();
    for (size_t h = 0; same_count && h < targets[t].hypotheses.size(); ++h) {
      const auto& a = targets[t].hypotheses[h];
      const auto& b = reference[t].hypotheses[h];
      rotation = std::max(rotation,
                          Eigen::AngleAxisd(a.X_CG.linear().transpose() * b.X_CG.linear()).angle());
      translation = std::max(translation, (a.X_CG.translation() - b.X_CG.translation()).norm());
      error = std::max(error, std::abs(a.reprojection_error_px - b.reprojection_error_px));
    }
  }
  // Facing error against the rendered truth (mrad), of the best hypothesis and of the closest.
  double best_error = 0.0, closest_error = 0.0;
  for (const vision::TargetObservation& t : targets) {
    const double truth = t.target_id == 1 ? kPersonPose.theta : kCartPose.theta;
    double closest = INFINITY;
    for (const auto& h : t.hypotheses) {
      const double e = std::abs(WrapAngle(vision::FacingFromTarget(ViewCamera(), h.X_CG) - truth));
      closest = std::min(closest, e);
      if (&h == &t.hypotheses[0]) best_error = std::max(best_error, e);
    }
    closest_error = std::max(closest_error, closest);
  }
  state.counters["facing_err_best_mrad"] = 1e3 * best_error;
  state.counters["facing_err_closest_mrad"] = 1e3 * closest_error;
  state.counters["same_hypotheses"] = same_count;
  state.counters["d_rot_mrad"] = 1e3 * rotation;
  state.counters["d_trans_mm"] = 1e3 * translation;
  state.counters["d_err_px"] = error;
}
BENCHMARK(BM_EstimateTargetPosesIterations)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

// The proposed shortcut, measured: for a target seen through one tag, take each IPPE solution
// as the hypothesis without LM, computing only what Refine computes after LM (reprojection
// error, likelihood and the Gauss-Newton covariance at that pose). A replica of target_pose.cc's
// Refine minus solvePnPRefineLM, to price the change before making it.
void BM_SingleTagWithoutLm(benchmark::State& state) {
  const std::vector<vision::TagDetection>& detections = FrameDetections();
  const CameraIntrinsics& k = Camera().intrinsics;
  const cv::Matx33d K(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const double sigma2 = 0.3 * 0.3;
  size_t hypotheses = 0;
  for (auto _ : state) {
    hypotheses = 0;
    for (const vision::TagDetection& d : detections) {
      const TagBundle* bundle = FindBundleOfTag(Bundles(), "tag36h11", d.id);
      if (bundle == nullptr) continue;
      const BundleTag* tag = nullptr;
      for (const BundleTag& t : bundle->tags) tag = t.id == d.id ? &t : tag;
      std::vector<cv::Point3d> object_G;
      std::vector<cv::Point2d> image_px;
      const auto corners_T = TagCornersInTag(tag->size);
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d p_G = tag->X_GT * corners_T[c];
        object_G.emplace_back(p_G.x(), p_G.y(), p_G.z());
        image_px.emplace_back(d.corners_px[c].x(), d.corners_px[c].y());
      }
      for (const vision::TagPose& pose : vision::EstimateTagPoses(d, tag->size, Camera())) {
        const Eigen::Isometry3d X_CG = pose.X_CT * tag->X_GT.inverse();
        cv::Mat R_cv, rvec;
        cv::eigen2cv(Eigen::Matrix3d(X_CG.linear()), R_cv);
        cv::Rodrigues(R_cv, rvec);
        const Eigen::Vector3d t = X_CG.translation();
        const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
        std::vector<cv::Point2d> projected;
        cv::Mat jacobian;
        cv::projectPoints(object_G, rvec, tvec, K, cv::Mat(), projected, jacobian);
        double sum_squares = 0.0;
        Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
        for (int i = 0; i < 4; ++i) {
          const double du = projected[i].x - image_px[i].x, dv = projected[i].y - image_px[i].y;
          sum_squares += du * du + dv * dv;
          for (int row = 2 * i; row < 2 * i + 2; ++row) {
            Eigen::Matrix<double, 1, 6> j;
            for (int c = 0; c < 6; ++c) j(c) = jacobian.at<double>(row, c);
            JtJ += j.transpose() * j;
          }
        }
        const Eigen::Matrix<double, 6, 6> covariance =
            sigma2 * JtJ.completeOrthogonalDecomposition().pseudoInverse();
        benchmark::DoNotOptimize(covariance.data());
        benchmark::DoNotOptimize(sum_squares);
        ++hypotheses;
      }
    }
  }
  state.counters["hypotheses"] = static_cast<double>(hypotheses);
}
BENCHMARK(BM_SingleTagWithoutLm)->Unit(benchmark::kMicrosecond);

// Stage: everything after detection that ObserveFrame does (tag poses + target poses).
void BM_ObserveDetections(benchmark::State& state) {
  const std::vector<vision::TagDetection>& detections = FrameDetections();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        vision::ObserveDetections(detections, "tag36h11", Bundles(), 0.0, Camera()));
  }
}
BENCHMARK(BM_ObserveDetections)->Unit(benchmark::kMicrosecond);

// Stage: measurements from the observations and one tracker update.
void BM_TrackerUpdate(benchmark::State& state) {
  const vision::FrameObservation seen =
      vision::ObserveDetections(FrameDetections(), "tag36h11", Bundles(), 0.0, Camera());
  const vision::TrackerState& prior = PriorTracker();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        vision::UpdateTracker(prior, Measurements(seen, 1.0 / kFps), vision::TrackerConfig{}));
  }
}
BENCHMARK(BM_TrackerUpdate)->Unit(benchmark::kMicrosecond);

// Stage: the facing of each target's best hypothesis.
void BM_Facing(benchmark::State& state) {
  const std::vector<vision::TargetObservation> targets =
      vision::EstimateTargetPoses(FrameDetections(), "tag36h11", Bundles(), Camera());
  for (auto _ : state) {
    for (const auto& t : targets) {
      benchmark::DoNotOptimize(vision::FacingFromTarget(ViewCamera(), t.hypotheses[0].X_CG));
    }
  }
}
BENCHMARK(BM_Facing)->Unit(benchmark::kMicrosecond);

enum RoiMode { kFullFrame = 0, kPreviousDetections = 1, kTrackerPrediction = 2 };

struct SequenceResult {
  std::vector<std::set<int>> found;  // tag ids per frame
  int full_passes = 0;
  double detect_seconds = 0.0;
};

// The whole pipeline over the sequence in one ROI mode.
SequenceResult RunSequence(RoiMode mode) {
  const std::vector<cv::Mat>& frames = Sequence();
  const vision::TagDetector& detector = DefaultDetector();
  const vision::TrackerConfig tracker_config;
  SequenceResult result;
  vision::TrackerState tracker;
  std::vector<cv::Rect> last_boxes;
  std::set<int> expected_targets;  // targets of the last full pass
  std::set<int> last_targets;
  int since_full = 0;
  for (int i = 0; i < kSequenceFrames; ++i) {
    const double time = i / kFps;
    // A full pass on the first frame, every kFullEvery frames, and after a frame that missed a
    // target the last full pass saw (it may have left its region).
    bool full = mode == kFullFrame || i == 0 || since_full + 1 >= kFullEvery ||
                !std::includes(last_targets.begin(), last_targets.end(), expected_targets.begin(),
                               expected_targets.end());
    std::optional<vision::SearchRegions> regions;
    if (!full && mode == kPreviousDetections) {
      regions = last_boxes;
    } else if (!full && mode == kTrackerPrediction) {
      regions.emplace();
      for (const vision::TrackedTarget& t : vision::TrackedTargets(tracker, time, tracker_config)) {
        if (t.lost) continue;
        const Eigen::Isometry3d X_CG = ViewCamera().inverse() * TargetPose(t.pose);
        for (const TagBundle& b : Bundles()) {
          if (b.target_id != t.target_id) continue;
          // Margin as the footage rule's, from the tag's predicted size in the image.
          const double size_px =
              Camera().intrinsics.fx * 0.2 / std::max(0.1, X_CG.translation().z());
          regions->push_back(vision::PredictedRegion(
              b, X_CG, Camera(),
              std::max(vision::kRegionMinMarginPx, vision::kRegionGrowth * size_px)));
        }
      }
    }
    if (regions && regions->empty()) regions.reset(), full = true;
    since_full = full ? 0 : since_full + 1;
    result.full_passes += full;

    const auto t0 = Clock::now();
    const std::vector<vision::TagDetection> detections =
        vision::DetectTags(detector, frames[i], regions);
    result.detect_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    const vision::FrameObservation seen =
        vision::ObserveDetections(detections, "tag36h11", Bundles(), 0.0, Camera());
    tracker = vision::UpdateTracker(tracker, Measurements(seen, time), tracker_config).state;
    double facing_sum = 0.0;
    for (const vision::TargetObservation& t : seen.targets) {
      facing_sum += vision::FacingFromTarget(ViewCamera(), t.hypotheses[0].X_CG);
    }
    benchmark::DoNotOptimize(facing_sum);

    std::set<int> ids;
    last_boxes.clear();
    for (const vision::TagDetection& d : detections) {
      ids.insert(d.id);
      last_boxes.push_back(vision::RegionAroundDetection(d));
    }
    last_targets.clear();
    for (const vision::TargetObservation& t : seen.targets) last_targets.insert(t.target_id);
    if (full) expected_targets = last_targets;
    result.found.push_back(std::move(ids));
  }
  return result;
}

const SequenceResult& FullFrameReference() {
  static const SequenceResult reference = RunSequence(kFullFrame);
  return reference;
}

void BM_Sequence(benchmark::State& state) {
  const RoiMode mode = static_cast<RoiMode>(state.range(0));
  state.SetLabel(mode == kFullFrame            ? "full frame"
                 : mode == kPreviousDetections ? "roi: previous detections"
                                               : "roi: tracker prediction");
  const SequenceResult& reference = FullFrameReference();
  SequenceResult last;
  double detect_seconds = 0.0;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    last = RunSequence(mode);
    seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    detect_seconds += last.detect_seconds;
  }
  // Recall: tags this mode found among those the full-frame run found, over all frames.
  // Also over tags this mode saw in the previous frame only: what a region can find at all (a
  // tag entering the view or coming out from behind another waits for the next full pass).
  int found = 0, reference_found = 0, extra = 0, tracked = 0, tracked_found = 0;
  for (int i = 0; i < kSequenceFrames; ++i) {
    for (int id : reference.found[i]) {
      ++reference_found;
      found += last.found[i].count(id);
      if (i > 0 && last.found[i - 1].count(id)) {
        ++tracked;
        tracked_found += last.found[i].count(id);
      }
    }
    for (int id : last.found[i]) extra += !reference.found[i].count(id);
  }
  // VISION_BENCH_DEBUG=1 lists the tags of every frame, to see which frames a mode missed.
  if (std::getenv("VISION_BENCH_DEBUG") != nullptr) {
    for (int i = 0; i < kSequenceFrames; ++i) {
      std::string a, b;
      for (int id : reference.found[i]) a += std::to_string(id) + " ";
      for (int id : last.found[i]) b += std::to_string(id) + " ";
      std::fprintf(stderr, "mode %d frame %2d: full [%s] this [%s]\n", mode, i, a.c_str(),
                   b.c_str());
    }
  }
  const double frames = static_cast<double>(kSequenceFrames) * state.iterations();
  state.counters["ms_per_frame"] = 1e3 * seconds / frames;
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["detect_ms"] = 1e3 * detect_seconds / frames;
  state.counters["recall"] = static_cast<double>(found) / reference_found;
  state.counters["recall_tracked"] =
      tracked > 0 ? static_cast<double>(tracked_found) / tracked : 0.0;
  state.counters["extra_tags"] = extra;
  state.counters["full_passes"] = last.full_passes;
  state.counters["tags_per_frame"] = static_cast<double>(reference_found) / kSequenceFrames;
}
BENCHMARK(BM_Sequence)
    ->Arg(kFullFrame)
    ->Arg(kPreviousDetections)
    ->Arg(kTrackerPrediction)
    ->Unit(benchmark::kMillisecond);

// Console output plus, at the end, the ratios of the medians (else of the single runs).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // Colour only on a terminal (constructing the reporter ourselves bypasses --benchmark_color).
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const bool aggregate = run.run_type == Run::RT_Aggregate;
      if (aggregate && run.aggregate_name != "median") continue;
      // Repetitions arrive before their aggregates, so a median overwrites them. Times in us.
      const std::string name = run.run_name.str();
      times_[name] = run.GetAdjustedRealTime() * Scale(run.time_unit);
      cpu_times_[name] = run.GetAdjustedCPUTime() * Scale(run.time_unit);
      for (const auto& [key, counter] : run.counters) counters_[name][key] = counter.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    const double bare = Time("BM_BareDetection");
    const double pipeline = Time("BM_DetectionPoseFacing");
    const double subpixel = Time("BM_SubpixelDetection");
    const double tags = Counter("BM_BareDetection", "tags");
    if (bare > 0 && pipeline > 0) {
      std::printf("\nBM_DetectionPoseFacing / BM_BareDetection = %.3f (goal <= 1.1: %s)\n",
                  pipeline / bare, pipeline / bare <= 1.1 ? "met" : "not met");
      const double cpu =
          cpu_times_.at("BM_DetectionPoseFacing") / cpu_times_.at("BM_BareDetection");
      std::printf("the same in CPU time = %.3f\n", cpu);
    }
    if (Counter("BM_PairedPipelineOverBare", "ratio") > 0) {
      std::printf("paired in one iteration: pipeline / bare = %.3f\n",
                  Counter("BM_PairedPipelineOverBare", "ratio"));
    }
    if (bare > 0 && subpixel > 0 && tags > 0) {
      std::printf("sub-pixel corners: %.1f us per frame, %.1f us per tag (%g tags)\n",
                  subpixel - bare, (subpixel - bare) / tags, tags);
    }
    if (bare > 0) {
      for (const char* stage :
           {"BM_CornerRefine", "BM_TagPoses", "BM_EstimateTargetPoses", "BM_ObserveDetections",
            "BM_SingleTagWithoutLm", "BM_TrackerUpdate", "BM_Facing"}) {
        const double t = Time(stage);
        if (t > 0)
          std::printf("%-24s %8.1f us = %5.1f%% of bare detection\n", stage, t, 100.0 * t / bare);
      }
    }
    const double full = Time("BM_Sequence/0");
    for (const char* roi : {"BM_Sequence/1", "BM_Sequence/2"}) {
      const double t = Time(roi);
      if (full > 0 && t > 0) {
        std::printf("%s: speed-up %.2fx per frame, detection alone %.2fx, recall %.3f\n", roi,
                    full / t, Counter("BM_Sequence/0", "detect_ms") / Counter(roi, "detect_ms"),
                    Counter(roi, "recall"));
      }
    }
  }

 private:
  static double Scale(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond:
        return 1e-3;
      case benchmark::kMicrosecond:
        return 1.0;
      case benchmark::kMillisecond:
        return 1e3;
      case benchmark::kSecond:
        return 1e6;
    }
    return 1.0;
  }
  double Time(const std::string& name) const {
    const auto it = times_.find(name);
    return it == times_.end() ? 0.0 : it->second;
  }
  double Counter(const std::string& name, const std::string& key) const {
    const auto it = counters_.find(name);
    if (it == counters_.end()) return 0.0;
    const auto c = it->second.find(key);
    return c == it->second.end() ? 0.0 : c->second;
  }

  std::map<std::string, double> times_;      // us, wall clock
  std::map<std::string, double> cpu_times_;  // us, CPU
  std::map<std::string, std::map<std::string, double>> counters_;
};

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  vantage::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
