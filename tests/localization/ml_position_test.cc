#include "vantage/localization/ml_position.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "support/input_error.h"

namespace vantage::localization {
namespace {

using ::testing::HasSubstr;

// Ranges from the beacons to p_W, each the mean of `samples` pings with N(0, sigma_b^2) noise
// (sigma_b 0: exact), clamped at 0 as a time of flight is.
std::vector<RangeMeasurement> Ping(const Vector2& p_W, const std::vector<Vector2>& beacons,
                                   const std::vector<int>& samples, double sigma_b,
                                   std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<RangeMeasurement> ranges;
  for (size_t i = 0; i < beacons.size(); ++i) {
    double sum = 0.0;
    for (int k = 0; k < samples[i]; ++k) sum += (p_W - beacons[i]).norm() + sigma_b * noise(rng);
    ranges.push_back({beacons[i], std::max(0.0, sum / samples[i]), samples[i]});
  }
  return ranges;
}

std::vector<RangeMeasurement> Exact(const Vector2& p_W, const std::vector<Vector2>& beacons) {
  std::mt19937 unused(0);
  return Ping(p_W, beacons, std::vector<int>(beacons.size(), 1), 0.0, unused);
}

// The cost of eq. (6) written out again, independently of the library, for the grid search.
class Problem {
 public:
  Problem(const PositionPrior& prior, const std::vector<RangeMeasurement>& ranges, double sigma_b)
      : prior_(prior) {
    for (const RangeMeasurement& r : ranges) {
      beacons_.push_back({r.p_WU.x(), r.p_WU.y(), r.range, std::sqrt(1.0 * r.samples) / sigma_b});
    }
  }

  double Cost(double x, double y) const {
    std::vector<double> cost(1);
    Row(x, 0.0, y, cost);
    return cost[0];
  }

  // The costs at (x0 + i * step, y), i = 0 .. costs.size() - 1, into costs: one term at a time
  // over the whole row, the grid search's hot loop.
  void Row(double x0, double step, double y, std::vector<double>& costs) const {
    const double ey = (y - prior_.p_W.y()) / prior_.sigma_y;
    for (size_t i = 0; i < costs.size(); ++i) {
      const double ex = (x0 + i * step - prior_.p_W.x()) / prior_.sigma_x;
      costs[i] = 0.5 * (ex * ex + ey * ey);
    }
    for (const Beacon& b : beacons_) {
      const double dy2 = (y - b.y) * (y - b.y);
      const double half_w2 = 0.5 * b.w * b.w;
      for (size_t i = 0; i < costs.size(); ++i) {
        const double dx = x0 + i * step - b.x;
        const double e = std::sqrt(dx * dx + dy2) - b.range;
        costs[i] += half_w2 * e * e;
      }
    }
  }

