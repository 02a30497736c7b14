#include "vantage/schedule/metrics.h"

#include <gtest/gtest.h>

#include "vantage/core/error.h"

namespace vantage {
namespace {

TEST(GiniTest, KnownValues) {
  EXPECT_DOUBLE_EQ(Gini({}), 0.0);
  EXPECT_DOUBLE_EQ(Gini({0.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(Gini({3.0, 3.0, 3.0}), 0.0);
  EXPECT_DOUBLE_EQ(Gini({0.0, 0.0, 0.0, 8.0}), 0.75);  // one holds all: (n - 1) / n
  EXPECT_NEAR(Gini({1.0, 2.0, 3.0}), 2.0 / 9.0, 1e-15);
}

TEST(MetricsTest, AccumulatesTheObjectiveAndTheEnergySpread) {
  MetricsTotals totals = MakeTotals(2, 2, 0.5, 1.0);
  MetricsSample a;
  a.dt = 1.0;
  a.target_value = {1.0, 0.2};
  a.target_observed = {true, true};
  a.robot_distance = {2.0, 0.0};
  a.robot_energy = {30.0, 10.0};
  a.handoffs = 1;
  MetricsSample b = a;
  b.dt = 3.0;
  b.target_value = {0.6, 0.0};
  b.target_observed = {true, false};
  b.robot_energy = {0.0, 0.0};
  b.handoffs = 0;
  totals = Accumulate(Accumulate(totals, a), b);
  const MetricsSummary s = Summarize(totals);
  EXPECT_DOUBLE_EQ(s.duration, 4.0);
  EXPECT_NEAR(s.target_mean[0], (1.0 + 1.8) / 4.0, 1e-15);
  EXPECT_NEAR(s.target_mean[1], 0.2 / 4.0, 1e-15);
  EXPECT_NEAR(s.mean_evaluation, (0.7 + 0.05) / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.fraction_above[0], 1.0);
  EXPECT_DOUBLE_EQ(s.fraction_above[1], 0.0);
  EXPECT_DOUBLE_EQ(s.time_unobserved[1], 3.0);
  EXPECT_DOUBLE_EQ(s.total_distance, 4.0);
  EXPECT_DOUBLE_EQ(s.total_energy, 40.0);
  EXPECT_DOUBLE_EQ(s.energy_max_over_mean, 1.5);
  EXPECT_DOUBLE_EQ(s.energy_gini, 0.25);
  EXPECT_EQ(s.handoffs, 1);
}

TEST(MetricsTest, CountsATargetOnlyWhilePresent) {
  // Target 1 enters at t = 1 s, is unseen for 2 s, seen at E = 0.8 for 1 s and leaves at 4 s.
  MetricsTotals totals = MakeTotals(2, 0, 0.5, 1.0);
  auto sample = [](bool present, double value) {
    MetricsSample s;
    s.dt = 1.0;
    s.target_value = {1.0, value};
    s.target_observed = {true, value > 0.0};
    s.target_present = {true, present};
    return s;
  };
  for (const MetricsSample& s : {sample(false, 0.0), sample(true, 0.0), sample(true, 0.05),
                                 sample(true, 0.8), sample(false, 0.0), sample(false, 0.0)}) {
    totals = Accumulate(totals, s);
  }
  const MetricsSummary s = Summarize(totals);
  EXPECT_DOUBLE_EQ(s.time_present[1], 3.0);
  EXPECT_DOUBLE_EQ(s.target_mean[1], (0.05 + 0.8) / 3.0);
  EXPECT_DOUBLE_EQ(s.time_unobserved[1], 1.0);
  EXPECT_DOUBLE_EQ(s.longest_gap[1], 2.0);  // E < 0.1 from its entry until it is seen well
  EXPECT_DOUBLE_EQ(s.first_observation_delay[1], 1.0);
  EXPECT_DOUBLE_EQ(s.first_observation_delay[0], 0.0);
  // Weighted by presence: 6 s of target 0 at 1, 3 s of target 1.
  EXPECT_DOUBLE_EQ(s.mean_evaluation, (6.0 + 0.85) / 9.0);
}

// A handoff gap is E < 0.1 while a handoff is open; it is broken once it outlasts the
// allowance, counted once however long it goes on.
TEST(MetricsTest, MeasuresHandoffGapsAndCountsTheBrokenOnes) {
  MetricsTotals totals = MakeTotals(2, 0, 0.5, 1.0);
  auto sample = [](double value, bool in_handoff) {
    MetricsSample s;
    s.dt = 0.5;
    s.target_value = {value, 0.0};
    s.target_observed = {value > 0.0, false};
    s.target_in_handoff = {in_handoff, false};
    return s;
  };
  // Target 0: a 1 s gap in a handoff (within the allowance), a view, then a 2 s gap in another.
  // Target 1 is never seen and never handed over: a gap, but no handoff gap.
  for (const MetricsSample& s :
       {sample(0.8, true), sample(0.0, true), sample(0.05, true), sample(0.6, true),
        sample(0.0, false), sample(0.0, true), sample(0.0, true), sample(0.0, true),
        sample(0.0, true), sample(0.7, true)}) {
    totals = Accumulate(totals, s);
  }
  const MetricsSummary s = Summarize(totals);
  EXPECT_DOUBLE_EQ(s.longest_handoff_gap[0], 2.0);
  EXPECT_DOUBLE_EQ(s.longest_gap[0], 2.5);  // the gap began before the handoff did
  EXPECT_DOUBLE_EQ(s.longest_handoff_gap[1], 0.0);
  EXPECT_DOUBLE_EQ(s.longest_gap[1], 5.0);
  EXPECT_EQ(s.broken_handoffs, 1);
  EXPECT_THROW(MakeTotals(1, 0, 0.5, 0.0), InputError);
  MetricsSample wrong = sample(0.5, true);
  wrong.target_in_handoff = {true};
  EXPECT_THROW(Accumulate(MakeTotals(2, 0, 0.5, 1.0), wrong), InputError);
}

TEST(MetricsTest, RejectsMismatchedSamples) {
  MetricsSample s;
  s.dt = 1.0;
  s.target_value = {1.0};
  s.target_observed = {true};
  EXPECT_THROW(Accumulate(MakeTotals(2, 0, 0.5, 1.0), s), InputError);
  s.dt = 0.0;
  EXPECT_THROW(Accumulate(MakeTotals(1, 0, 0.5, 1.0), s), InputError);
}

}  // namespace
}  // namespace vantage
