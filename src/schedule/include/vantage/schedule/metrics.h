#pragma once

/// @file
/// Run metrics shared by both scheduling policies and the simulator: the paper's
/// objective (mean evaluation over targets and time, each target counted once, by its best
/// observing camera), time at or above the threshold, time unobserved, distance and energy per
/// robot, the spread of energy use across the team, and handoffs.

#include <vector>

namespace vantage {

/// What happened during one step of a run.
struct MetricsSample {
  double dt = 0.0;                     ///< step length (s). > 0.
  std::vector<double> target_value;    ///< per target: E of its best observing camera, 0 if none
  std::vector<bool> target_observed;   ///< per target: whether any camera observed it
  std::vector<double> robot_distance;  ///< per robot: distance moved in the step (m)
  std::vector<double> robot_energy;    ///< per robot: energy drawn in the step (J)
  int handoffs = 0;                    ///< targets that changed observer in the step
};

/// Running totals. Plain value; start from MakeTotals and fold samples in with Accumulate.
struct MetricsTotals {
  double threshold = 0.5;               ///< the "good view" level, in [0, 1]
  double duration = 0.0;                ///< time covered (s)
  std::vector<double> value_integral;   ///< per target: integral of E over time (s)
  std::vector<double> time_above;       ///< per target: time with E >= threshold (s)
  std::vector<double> time_unobserved;  ///< per target: time with no camera on it (s)
  std::vector<double> distance;         ///< per robot: distance moved (m)
  std::vector<double> energy;           ///< per robot: energy drawn (J)
  int handoffs = 0;                     ///< total handoffs
};

/// Empty totals for `targets` targets and `robots` robots.
MetricsTotals MakeTotals(int targets, int robots, double threshold);

/// Folds one sample into the totals.
/// @throws InputError when the sample's sizes differ from the totals' or dt is not > 0.
MetricsTotals Accumulate(MetricsTotals totals, const MetricsSample& sample);

/// The summary of a run.
struct MetricsSummary {
  double duration = 0.0;                ///< s
  double mean_evaluation = 0.0;         ///< mean over targets and time of E, [0, 1]
  std::vector<double> target_mean;      ///< per target mean E over time
  std::vector<double> fraction_above;   ///< per target fraction of time with E >= threshold
  std::vector<double> time_unobserved;  ///< per target (s)
  std::vector<double> distance;         ///< per robot (m)
  std::vector<double> energy;           ///< per robot (J)
  double total_distance = 0.0;          ///< m
  double total_energy = 0.0;            ///< J
  double energy_max_over_mean = 0.0;    ///< 1 when every robot used the same energy
  double energy_gini = 0.0;             ///< Gini coefficient of energy use, [0, 1)
  int handoffs = 0;                     ///< total handoffs
};

/// Summarises totals (means over the duration; 0 where the duration is 0).
MetricsSummary Summarize(const MetricsTotals& totals);

/// The Gini coefficient of non-negative values: 0 when all are equal, up to (n-1)/n when one
/// holds everything; 0 for an empty or all-zero list.
double Gini(const std::vector<double>& values);

}  // namespace vantage
