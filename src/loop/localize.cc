// The localize stage: the robots' odometry over each step and the leader's fixes (the paper's
// Appendix A), and the frames in which the loop's other stages see the robots.

#include <cmath>

#include "vantage/core/frames.h"
#include "vantage/core/random.h"
#include "vantage/localization/heading.h"
#include "vantage/localization/landmark.h"
#include "vantage/localization/ml_position.h"
#include "vantage/loop/stages.h"

namespace vantage::loop {
namespace {

// Right after a fix or at a surveyed start the dead reckoning's covariance can be 0; eq. (6)
// needs a prior of some width.
constexpr double kMinPriorSigma = 1e-3;  // m
// Noise-free ranging (sigma 0) is weighted as this precise.
constexpr double kMinRangeSigma = 1e-4;  // m

// What `p_W` (seen by robot i's sensors, which measure relative to the robot) is in the frame
// where the robot believes it stands: X_WB_believed * X_WB_true^-1 * p_W.
Vector2 InBelievedFrame(const Pose2& X_WB_true, const Pose2& X_WB_believed, const Vector2& p_W) {
  const Eigen::Rotation2Dd R(X_WB_believed.theta - X_WB_true.theta);
  return X_WB_believed.position() + R * (p_W - X_WB_true.position());
}

// The leader's fix for robot i: eq. (6) given its dead reckoning and the ranges it hears, and
// with LocalizationSpec::heading_from_track its heading corrected by the track from `last_fix`,
// which becomes this fix. Without a range the dead reckoning stands and `last_fix` stays.
sim::DeadReckoning Fix(const LoopSetup& setup, const std::vector<sim::DeadReckoning>& belief,
                       const sim::WorldState& world, const sim::GroundTruth& truth, size_t i,
                       localization::PositionFix& last_fix, std::uint64_t& rng) {
  const LocalizationSpec& spec = setup.scenario.localization;
  // The beacons' true places ping; robot beacons are taken to be where they believe they are.
  std::vector<Vector2> heard_from, believed_at;
  for (const BeaconSpec& b : spec.beacons) {
    heard_from.push_back(b.p_WU);
    believed_at.push_back(b.p_WU);
  }
  for (int id : spec.beacon_robots) {
    const size_t j = RobotIndex(setup, id);
    if (j == i || world.robots[j].charge <= 0.0) continue;  // a dead robot does not ping
    heard_from.push_back(truth.robots[j].base.position());
    believed_at.push_back(belief[j].X_WB.position());
  }
  const std::vector<sim::RangeReading> readings = sim::MeasureRanges(
      truth.robots[i].base.position(), heard_from, setup.scenario.region, spec.ranging, rng);
  sim::DeadReckoning fixed = belief[i];
  if (readings.empty()) return fixed;
  localization::PositionPrior prior;
  prior.p_W = fixed.X_WB.position();
  prior.sigma_x = std::max(std::sqrt(fixed.covariance(0, 0)), kMinPriorSigma);
  prior.sigma_y = std::max(std::sqrt(fixed.covariance(1, 1)), kMinPriorSigma);
  std::vector<localization::RangeMeasurement> ranges;
  for (const sim::RangeReading& r : readings) {
    ranges.push_back({believed_at[static_cast<size_t>(r.beacon)], r.range, r.samples});
  }
  localization::MlConfig ml;
  ml.sigma_b = std::max(spec.ranging.sigma, kMinRangeSigma);
  const localization::PositionEstimate estimate =
      localization::MaximumLikelihoodPosition(prior, ranges, ml);
  fixed.X_WB.x = estimate.p_W.x();
  fixed.X_WB.y = estimate.p_W.y();
  // The fix's position covariance; the correlation with the heading is dropped with the dead
  // reckoning's position.
  fixed.covariance.topLeftCorner<2, 2>() = estimate.covariance;
  fixed.covariance.block<2, 1>(0, 2).setZero();
  fixed.covariance.block<1, 2>(2, 0).setZero();
  const localization::PositionFix now{estimate.p_W, estimate.covariance};
  if (spec.heading_from_track) {
    // Since the last fix the belief moved by odometry alone, along the believed heading.
    const Vector2 d_W_odometry = belief[i].X_WB.position() - last_fix.p_W;
    const double t = spec.odometry.translation_sigma;
    const localization::HeadingBelief heading =
        localization::CorrectHeading(fixed.X_WB.theta, fixed.covariance(2, 2),
                                     localization::HeadingErrorFromFixes(
                                         last_fix, now, d_W_odometry, t * t * d_W_odometry.norm()));
    fixed.X_WB.theta = heading.theta;
    fixed.covariance(2, 2) = heading.variance;
  }
  last_fix = now;
  return fixed;
}

// Robot i's belief after the most precise of its wall-tag sightings that passes the gate (each
// sighting's hypothesis nearest the belief); `fused` says whether one did.
sim::DeadReckoning FuseSightings(const sim::DeadReckoning& belief,
                                 const std::vector<WallTagSighting>& sightings, bool& fused) {
  fused = false;
  const localization::PoseMeasurement* best = nullptr;
  double best_size = HUGE_VAL;
  for (const WallTagSighting& s : sightings) {
    const localization::PoseMeasurement* nearest = nullptr;
    double nearest_d2 = HUGE_VAL;
    for (const localization::PoseMeasurement& h : s.hypotheses) {
      const localization::PoseBelief b =
          localization::FusePoseMeasurement(belief.X_WB, belief.covariance, h);
      if (b.fused && b.mahalanobis2 < nearest_d2) {
        nearest = &h;
        nearest_d2 = b.mahalanobis2;
      }
    }
    if (nearest && nearest->covariance.determinant() < best_size) {
      best = nearest;
      best_size = nearest->covariance.determinant();
    }
  }
  if (!best) return belief;
  const localization::PoseBelief b =
      localization::FusePoseMeasurement(belief.X_WB, belief.covariance, *best);
  sim::DeadReckoning out = belief;
  out.X_WB = b.X_WB;
  out.covariance = b.covariance;
  fused = true;
  return out;
}

}  // namespace

bool Localizing(const LoopSetup& setup) {
  return setup.scenario.localization.enabled && !setup.config.perfect_localization;
}

std::vector<sim::DeadReckoning> StartBeliefs(const LoopSetup& setup, const sim::WorldState& world) {
  std::vector<sim::DeadReckoning> belief;
  if (!Localizing(setup)) return belief;
  for (size_t i = 0; i < world.robots.size(); ++i) {
    belief.push_back(sim::StartDeadReckoning(
        world.robots[i].base,
        setup.scenario.parameters.seed * 2654435761ull + static_cast<std::uint64_t>(i)));
  }
  return belief;
}

LoopState AsBelieved(const LoopSetup& setup, const LoopState& state) {
  LoopState believed = state;
  if (!Localizing(setup)) return believed;
  for (size_t i = 0; i < state.belief.size(); ++i) {
    believed.world.robots[i].base = state.belief[i].X_WB;
  }
  return believed;
}

std::vector<Eigen::Isometry3d> BelievedCameras(const LoopSetup& setup, const LoopState& state,
                                               const sim::GroundTruth& truth) {
  std::vector<Eigen::Isometry3d> X_WC;
  for (size_t i = 0; i < truth.robots.size(); ++i) {
    // The pan encoder is exact; the base is where the robot believes it is.
    X_WC.push_back(Localizing(setup) ? CameraPose(state.belief[i].X_WB, truth.robots[i].pan,
                                                  setup.scenario.robots[i].mount_height)
                                     : truth.robots[i].X_WC);
  }
  return X_WC;
}

void ToBelievedFrame(const LoopSetup& setup, const LoopState& state, const sim::GroundTruth& truth,
                     std::vector<std::vector<sim::ProximityDetection>>& proximity) {
  if (!Localizing(setup)) return;
  for (size_t i = 0; i < proximity.size(); ++i) {
    const Pose2& X_WB_true = truth.robots[i].base;
    const Pose2& X_WB_believed = state.belief[i].X_WB;
    const Eigen::Rotation2Dd R(X_WB_believed.theta - X_WB_true.theta);
    for (sim::ProximityDetection& d : proximity[i]) {
      d.p_W = InBelievedFrame(X_WB_true, X_WB_believed, d.p_W);
      d.v_W = R * d.v_W;
    }
  }
}

void ToTrueFrame(const LoopSetup& setup, const LoopState& state, const sim::GroundTruth& truth,
                 std::vector<sim::RobotCommand>& commands) {
  if (!Localizing(setup)) return;
  for (sim::RobotCommand& c : commands) {
    const size_t i = RobotIndex(setup, c.robot_id);
    // A holonomic base executes its velocity in its own frame: a velocity meant in the believed
    // world frame is turned by the heading error. Unicycle commands are the base's own already.
    const Eigen::Rotation2Dd R(truth.robots[i].base.theta - state.belief[i].X_WB.theta);
    c.velocity_W = R * c.velocity_W;
  }
}

LocalizeOutput Localize(const LoopSetup& setup, const LoopState& state,
                        const std::vector<std::vector<WallTagSighting>>& sightings,
                        const sim::GroundTruth& before, const sim::GroundTruth& after) {
  LocalizeOutput out;
  out.next_fix = state.next_fix;
  out.ranging_rng = state.ranging_rng;
  out.last_fix = state.last_fix;
  out.next_sighting = state.next_sighting;
  if (!Localizing(setup)) return out;
  const LocalizationSpec& spec = setup.scenario.localization;
  for (size_t i = 0; i < state.belief.size(); ++i) {
    sim::DeadReckoning belief = state.belief[i];
    // The sightings were made from the belief at the step's start, before this step's motion.
    if (i < sightings.size() && !sightings[i].empty() &&
        before.time + 1e-9 >= state.next_sighting[i]) {
      bool fused = false;
      belief = FuseSightings(belief, sightings[i], fused);
      if (fused) {
        ++out.sightings_fused;
        out.next_sighting[i] = before.time + spec.period;
        out.last_fix[i] = {belief.X_WB.position(), belief.covariance.topLeftCorner<2, 2>()};
      }
    }
    out.belief.push_back(
        sim::IntegrateOdometry(belief, before.robots[i].base, after.robots[i].base, spec.odometry));
  }
  if (after.time + 1e-9 < state.next_fix) return out;
  // Every robot's fix from the dead reckoning of all (robot beacons are where they believe).
  const std::vector<sim::DeadReckoning> dead_reckoned = out.belief;
  for (size_t i = 0; i < dead_reckoned.size(); ++i) {
    if (state.world.robots[i].charge <= 0.0) continue;  // a dead robot hears nothing
    out.belief[i] =
        Fix(setup, dead_reckoned, state.world, after, i, out.last_fix[i], out.ranging_rng);
  }
  out.fixed = true;
  while (out.next_fix <= after.time + 1e-9) out.next_fix += spec.period;
  return out;
}

}  // namespace vantage::loop
