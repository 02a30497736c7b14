#pragma once

/// @file
/// Run metrics shared by both scheduling policies and the simulator: the paper's
/// objective (mean evaluation over targets and time, each target counted once, by its best
/// observing camera, and only while it is in the region), time at or above the threshold, time
/// unobserved, the longest gap in a target's view, the delay from a target's entry to its first
/// observation, distance and energy per robot, the spread of energy use across the team, and
/// handoffs.

#include <vector>

namespace vantage {

/// What happened during one step of a run.
struct MetricsSample {
  double dt = 0.0;                    ///< step length (s). > 0.
  std::vector<double> target_value;   ///< per target: E of its best observing camera, 0 if none
  std::vector<bool> target_observed;  ///< per target: whether any camera observed it
  /// per target: whether it is in the region; empty means every target is. Absent targets
  /// count nowhere.
  std::vector<bool> target_present;
  std::vector<double> robot_distance;  ///< per robot: distance moved in the step (m)
  std::vector<double> robot_energy;    ///< per robot: energy drawn in the step (J)
  int handoffs = 0;                    ///< targets that changed observer in the step
  /// per target: a handoff is in progress, made while the old camera still saw the target
  /// (E >= kGapLevel) and open until the new camera sees it (E >= kGapLevel from there), the
  /// target changes hands again or leaves; empty means none is.
  std::vector<bool> target_in_handoff;
};

/// E below which a present target counts as not watched in MetricsTotals::longest_gap.
constexpr double kGapLevel = 0.1;

/// Running totals. Plain value; start from MakeTotals and fold samples in with Accumulate.
struct MetricsTotals {
  double threshold = 0.5;  ///< the "good view" level, in [0, 1]
  /// The longest handoff gap (s) that does not count as a broken handoff: the scheduling period,
  /// within which a decision can put things right. > 0.
  double handoff_allowance = 1.0;
  double duration = 0.0;                ///< time covered (s)
  std::vector<double> value_integral;   ///< per target: integral of E over time (s)
  std::vector<double> time_above;       ///< per target: time with E >= threshold (s)
  std::vector<double> time_unobserved;  ///< per target: present time with no camera on it (s)
  std::vector<double> time_present;     ///< per target: time in the region (s)
  std::vector<double> gap;              ///< per target: present time with E < kGapLevel so far (s)
  std::vector<double> longest_gap;      ///< per target: longest such stretch (s)
  /// per target: time with E < kGapLevel so far during the open handoff (s)
  std::vector<double> handoff_gap;
  std::vector<double> longest_handoff_gap;  ///< per target: longest such stretch (s)
  /// handoff gaps that grew longer than handoff_allowance: handoffs broken before made
  int broken_handoffs = 0;
  std::vector<double> entered;         ///< per target: first time present (s), NaN before
  std::vector<double> first_observed;  ///< per target: first time observed (s), NaN before
  std::vector<double> distance;        ///< per robot: distance moved (m)
  std::vector<double> energy;          ///< per robot: energy drawn (J)
  int handoffs = 0;                    ///< total handoffs
};

/// Empty totals for `targets` targets and `robots` robots; `handoff_allowance` (s) as in
/// MetricsTotals.
MetricsTotals MakeTotals(int targets, int robots, double threshold, double handoff_allowance);

/// Folds one sample into the totals.
/// @throws InputError when the sample's sizes differ from the totals' or dt is not > 0.
MetricsTotals Accumulate(MetricsTotals totals, const MetricsSample& sample);

/// The summary of a run.
struct MetricsSummary {
  double duration = 0.0;  ///< s
  /// mean of E over targets and the time each is present, [0, 1]
  double mean_evaluation = 0.0;
  std::vector<double> target_mean;      ///< per target mean E over its present time (0 if never)
  std::vector<double> fraction_above;   ///< per target fraction of present time with E >= threshold
  std::vector<double> time_unobserved;  ///< per target, while present (s)
  std::vector<double> time_present;     ///< per target (s)
  std::vector<double> longest_gap;      ///< per target: longest stretch with E < kGapLevel (s)
  /// per target: longest stretch with E < kGapLevel during a handoff made while the old camera
  /// still saw it (s): what make-before-break is to keep short
  std::vector<double> longest_handoff_gap;
  int broken_handoffs = 0;  ///< handoff gaps longer than the allowance (one period)
  /// per target: time from its entry to its first observation (s); NaN when never observed
  std::vector<double> first_observation_delay;
  std::vector<double> distance;       ///< per robot (m)
  std::vector<double> energy;         ///< per robot (J)
  double total_distance = 0.0;        ///< m
  double total_energy = 0.0;          ///< J
  double energy_max_over_mean = 0.0;  ///< 1 when every robot used the same energy
  double energy_gini = 0.0;           ///< Gini coefficient of energy use, [0, 1)
  int handoffs = 0;                   ///< total handoffs
};

/// Summarises totals (means over the present time; 0 where it is 0).
MetricsSummary Summarize(const MetricsTotals& totals);

/// The Gini coefficient of non-negative values: 0 when all are equal, up to (n-1)/n when one
/// holds everything; 0 for an empty or all-zero list.
double Gini(const std::vector<double>& values);

}  // namespace vantage
