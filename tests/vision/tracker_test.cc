// Tests of the target tracker (vision/tracker.cc): a constant-velocity target's velocity and
// position, covariance consistency (NEES), the facing wrapped across +-pi, gating and restarts,
// lost tracks, prediction, the Gaussian-sum update of ambiguous measurements, fusion of cameras,
// the error messages and measurements from image observations. Every RNG is seeded.

#include "vantage/vision/tracker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "support/input_error.h"
#include "vantage/core/frames.h"
#include "vantage/core/random.h"

namespace vantage::vision {
namespace {

using test::InputErrorOf;
using ::testing::HasSubstr;

constexpr double kRate = 30.0;  // camera frame rate (Hz)
constexpr double kDt = 1.0 / kRate;
constexpr double kDeg = M_PI / 180.0;

// A hypothesis at (x, y, phi) with independent standard deviations (m, m, rad).
PlanarHypothesis Hypothesis(double x, double y, double phi, double position_sigma,
                            double facing_sigma, double log_likelihood = 0.0) {
  PlanarHypothesis h;
  h.estimate.X_WG = Pose2{x, y, phi};
  h.estimate.covariance =
      Eigen::Vector3d(position_sigma * position_sigma, position_sigma * position_sigma,
                      facing_sigma * facing_sigma)
          .asDiagonal();
  h.log_likelihood = log_likelihood;
  return h;
}

TargetMeasurement Measurement(int target_id, double time, std::vector<PlanarHypothesis> hypotheses,
                              int camera_id = 0) {
  TargetMeasurement m;
  m.target_id = target_id;
  m.camera_id = camera_id;
  m.time = time;
  m.hypotheses = std::move(hypotheses);
  return m;
}

// Applies one measurement; returns its outcome.
MeasurementOutcome Apply(TrackerState& state, const TargetMeasurement& m,
                         const TrackerConfig& config) {
  TrackerUpdateResult r = UpdateTracker(state, {m}, config);
  state = std::move(r.state);
  return r.outcomes.at(0);
}

const TargetTrack& TrackOf(const TrackerState& state, int target_id) {
  for (const TargetTrack& t : state.tracks) {
    if (t.target_id == target_id) return t;
  }
  ADD_FAILURE() << "no track of target " << target_id;
  return state.tracks.at(0);
}

// A static target at (x, y, phi) measured without noise for `frames` frames from t = 0.
TrackerState Established(int target_id, double x, double y, double phi, int frames,
                         double position_sigma, double facing_sigma, const TrackerConfig& config) {
  TrackerState state;
  for (int k = 0; k < frames; ++k) {
    Apply(state,
          Measurement(target_id, k * kDt, {Hypothesis(x, y, phi, position_sigma, facing_sigma)}),
          config);
  }
  return state;
}

// ---------------------------------------------------------------------------------------------
// Physics and numbers

// A target walking at constant velocity, measured at 30 Hz with 5 cm and 1.15 deg of Gaussian
// noise, with the default tuning (1 m s^-2 acceleration noise, which follows people's
// manoeuvres and so smooths little): after 2 s its velocity errs by less than 0.4 m/s, about the
// filter's own 1-sigma of 0.35 m/s per axis (measured 0.10 here, 0.10..0.31 over seeds 1..10),
// and the filtered position errs by less than 0.8 of the measurement noise (per-axis RMS from
// 0.5 s on; measured 0.58 here, 0.45..0.68 over seeds 1..10).
TEST(TrackerTest, ConstantVelocityTargetAt30Hz) {
  const TrackerConfig config;
  const Vector2 start(1.0, 2.0), velocity(0.8, -0.4);
  const double phi = 0.5, sigma_p = 0.05, sigma_phi = 0.02;
  std::uint64_t rng = Mix64(11);
  TrackerState state;
  double sum_position2 = 0.0, sum_measured2 = 0.0, sum_facing2 = 0.0;
  int n = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * kDt;
    const Vector2 p = start + velocity * t;
    const double mx = p.x() + sigma_p * NextGaussian(rng);
    const double my = p.y() + sigma_p * NextGaussian(rng);
    const double mphi = phi + sigma_phi * NextGaussian(rng);
    const MeasurementOutcome o =
        Apply(state, Measurement(1, t, {Hypothesis(mx, my, mphi, sigma_p, sigma_phi)}), config);
    ASSERT_TRUE(o.accepted) << "frame " << k;
    EXPECT_EQ(o.started, k == 0);
    if (t >= 0.5) {  // after the velocity has settled
      const TargetTrack& track = state.tracks[0];
      sum_position2 += (Vector2(track.x(0), track.x(1)) - p).squaredNorm();
      sum_measured2 += (Vector2(mx, my) - p).squaredNorm();
      sum_facing2 += std::pow(WrapAngle(track.x(4) - phi), 2);
      ++n;
    }
  }
  ASSERT_EQ(state.tracks.size(), 1u);
  const TargetTrack& track = state.tracks[0];
  EXPECT_NEAR(track.time, 2.0, 1e-12);
  EXPECT_EQ(track.updates, 61);
  const Vector2 v(track.x(2), track.x(3));
  const double speed_sigma = std::sqrt(track.P(2, 2));
  EXPECT_LT((v - velocity).norm(), 0.4) << "estimated " << v.transpose();
  EXPECT_LT((v - velocity).norm(), 3.0 * std::sqrt(2.0) * speed_sigma);
  EXPECT_GT(speed_sigma, 0.2);  // the steady state of this tuning: 0.35 m/s
  EXPECT_LT(speed_sigma, 0.5);
  const double position_rms = std::sqrt(sum_position2 / (2 * n));  // per axis
  const double measured_rms = std::sqrt(sum_measured2 / (2 * n));
  EXPECT_LT(position_rms, 0.8 * sigma_p) << "measurements' RMS " << measured_rms;
  EXPECT_GT(measured_rms, 0.8 * sigma_p);                  // the noise really was there
  EXPECT_LT(std::sqrt(sum_facing2 / n), 0.9 * sigma_phi);  // measured 0.73 (0.51..0.82)
}

// The normalised estimation error squared e^T C^-1 e of (x, y, phi), averaged over 40 runs of
// 90 frames of a target that moves exactly as the filter's model says (white acceleration, the
// initial velocity and rate drawn from the new-track prior), is 3 for a consistent filter.
// Measured 2.94 here and 2.86..3.13 over seeds 1..10 (standard deviation 0.07); the band
// 2.6..3.4 is five of those either side, far tighter than a single frame's chi-square(3) spread
// because it averages 3600 frames.
TEST(TrackerTest, CovarianceIsConsistent) {
  TrackerConfig config;
  config.acceleration_noise = 0.5;
  config.angular_acceleration_noise = 1.0;
  config.position_floor = 0.0;
  config.facing_floor = 0.0;
  const double sigma_p = 0.04, sigma_phi = 0.03;
  // One axis' exact discrete process noise q [[dt^3/3, dt^2/2], [dt^2/2, dt]], as a Cholesky
  // factor [[a, 0], [b, c]].
  const auto factor = [](double sigma) {
    const double q = sigma * sigma;
    const double a = std::sqrt(q * kDt * kDt * kDt / 3.0);
    const double b = q * kDt * kDt / 2.0 / a;
    return std::array<double, 3>{a, b, std::sqrt(q * kDt - b * b)};
  };
  const auto linear = factor(config.acceleration_noise);
  const auto angular = factor(config.angular_acceleration_noise);
  std::uint64_t rng = Mix64(2024);
  double sum = 0.0;
  int n = 0, rejected = 0;
  for (int run = 0; run < 40; ++run) {
    // Truth (x, vx), (y, vy), (phi, omega).
    double s[3][2] = {{0.0, config.initial_speed_sigma * NextGaussian(rng)},
                      {0.0, config.initial_speed_sigma * NextGaussian(rng)},
                      {3.0 * NextUniform(rng), config.initial_rate_sigma * NextGaussian(rng)}};
    TrackerState state;
    for (int k = 0; k < 90; ++k) {
      if (k > 0) {
        for (int axis = 0; axis < 3; ++axis) {
          const auto& f = axis < 2 ? linear : angular;
          const double w1 = NextGaussian(rng), w2 = NextGaussian(rng);
          s[axis][0] += kDt * s[axis][1] + f[0] * w1;
          s[axis][1] += f[1] * w1 + f[2] * w2;
        }
      }
      const double t = k * kDt;
      const double nx = NextGaussian(rng), ny = NextGaussian(rng), nphi = NextGaussian(rng);
      const PlanarHypothesis h =
          Hypothesis(s[0][0] + sigma_p * nx, s[1][0] + sigma_p * ny,
                     WrapAngle(s[2][0] + sigma_phi * nphi), sigma_p, sigma_phi);
      if (!Apply(state, Measurement(1, t, {h}), config).accepted) ++rejected;
      const TrackedTarget tracked = TrackedTargets(state, t, config).at(0);
      const Eigen::Vector3d e(tracked.pose.x - s[0][0], tracked.pose.y - s[1][0],
                              WrapAngle(tracked.pose.theta - s[2][0]));
      sum += e.dot(tracked.covariance.ldlt().solve(e));
      ++n;
    }
  }
  const double nees = sum / n;
  EXPECT_GT(nees, 2.6);
  EXPECT_LT(nees, 3.4);
  EXPECT_LE(rejected, 10) << "of " << n;  // the gate keeps 99.9 % of true measurements
}

// A target turning at 1 rad/s through pi: the measurements jump from +pi to -pi, the estimate
// stays in (-pi, pi], moves by about omega dt each frame and errs by less than the noise (RMS
// from 0.5 s on: measured 0.014 rad of 0.02, 0.013..0.016 over seeds 1..10). The default
// tuning knows the rate only to 0.44 rad/s (1-sigma) after 2 s: measured errors 0.03..0.6.
TEST(TrackerTest, FacingWrapsAcrossPi) {
  const TrackerConfig config;
  const double omega = 1.0, phi0 = M_PI - 0.5, sigma_phi = 0.02;
  std::uint64_t rng = Mix64(7);
  TrackerState state;
  double previous = 0.0, sum2 = 0.0, worst = 0.0;
  int n = 0;
  bool crossed = false;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * kDt;
    const double truth = phi0 + omega * t;
    const double measured = WrapAngle(truth + sigma_phi * NextGaussian(rng));
    ASSERT_TRUE(
        Apply(state, Measurement(3, t, {Hypothesis(0.5, 0.5, measured, 0.02, sigma_phi)}), config)
            .accepted)
        << "frame " << k;
    const double phi = state.tracks[0].x(4);
    EXPECT_GT(phi, -M_PI);
    EXPECT_LE(phi, M_PI);
    if (k > 0) {
      const double step = WrapAngle(phi - previous);
      EXPECT_GT(step, -0.02) << "frame " << k;  // the truth moves 0.033 rad per frame
      EXPECT_LT(step, 0.09) << "frame " << k;
      crossed |= previous > 2.5 && phi < -2.5;
    }
    previous = phi;
    const double error = std::abs(WrapAngle(phi - truth));
    EXPECT_LT(error, 0.06) << "frame " << k;
    if (t >= 0.5) {
      worst = std::max(worst, error);
      sum2 += error * error;
      ++n;
    }
  }
  EXPECT_TRUE(crossed);
  EXPECT_LT(std::sqrt(sum2 / n), sigma_phi);
  EXPECT_LT(worst, 2.5 * sigma_phi);
  EXPECT_NEAR(state.tracks[0].x(5), omega, 0.8);
  EXPECT_LT(std::abs(state.tracks[0].x(5) - omega), 2.0 * std::sqrt(state.tracks[0].P(5, 5)));
  EXPECT_NEAR(WrapAngle(state.tracks[0].x(4) - (phi0 + 2.0 * omega)), 0.0, 0.03);
}