 private:
  struct Beacon {
    double x, y, range, w;  // w: 1 / the standard deviation of the mean range
  };
  PositionPrior prior_;
  std::vector<Beacon> beacons_;
};

struct GridPoint {
  Vector2 p_W{0.0, 0.0};
  double cost = std::numeric_limits<double>::infinity();
};

// The best node of the grid center + step * (i, j), |i|, |j| <= half_width / step.
GridPoint Scan(const Problem& problem, const Vector2& center, double half_width, double step) {
  const int n = static_cast<int>(std::lround(half_width / step));
  const double x0 = center.x() - n * step;
  std::vector<double> costs(2 * n + 1);
  GridPoint best;
  for (int j = -n; j <= n; ++j) {
    const double y = center.y() + j * step;
    problem.Row(x0, step, y, costs);
    const auto lowest = std::min_element(costs.begin(), costs.end());
    if (*lowest < best.cost) best = {{x0 + (lowest - costs.begin()) * step, y}, *lowest};
  }
  return best;
}

// The maximum of eq. (6) by brute force: a 2 cm grid over the box [0, 10]^2, then a 0.1 mm grid
// +-3 cm around its best cell. Two refinements keep it a true reference where the likelihood is
// a long ring-shaped valley (one beacon and a loose prior), which is flat along its length to
// within a grid's rounding:
// - the best coarse node can lie far along such a valley from the optimum, and separate maxima
//   can swap their order on the coarse grid, so every coarse local minimum near the best is
//   followed down with +-3 cm windows of 2 mm, re-centred until the best node is inside, and the
//   fine grid is laid around each one that is still near the best;
// - the fine grid's best node can itself be a few tenths of a millimetre along the valley from
//   the optimum, so a last 10 um grid +-0.3 mm around it settles the optimum well below 1 mm.
GridPoint GridMaximum(const Problem& problem) {
  constexpr double kCoarse = 0.02;
  constexpr int kNodes = 501;
  std::vector<double> costs(kNodes * kNodes);
  std::vector<double> row(kNodes);
  for (int j = 0; j < kNodes; ++j) {
    problem.Row(0.0, kCoarse, j * kCoarse, row);
    std::copy(row.begin(), row.end(), costs.begin() + j * kNodes);
  }
  const double coarse_best = *std::min_element(costs.begin(), costs.end());
  std::vector<GridPoint> walked;
  for (int j = 0; j < kNodes; ++j) {
    for (int i = 0; i < kNodes; ++i) {
      const double c = costs[j * kNodes + i];
      // The coarse grid misplaces a cost by up to about 0.5 (1.4 cm / sigma)^2 per range, at
      // most 1.2 for the sharpest ranges drawn (sigma_b / sqrt(k) = 9 mm); 5 covers it.
      if (c > coarse_best + 5.0) continue;
      bool minimum = true;
      for (int dj = -1; dj <= 1 && minimum; ++dj) {
        for (int di = -1; di <= 1 && minimum; ++di) {
          const int a = i + di;
          const int b = j + dj;
          if (a >= 0 && b >= 0 && a < kNodes && b < kNodes) minimum = costs[b * kNodes + a] >= c;
        }
      }
      if (!minimum) continue;
      GridPoint point{{i * kCoarse, j * kCoarse}, c};
      for (int walk = 0; walk < 200; ++walk) {
        const GridPoint next = Scan(problem, point.p_W, 0.03, 0.002);
        const bool inside = (next.p_W - point.p_W).lpNorm<Eigen::Infinity>() < 0.03 - 1e-9;
        point = next;
        if (inside) break;
      }
      walked.push_back(point);
    }
  }
  double walked_best = std::numeric_limits<double>::infinity();
  for (const GridPoint& w : walked) walked_best = std::min(walked_best, w.cost);
  GridPoint best;
  std::vector<Vector2> scanned;
  for (const GridPoint& w : walked) {
    // The 2 mm windows misplace a cost by up to 0.5 (1.4 mm / 9 mm)^2 per range; 0.05 covers it.
    if (w.cost > walked_best + 0.05) continue;
    const bool seen = std::any_of(scanned.begin(), scanned.end(),
                                  [&](const Vector2& s) { return (s - w.p_W).norm() < 0.005; });
    if (seen) continue;
    scanned.push_back(w.p_W);
    const GridPoint fine = Scan(problem, w.p_W, 0.03, 1e-4);
    const GridPoint finest = Scan(problem, fine.p_W, 3e-4, 1e-5);
    if (finest.cost < best.cost) best = finest;
  }
  return best;
}

bool IsSymmetricPositiveDefinite(const Eigen::Matrix2d& c) {
  return c(0, 1) == c(1, 0) && c.llt().info() == Eigen::Success && c(0, 0) > 0.0 &&
         c.determinant() > 0.0;
}

TEST(MlPositionTest, EqualsTheDenseGridMaximumOfEq6) {
  // Dead-reckoning sigmas from 0.1 m (the ranges only refine it) to 3 m (two beacons' crossings
  // and rings compete, and Gauss-Newton from the dead-reckoning position alone often ends in the
  // wrong one).
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> box(0.0, 10.0);
  std::uniform_real_distribution<double> inner(1.0, 9.0);
  std::uniform_real_distribution<double> log_sigma_prior(std::log(0.1), std::log(3.0));
  std::uniform_real_distribution<double> sigma_ping(0.02, 0.2);
  std::uniform_int_distribution<int> beacon_count(1, 4);
  std::uniform_int_distribution<int> pings(1, 5);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst_distance = 0.0;
  int worst_case = -1;
  double worst_cost_excess = -std::numeric_limits<double>::infinity();
  int interior = 0;
  int unconverged = 0;
  for (int c = 0; c < 300; ++c) {
    const Vector2 p_true(inner(rng), inner(rng));
    std::vector<Vector2> beacons(beacon_count(rng));
    std::vector<int> samples(beacons.size());
    for (size_t i = 0; i < beacons.size(); ++i) {
      beacons[i] = Vector2(box(rng), box(rng));
      samples[i] = pings(rng);
    }
    MlConfig config;
    config.sigma_b = sigma_ping(rng);
    const std::vector<RangeMeasurement> ranges =
        Ping(p_true, beacons, samples, config.sigma_b, rng);
    PositionPrior prior;
    prior.sigma_x = std::exp(log_sigma_prior(rng));
    prior.sigma_y = std::exp(log_sigma_prior(rng));
    prior.p_W = p_true + Vector2(prior.sigma_x * normal(rng), prior.sigma_y * normal(rng));
    const Problem problem(prior, ranges, config.sigma_b);

    const PositionEstimate estimate = MaximumLikelihoodPosition(prior, ranges, config);
    const GridPoint grid = GridMaximum(problem);
    // The plane holds the box, so the maximum of (6) is at least the box's, wherever it lies.
    EXPECT_LE(estimate.cost, grid.cost + 1e-9) << "case " << c;
    worst_cost_excess = std::max(worst_cost_excess, estimate.cost - grid.cost);
    EXPECT_NEAR(estimate.cost, problem.Cost(estimate.p_W.x(), estimate.p_W.y()), 1e-9);
    EXPECT_TRUE(IsSymmetricPositiveDefinite(estimate.covariance)) << "case " << c;
    if (!estimate.converged) ++unconverged;
    // A grid maximum on the box's edge may stand for a maximum outside it.
    if (grid.p_W.minCoeff() < 0.03 || grid.p_W.maxCoeff() > 10.0 - 0.03) continue;
    ++interior;
    const double distance = (estimate.p_W - grid.p_W).norm();
    if (distance > worst_distance) {
      worst_distance = distance;
      worst_case = c;
    }
    EXPECT_LT(distance, 1e-3) << "case " << c << ": estimate (" << estimate.p_W.transpose()
                              << ") cost " << estimate.cost << ", grid (" << grid.p_W.transpose()
                              << ") cost " << grid.cost;
  }
  EXPECT_GE(interior, 280);
  EXPECT_EQ(unconverged, 0);
  std::printf(
      "%d of 300 grid maxima inside the box; worst distance to them %.3g m (case %d); worst "
      "cost above the grid's %.3g\n",
      interior, worst_distance, worst_case, worst_cost_excess);
}

TEST(MlPositionTest, NoiselessRangesFromThreeBeaconsGiveTheTruePosition) {
  const Vector2 p_true(3.3, 1.7);
  const std::vector<Vector2> beacons = {{0.0, 0.0}, {6.0, 0.0}, {2.0, 5.0}};
  const PositionPrior prior{p_true + Vector2(0.3, -0.4), 1.0, 1.0};  // 0.5 m off
  MlConfig config;
  config.sigma_b = 1e-4;
  const PositionEstimate estimate =
      MaximumLikelihoodPosition(prior, Exact(p_true, beacons), config);
  EXPECT_LT((estimate.p_W - p_true).norm(), 1e-6);
  EXPECT_TRUE(estimate.converged);
  // What is left of the cost is the prior's 0.5 m at sigma 1 m: 0.5 * 0.5^2.
  EXPECT_NEAR(estimate.cost, 0.125, 1e-6);
}

TEST(MlPositionTest, TwoBeaconsTakeTheCircleCrossingTheDeadReckoningFavours) {
  // Circles of 2.5 m around (0, 0) and (4, 0) cross at (2, 1.5) and (2, -1.5).
  const std::vector<Vector2> beacons = {{0.0, 0.0}, {4.0, 0.0}};
  const std::vector<RangeMeasurement> ranges = Exact({2.0, 1.5}, beacons);
  MlConfig config;
  config.sigma_b = 0.01;
  const PositionEstimate upper = MaximumLikelihoodPosition({{2.3, 1.1}, 0.5, 0.5}, ranges, config);
  EXPECT_NEAR(upper.p_W.x(), 2.0, 1e-3);
  EXPECT_NEAR(upper.p_W.y(), 1.5, 1e-3);
  const PositionEstimate lower = MaximumLikelihoodPosition({{1.7, -1.1}, 0.5, 0.5}, ranges, config);
  EXPECT_NEAR(lower.p_W.x(), 2.0, 1e-3);
  EXPECT_NEAR(lower.p_W.y(), -1.5, 1e-3);
  // A prior far from both, nearer the lower crossing: there the prior costs 4.6, at the upper 7.6.
  const PositionEstimate far = MaximumLikelihoodPosition({{-1.0, -1.0}, 1.0, 1.0}, ranges, config);
  EXPECT_NEAR(far.p_W.y(), -1.5, 0.05);
}

TEST(MlPositionTest, DeadReckoningOnTheBeaconStillFindsItsRing) {
  // Dead reckoning puts the robot on the beacon, 2 m from where the range says it is. There the
  // range has no gradient, so Gauss-Newton from the prior alone cannot move; the start on the
  // ring can. The likeliest points are 2 m from the beacon along the prior's looser axis, at
  // 2 / (1 + (sigma / sigma_loose)^2) where the two pulls balance.
  const Vector2 p_WU(4.0, 3.0);
  MlConfig config;
  config.sigma_b = 0.1;
  const double sigma = 0.1 / std::sqrt(4.0);
  for (const bool loose_x : {true, false}) {
    const PositionPrior prior{p_WU, loose_x ? 1.0 : 0.5, loose_x ? 0.5 : 1.0};
    const PositionEstimate estimate = MaximumLikelihoodPosition(prior, {{p_WU, 2.0, 4}}, config);
    const Vector2 p_UR_W = estimate.p_W - p_WU;
    EXPECT_NEAR(std::abs(p_UR_W[loose_x ? 0 : 1]), 2.0 / (1.0 + sigma * sigma), 1e-9);
    EXPECT_NEAR(p_UR_W[loose_x ? 1 : 0], 0.0, 1e-9);
    EXPECT_TRUE(estimate.converged);
  }
}

TEST(MlPositionTest, OneBeaconAlongXNarrowsOnlyX) {
  // The beacon lies along +x of the robot: its range measures x, and says nothing of y.
  const Vector2 p_true(0.0, 0.0);
  const PositionPrior prior{p_true, 0.5, 0.5};
  MlConfig config;
  config.sigma_b = 0.05;
  const PositionEstimate estimate =
      MaximumLikelihoodPosition(prior, Exact(p_true, {{5.0, 0.0}}), config);
  EXPECT_NEAR(estimate.p_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(estimate.p_W.y(), 0.0, 1e-9);
  // Along x the two informations add, 1 / 0.5^2 + 1 / 0.05^2; along y only the prior's is left.
  EXPECT_NEAR(estimate.covariance(0, 0), 1.0 / (1.0 / 0.25 + 1.0 / 0.0025), 1e-12);
  EXPECT_LT(estimate.covariance(0, 0), 0.25);
  EXPECT_NEAR(estimate.covariance(1, 1), 0.25, 1e-9);
  EXPECT_NEAR(estimate.covariance(0, 1), 0.0, 1e-12);
  EXPECT_TRUE(IsSymmetricPositiveDefinite(estimate.covariance));
}

TEST(MlPositionTest, CovarianceShrinksAsSigmaBSquaredOverK) {
  // Eight beacons evenly around the robot at 3 m, a prior too loose to matter: each beacon
  // informs its own direction with k / sigma_b^2, the eight together (n / 2) k / sigma_b^2 in
  // every direction.
  const Vector2 p_true(1.0, 2.0);
  std::vector<Vector2> beacons;
  for (int i = 0; i < 8; ++i) beacons.push_back(p_true + 3.0 * UnitVector(i * M_PI / 4 + 0.3));
  const PositionPrior prior{p_true, 100.0, 100.0};
  MlConfig config;
  config.sigma_b = 0.05;
  for (const int k : {1, 4, 16}) {
    std::vector<RangeMeasurement> ranges = Exact(p_true, beacons);
    for (RangeMeasurement& r : ranges) r.samples = k;
    const PositionEstimate estimate = MaximumLikelihoodPosition(prior, ranges, config);
    const double expected = 2.0 * 0.05 * 0.05 / (8.0 * k);
    EXPECT_NEAR(estimate.covariance(0, 0) / expected, 1.0, 1e-6) << "k " << k;
    EXPECT_NEAR(estimate.covariance(1, 1) / expected, 1.0, 1e-6) << "k " << k;
    EXPECT_NEAR(estimate.covariance(0, 1) / expected, 0.0, 1e-6) << "k " << k;
    EXPECT_TRUE(IsSymmetricPositiveDefinite(estimate.covariance));
  }
}

TEST(MlPositionTest, CovarianceIsConsistentWithTheErrors) {
  // NEES: for a consistent 2-D estimator (p - p_true)^T C^-1 (p - p_true) is chi-squared with 2
  // degrees of freedom, of mean 2 (over 500 trials its mean has a standard error of 0.09).
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> box(0.0, 10.0);
  std::uniform_real_distribution<double> inner(2.0, 8.0);
  std::uniform_real_distribution<double> sigma_prior(0.1, 0.3);
  std::uniform_int_distribution<int> beacon_count(1, 4);
  std::uniform_int_distribution<int> pings(1, 5);
  std::normal_distribution<double> normal(0.0, 1.0);
  MlConfig config;
  config.sigma_b = 0.05;
  double sum = 0.0;
  constexpr int kTrials = 500;
  for (int t = 0; t < kTrials; ++t) {
    const Vector2 p_true(inner(rng), inner(rng));
    std::vector<Vector2> beacons(beacon_count(rng));
    std::vector<int> samples(beacons.size());
    for (size_t i = 0; i < beacons.size(); ++i) {
      do {
        beacons[i] = Vector2(box(rng), box(rng));
      } while ((beacons[i] - p_true).norm() < 1.0);
      samples[i] = pings(rng);
    }
    PositionPrior prior;
    prior.sigma_x = sigma_prior(rng);
    prior.sigma_y = sigma_prior(rng);
    prior.p_W = p_true + Vector2(prior.sigma_x * normal(rng), prior.sigma_y * normal(rng));
    const PositionEstimate estimate = MaximumLikelihoodPosition(
        prior, Ping(p_true, beacons, samples, config.sigma_b, rng), config);
    const Vector2 error = estimate.p_W - p_true;
    sum += error.dot(estimate.covariance.inverse() * error);
  }
  const double nees = sum / kTrials;
  EXPECT_GE(nees, 1.7);
  EXPECT_LE(nees, 2.3);
  std::printf("mean NEES over %d trials %.3f\n", kTrials, nees);
}

TEST(MlPositionTest, CostIsTheNegativeLogOfEq6UpToItsConstant) {
  const PositionPrior prior{{1.0, -2.0}, 0.3, 0.7};
  const std::vector<RangeMeasurement> ranges = {{{4.0, 1.0}, 4.2, 3}, {{-1.0, 0.5}, 2.9, 1}};
  MlConfig config;
  config.sigma_b = 0.4;
  auto normal = [](double e, double sigma) {
    return std::exp(-0.5 * e * e / (sigma * sigma)) / (std::sqrt(2.0 * M_PI) * sigma);
  };
  const Vector2 p_W(1.4, -1.1);
  double likelihood = normal(p_W.x() - 1.0, 0.3) * normal(p_W.y() + 2.0, 0.7);
  double constant = std::log(2.0 * M_PI * 0.3 * 0.7);
  for (const RangeMeasurement& r : ranges) {
    const double sigma = 0.4 / std::sqrt(r.samples);
    likelihood *= normal((p_W - r.p_WU).norm() - r.range, sigma);
    constant += std::log(std::sqrt(2.0 * M_PI) * sigma);
  }
  EXPECT_NEAR(NegativeLogLikelihood(p_W, prior, ranges, config), -std::log(likelihood) - constant,
              1e-12);
}

TEST(MlPositionTest, WithoutRangesTheEstimateIsThePrior) {
  const PositionEstimate estimate = MaximumLikelihoodPosition({{1.5, -0.5}, 0.2, 0.4}, {}, {});
  EXPECT_EQ(estimate.p_W, Vector2(1.5, -0.5));
  EXPECT_DOUBLE_EQ(estimate.covariance(0, 0), 0.04);
  EXPECT_DOUBLE_EQ(estimate.covariance(1, 1), 0.16);
  EXPECT_EQ(estimate.covariance(0, 1), 0.0);
  EXPECT_EQ(estimate.cost, 0.0);
  EXPECT_TRUE(estimate.converged);
}

TEST(MlPositionTest, InvalidInputNamesTheFieldAndItsValue) {
  using test::InputErrorOf;
  const PositionPrior prior{{0.0, 0.0}, 0.5, 0.5};
  const std::vector<RangeMeasurement> ranges = {
      {{3.0, 0.0}, 3.0, 2}, {{0.0, 4.0}, 4.0, 1}, {{3.0, 4.0}, 5.0, 1}};
  const MlConfig config;
  auto with_config = [&](MlConfig c) {
    return InputErrorOf([&] { MaximumLikelihoodPosition(prior, ranges, c); });
  };
  auto with_prior = [&](PositionPrior p) {
    return InputErrorOf([&] { MaximumLikelihoodPosition(p, ranges, config); });
  };
  auto with_range = [&](int i, RangeMeasurement r) {
    std::vector<RangeMeasurement> bad = ranges;
    bad[i] = r;
    return InputErrorOf([&] { MaximumLikelihoodPosition(prior, bad, config); });
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  EXPECT_THAT(with_config({-0.1, 100, 1e-9}), HasSubstr("sigma_b is -0.1 m"));
  EXPECT_THAT(with_config({0.0, 100, 1e-9}), HasSubstr("sigma_b is 0 m"));
  EXPECT_THAT(with_config({nan, 100, 1e-9}), HasSubstr("sigma_b is nan m"));
  EXPECT_THAT(with_config({0.02, 0, 1e-9}), HasSubstr("max_iterations is 0"));
  EXPECT_THAT(with_config({0.02, 100, 0.0}), HasSubstr("tolerance is 0 m"));
  EXPECT_THAT(with_config({0.02, 100, inf}), HasSubstr("tolerance is inf m"));
  EXPECT_THAT(with_prior({{0.0, 0.0}, -1.0, 0.5}), HasSubstr("prior sigma_x is -1 m"));
  EXPECT_THAT(with_prior({{0.0, 0.0}, 0.5, 0.0}), HasSubstr("prior sigma_y is 0 m"));
  EXPECT_THAT(with_prior({{0.0, 0.0}, 0.5, inf}), HasSubstr("prior sigma_y is inf m"));
  EXPECT_THAT(with_prior({{nan, 1.0}, 0.5, 0.5}), HasSubstr("prior p_W is (nan, 1) m"));
  EXPECT_THAT(with_prior({}), HasSubstr("prior sigma_x is 0 m"));
  EXPECT_THAT(with_range(0, {{3.0, 0.0}, 3.0, 0}), HasSubstr("range 1 of 3 has samples 0 (>= 1)"));
  EXPECT_THAT(with_range(1, {{0.0, 4.0}, -0.5, 1}), HasSubstr("range 2 of 3 has range -0.5 m"));
  EXPECT_THAT(with_range(2, {{3.0, 4.0}, nan, 1}), HasSubstr("range 3 of 3 has range nan m"));
  EXPECT_THAT(with_range(2, {{3.0, -inf}, 5.0, 1}), HasSubstr("range 3 of 3 has p_WU (3, -inf) m"));
  auto at_point = [&](Vector2 p_W, MlConfig c) {
    return InputErrorOf([&] { NegativeLogLikelihood(p_W, prior, ranges, c); });
  };
  EXPECT_THAT(at_point({inf, 0.0}, config), HasSubstr("p_W is (inf, 0) m"));
  EXPECT_THAT(at_point({0.0, 0.0}, {0.0, 1, 1}), HasSubstr("sigma_b is 0 m"));
}

}  // namespace
}  // namespace vantage::localization
