#include "vantage/report/traffic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::report {
namespace {

constexpr double kFirstBin = 1e-6;  // s: the lower edge of bin 0

}  // namespace

void LatencyHistogram::Add(double seconds) {
  int bin = 0;
  if (seconds > kFirstBin) {
    bin = static_cast<int>(std::floor(kBinsPerDecade * std::log10(seconds / kFirstBin)));
  }
  ++bins_[bin];
  ++count_;
  max_ = std::max(max_, seconds);
}

void LatencyHistogram::AddBin(int bin, long count, double max_seconds) {
  if (count <= 0) return;
  bins_[std::max(bin, 0)] += count;
  count_ += count;
  max_ = std::max(max_, max_seconds);
}

void LatencyHistogram::Merge(const LatencyHistogram& other) {
  for (const auto& [bin, n] : other.bins_) bins_[bin] += n;
  count_ += other.count_;
  max_ = std::max(max_, other.max_);
}

double LatencyHistogram::Quantile(double q) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const long rank = std::max(1L, static_cast<long>(std::ceil(std::clamp(q, 0.0, 1.0) * count_)));
  long seen = 0;
  for (const auto& [bin, n] : bins_) {
    seen += n;
    if (seen >= rank) {
      const double centre = kFirstBin * std::pow(10.0, (bin + 0.5) / kBinsPerDecade);
      return std::min(centre, max_);
    }
  }
  return max_;
}

std::vector<TopicTraffic> MergeTopics(const std::vector<TopicTraffic>& traffic) {
  std::map<std::string, TopicTraffic> by_name;
  for (const TopicTraffic& t : traffic) {
    TopicTraffic& sum = by_name[t.topic];
    sum.topic = t.topic;
    sum.written += t.written;
    sum.received += t.received;
    sum.late += t.late;
    sum.missing += t.missing;
    sum.latency.Merge(t.latency);
  }
  std::vector<TopicTraffic> out;
  for (auto& [name, t] : by_name) out.push_back(std::move(t));
  return out;
}

}  // namespace vantage::report
