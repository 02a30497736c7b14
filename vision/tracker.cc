#include "vantage/vision/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "vantage/core/error.h"

namespace vantage::vision {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix36d = Eigen::Matrix<double, 3, 6>;

// State indices.
constexpr int kX = 0, kY = 1, kVx = 2, kVy = 3, kPhi = 4, kOmega = 5;

void Validate(const TrackerConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  VANTAGE_THROW_UNLESS(positive(c.acceleration_noise),
                       "tracker acceleration_noise is " << c.acceleration_noise);
  VANTAGE_THROW_UNLESS(positive(c.angular_acceleration_noise),
                       "tracker angular_acceleration_noise is " << c.angular_acceleration_noise);
  VANTAGE_THROW_UNLESS(non_negative(c.position_floor),
                       "tracker position_floor is " << c.position_floor);
  VANTAGE_THROW_UNLESS(non_negative(c.facing_floor), "tracker facing_floor is " << c.facing_floor);
  VANTAGE_THROW_UNLESS(positive(c.gate), "tracker gate is " << c.gate);
  VANTAGE_THROW_UNLESS(c.restart_after_rejections >= 1,
                       "tracker restart_after_rejections is " << c.restart_after_rejections);
  VANTAGE_THROW_UNLESS(positive(c.lost_after), "tracker lost_after is " << c.lost_after);
  VANTAGE_THROW_UNLESS(positive(c.initial_speed_sigma),
                       "tracker initial_speed_sigma is " << c.initial_speed_sigma);
  VANTAGE_THROW_UNLESS(positive(c.initial_rate_sigma),
                       "tracker initial_rate_sigma is " << c.initial_rate_sigma);
}

Matrix36d MeasurementMatrix() {
  Matrix36d H = Matrix36d::Zero();
  H(0, kX) = 1.0;
  H(1, kY) = 1.0;
  H(2, kPhi) = 1.0;
  return H;
}

// The hypothesis as a measurement (x, y, phi) with its noise, floors included.
struct Observed {
  Eigen::Vector3d z;
  Eigen::Matrix3d R;
  double log_likelihood;
};

std::vector<Observed> Observe(const TargetMeasurement& m, const TrackerConfig& config) {
  VANTAGE_THROW_UNLESS(!m.hypotheses.empty(),
                       "measurement of target " << m.target_id << " has no hypothesis");
  VANTAGE_THROW_UNLESS(std::isfinite(m.time), "measurement time is " << m.time);
  VANTAGE_THROW_UNLESS(
      m.pose_covariance.allFinite() &&
          (m.pose_covariance - m.pose_covariance.transpose()).norm() <=
              1e-9 * (1.0 + m.pose_covariance.norm()) &&
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m.pose_covariance, Eigen::EigenvaluesOnly)
                  .eigenvalues()
                  .minCoeff() >= -1e-12 * (1.0 + m.pose_covariance.norm()),
      "camera pose covariance of the measurement of target "
          << m.target_id << " is not symmetric positive semi-definite");
  std::vector<Observed> out;
  for (const PlanarHypothesis& h : m.hypotheses) {
    Observed o;
    o.z = Eigen::Vector3d(h.estimate.X_WG.x, h.estimate.X_WG.y, WrapAngle(h.estimate.X_WG.theta));
    o.R = 0.5 * (h.estimate.covariance + h.estimate.covariance.transpose());
    o.R.diagonal() += Eigen::Vector3d(config.position_floor * config.position_floor,
                                      config.position_floor * config.position_floor,
                                      config.facing_floor * config.facing_floor);
    o.log_likelihood = h.log_likelihood;
    VANTAGE_THROW_UNLESS(o.z.allFinite() && o.R.allFinite() && std::isfinite(o.log_likelihood),
                         "measurement of target " << m.target_id << " is not finite");
    VANTAGE_THROW_UNLESS(o.R.llt().info() == Eigen::Success, "measurement covariance of target "
                                                                 << m.target_id
                                                                 << " is not positive definite");
    out.push_back(o);
  }
  return out;
}

