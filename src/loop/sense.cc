// The sense stage: which cameras capture, rendering, and vision on each frame.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <thread>

#include "vantage/core/error.h"
#include "vantage/core/frames.h"
#include "vantage/core/random.h"
#include "vantage/loop/stages.h"
#include "vantage/sim/exposure.h"
#include "vantage/sim/proximity.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"

namespace vantage::loop {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The scenario's degradations for a frame, seeded per run, robot and step, but for motion blur,
// which the exposure's rendering made (sim::RenderExposure).
cv::Mat DegradeFrame(const Scenario& scenario, cv::Mat image, size_t robot, int step) {
  const Degradations& d = scenario.degradations;
  if (d.noise_sigma <= 0.0 && d.defocus_sigma_px <= 0.0 && d.gain == 1.0) return image;
  Degradations without_blur = d;
  without_blur.exposure_time = 0.0;
  return sim::Degrade(image, without_blur, Eigen::Vector2d::Zero(),
                      scenario.parameters.seed * 7919u + static_cast<unsigned>(robot) * 104729u +
                          static_cast<unsigned>(step));
}

// A tag is searched for in a decimated region only when every tag of its bundle that faces
// the camera is predicted at least this wide (px, its black border's shortest projected side):
// 16 px after decimation by 2, where libapriltag finds the quad as surely as at full
// resolution and refines it there.
constexpr double kCoarseTagPx = 32.0;

// The shortest projected side (px) of the black borders of `bundle`'s tags that face the camera
// with the target at X_CG; infinity when none does, 0 when one is behind the camera.
double SmallestFacingTagPx(const TagBundle& bundle, const Eigen::Isometry3d& X_CG,
                           const CameraModel& camera) {
  double smallest = std::numeric_limits<double>::infinity();
  for (const BundleTag& tag : bundle.tags) {
    const Eigen::Isometry3d X_CT = X_CG * tag.X_GT;
    // T's z goes into the tag (x right, y down as seen from its front): it faces the camera when
    // z points away from the camera.
    if (X_CT.linear().col(2).dot(X_CT.translation()) <= 0.0) continue;
    std::array<Eigen::Vector2d, 4> uv;
    const std::array<Eigen::Vector3d, 4> corners = TagCornersInTag(tag.size);
    for (size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d p_C = X_CT * corners[k];
      if (!(p_C.z() > 1e-3)) return 0.0;
      uv[k] = Project(camera, p_C);
    }
    for (size_t k = 0; k < 4; ++k) smallest = std::min(smallest, (uv[(k + 1) % 4] - uv[k]).norm());
  }
  return smallest;
}

// Overlapping `regions` (clipped to `image`) merged while the box around two has no more pixels
// than the two: one search and one draw instead of two over the same pixels.
void MergeOverlapping(const cv::Rect& image, vision::SearchRegions& regions) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t a = 0; a < regions.size() && !merged; ++a) {
      for (size_t b = a + 1; b < regions.size() && !merged; ++b) {
        const cv::Rect ra = regions[a] & image, rb = regions[b] & image;
        const cv::Rect box = ra | rb;
        if (box.area() <= ra.area() + rb.area()) {
          regions[a] = box;
          regions.erase(regions.begin() + static_cast<std::ptrdiff_t>(b));
          merged = true;
        }
      }
    }
  }
}

// The predicted tag boxes of every target the camera at X_WC (as vision believes it) may see,
// into `plan`: fine, or (`coarse_too`) coarse for targets whose facing tags are all wide.
void PlanRegions(const LoopSetup& setup, const LoopState& state, const Eigen::Isometry3d& X_WC,
                 bool coarse_too, vision::SearchPlan& plan) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  for (const TagBundle& b : setup.bundles) {
    const auto e = state.predicted.find(b.target_id);
    if (e == state.predicted.end()) continue;
    const Eigen::Isometry3d X_CG = X_CW * TargetPose(e->second);
    const cv::Rect r = vision::PredictedRegion(b, X_CG, setup.camera, setup.config.roi_margin_px);
    if (r.empty()) continue;
    const bool coarse =
        coarse_too && SmallestFacingTagPx(b, X_CG, setup.camera) >= kCoarseTagPx * plan.decimate;
    (coarse ? plan.coarse : plan.fine).push_back(r);
  }
  if (coarse_too) {
    const cv::Rect image(0, 0, setup.camera.intrinsics.width, setup.camera.intrinsics.height);
    MergeOverlapping(image, plan.fine);
    MergeOverlapping(image, plan.coarse);
  }
}