// A measurement 5 m off is gated out: the track is its prediction, with one rejection counted.
// After restart_after_rejections such measurements in a row the next one restarts the track there.
TEST(TrackerTest, OutlierIsRejectedAndRepeatedOnesRestart) {
  TrackerConfig config;
  config.restart_after_rejections = 3;
  TrackerState state = Established(2, 1.0, 1.0, 0.2, 30, 0.03, 0.02, config);
  double t = 30 * kDt;
  for (int r = 1; r <= 3; ++r, t += kDt) {
    const TargetTrack before = state.tracks[0];
    const MeasurementOutcome o =
        Apply(state, Measurement(2, t, {Hypothesis(6.0, 1.0, 0.2, 0.03, 0.02)}, 4), config);
    EXPECT_FALSE(o.accepted);
    EXPECT_FALSE(o.started);
    EXPECT_EQ(o.target_id, 2);
    EXPECT_EQ(o.camera_id, 4);
    EXPECT_GT(o.mahalanobis2, 1000.0);  // 5 m against a few cm
    const TargetTrack predicted = PredictTrack(before, t, config);
    const TargetTrack& after = state.tracks[0];
    EXPECT_EQ(after.time, t);
    EXPECT_LT((after.x - predicted.x).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((after.P - predicted.P).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_GT(after.P(0, 0), before.P(0, 0));  // it grows while rejecting
    EXPECT_EQ(after.last_update_time, 29 * kDt);
    EXPECT_EQ(after.updates, 30);
    EXPECT_EQ(after.rejections_in_row, r);
    EXPECT_NEAR(after.x(0), 1.0, 1e-3);
  }
  const MeasurementOutcome o =
      Apply(state, Measurement(2, t, {Hypothesis(6.0, 1.0, 0.2, 0.03, 0.02)}), config);
  EXPECT_TRUE(o.accepted);
  EXPECT_TRUE(o.started);
  EXPECT_EQ(o.mahalanobis2, 0.0);
  const TargetTrack& restarted = state.tracks[0];
  EXPECT_NEAR(restarted.x(0), 6.0, 1e-12);
  EXPECT_NEAR(restarted.x(1), 1.0, 1e-12);
  EXPECT_NEAR(restarted.x(4), 0.2, 1e-12);
  EXPECT_EQ(restarted.x(2), 0.0);  // a new track has no velocity yet
  EXPECT_NEAR(restarted.P(2, 2), config.initial_speed_sigma * config.initial_speed_sigma, 1e-15);
  EXPECT_EQ(restarted.updates, 1);
  EXPECT_EQ(restarted.rejections_in_row, 0);
  EXPECT_EQ(restarted.last_update_time, t);
}

TEST(TrackerTest, AnAcceptedMeasurementClearsTheRejections) {
  const TrackerConfig config;
  TrackerState state = Established(2, 1.0, 1.0, 0.2, 30, 0.03, 0.02, config);
  double t = 30 * kDt;
  for (int r = 0; r < 2; ++r, t += kDt) {
    EXPECT_FALSE(
        Apply(state, Measurement(2, t, {Hypothesis(6.0, 1.0, 0.2, 0.03, 0.02)}), config).accepted);
  }
  EXPECT_EQ(state.tracks[0].rejections_in_row, 2);
  const MeasurementOutcome o =
      Apply(state, Measurement(2, t, {Hypothesis(1.0, 1.0, 0.2, 0.03, 0.02)}), config);
  EXPECT_TRUE(o.accepted);
  EXPECT_FALSE(o.started);
  EXPECT_LT(o.mahalanobis2, 1.0);
  EXPECT_EQ(state.tracks[0].rejections_in_row, 0);
  EXPECT_EQ(state.tracks[0].updates, 31);
  t += kDt;
  EXPECT_FALSE(
      Apply(state, Measurement(2, t, {Hypothesis(6.0, 1.0, 0.2, 0.03, 0.02)}), config).accepted);
  EXPECT_EQ(state.tracks[0].rejections_in_row, 1);
}

// Target 1 is last seen at t = 1, target 2 at t = 2.4; at t = 2.5 target 1 is lost (1.5 s >
// lost_after = 1 s), left out of the scheduler's inputs, and its next measurement restarts it
// even though it agrees with the prediction.
TEST(TrackerTest, LostTrackIsExcludedAndRestarts) {
  const TrackerConfig config;
  ASSERT_EQ(config.lost_after, 1.0);
  TrackerState state;
  for (int k = 0; k <= 30; ++k) {
    Apply(state, Measurement(1, k * kDt, {Hypothesis(0.5 * k * kDt, 0.0, 0.0, 0.02, 0.02)}),
          config);
  }
  for (int k = 0; k <= 72; ++k) {
    Apply(state, Measurement(2, k * kDt, {Hypothesis(3.0, 1.0, 1.0, 0.02, 0.02)}), config);
  }
  ASSERT_EQ(state.tracks.size(), 2u);
  EXPECT_EQ(state.tracks[0].target_id, 1);  // increasing target id
  EXPECT_EQ(state.tracks[1].target_id, 2);

  const std::vector<TrackedTarget> at_1_9 = TrackedTargets(state, 1.9, config);
  ASSERT_EQ(at_1_9.size(), 2u);
  EXPECT_NEAR(at_1_9[0].since_update, 0.9, 1e-9);
  EXPECT_FALSE(at_1_9[0].lost);

  const std::vector<TrackedTarget> tracked = TrackedTargets(state, 2.5, config);
  ASSERT_EQ(tracked.size(), 2u);
  EXPECT_EQ(tracked[0].target_id, 1);
  EXPECT_NEAR(tracked[0].since_update, 1.5, 1e-9);
  EXPECT_TRUE(tracked[0].lost);
  EXPECT_NEAR(tracked[0].pose.x, 0.5 * 2.5, 0.05);  // it keeps predicting at 0.5 m/s
  EXPECT_NEAR(tracked[1].since_update, 2.5 - 72 * kDt, 1e-9);
  EXPECT_FALSE(tracked[1].lost);

  const MeasurementOutcome o = Apply(
      state, Measurement(1, 2.5, {Hypothesis(tracked[0].pose.x, 0.0, 0.0, 0.02, 0.02)}), config);
  EXPECT_TRUE(o.accepted);
  EXPECT_TRUE(o.started);
  EXPECT_EQ(TrackOf(state, 1).updates, 1);
  EXPECT_EQ(TrackOf(state, 1).x(2), 0.0);
  EXPECT_FALSE(TrackedTargets(state, 2.5, config)[0].lost);
  EXPECT_FALSE(TrackedTargets(state, 2.5, config)[1].lost);
}

// Through missed frames the mean moves by v dt (and the facing by omega dt, wrapped), and each
// position variance grows by 2 dt P_xv + dt^2 P_vv + q dt^3 / 3 exactly.
TEST(TrackerTest, PredictionMovesByVelocityAndGrowsTheCovariance) {
  const TrackerConfig config;
  TargetTrack track;
  track.target_id = 4;
  track.time = 10.0;
  track.last_update_time = 10.0;
  track.x << 1.0, 2.0, 0.6, -0.3, 3.0, 0.5;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) A(i, j) = 0.01 * (1 + ((i * 7 + j * 3) % 5));
  }
  track.P = A * A.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
  const double dt = 0.5;
  const TargetTrack p = PredictTrack(track, 10.5, config);
  EXPECT_EQ(p.time, 10.5);
  EXPECT_NEAR(p.x(0), 1.0 + 0.6 * dt, 1e-12);
  EXPECT_NEAR(p.x(1), 2.0 - 0.3 * dt, 1e-12);
  EXPECT_EQ(p.x(2), 0.6);
  EXPECT_EQ(p.x(3), -0.3);
  EXPECT_NEAR(p.x(4), WrapAngle(3.0 + 0.5 * dt), 1e-12);  // 3.25 wraps to 3.25 - 2 pi
  EXPECT_LT(p.x(4), 0.0);
  EXPECT_EQ(p.x(5), 0.5);
  const double q = config.acceleration_noise * config.acceleration_noise;
  const double qa = config.angular_acceleration_noise * config.angular_acceleration_noise;
  const Eigen::Matrix<double, 6, 6>& P = track.P;
  EXPECT_NEAR(p.P(0, 0), P(0, 0) + 2 * dt * P(0, 2) + dt * dt * P(2, 2) + q * dt * dt * dt / 3,
              1e-12);
  EXPECT_NEAR(p.P(4, 4), P(4, 4) + 2 * dt * P(4, 5) + dt * dt * P(5, 5) + qa * dt * dt * dt / 3,
              1e-12);
  EXPECT_NEAR(p.P(2, 2), P(2, 2) + q * dt, 1e-12);
  // The growth is positive semi-definite with a positive trace.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> growth(p.P - P);
  EXPECT_GT(growth.eigenvalues().minCoeff(), -1e-12);
  EXPECT_GT((p.P - P).trace(), 0.1);
  // Fifteen missed frames predict to the same as one prediction over them.
  TargetTrack stepped = track;
  for (int k = 1; k <= 15; ++k) stepped = PredictTrack(stepped, 10.0 + k * kDt, config);
  EXPECT_LT((stepped.x - p.x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((stepped.P - p.P).cwiseAbs().maxCoeff(), 1e-12);
  // TrackedTargets reports the same prediction; predicting to the same time changes nothing.
  TrackerState state;
  state.tracks = {track};
  const TrackedTarget t = TrackedTargets(state, 10.5, config).at(0);
  EXPECT_NEAR(t.pose.x, p.x(0), 1e-15);
  EXPECT_NEAR(t.velocity.x(), 0.6, 1e-15);
  EXPECT_NEAR(t.facing_rate, 0.5, 1e-15);
  EXPECT_NEAR(t.covariance(2, 2), p.P(4, 4), 1e-15);
  EXPECT_NEAR(t.covariance(0, 2), p.P(0, 4), 1e-15);
  EXPECT_NEAR(t.since_update, 0.5, 1e-12);
  const TargetTrack same = PredictTrack(track, 10.0, config);
  EXPECT_EQ(same.x, track.x);
  EXPECT_EQ(same.P, track.P);
}

// The two-fold planar ambiguity: every frame gives the true facing and one 4 deg off, equally
// likely and equally uncertain (0.2 deg), in a random order. A track established on the truth of
// a slowly turning target (angular acceleration noise 0.5) weighs the agreeing hypothesis > 0.9
// and never flips: for 30 frames the facing stays within 0.5 deg of the truth and within 0.1 deg
// of the track fed the true hypothesis alone.
// Measured: weights >= 0.999999 and errors <= 0.37 deg over seeds 1..10. With the default angular
// acceleration noise (2) the prediction is too loose (1.1 deg 1-sigma a frame ahead) for a
// 4 deg ambiguity: the moment-matched collapse then drifts to the midpoint of the two
// hypotheses within 4 frames, even without noise.
TEST(TrackerTest, AmbiguousHypothesesFollowTheTrack) {
  TrackerConfig config;
  config.angular_acceleration_noise = 0.5;
  const double phi = 0.3, sigma_p = 0.02, sigma_phi = 0.2 * kDeg;
  std::uint64_t rng = Mix64(99);
  TrackerState state;
  int k = 0;
  for (; k < 60; ++k) {
    const double nx = NextGaussian(rng), ny = NextGaussian(rng), nphi = NextGaussian(rng);
    Apply(state,
          Measurement(5, k * kDt,
                      {Hypothesis(2.0 + sigma_p * nx, sigma_p * ny, phi + sigma_phi * nphi, sigma_p,
                                  sigma_phi)}),
          config);
  }
  TrackerState alone = state;  // fed only the true hypothesis
  double worst = 0.0, worst_apart = 0.0, lowest_weight = 1.0;
  int first = 0;
  for (int frame = 0; frame < 30; ++frame, ++k) {
    const double x = 2.0 + sigma_p * NextGaussian(rng), y = sigma_p * NextGaussian(rng);
    const double noise = sigma_phi * NextGaussian(rng);
    const PlanarHypothesis right = Hypothesis(x, y, phi + noise, sigma_p, sigma_phi);
    const PlanarHypothesis wrong = Hypothesis(x, y, phi + noise + 4.0 * kDeg, sigma_p, sigma_phi);
    const bool right_first = NextUniform(rng) < 0.5;
    first += right_first;
    const MeasurementOutcome o =
        Apply(state,
              Measurement(5, k * kDt,
                          right_first ? std::vector<PlanarHypothesis>{right, wrong}
                                      : std::vector<PlanarHypothesis>{wrong, right}),
              config);
    Apply(alone, Measurement(5, k * kDt, {right}), config);
    ASSERT_TRUE(o.accepted);
    EXPECT_EQ(o.best_hypothesis, right_first ? 0 : 1) << "frame " << frame;
    EXPECT_GT(o.best_weight, 0.9) << "frame " << frame;
    lowest_weight = std::min(lowest_weight, o.best_weight);
    worst = std::max(worst, std::abs(WrapAngle(state.tracks[0].x(4) - phi)));
    worst_apart = std::max(worst_apart, std::abs(state.tracks[0].x(4) - alone.tracks[0].x(4)));
  }
  EXPECT_GT(first, 5);  // both orders occurred
  EXPECT_LT(first, 25);
  EXPECT_LT(worst, 0.5 * kDeg);
  EXPECT_LT(worst_apart, 0.1 * kDeg);
}

// Without a track, equally likely hypotheses start it at their mean, with their spread in the
// covariance; unequal ones at their likelihood-weighted mean.
TEST(TrackerTest, FirstAmbiguousMeasurementStartsAtTheMean) {
  TrackerConfig config;
  config.position_floor = 0.0;
  config.facing_floor = 0.0;
  const double a = 0.1, b = 0.1 + 4.0 * kDeg, sigma = 0.01;
  TrackerState state;
  MeasurementOutcome o = Apply(
      state,
      Measurement(6, 0.0,
                  {Hypothesis(1.0, 2.0, a, 0.02, sigma), Hypothesis(1.04, 2.0, b, 0.02, sigma)}),
      config);
  EXPECT_TRUE(o.started);
  EXPECT_NEAR(o.best_weight, 0.5, 1e-12);
  const TargetTrack& t = state.tracks[0];
  EXPECT_NEAR(t.x(0), 1.02, 1e-12);
  EXPECT_NEAR(t.x(1), 2.0, 1e-12);
  EXPECT_NEAR(t.x(4), 0.1 + 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(t.P(4, 4), sigma * sigma + std::pow(2.0 * kDeg, 2), 1e-15);
  EXPECT_NEAR(t.P(0, 0), 0.02 * 0.02 + 0.02 * 0.02, 1e-15);
  EXPECT_NEAR(t.P(0, 4), 0.02 * 2.0 * kDeg, 1e-15);

  // Across pi: the mean of pi - 0.01 and -pi + 0.01 is pi, not 0.
  state = {};
  Apply(state,
        Measurement(6, 0.0,
                    {Hypothesis(0, 0, M_PI - 0.01, 0.02, sigma),
                     Hypothesis(0, 0, -M_PI + 0.01, 0.02, sigma)}),
        config);
  EXPECT_NEAR(std::abs(state.tracks[0].x(4)), M_PI, 1e-12);
  EXPECT_NEAR(state.tracks[0].P(4, 4), sigma * sigma + 0.01 * 0.01, 1e-15);

  // Likelihoods 3 : 1.
  state = {};
  o = Apply(state,
            Measurement(6, 0.0,
                        {Hypothesis(0, 0, a, 0.02, sigma),
                         Hypothesis(0, 0, b, 0.02, sigma, std::log(3.0))}),
            config);
  EXPECT_EQ(o.best_hypothesis, 1);
  EXPECT_NEAR(o.best_weight, 0.75, 1e-12);
  EXPECT_NEAR(state.tracks[0].x(4), 0.25 * a + 0.75 * b, 1e-12);
}

// Two cameras measuring at the same time: the variance is below one camera's, and two equal
// measurements with covariance R are exactly one with R / 2 (independent Gaussian fusion).
TEST(TrackerTest, FusingTwoCamerasReducesTheVariance) {
  TrackerConfig config;
  config.position_floor = 0.0;
  config.facing_floor = 0.0;
  const TrackerState start = Established(7, 0.0, 0.0, 1.0, 20, 0.03, 0.02, config);
  const double t = 20 * kDt;
  const TargetMeasurement one = Measurement(7, t, {Hypothesis(0.01, -0.02, 1.01, 0.03, 0.02)}, 1);
  TargetMeasurement other = one;
  other.camera_id = 2;
  const TrackerUpdateResult single = UpdateTracker(start, {one}, config);
  const TrackerUpdateResult both = UpdateTracker(start, {one, other}, config);
  ASSERT_EQ(both.outcomes.size(), 2u);
  EXPECT_EQ(both.outcomes[0].camera_id, 1);
  EXPECT_EQ(both.outcomes[1].camera_id, 2);
  EXPECT_TRUE(both.outcomes[0].accepted && both.outcomes[1].accepted);
  const TargetTrack& s = single.state.tracks[0];
  const TargetTrack& f = both.state.tracks[0];
  EXPECT_EQ(f.updates, s.updates + 1);
  for (int i : {0, 1, 4}) {
    EXPECT_LT(f.P(i, i), 0.8 * s.P(i, i)) << "state " << i;
  }
  const TrackerUpdateResult halved = UpdateTracker(
      start,
      {Measurement(7, t,
                   {Hypothesis(0.01, -0.02, 1.01, 0.03 / std::sqrt(2.0), 0.02 / std::sqrt(2.0))})},
      config);
  EXPECT_LT((halved.state.tracks[0].x - f.x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((halved.state.tracks[0].P - f.P).cwiseAbs().maxCoeff(), 1e-12);
  // The order of the two does not matter.
  const TrackerUpdateResult swapped = UpdateTracker(start, {other, one}, config);
  EXPECT_LT((swapped.state.tracks[0].P - f.P).cwiseAbs().maxCoeff(), 1e-15);
}

// A static target seen by cameras whose robots are unsure of their poses: each trial draws each
// camera's pose error once (it persists over that camera's frames) and the image noise per frame.
struct PoseErrorTrials {
  double nees = 0.0;       // mean NEES of (x, y, phi) over trials and frames from 1 s on
  double rms_error = 0.0;  // RMS position error (m) over the same
};
PoseErrorTrials RunPoseErrorTrials(const std::vector<Eigen::Matrix3d>& camera_pose_covariances,
                                   bool tell_tracker, std::uint64_t seed) {
  TrackerConfig config;
  config.position_floor = 0.0;
  config.facing_floor = 0.0;
  const double sigma_p = 0.03, sigma_phi = 0.02;
  std::uint64_t rng = Mix64(seed);
  double nees = 0.0, squared = 0.0;
  int n = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Eigen::Vector3d> bias;
    for (const Eigen::Matrix3d& C : camera_pose_covariances) {
      const Eigen::Matrix3d L = C.llt().matrixL();
      bias.push_back(L * Eigen::Vector3d(NextGaussian(rng), NextGaussian(rng), NextGaussian(rng)));
    }
    TrackerState state;
    for (int k = 0; k < 90; ++k) {
      const size_t c = static_cast<size_t>(k) % bias.size();  // the cameras take turns
      const Eigen::Vector3d z =
          Eigen::Vector3d(2.0, 1.0, 0.5) + bias[c] +
          Eigen::Vector3d(sigma_p * NextGaussian(rng), sigma_p * NextGaussian(rng),
                          sigma_phi * NextGaussian(rng));
      TargetMeasurement m = Measurement(
          3, k * kDt, {Hypothesis(z.x(), z.y(), z.z(), sigma_p, sigma_phi)}, static_cast<int>(c));
      if (tell_tracker) m.pose_covariance = camera_pose_covariances[c];
      Apply(state, m, config);
      if (k < 30) continue;
      const TrackedTarget t = TrackedTargets(state, k * kDt, config).at(0);
      const Eigen::Vector3d e(t.pose.x - 2.0, t.pose.y - 1.0, WrapAngle(t.pose.theta - 0.5));
      nees += e.dot(t.covariance.ldlt().solve(e));
      squared += e.head<2>().squaredNorm();
      ++n;
    }
  }
  return {nees / n, std::sqrt(squared / n)};
}

// One camera on a robot 8 cm and 2 degrees unsure of its pose: its error does not average away,
// and the track's covariance says so. Told the pose covariance, the tracker's NEES of (x, y,
// phi) is near 3 (measured 2.79); not told, it believes the frames' 3 cm noise averages down and
// its NEES is far above (measured 33).
TEST(TrackerTest, APersistentCameraPoseErrorStaysInTheCovariance) {
  const Eigen::Matrix3d C =
      Eigen::Vector3d(0.08 * 0.08, 0.08 * 0.08, std::pow(2.0 * kDeg, 2)).asDiagonal();
  const PoseErrorTrials told = RunPoseErrorTrials({C}, true, 11);
  const PoseErrorTrials blind = RunPoseErrorTrials({C}, false, 11);
  EXPECT_GT(told.nees, 2.3);
  EXPECT_LT(told.nees, 3.8);
  EXPECT_GT(blind.nees, 15.0);
  // The estimate itself is as good: the shared error does not slow the camera's own frames (the
  // two differ only where the blind gate rejects a frame).
  EXPECT_NEAR(told.rms_error, blind.rms_error, 0.01 * blind.rms_error);
}

// Two cameras take turns on one target, one robot localized to 1 cm, the other only to 30 cm:
// weighing each by its pose covariance, the track keeps to the good one (RMS error measured
// 3.9 cm against 9.0 cm when the tracker is not told) and stays consistent (NEES measured 2.5).
TEST(TrackerTest, TheBetterLocalizedCameraCountsMore) {
  const Eigen::Matrix3d good = Eigen::Vector3d(1e-4, 1e-4, 1e-6).asDiagonal();
  const Eigen::Matrix3d poor = Eigen::Vector3d(0.09, 0.09, 1e-3).asDiagonal();
  const PoseErrorTrials told = RunPoseErrorTrials({good, poor}, true, 12);
  const PoseErrorTrials blind = RunPoseErrorTrials({good, poor}, false, 12);
  EXPECT_LT(told.rms_error, 0.06);
  EXPECT_GT(blind.rms_error, 1.8 * told.rms_error);
  EXPECT_GT(told.nees, 2.0);
  EXPECT_LT(told.nees, 4.0);
}

// A robot 4 m behind a target and 0.05 rad unsure of its heading sees it 0.2 m unsure across
// the line of sight, its facing as unsure as its own heading, its position error as is.
TEST(TrackerTest, CameraPoseCovarianceCarriesTheBaseToTheTarget) {
  const Eigen::Matrix3d P = CameraPoseCovariance(
      {1.0, 2.0, 0.0}, Eigen::Vector3d(0.01, 0.04, 0.0025).asDiagonal(), {5.0, 2.0});
  EXPECT_NEAR(P(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(P(1, 1), 0.04 + 16.0 * 0.0025, 1e-12);
  EXPECT_NEAR(P(2, 2), 0.0025, 1e-12);
  EXPECT_NEAR(P(1, 2), 4.0 * 0.0025, 1e-12);
  EXPECT_NEAR(P(0, 1), 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(TrackerErrorTest, EveryConfigFieldIsNamed) {
  const std::vector<std::pair<std::string, void (*)(TrackerConfig&)>> cases = {
      {"acceleration_noise", [](TrackerConfig& c) { c.acceleration_noise = 0.0; }},
      {"angular_acceleration_noise", [](TrackerConfig& c) { c.angular_acceleration_noise = -1; }},
      {"position_floor", [](TrackerConfig& c) { c.position_floor = -0.01; }},
      {"facing_floor", [](TrackerConfig& c) { c.facing_floor = NAN; }},
      {"gate", [](TrackerConfig& c) { c.gate = 0.0; }},
      {"restart_after_rejections", [](TrackerConfig& c) { c.restart_after_rejections = 0; }},
      {"lost_after", [](TrackerConfig& c) { c.lost_after = INFINITY; }},
      {"initial_speed_sigma", [](TrackerConfig& c) { c.initial_speed_sigma = 0.0; }},
      {"initial_rate_sigma", [](TrackerConfig& c) { c.initial_rate_sigma = -2.0; }},
  };
  TrackerState state;
  state.tracks.resize(1);
  for (const auto& [field, spoil] : cases) {
    TrackerConfig config;
    spoil(config);
    EXPECT_THAT(InputErrorOf([&] { UpdateTracker({}, {}, config); }),
                HasSubstr("tracker " + field + " is "));
    EXPECT_THAT(InputErrorOf([&] { PredictTrack(TargetTrack{}, 1.0, config); }),
                HasSubstr("tracker " + field + " is "));
    EXPECT_THAT(InputErrorOf([&] { TrackedTargets(state, 1.0, config); }),
                HasSubstr("tracker " + field + " is "));
  }
  TrackerConfig zero_floors;
  zero_floors.position_floor = zero_floors.facing_floor = 0.0;  // >= 0 is allowed
  EXPECT_NO_THROW(UpdateTracker({}, {}, zero_floors));
}

TEST(TrackerErrorTest, BadMeasurementsAndTimes) {
  const TrackerConfig config;
  EXPECT_THAT(InputErrorOf([&] { UpdateTracker({}, {Measurement(4, 0.0, {})}, config); }),
              HasSubstr("measurement of target 4 has no hypothesis"));

  PlanarHypothesis indefinite = Hypothesis(0, 0, 0, 0.1, 0.1);
  indefinite.estimate.covariance(0, 0) = -1.0;
  EXPECT_THAT(InputErrorOf([&] { UpdateTracker({}, {Measurement(4, 0.0, {indefinite})}, config); }),
              HasSubstr("measurement covariance of target 4 is not positive definite"));
  PlanarHypothesis infinite = Hypothesis(0, 0, 0, 0.1, 0.1);
  infinite.estimate.X_WG.x = INFINITY;
  EXPECT_THAT(InputErrorOf([&] { UpdateTracker({}, {Measurement(4, 0.0, {infinite})}, config); }),
              HasSubstr("measurement of target 4 is not finite"));
  TargetMeasurement unsure = Measurement(4, 0.0, {Hypothesis(0, 0, 0, 0.1, 0.1)});
  unsure.pose_covariance(1, 1) = -0.5;
  EXPECT_THAT(InputErrorOf([&] { UpdateTracker({}, {unsure}, config); }),
              HasSubstr("camera pose covariance of the measurement of target 4 is not symmetric "
                        "positive semi-definite"));

  TargetTrack track;
  track.target_id = 3;
  track.time = 2.0;
  EXPECT_THAT(InputErrorOf([&] { PredictTrack(track, 1.0, config); }),
              HasSubstr("cannot predict target 3 back from t = 2 s to t = 1 s"));
  const TrackerState state = Established(3, 0, 0, 0, 3, 0.02, 0.02, config);
  EXPECT_THAT(InputErrorOf([&] {
                UpdateTracker(state, {Measurement(3, 0.0, {Hypothesis(0, 0, 0, 0.02, 0.02)})},
                              config);
              }),
              HasSubstr("cannot predict target 3 back"));
}

// ---------------------------------------------------------------------------------------------
// Measurements from observations

TEST(MeasurementFromObservationTest, OnePlanarHypothesisPerPoseHypothesis) {
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{0.0, 0.0, 0.2}, 0.1, 1.2);
  const Eigen::Isometry3d X_WG = TargetPose(Pose2{3.0, 1.0, M_PI - 0.2});
  TargetObservation observation;
  observation.target_id = 9;
  observation.tag_ids = {0};
  TargetPoseHypothesis h0, h1;
  h0.X_CG = X_WC.inverse() * X_WG;
  // The other hypothesis tilted by 4 deg about G's y axis and turned by 3 deg about z.
  h1.X_CG = h0.X_CG * Eigen::AngleAxisd(3.0 * kDeg, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(4.0 * kDeg, Eigen::Vector3d::UnitY());
  h0.log_likelihood = -1.5;
  h1.log_likelihood = -2.5;
  Eigen::Matrix<double, 6, 1> d;
  d << 1e-4, 4e-4, 1e-4, 1e-4, 1e-4, 9e-4;
  h0.covariance = d.asDiagonal();
  h1.covariance = 2.0 * h0.covariance;
  observation.hypotheses = {h0, h1};

  const TargetMeasurement m = MeasurementFromObservation(observation, X_WC, 4.25, 3);
  EXPECT_EQ(m.target_id, 9);
  EXPECT_EQ(m.camera_id, 3);
  EXPECT_EQ(m.time, 4.25);
  ASSERT_EQ(m.hypotheses.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const PlanarEstimate expected = PlanarPoseInWorld(X_WC, observation.hypotheses[i]);
    EXPECT_EQ(m.hypotheses[i].estimate.X_WG.x, expected.X_WG.x);
    EXPECT_EQ(m.hypotheses[i].estimate.X_WG.y, expected.X_WG.y);
    EXPECT_EQ(m.hypotheses[i].estimate.X_WG.theta, expected.X_WG.theta);
    EXPECT_EQ(m.hypotheses[i].estimate.covariance, expected.covariance);
    EXPECT_EQ(m.hypotheses[i].log_likelihood, observation.hypotheses[i].log_likelihood);
  }
  // The true hypothesis is the target's planar pose.
  EXPECT_NEAR(m.hypotheses[0].estimate.X_WG.x, 3.0, 1e-9);
  EXPECT_NEAR(m.hypotheses[0].estimate.X_WG.y, 1.0, 1e-9);
  EXPECT_NEAR(m.hypotheses[0].estimate.X_WG.theta, M_PI - 0.2, 1e-9);
  EXPECT_NEAR(WrapAngle(m.hypotheses[1].estimate.X_WG.theta - (M_PI - 0.2)), 3.0 * kDeg, 1e-3);
  EXPECT_GT(m.hypotheses[1].estimate.covariance.trace(),
            m.hypotheses[0].estimate.covariance.trace());
  EXPECT_EQ(MeasurementFromObservation(observation, X_WC, 0.0).camera_id, 0);

  observation.hypotheses.clear();
  EXPECT_THAT(InputErrorOf([&] { MeasurementFromObservation(observation, X_WC, 0.0); }),
              HasSubstr("observation of target 9 has no hypothesis"));
}

}  // namespace
}  // namespace vantage::vision
