// The sense stage: which cameras capture, rendering, and vision on each frame.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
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

// A tracking camera's regions: the predicted tag boxes of every target, when it is not time for
// a full-frame pass; nullopt searches the whole frame.
std::optional<vision::SearchRegions> TrackingRegions(const LoopSetup& setup, const LoopState& state,
                                                     size_t i, const Eigen::Isometry3d& X_WC) {
  if (setup.config.no_roi || state.missed[i] ||
      state.since_full[i] + 1 >= setup.config.full_frame_every) {
    return std::nullopt;
  }
  vision::SearchRegions rois;
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  for (const TagBundle& b : setup.bundles) {
    const auto e = state.predicted.find(b.target_id);
    if (e == state.predicted.end()) continue;
    const cv::Rect r = vision::PredictedRegion(b, X_CW * TargetPose(e->second), setup.camera,
                                               setup.config.roi_margin_px);
    if (!r.empty()) rois.push_back(r);
  }
  if (rois.empty()) return std::nullopt;
  return rois;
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

// Vision on one camera's frame, searched in `regions` (whole when nullopt): every family's
// detector, the targets as measurements for the tracker, and whether a target of the camera's
// group was missed.
void ObserveCamera(const LoopSetup& setup, const Perception& perception, int unit,
                   const LoopState& state, size_t i, const Eigen::Isometry3d& X_WC,
                   const cv::Mat& image, const std::optional<vision::SearchRegions>& regions,
                   CameraFrame& frame, SenseOutput& out) {
  const int robot_id = setup.scenario.robots[i].id;
  const Assignment* job = JobOf(setup, state, i);
  out.since_full[i] = regions ? state.since_full[i] + 1 : 0;
  for (const std::string& family : setup.families) {
    // A released camera only has to notice targets: a decimated search is enough.
    const vision::TagDetector& detector =
        job ? perception.detector(family, unit) : perception.survey_detector(family, unit);
    const std::vector<vision::TagDetection> detections =
        vision::DetectTags(detector, image, regions);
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
  // A tracking camera searches its regions; computed from the estimated camera pose, as vision
  // knows it.
  const std::optional<vision::SearchRegions> regions =
      JobOf(setup, state, i) ? TrackingRegions(setup, state, i, input.X_WC[i]) : std::nullopt;
  const double exposure = setup.scenario.degradations.exposure_time;
  sim::Renderer& renderer = perception.renderer(unit);
  cv::Mat rendered;
  if (exposure > 0.0) {
    rendered = sim::RenderExposure(renderer, setup.scenario, state.world, i, exposure);
  } else if (regions && !oracle && !input.keep_images && !setup.config.full_frames) {
    // Only what vision reads, unless the whole image is wanted (a recorder's video or
    // snapshot, or the full-frames reference): the regions' pixels are the same either way.
    rendered = renderer.RenderRegions(*scene, X_WC_true, RenderedRegions(setup.scenario, *regions));
  } else {
    rendered = renderer.Render(*scene, X_WC_true);
  }
  const cv::Mat image = DegradeFrame(setup.scenario, rendered, i, state.step);
  ++part.frames_rendered;
  const auto r1 = Clock::now();
  part.render_s += Seconds(r1 - r0);
  if (!oracle) {
    ObserveCamera(setup, perception, unit, state, i, input.X_WC[i], image, regions, frame, part);
    ++part.frames_processed;
    part.vision_s += Seconds(Clock::now() - r1);
  }
  if (input.keep_images) frame.image = image;
}

}  // namespace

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
  const Vector2 p_WC = X_WC.translation().head<2>();
  const Eigen::Vector3d z = X_WC.linear().col(2);
  const double view = std::atan2(z.y(), z.x());
  const Vector2 d = p_WG - p_WC;
  if (d.norm() < 1e-6) return false;
  if (std::abs(WrapAngle(std::atan2(d.y(), d.x()) - view)) > 0.5 * fov) return false;
  return HasLineOfSight(region, p_WC, p_WG);
}

std::vector<bool> CamerasDue(const LoopSetup& setup, const LoopState& state) {
  std::vector<bool> due(state.command.size(), false);
  for (size_t i = 0; i < state.command.size(); ++i) {
    const servo::ServoCommand& c = state.command[i];
    if (!c.camera_on || c.frame_rate <= 0.0 || state.world.robots[i].charge <= 0.0) continue;
    const int every =
        std::max(1, static_cast<int>(std::lround(setup.scenario.parameters.rate / c.frame_rate)));
    due[i] = (state.step + static_cast<int>(i)) % every == 0;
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
