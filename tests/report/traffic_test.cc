// The latency histogram's quantiles against exact ones on seeded samples, merging, and the
// per-topic sums summary.json's `team` is built from.

#include "vantage/report/traffic.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace vantage::report {
namespace {

// Exact nearest-rank quantile of `v`.
double Exact(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t rank = std::max<size_t>(1, static_cast<size_t>(std::ceil(q * v.size())));
  return v[rank - 1];
}

TEST(LatencyHistogram, QuantilesAreWithinOneBinOfTheExactOnes) {
  std::mt19937 rng(7);
  // Log-normal around 0.3 ms with a tail to tens of ms, as loopback deliveries are.
  std::lognormal_distribution<double> latency(std::log(3e-4), 1.2);
  std::vector<double> samples;
  LatencyHistogram h;
  for (int k = 0; k < 20000; ++k) {
    samples.push_back(latency(rng));
    h.Add(samples.back());
  }
  EXPECT_EQ(h.count(), 20000);
  EXPECT_EQ(h.max(), *std::max_element(samples.begin(), samples.end()));
  const double bin = std::pow(10.0, 1.0 / LatencyHistogram::kBinsPerDecade);  // 1.023
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = Exact(samples, q);
    EXPECT_LE(h.Quantile(q), exact * bin) << q;
    EXPECT_GE(h.Quantile(q), exact / bin) << q;
  }
  EXPECT_EQ(h.Quantile(1.0), std::min(h.max(), h.Quantile(1.0)));
}

TEST(LatencyHistogram, MergingEqualsCountingEverythingInOne) {
  std::mt19937 rng(11);
  std::exponential_distribution<double> latency(1e3);
  LatencyHistogram a, b, all;
  for (int k = 0; k < 3000; ++k) {
    const double t = latency(rng);
    (k % 3 == 0 ? a : b).Add(t);
    all.Add(t);
  }
  LatencyHistogram merged = a;
  merged.Merge(b);
  EXPECT_EQ(merged.bins(), all.bins());
  EXPECT_EQ(merged.count(), all.count());
  EXPECT_EQ(merged.max(), all.max());
  // Rebuilt from its bins, as the wire carries it.
  LatencyHistogram rebuilt;
  for (const auto& [bin, n] : all.bins()) rebuilt.AddBin(bin, n, all.max());
  EXPECT_EQ(rebuilt.Quantile(0.99), all.Quantile(0.99));
}

TEST(LatencyHistogram, EmptyHasNoQuantileAndTinyOrNegativeTimesCountInTheFirstBin) {
  LatencyHistogram h;
  EXPECT_TRUE(std::isnan(h.Quantile(0.5)));
  h.Add(-2e-3);  // two machines' clocks apart
  h.Add(1e-9);
  EXPECT_EQ(h.count(), 2);
  ASSERT_EQ(h.bins().size(), 1u);
  EXPECT_EQ(h.bins().begin()->first, 0);
}

TEST(MergeTopics, SumsEachTopicOverTheProcesses) {
  TopicTraffic plan_leader{"rt/vantage/plan", 10, 0, 0, 0, {}};
  TopicTraffic plan_robot{"rt/vantage/plan", 0, 10, 0, 0, {}};
  plan_robot.latency.Add(1e-3);
  TopicTraffic world{"rt/vantage/world", 11, 0, 0, 0, {}};
  const std::vector<TopicTraffic> merged = MergeTopics({world, plan_leader, plan_robot});
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].topic, "rt/vantage/plan");
  EXPECT_EQ(merged[0].written, 10);
  EXPECT_EQ(merged[0].received, 10);
  EXPECT_EQ(merged[0].latency.count(), 1);
  EXPECT_EQ(merged[1].written, 11);
  TopicTraffic late_robot{"rt/vantage/plan", 0, 9, 2, 1, {}};
  EXPECT_EQ(MergeTopics({plan_robot, late_robot})[0].late, 2);
  EXPECT_EQ(MergeTopics({plan_robot, late_robot})[0].missing, 1);
}

}  // namespace
}  // namespace vantage::report