// The symmetric square root of a positive semi-definite matrix.
Eigen::Matrix3d SquareRoot(const Eigen::Matrix3d& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(A);
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         eigen.eigenvectors().transpose();
}

// The pose covariance a track keeps after an update with gain K (6x3) from a camera whose pose
// covariance is `sigma`. The same camera's pose error is the one the track already holds, fully
// correlated with it, so the two blend as standard deviations and the track's converges to that
// camera's; another camera's error is independent of the track's. The part the update leaves in
// the velocities is dropped (first order in the pose error).
Eigen::Matrix3d KeptPoseCovariance(const Eigen::Matrix3d& held, const Eigen::Matrix3d& sigma,
                                   const Eigen::Matrix<double, 6, 3>& K, bool same_camera) {
  const Matrix36d H = MeasurementMatrix();
  const Eigen::Matrix3d K3 = H * K;
  const Eigen::Matrix3d I_K = Eigen::Matrix3d::Identity() - K3;
  if (same_camera) {
    const Eigen::Matrix3d A = I_K * SquareRoot(held) + K3 * SquareRoot(sigma);
    return A * A.transpose();
  }
  return I_K * held * I_K.transpose() + K3 * sigma * K3.transpose();
}

// Normalised weights from log weights.
std::vector<double> Normalise(const std::vector<double>& log_weights) {
  const double top = *std::max_element(log_weights.begin(), log_weights.end());
  std::vector<double> w;
  double sum = 0.0;
  for (double lw : log_weights) sum += w.emplace_back(std::exp(lw - top));
  for (double& x : w) x /= sum;
  return w;
}

TargetTrack Start(const TargetMeasurement& m, const std::vector<Observed>& observed,
                  const TrackerConfig& config, MeasurementOutcome& outcome) {
  std::vector<double> log_weights;
  for (const Observed& o : observed) log_weights.push_back(o.log_likelihood);
  const std::vector<double> w = Normalise(log_weights);
  // Moment-matched mixture, angles taken relative to the first hypothesis.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < observed.size(); ++i) {
    Eigen::Vector3d d = observed[i].z - observed[0].z;
    d.z() = WrapAngle(d.z());
    mean += w[i] * d;
  }
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < observed.size(); ++i) {
    Eigen::Vector3d d = observed[i].z - observed[0].z;
    d.z() = WrapAngle(d.z());
    const Eigen::Vector3d e = d - mean;
    R += w[i] * (observed[i].R + e * e.transpose());
  }
  mean += observed[0].z;
  TargetTrack track;
  track.target_id = m.target_id;
  track.time = m.time;
  track.x.setZero();
  track.x(kX) = mean.x();
  track.x(kY) = mean.y();
  track.x(kPhi) = WrapAngle(mean.z());
  const Matrix36d H = MeasurementMatrix();
  track.P = H.transpose() * R * H;
  track.P(kVx, kVx) = track.P(kVy, kVy) = config.initial_speed_sigma * config.initial_speed_sigma;
  track.P(kOmega, kOmega) = config.initial_rate_sigma * config.initial_rate_sigma;
  track.last_update_time = m.time;
  track.camera_id = m.camera_id;
  track.pose_covariance = 0.5 * (m.pose_covariance + m.pose_covariance.transpose());
  track.updates = 1;
  track.rejections_in_row = 0;
  outcome.accepted = outcome.started = true;
  outcome.best_hypothesis = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
  outcome.best_weight = w[outcome.best_hypothesis];
  return track;
}

}  // namespace

TargetMeasurement MeasurementFromObservation(const TargetObservation& observation,
                                             const Eigen::Isometry3d& X_WC, double time,
                                             int camera_id) {
  VANTAGE_THROW_UNLESS(!observation.hypotheses.empty(),
                       "observation of target " << observation.target_id << " has no hypothesis");
  TargetMeasurement m;
  m.target_id = observation.target_id;
  m.camera_id = camera_id;
  m.time = time;
  for (const TargetPoseHypothesis& h : observation.hypotheses) {
    m.hypotheses.push_back(PlanarHypothesis{PlanarPoseInWorld(X_WC, h), h.log_likelihood});
  }
  return m;
}

