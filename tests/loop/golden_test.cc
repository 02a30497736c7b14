// The closed loop against recorded runs: timeline.csv and events.csv of every bundled scenario,
// from images and as an oracle, byte for byte as the loop wrote them before it became a library
// (tests/data/golden/README.md). A change that means to change behaviour re-records them with
// scripts/record_golden.sh and says why in its commit.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "vantage/io/scenario_io.h"
#include "vantage/report/run_report.h"

namespace vantage::report {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first line where two texts differ, for a readable failure.
std::string FirstDifference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(sa, la));
    const bool more_b = static_cast<bool>(std::getline(sb, lb));
    if (!more_a && !more_b) return "none";
    if (la != lb || more_a != more_b) {
      return "line " + std::to_string(line) + ":\n  recorded: " + la + "\n  now:      " + lb;
    }
  }
}

struct GoldenRun {
  const char* scenario;
  Policy policy;
  bool oracle;
  const char* folder;
};

void PrintTo(const GoldenRun& run, std::ostream* os) { *os << run.folder; }

class GoldenTest : public ::testing::TestWithParam<GoldenRun> {};

TEST_P(GoldenTest, TimelineAndEventsAreUnchanged) {
  const GoldenRun& run = GetParam();
  const Scenario scenario =
      LoadScenario(std::string(VANTAGE_SOURCE_DIR "/data/scenarios/") + run.scenario + ".yaml");
  SimulationOptions options;
  options.out = (fs::temp_directory_path() /
                 ("vantage_golden_" + std::string(run.folder) + "_" + std::to_string(::getpid())))
                    .string();
  options.loop.policy = run.policy;
  options.loop.oracle = run.oracle;
  options.duration = 6.0;  // through the hallway's switch from one camera to two at 5 s
  options.video = false;
  options.plots = false;
  options.progress = false;
  Simulate(scenario, options);
  const fs::path recorded = fs::path(VANTAGE_TEST_DATA_DIR) / "golden" / run.folder;
  for (const char* file : {"timeline.csv", "events.csv"}) {
    const std::string want = ReadAll(recorded / file);
    const std::string got = ReadAll(fs::path(options.out) / file);
    ASSERT_FALSE(want.empty()) << "missing " << (recorded / file);
    EXPECT_TRUE(want == got) << run.folder << "/" << file << " differs, first at "
                             << FirstDifference(want, got);
  }
  fs::remove_all(options.out);
}

INSTANTIATE_TEST_SUITE_P(
    BundledScenarios, GoldenTest,
    ::testing::Values(
        GoldenRun{"paper_fig6_hallway", Policy::kPaper, false, "paper_fig6_hallway_paper_vision"},
        GoldenRun{"paper_fig6_hallway", Policy::kPaper, true, "paper_fig6_hallway_paper_oracle"},
        GoldenRun{"paper_fig6_hallway", Policy::kBalanced, false,
                  "paper_fig6_hallway_balanced_vision"},
        GoldenRun{"paper_fig4", Policy::kPaper, false, "paper_fig4_paper_vision"},
        GoldenRun{"paper_fig4", Policy::kPaper, true, "paper_fig4_paper_oracle"},
        GoldenRun{"obstacles_four_targets", Policy::kPaper, false,
                  "obstacles_four_targets_paper_vision"},
        GoldenRun{"obstacles_four_targets", Policy::kPaper, true,
                  "obstacles_four_targets_paper_oracle"}),
    [](const ::testing::TestParamInfo<GoldenRun>& info) { return std::string(info.param.folder); });

}  // namespace
}  // namespace vantage::report