// How far (m) from its predicted position a tracked target may show for a released camera to
// look: its body's half-width (about 0.25 m) and a prediction up to 0.75 m off, e.g. a target
// that turned at 1.5 m/s half a second after its last measurement.
constexpr double kPredictionReach = 1.0;

// How far (m) in front of a wall tag's plate its sight line is tested.
constexpr double kPlateFront = 0.2;

// Whether something within `reach` (m) of p_WG can be in the view of the camera at X_WC: a
// point of the disc within the horizontal field of view `fov` (rad) and in line of sight (of
// its centre or the disc's two edges across the line of sight).
bool NearView(const Region& region, const Eigen::Isometry3d& X_WC, double fov, const Vector2& p_WG,
              double reach) {
  const Vector2 p_WC = X_WC.translation().head<2>();
  const Vector2 d = p_WG - p_WC;
  const double distance = d.norm();
  if (distance < 1e-6) return reach > 0.0;  // a point at the camera has no direction
  if (distance <= reach) return true;
  const Eigen::Vector3d z = X_WC.linear().col(2);
  const double off_axis = std::abs(WrapAngle(std::atan2(d.y(), d.x()) - std::atan2(z.y(), z.x())));
  if (off_axis > 0.5 * fov + std::asin(reach / distance)) return false;
  if (HasLineOfSight(region, p_WC, p_WG)) return true;
  if (reach <= 0.0) return false;
  const Vector2 across = reach * Vector2(-d.y(), d.x()) / distance;
  return HasLineOfSight(region, p_WC, p_WG + across) || HasLineOfSight(region, p_WC, p_WG - across);
}

// The job of robot i in the current decision, or nullptr when it is released.
const Assignment* JobOf(const LoopSetup& setup, const LoopState& state, size_t i) {
  return state.decided ? AssignmentOf(state.decision, setup.scenario.robots[i].id) : nullptr;
}

// What a wall tag's sighting adds to its pose estimate's covariance: the survey of the tag's
// place and the corner detector's bias, which persist over frames.
constexpr double kWallTagPositionFloor = 0.01;  // m
constexpr double kWallTagFacingFloor = 0.0087;  // rad, 0.5 degrees

// The wall tags among `detections`, as base poses of the robot whose camera, at X_WC as it
// believes, saw them.
void SeeWallTags(const LoopSetup& setup, const std::vector<vision::TagDetection>& detections,
                 const std::string& family, const Eigen::Isometry3d& X_WC,
                 const sim::DeadReckoning& belief, std::vector<WallTagSighting>& sightings) {
  const vision::FrameObservation walls =
      vision::ObserveDetections(detections, family, setup.wall_tag_bundles, 0.0, setup.camera);
  for (const vision::TargetObservation& seen : walls.targets) {
    const vision::TargetObservation upright = vision::UprightHypotheses(seen, X_WC);
    WallTagSighting sighting;
    sighting.wall_tag = seen.target_id;
    for (const vision::TargetPoseHypothesis& h : upright.hypotheses) {
      vision::PlanarEstimate X_WV = vision::PlanarPoseInWorld(X_WC, h);
      X_WV.covariance.diagonal() += Eigen::Vector3d(kWallTagPositionFloor * kWallTagPositionFloor,
                                                    kWallTagPositionFloor * kWallTagPositionFloor,
                                                    kWallTagFacingFloor * kWallTagFacingFloor);
      sighting.hypotheses.push_back(localization::BasePoseFromLandmark(
          setup.wall_tag_poses[static_cast<size_t>(seen.target_id)], X_WV.X_WG, X_WV.covariance,
          belief.X_WB));
    }
    if (!sighting.hypotheses.empty()) sightings.push_back(std::move(sighting));
  }
}

// Whether every target of the bundles is predicted: then nothing unknown can show in a frame,
// only a known target where the tracker did not expect it.
bool AllPredicted(const LoopSetup& setup, const LoopState& state) {
  return std::all_of(setup.bundles.begin(), setup.bundles.end(),
                     [&](const TagBundle& b) { return state.predicted.count(b.target_id) > 0; });
}

// With every target tracked, a target that stays missed (hidden behind another, or turned
// away) gets a whole-frame pass every this many frames, not every frame: its region is
// searched at full resolution in between.
constexpr int kMissedPassEvery = 3;