Eigen::Matrix3d CameraPoseCovariance(const Pose2& X_WB, const Eigen::Matrix3d& covariance_B,
                                     const Vector2& p_WG) {
  const Vector2 d = p_WG - X_WB.position();
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 2) = -d.y();
  J(1, 2) = d.x();
  const Eigen::Matrix3d C = J * covariance_B * J.transpose();
  return 0.5 * (C + C.transpose());
}

TargetTrack PredictTrack(const TargetTrack& track, double time, const TrackerConfig& config) {
  Validate(config);
  VANTAGE_THROW_UNLESS(std::isfinite(time) && time >= track.time - 1e-9,
                       "cannot predict target " << track.target_id << " back from t = "
                                                << track.time << " s to t = " << time << " s");
  const double dt = std::max(0.0, time - track.time);
  TargetTrack next = track;
  next.time = std::max(time, track.time);
  if (dt == 0.0) return next;
  Matrix6d F = Matrix6d::Identity();
  F(kX, kVx) = F(kY, kVy) = F(kPhi, kOmega) = dt;
  // Discretised white acceleration: q [[dt^3/3, dt^2/2], [dt^2/2, dt]] per axis.
  Matrix6d Q = Matrix6d::Zero();
  const auto block = [&](int p, int v, double sigma) {
    const double q = sigma * sigma;
    Q(p, p) = q * dt * dt * dt / 3.0;
    Q(p, v) = Q(v, p) = q * dt * dt / 2.0;
    Q(v, v) = q * dt;
  };
  block(kX, kVx, config.acceleration_noise);
  block(kY, kVy, config.acceleration_noise);
  block(kPhi, kOmega, config.angular_acceleration_noise);
  next.x = F * track.x;
  next.x(kPhi) = WrapAngle(next.x(kPhi));
  next.P = F * track.P * F.transpose() + Q;
  return next;
}

