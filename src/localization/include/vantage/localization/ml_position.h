#pragma once

/// @file
/// The maximum-likelihood position of a robot from dead reckoning and ultrasonic ranges to
/// beacons, eq. (6) of the paper (Appendix A):
///
///   P(x, y | x_d, y_d, rb(1..m)) = N(x - x_d, sigma_x^2) N(y - y_d, sigma_y^2)
///                                  prod_i N(r(i) - rb(i), sigma_b^2)
///
/// where (x_d, y_d) is the dead-reckoning position, r(i) the distance from beacon i to (x, y) and
/// rb(i) the sample mean of the k pinged ranges to beacon i. Everything is planar, in the world
/// frame W (m).

#include <vector>

#include <Eigen/Core>

#include "vantage/core/geometry.h"

namespace vantage::localization {

/// One beacon's range measurement: the paper's rb(i), the sample mean of `samples` pings.
struct RangeMeasurement {
  Vector2 p_WU{0.0, 0.0};  ///< position of beacon U in W (m), finite
  double range = 0.0;      ///< mean of the pinged ranges from B to the robot (m), finite, >= 0
  int samples = 1;         ///< pings averaged into `range` (the paper's k), >= 1
};

/// The dead-reckoning position (x_d, y_d) of eq. (6) and its uncertainty, independent along W's
/// axes as the paper writes it. No defaults for the sigmas: a default-constructed prior is
/// rejected, since no value suits every robot.
struct PositionPrior {
  Vector2 p_W{0.0, 0.0};  ///< the robot's dead-reckoning position in W (m), finite
  double sigma_x = 0.0;   ///< standard deviation of p_W along W's x axis (m), finite, > 0
  double sigma_y = 0.0;   ///< standard deviation of p_W along W's y axis (m), finite, > 0
};

/// Settings of MaximumLikelihoodPosition. Plain copyable value; check with Validate().
struct MlConfig {
  /// Standard deviation of ONE ping's range (m), finite, > 0. The paper writes sigma_b for the
  /// sample mean rb(i) itself; here sigma_b is per ping and the mean of k independent pings has
  /// sigma_b / sqrt(k), so measurements averaged over different numbers of pings are weighted
  /// by what they are worth. Smaller trusts the ranges more against dead reckoning (a sharper,
  /// more ring-shaped likelihood with more distinct local maxima). The default, 2 cm, is an
  /// assumption for an ultrasonic time-of-flight ranger, not a value from the paper.
  double sigma_b = 0.02;
  /// Gauss-Newton iterations allowed from each start, >= 1. More lets the slow, linearly
  /// converging cases (a range that disagrees with dead reckoning) finish, at more time in the
  /// rare inputs that need them.
  int max_iterations = 1000;
  /// Gauss-Newton stops when its full step is shorter than this (m), finite, > 0. Smaller gives
  /// a more precise optimum at more iterations; far below sigma_b / sqrt(k) it gains nothing
  /// physical.
  double tolerance = 1e-9;
};

/// @throws InputError naming the field (sigma_b, max_iterations, tolerance) and its value when it
/// is out of the range its documentation gives.
void Validate(const MlConfig& config);

/// The maximum of eq. (6): the robot's most likely position and its uncertainty.
struct PositionEstimate {
  Vector2 p_W{0.0, 0.0};  ///< the most likely position of the robot in W (m)
  /// Covariance of p_W (m^2): the inverse of J^T W J at the optimum, J the Jacobian of the
  /// residuals (x - x_d, y - y_d, r(i) - rb(i)) and W their inverse variances. It is the
  /// Gauss-Newton approximation of the inverse Hessian of the cost (it leaves out the ranges'
  /// curvature times their residuals), so it is the usual linearised uncertainty, exact only
  /// when the ranges are linear in the position near the optimum.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  /// The cost at p_W: the negative log of eq. (6) up to its constant, i.e. 0.5 times the sum of
  /// the squared whitened residuals (NegativeLogLikelihood). Dimensionless.
  double cost = 0.0;
  /// Gauss-Newton iterations of the start that gave p_W (0 with no ranges).
  int iterations = 0;
  /// True when that start's Gauss-Newton step fell below MlConfig::tolerance (or no step could
  /// lower the cost any more) within MlConfig::max_iterations.
  bool converged = false;
};

/// The negative log of eq. (6) of the paper (Appendix A) at p_W, up to its constant:
/// 0.5 ((x - x_d) / sigma_x)^2 + 0.5 ((y - y_d) / sigma_y)^2
/// + sum_i 0.5 ((|p_W - p_WU(i)| - rb(i)) / (sigma_b / sqrt(k_i)))^2 (dimensionless). The constant
/// left out is log(2 pi sigma_x sigma_y) + sum_i log(sqrt(2 pi) sigma_b / sqrt(k_i)).
/// @param p_W a candidate robot position in W (m).
/// @throws InputError naming the field and its value when p_W or the prior's position is not
/// finite, a prior sigma is not finite and > 0, a range is negative or not finite, a beacon
/// position is not finite, samples < 1, or the config is invalid (see Validate).
double NegativeLogLikelihood(const Vector2& p_W, const PositionPrior& prior,
                             const std::vector<RangeMeasurement>& ranges, const MlConfig& config);

/// The maximum-likelihood position, the maximum of eq. (6) of the paper (Appendix A), found by
/// Gauss-Newton on the whitened residuals with step halving, so that no step raises the cost.
///
/// Eq. (6) can have several local maxima: two beacons' circles cross at two points, and one
/// beacon's circle is a ring of equally likely ranges that only the prior breaks. A single start
/// at the dead-reckoning position can end in the wrong one, so Gauss-Newton runs from each of
/// these starts and the lowest cost wins (the first start on ties):
/// - the dead-reckoning position prior.p_W;
/// - for each beacon, the point on its range circle nearest prior.p_W (when the prior sits on
///   the beacon, the point along the prior's larger sigma, the likeliest of the circle);
/// - for each pair of beacons, the two intersections of their range circles; circles that noise
///   keeps apart (or nested) give instead the midpoint of their closest approach on the line
///   through the two beacons. A pair at the same place gives none.
/// There are 1 + m + m (m - 1) starts at most, for the handful of beacons a team has.
///
/// With no ranges the result is the prior: p_W = prior.p_W, covariance diag(sigma_x^2,
/// sigma_y^2), cost 0, iterations 0, converged.
/// @throws InputError as NegativeLogLikelihood.
PositionEstimate MaximumLikelihoodPosition(const PositionPrior& prior,
                                           const std::vector<RangeMeasurement>& ranges,
                                           const MlConfig& config);

}  // namespace vantage::localization