// How camera i searches its frame. A released camera only has to notice targets: a decimated
// whole frame is enough. A tracking camera searches the regions around the predictions, and the
// whole frame at full resolution (the reference, full_frames) every full_frame_every frames,
// after a miss, and with nothing predicted in view. The fast path does the same while a target
// is not predicted (a whole pass is how a far one is found), but once every target is: it
// searches the regions of targets whose tags are all wide decimated; after a miss it searches
// the whole frame decimated, with the regions as usual (the missed target is near, or where
// the regions look), every kMissedPassEvery frames; and at full resolution once per quiet
// survey period rather than every full_frame_every frames.
vision::SearchPlan PlanOf(const LoopSetup& setup, const LoopState& state, size_t i,
                          const Eigen::Isometry3d& X_WC) {
  const LoopConfig& config = setup.config;
  vision::SearchPlan plan;
  plan.whole = true;
  plan.decimate = config.decimate;
  if (!JobOf(setup, state, i)) return plan;
  const bool fast = !config.full_frames && !config.no_roi && AllPredicted(setup, state);
  PlanRegions(setup, state, X_WC, fast, plan);
  const int since_full = state.since_full[i] + 1;
  const int quiet = std::max(
      config.full_frame_every,
      static_cast<int>(std::lround(config.quiet_survey_period * setup.scenario.frame_rate)));
  const bool none = plan.fine.empty() && plan.coarse.empty();
  const bool reference_pass =
      config.no_roi || none ||
      (!fast && (state.missed[i] || since_full >= config.full_frame_every)) ||
      (fast && since_full >= quiet);
  if (reference_pass) {
    plan = vision::SearchPlan{};
    plan.whole = true;
  } else {
    plan.whole = fast && state.missed[i] && since_full >= kMissedPassEvery;
  }
  return plan;
}

// Vision on one camera's frame as `plan` says: every family's detector, the targets as
// measurements for the tracker, and whether a target of the camera's group was missed.
void ObserveCamera(const LoopSetup& setup, const Perception& perception, int unit,
                   const LoopState& state, size_t i, const Eigen::Isometry3d& X_WC,
                   const cv::Mat& image, const vision::SearchPlan& plan, CameraFrame& frame,
                   SenseOutput& out) {
  const int robot_id = setup.scenario.robots[i].id;
  const Assignment* job = JobOf(setup, state, i);
  out.since_full[i] = plan.whole ? 0 : state.since_full[i] + 1;
  for (const std::string& family : setup.families) {
    const vision::TagDetector& detector = perception.detector(family, unit);
    const std::vector<vision::TagDetection> detections =
        vision::DetectTagsIn(detector, image, plan);
    vision::FrameObservation seen = vision::ObserveDetections(detections, detector.config().family,
                                                              setup.bundles, 0.0, setup.camera);
    if (!state.belief.empty() && !setup.wall_tag_bundles.empty()) {
      SeeWallTags(setup, detections, detector.config().family, X_WC, state.belief[i],
                  out.sightings[i]);
    }
    for (auto& tag : seen.tags) frame.observation.tags.push_back(std::move(tag));
    for (const vision::TargetObservation& target : seen.targets) {
      vision::TargetObservation upright = vision::UprightHypotheses(target, X_WC);
      if (upright.hypotheses.empty()) continue;
      out.measurements.push_back(
          vision::MeasurementFromObservation(upright, X_WC, state.world.time, robot_id));
      if (!state.belief.empty()) {
        vision::TargetMeasurement& m = out.measurements.back();
        m.pose_covariance =
            vision::CameraPoseCovariance(state.belief[i].X_WB, state.belief[i].covariance,
                                         m.hypotheses[0].estimate.X_WG.position());
      }
      frame.observation.targets.push_back(std::move(upright));
    }
  }
  for (const vision::TargetObservation& o : frame.observation.targets) {
    if (!o.hypotheses.empty()) frame.seen.emplace_back(o.target_id, o.hypotheses[0].X_CG);
  }
  if (job) {
    bool missed = false;
    for (int id : WatchList(*job)) {
      bool seen = false;
      for (const auto& o : frame.observation.targets) seen = seen || o.target_id == id;
      missed = missed || !seen;
    }
    out.missed[i] = missed;
  }
}

// The oracle's view: every target in the camera's field of view and line of sight.
void OracleView(const LoopSetup& setup, const sim::GroundTruth& truth,
                const Eigen::Isometry3d& X_WC, CameraFrame& frame) {
  for (const sim::TargetTruth& tt : truth.targets) {
    if (tt.present && InView(setup.scenario.region, X_WC, setup.fov, tt.pose.position())) {
      frame.seen.emplace_back(tt.id, X_WC.inverse() * tt.X_WG);
    }
  }
}