TrackerUpdateResult UpdateTracker(const TrackerState& state,
                                  const std::vector<TargetMeasurement>& measurements,
                                  const TrackerConfig& config) {
  Validate(config);
  TrackerUpdateResult result;
  result.state = state;
  std::vector<TargetTrack>& tracks = result.state.tracks;
  const Matrix36d H = MeasurementMatrix();
  for (const TargetMeasurement& m : measurements) {
    const std::vector<Observed> observed = Observe(m, config);
    MeasurementOutcome outcome;
    outcome.target_id = m.target_id;
    outcome.camera_id = m.camera_id;
    auto it = std::lower_bound(tracks.begin(), tracks.end(), m.target_id,
                               [](const TargetTrack& t, int id) { return t.target_id < id; });
    if (it == tracks.end() || it->target_id != m.target_id) {
      tracks.insert(it, Start(m, observed, config, outcome));
      result.outcomes.push_back(outcome);
      continue;
    }
    const TargetTrack predicted = PredictTrack(*it, m.time, config);
    const bool lost = m.time - predicted.last_update_time > config.lost_after;
    if (lost || predicted.rejections_in_row >= config.restart_after_rejections) {
      *it = Start(m, observed, config, outcome);
      result.outcomes.push_back(outcome);
      continue;
    }
    // Each hypothesis' Kalman update and its weight: image likelihood times the predictive
    // density of its innovation.
    // On the track's own camera the pose error it shares cancels in the innovation; from
    // another camera both cameras' pose errors enter, independent of each other.
    const bool same_camera = m.camera_id == predicted.camera_id;
    const Eigen::Matrix3d sigma = 0.5 * (m.pose_covariance + m.pose_covariance.transpose());
    const Matrix6d P_gain =
        same_camera ? predicted.P
                    : Matrix6d(predicted.P + H.transpose() * predicted.pose_covariance * H);
    const Eigen::Matrix3d R_pose = same_camera ? Eigen::Matrix3d::Zero() : sigma;
    std::vector<Vector6d> means;
    std::vector<Matrix6d> covariances;
    std::vector<Eigen::Matrix3d> pose_covariances;
    std::vector<double> log_weights, distances;
    for (const Observed& o : observed) {
      Eigen::Vector3d innovation = o.z - H * predicted.x;
      innovation.z() = WrapAngle(innovation.z());
      const Eigen::Matrix3d S = H * P_gain * H.transpose() + o.R + R_pose;
      const Eigen::LLT<Eigen::Matrix3d> llt(S);
      VANTAGE_DEMAND(llt.info() == Eigen::Success);
      const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      const Eigen::Matrix<double, 6, 3> K =
          P_gain * H.transpose() * llt.solve(Eigen::Matrix3d::Identity());
      const Matrix6d I_KH = Matrix6d::Identity() - K * H;
      Vector6d x = predicted.x + K * innovation;
      means.push_back(x);
      covariances.push_back(I_KH * predicted.P * I_KH.transpose() + K * o.R * K.transpose());
      pose_covariances.push_back(
          KeptPoseCovariance(predicted.pose_covariance, sigma, K, same_camera));
      // The gate allows for every pose error in play, whichever camera: a robot's fix moves
      // its frame at once.
      const Eigen::Matrix3d S_gate =
          H * predicted.P * H.transpose() + o.R + predicted.pose_covariance + sigma;
      log_weights.push_back(o.log_likelihood -
                            0.5 * (innovation.dot(llt.solve(innovation)) + log_det));
      distances.push_back(innovation.dot(S_gate.llt().solve(innovation)));
    }
    const std::vector<double> w = Normalise(log_weights);
    outcome.best_hypothesis = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
    outcome.best_weight = w[outcome.best_hypothesis];
    outcome.mahalanobis2 = distances[outcome.best_hypothesis];
    if (*std::min_element(distances.begin(), distances.end()) > config.gate) {
      *it = predicted;
      ++it->rejections_in_row;
      result.outcomes.push_back(outcome);
      continue;
    }
    // Collapse the weighted updates into one Gaussian (angles relative to the predicted phi).
    Vector6d mean = Vector6d::Zero();
    std::vector<Vector6d> offsets;
    for (size_t i = 0; i < means.size(); ++i) {
      Vector6d d = means[i] - predicted.x;
      d(kPhi) = WrapAngle(d(kPhi));
      offsets.push_back(d);
      mean += w[i] * d;
    }
    Matrix6d P = Matrix6d::Zero();
    Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < means.size(); ++i) {
      const Vector6d e = offsets[i] - mean;
      P += w[i] * (covariances[i] + e * e.transpose());
      pose_covariance += w[i] * pose_covariances[i];
    }
    TargetTrack updated = predicted;
    updated.x = predicted.x + mean;
    updated.x(kPhi) = WrapAngle(updated.x(kPhi));
    updated.P = 0.5 * (P + P.transpose());
    updated.last_update_time = m.time;
    updated.camera_id = m.camera_id;
    updated.pose_covariance = 0.5 * (pose_covariance + pose_covariance.transpose());
    ++updated.updates;
    updated.rejections_in_row = 0;
    *it = updated;
    outcome.accepted = true;
    result.outcomes.push_back(outcome);
  }
  return result;
}

std::vector<TrackedTarget> TrackedTargets(const TrackerState& state, double time,
                                          const TrackerConfig& config) {
  std::vector<TrackedTarget> out;
  const Matrix36d H = MeasurementMatrix();
  for (const TargetTrack& track : state.tracks) {
    const TargetTrack p = PredictTrack(track, std::max(time, track.time), config);
    TrackedTarget t;
    t.target_id = p.target_id;
    t.pose = Pose2{p.x(kX), p.x(kY), p.x(kPhi)};
    t.velocity = Vector2(p.x(kVx), p.x(kVy));
    t.facing_rate = p.x(kOmega);
    t.covariance = H * p.P * H.transpose() + p.pose_covariance;
    t.since_update = p.time - p.last_update_time;
    t.lost = t.since_update > config.lost_after;
    out.push_back(t);
  }
  return out;
}

}  // namespace vantage::vision
