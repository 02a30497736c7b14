#include "vantage/schedule/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vantage/core/error.h"

namespace vantage {

MetricsTotals MakeTotals(int targets, int robots, double threshold, double handoff_allowance) {
  VANTAGE_THROW_UNLESS(std::isfinite(handoff_allowance) && handoff_allowance > 0.0,
                       "metrics handoff allowance is " << handoff_allowance << " s, not > 0");
  MetricsTotals t;
  t.threshold = threshold;
  t.handoff_allowance = handoff_allowance;
  t.handoff_gap.assign(targets, 0.0);
  t.longest_handoff_gap.assign(targets, 0.0);
  t.value_integral.assign(targets, 0.0);
  t.time_above.assign(targets, 0.0);
  t.time_unobserved.assign(targets, 0.0);
  t.time_present.assign(targets, 0.0);
  t.gap.assign(targets, 0.0);
  t.longest_gap.assign(targets, 0.0);
  t.entered.assign(targets, std::nan(""));
  t.first_observed.assign(targets, std::nan(""));
  t.distance.assign(robots, 0.0);
  t.energy.assign(robots, 0.0);
  return t;
}

MetricsTotals Accumulate(MetricsTotals totals, const MetricsSample& s) {
  VANTAGE_THROW_UNLESS(std::isfinite(s.dt) && s.dt > 0.0, "metrics sample dt is " << s.dt);
  VANTAGE_THROW_UNLESS(s.target_value.size() == totals.value_integral.size() &&
                           s.target_observed.size() == totals.value_integral.size(),
                       "metrics sample has " << s.target_value.size() << " targets, expected "
                                             << totals.value_integral.size());
  VANTAGE_THROW_UNLESS(s.robot_distance.size() == totals.distance.size() &&
                           s.robot_energy.size() == totals.distance.size(),
                       "metrics sample has " << s.robot_distance.size() << " robots, expected "
                                             << totals.distance.size());
  VANTAGE_THROW_UNLESS(s.target_present.empty() || s.target_present.size() == s.target_value.size(),
                       "metrics sample has presence for " << s.target_present.size()
                                                          << " targets, expected "
                                                          << s.target_value.size());
  VANTAGE_THROW_UNLESS(
      s.target_in_handoff.empty() || s.target_in_handoff.size() == s.target_value.size(),
      "metrics sample has handoffs for " << s.target_in_handoff.size() << " targets, expected "
                                         << s.target_value.size());
  const double start = totals.duration;
  totals.duration += s.dt;
  for (size_t k = 0; k < s.target_value.size(); ++k) {
    if (!s.target_present.empty() && !s.target_present[k]) {
      totals.gap[k] = 0.0;
      totals.handoff_gap[k] = 0.0;
      continue;
    }
    if (std::isnan(totals.entered[k])) totals.entered[k] = start;
    totals.time_present[k] += s.dt;
    totals.value_integral[k] += s.target_value[k] * s.dt;
    if (s.target_value[k] >= totals.threshold) totals.time_above[k] += s.dt;
    if (!s.target_observed[k]) totals.time_unobserved[k] += s.dt;
    if (s.target_observed[k] && std::isnan(totals.first_observed[k])) {
      totals.first_observed[k] = start;
    }
    totals.gap[k] = s.target_value[k] < kGapLevel ? totals.gap[k] + s.dt : 0.0;
    totals.longest_gap[k] = std::max(totals.longest_gap[k], totals.gap[k]);
    const bool in_handoff = !s.target_in_handoff.empty() && s.target_in_handoff[k];
    const double handoff_gap =
        in_handoff && s.target_value[k] < kGapLevel ? totals.handoff_gap[k] + s.dt : 0.0;
    // Counted once, as the gap grows past the allowance.
    if (totals.handoff_gap[k] <= totals.handoff_allowance &&
        handoff_gap > totals.handoff_allowance) {
      ++totals.broken_handoffs;
    }
    totals.handoff_gap[k] = handoff_gap;
    totals.longest_handoff_gap[k] = std::max(totals.longest_handoff_gap[k], handoff_gap);
  }
  for (size_t r = 0; r < s.robot_distance.size(); ++r) {
    totals.distance[r] += s.robot_distance[r];
    totals.energy[r] += s.robot_energy[r];
  }
  totals.handoffs += s.handoffs;
  return totals;
}

double Gini(const std::vector<double>& values) {
  // Mean absolute difference over twice the mean, from the sorted values.
  if (values.empty()) return 0.0;
  std::vector<double> v = values;
  std::sort(v.begin(), v.end());
  const double sum = std::accumulate(v.begin(), v.end(), 0.0);
  if (sum <= 0.0) return 0.0;
  const double n = static_cast<double>(v.size());
  double weighted = 0.0;
  for (size_t i = 0; i < v.size(); ++i) weighted += (2.0 * (i + 1) - n - 1.0) * v[i];
  return weighted / (n * sum);
}

MetricsSummary Summarize(const MetricsTotals& t) {
  MetricsSummary s;
  s.duration = t.duration;
  s.distance = t.distance;
  s.energy = t.energy;
  s.time_unobserved = t.time_unobserved;
  s.handoffs = t.handoffs;
  s.time_present = t.time_present;
  s.longest_gap = t.longest_gap;
  s.longest_handoff_gap = t.longest_handoff_gap;
  s.broken_handoffs = t.broken_handoffs;
  double integral = 0.0;
  double present = 0.0;
  for (size_t k = 0; k < t.value_integral.size(); ++k) {
    const double scale = t.time_present[k] > 0.0 ? 1.0 / t.time_present[k] : 0.0;
    s.target_mean.push_back(t.value_integral[k] * scale);
    s.fraction_above.push_back(t.time_above[k] * scale);
    s.first_observation_delay.push_back(t.first_observed[k] - t.entered[k]);
    integral += t.value_integral[k];
    present += t.time_present[k];
  }
  // Each target weighs by the time it is present, so a target that stays briefly counts briefly.
  if (present > 0.0) s.mean_evaluation = integral / present;
  s.total_distance = std::accumulate(t.distance.begin(), t.distance.end(), 0.0);
  s.total_energy = std::accumulate(t.energy.begin(), t.energy.end(), 0.0);
  if (!t.energy.empty() && s.total_energy > 0.0) {
    const double mean = s.total_energy / static_cast<double>(t.energy.size());
    s.energy_max_over_mean = *std::max_element(t.energy.begin(), t.energy.end()) / mean;
  }
  s.energy_gini = Gini(t.energy);
  return s;
}

}  // namespace vantage