// Renders camera i (as `unit`) and runs vision on it, into `part` (its frame is part.frames[0];
// its measurements, since_full[i], missed[i], counts and times).
void SenseCamera(const LoopSetup& setup, Perception& perception, int unit, const LoopState& state,
                 const SenseInput& input, size_t i, const sim::RenderScene* scene,
                 SenseOutput& part) {
  CameraFrame& frame = part.frames.front();
  frame.captured = true;
  const bool oracle = setup.config.oracle;
  const Eigen::Isometry3d& X_WC_true = input.truth->robots[i].X_WC;
  if (oracle) {
    OracleView(setup, *input.truth, X_WC_true, frame);
    if (!input.keep_images) return;
  }
  const auto r0 = Clock::now();
  // Searched where the estimated camera pose, as vision knows it, predicts the targets.
  const vision::SearchPlan plan = PlanOf(setup, state, i, input.X_WC[i]);
  const double exposure = setup.scenario.degradations.exposure_time;
  sim::Renderer& renderer = perception.renderer(unit);
  cv::Mat rendered;
  if (exposure > 0.0) {
    rendered = sim::RenderExposure(renderer, setup.scenario, state.world, i, exposure);
  } else if (!plan.whole && !oracle && !input.keep_images && !setup.config.full_frames) {
    // Only what vision reads, unless the whole image is wanted (a recorder's video or
    // snapshot, or the full-frames reference): the regions' pixels are the same either way.
    std::vector<cv::Rect> regions = plan.fine;
    regions.insert(regions.end(), plan.coarse.begin(), plan.coarse.end());
    rendered = renderer.RenderRegions(*scene, X_WC_true, RenderedRegions(setup.scenario, regions));
  } else {
    rendered = renderer.Render(*scene, X_WC_true);
  }
  const cv::Mat image = DegradeFrame(setup.scenario, rendered, i, state.step);
  ++part.frames_rendered;
  const auto r1 = Clock::now();
  part.render_s += Seconds(r1 - r0);
  if (!oracle) {
    ObserveCamera(setup, perception, unit, state, i, input.X_WC[i], image, plan, frame, part);
    ++part.frames_processed;
    part.vision_s += Seconds(Clock::now() - r1);
  }
  if (input.keep_images) frame.image = image;
}

}  // namespace

bool CouldSeeSomething(const LoopSetup& setup, const LoopState& state,
                       const Eigen::Isometry3d& X_WC) {
  for (const TagBundle& b : setup.bundles) {
    const auto e = state.predicted.find(b.target_id);
    if (e == state.predicted.end()) return true;  // not tracked: it may be anywhere
    if (NearView(setup.scenario.region, X_WC, setup.fov, e->second.position(), kPredictionReach)) {
      return true;
    }
  }
  if (!state.belief.empty()) {
    for (const Pose2& X_WV : setup.wall_tag_poses) {
      // A point in front of the plate, which stands against a wall that would block the sight.
      const Vector2 p_W =
          X_WV.position() + kPlateFront * Vector2(std::cos(X_WV.theta), std::sin(X_WV.theta));
      if (NearView(setup.scenario.region, X_WC, setup.fov, p_W, kPlateFront)) return true;
    }
  }
  return false;
}

std::vector<cv::Rect> RenderedRegions(const Scenario& scenario,
                                      const std::vector<cv::Rect>& regions) {
  const double sigma = scenario.degradations.defocus_sigma_px;
  const int pad = sigma > 0.0 ? static_cast<int>(std::ceil(4.0 * sigma)) + 2 : 0;
  std::vector<cv::Rect> grown;
  for (const cv::Rect& r : regions) {
    grown.emplace_back(r.x - pad, r.y - pad, r.width + 2 * pad, r.height + 2 * pad);
  }
  return grown;
}

bool InView(const Region& region, const Eigen::Isometry3d& X_WC, double fov, const Vector2& p_WG) {
  return NearView(region, X_WC, fov, p_WG, 0.0);
}

