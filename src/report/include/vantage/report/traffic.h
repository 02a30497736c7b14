#pragma once

/// @file
/// What the messages of a run spread over processes cost (a team over DDS, team/nodes.h): how
/// many each topic carried and how long they took, per process and summed over the team, for
/// summary.json.

#include <map>
#include <string>
#include <vector>

namespace vantage::report {

/// Delivery times in logarithmic bins of 1/100 decade (2.3 % wide) from 1 us up: quantiles
/// within 2.3 % at a fixed size whatever the count, and histograms of several processes merge
/// exactly. Plain copyable value.
class LatencyHistogram {
 public:
  /// Bins per decade of time: more resolve quantiles finer and hold more bins.
  static constexpr int kBinsPerDecade = 100;

  /// Counts one delivery time (s); times below 1 us count in the first bin, negative ones (clocks
  /// of two machines apart) too.
  void Add(double seconds);
  /// Adds another histogram's counts.
  void Merge(const LatencyHistogram& other);
  /// Adds `count` times to bin `bin` (as bins() gives them), the largest being `max_seconds`.
  void AddBin(int bin, long count, double max_seconds);

  long count() const { return count_; }
  /// The time (s) below which a fraction `q` in [0, 1] of the counted times lie (nearest rank),
  /// as its bin's geometric centre, the largest never above max(); NaN when nothing is counted.
  double Quantile(double q) const;
  double max() const { return max_; }  ///< the largest time counted (s); 0 if none
  const std::map<int, long>& bins() const { return bins_; }  ///< bin index -> count

 private:
  std::map<int, long> bins_;
  long count_ = 0;
  double max_ = 0.0;
};

/// One topic as one process saw it. Plain value.
struct TopicTraffic {
  std::string topic;  ///< e.g. "rt/vantage/observations"
  long written = 0;   ///< samples this process wrote
  long received = 0;  ///< samples it took
  /// Free-running (wall clock): samples that came after the step they were for had moved on,
  /// and were dropped.
  long late = 0;
  /// Free-running: times a sample a step needed (a robot's observations or command, a world
  /// state) had not come by the step's deadline; the step went on without it.
  long missing = 0;
  LatencyHistogram latency;  ///< of those taken: from the writer's write to the take (s)
};

/// One process's traffic. Plain value.
struct NodeTraffic {
  std::string node;                  ///< "leader", "world", "robot 3"
  double wall_s = 0.0;               ///< how long it exchanged messages (s, wall clock)
  std::vector<TopicTraffic> topics;  ///< one per topic, by name
};

/// `traffic` with every topic's entries of the same name summed (counts added, histograms merged),
/// ordered by topic name.
std::vector<TopicTraffic> MergeTopics(const std::vector<TopicTraffic>& traffic);

}  // namespace vantage::report