std::vector<bool> CamerasDue(const LoopSetup& setup, const LoopState& state,
                             const std::vector<Eigen::Isometry3d>& X_WC) {
  VANTAGE_THROW_UNLESS(
      X_WC.size() == state.command.size(),
      "sense: " << X_WC.size() << " camera poses for " << state.command.size() << " robots");
  const double rate = setup.scenario.parameters.rate;
  const bool skip_quiet = !setup.config.full_frames && !setup.config.oracle &&
                          setup.config.quiet_survey_period > 0.0 && state.decided;
  std::vector<bool> due(state.command.size(), false);
  for (size_t i = 0; i < state.command.size(); ++i) {
    const servo::ServoCommand& c = state.command[i];
    if (!c.camera_on || c.frame_rate <= 0.0 || state.world.robots[i].charge <= 0.0) continue;
    const int every = std::max(1, static_cast<int>(std::lround(rate / c.frame_rate)));
    const int phase = state.step + static_cast<int>(i);
    due[i] = phase % every == 0;
    if (!due[i] || !skip_quiet || JobOf(setup, state, i)) continue;
    // A released camera: its quiet frames skipped, but one in every quiet period.
    const int quiet_every =
        every *
        std::max(1, static_cast<int>(std::lround(setup.config.quiet_survey_period * rate / every)));
    due[i] = phase % quiet_every == 0 || CouldSeeSomething(setup, state, X_WC[i]);
  }
  return due;
}

SenseOutput Sense(const LoopSetup& setup, Perception& perception, const LoopState& state,
                  const SenseInput& input) {
  const size_t n = setup.scenario.robots.size();
  VANTAGE_THROW_UNLESS(input.truth != nullptr && input.truth->robots.size() == n,
                       "sense: the truth of the world is missing or of another scenario");
  VANTAGE_THROW_UNLESS(input.X_WC.size() == n && input.due.size() == n,
                       "sense: " << input.X_WC.size() << " camera poses and " << input.due.size()
                                 << " due flags for " << n << " robots");
  SenseOutput out;
  out.frames.resize(n);
  out.since_full = state.since_full;
  out.missed = state.missed;
  for (size_t i = 0; i < n; ++i) {
    const std::uint64_t seed = Mix64(setup.scenario.parameters.seed) ^
                               Mix64((static_cast<std::uint64_t>(state.step) << 16) + i);
    out.proximity.push_back(
        sim::SenseProximity(setup.scenario, *input.truth, i, setup.config.proximity, seed));
  }
  // The scene once for every camera; the cameras then in parallel, each filling its own part,
  // merged in scenario order so that the thread count changes nothing.
  const bool render = !setup.config.oracle || input.keep_images;
  std::optional<sim::RenderScene> scene;
  std::vector<size_t> cameras;
  for (size_t i = 0; i < n; ++i) {
    if (!input.due[i]) continue;
    cameras.push_back(i);
    if (render && !scene && setup.scenario.degradations.exposure_time <= 0.0) {
      scene = sim::MakeRenderScene(setup.scenario, state.world);
    }
  }
  std::vector<SenseOutput> parts(n);
  out.sightings.resize(state.belief.empty() ? 0 : n);
  const auto sense_one = [&](size_t i, int unit) {
    parts[i].since_full = state.since_full;
    parts[i].missed = state.missed;
    parts[i].sightings.resize(out.sightings.size());
    parts[i].frames.resize(1);
    SenseCamera(setup, perception, unit, state, input, i, scene ? &*scene : nullptr, parts[i]);
  };
  const int threads = std::min<int>(perception.units(), static_cast<int>(cameras.size()));
  if (threads <= 1) {
    for (size_t i : cameras) sense_one(i, 0);
  } else {
    std::atomic<size_t> next{0};
    std::vector<std::exception_ptr> failed(n);
    const auto work = [&](int unit) {
      for (size_t k = next++; k < cameras.size(); k = next++) {
        try {
          sense_one(cameras[k], unit);
        } catch (...) {
          failed[cameras[k]] = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int unit = 1; unit < threads; ++unit) pool.emplace_back(work, unit);
    work(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : failed) {
      if (e) std::rethrow_exception(e);  // the first camera's, whatever the thread count
    }
  }
  for (size_t i : cameras) {
    SenseOutput& part = parts[i];
    out.frames[i] = std::move(part.frames.front());
    for (auto& m : part.measurements) out.measurements.push_back(std::move(m));
    out.since_full[i] = part.since_full[i];
    out.missed[i] = part.missed[i];
    if (!out.sightings.empty()) out.sightings[i] = std::move(part.sightings[i]);
    out.frames_rendered += part.frames_rendered;
    out.frames_processed += part.frames_processed;
    out.render_s += part.render_s;
    out.vision_s += part.vision_s;
  }
  return out;
}

}  // namespace vantage::loop
