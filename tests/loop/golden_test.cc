// The closed loop against recorded runs: timeline.csv and events.csv of every bundled scenario,
// from images and as an oracle, byte for byte as the loop wrote them before it became a library
// (tests/data/golden/README.md). A change that means to change behaviour re-records them with
// scripts/record_golden.sh and says why in its commit.
//
// Byte for byte holds for the optimised build the files were recorded with. The sanitizer build
// (-O1) rounds some results differently in the last digit, and in a closed loop such a digit
// grows (a tracker that weighs two hypotheses picks the other one a few frames later): there
// events.csv must still match exactly and timeline.csv in its shape and every field that is not
// a number (who observes whom), its numbers being left to the optimised build.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

#ifndef VANTAGE_GOLDEN_EXACT
#define VANTAGE_GOLDEN_EXACT 1
#endif

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

bool IsNumber(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0';
}

// Whether two CSV texts agree: exactly, or (`numbers` false) in every field but the numbers;
// the first disagreement in `where`.
bool SameCsv(const std::string& want, const std::string& got, bool numbers, std::string& where) {
  if (want == got) return true;
  const std::vector<std::string> a = Split(want, '\n'), b = Split(got, '\n');
  where = FirstDifference(want, got);
  if (numbers || a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::vector<std::string> ca = Split(a[i], ','), cb = Split(b[i], ',');
    if (ca.size() != cb.size()) return false;
    for (size_t k = 0; k < ca.size(); ++k) {
      if (ca[k] != cb[k] && !(IsNumber(ca[k]) && IsNumber(cb[k]))) {
        where = "line " + std::to_string(i + 1) + " field " + std::to_string(k + 1) + ": " + ca[k] +
                " recorded, " + cb[k] + " now";
        return false;
      }
    }
  }
  return true;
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
    std::string where;
    const bool numbers = VANTAGE_GOLDEN_EXACT || std::string(file) == "events.csv";
    EXPECT_TRUE(SameCsv(want, got, numbers, where))
        << run.folder << "/" << file << " differs, first at " << where;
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

// The timeline.csv and events.csv of `scenario` run for `duration` s from images with `loop`.
struct RunOutput {
  std::string timeline, events;
  long frames_rendered = 0;
};

RunOutput RunWith(const Scenario& scenario, const loop::LoopConfig& loop, double duration,
                  const std::string& tag) {
  SimulationOptions options;
  options.out =
      (fs::temp_directory_path() / ("vantage_" + tag + "_" + std::to_string(::getpid()))).string();
  options.loop = loop;
  options.duration = duration;
  options.video = false;
  options.plots = false;
  options.progress = false;
  RunOutput files;
  files.frames_rendered = Simulate(scenario, options).frames_rendered;
  files.timeline = ReadAll(fs::path(options.out) / "timeline.csv");
  files.events = ReadAll(fs::path(options.out) / "events.csv");
  fs::remove_all(options.out);
  return files;
}

void ExpectSameRun(const RunOutput& reference, const RunOutput& run) {
  ASSERT_FALSE(reference.timeline.empty());
  ASSERT_FALSE(reference.events.empty());
  EXPECT_EQ(run.timeline, reference.timeline)
      << "timeline.csv differs, first at " << FirstDifference(reference.timeline, run.timeline);
  EXPECT_EQ(run.events, reference.events)
      << "events.csv differs, first at " << FirstDifference(reference.events, run.events);
}

// Rendering a tracking camera's frame only inside its search regions is an optimisation, not a
// change: the regions' pixels are the whole frame's (defocus included: the regions are grown by
// the blur's reach), and vision reads nothing else, so the run is the full-frames reference's,
// byte for byte in any build. Scenarios with defocus, noise and low contrast, and two targets.
class RegionRenderingTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RegionRenderingTest, GivesTheFullFramesRun) {
  const Scenario scenario =
      LoadScenario(std::string(VANTAGE_SOURCE_DIR "/data/scenarios/") + GetParam() + ".yaml");
  loop::LoopConfig full;
  full.full_frames = true;
  const RunOutput regions = RunWith(scenario, loop::LoopConfig{}, 3.0, "regions");
  EXPECT_GT(regions.frames_rendered, 0);
  ExpectSameRun(RunWith(scenario, full, 3.0, "full_frames"), regions);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, RegionRenderingTest,
                         ::testing::Values("obstacles_four_targets", "suite/degraded_low_light",
                                           "paper_fig4"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (c == '/') c = '_';
                           }
                           return name;
                         });

// Cameras rendered and detected on several threads give the one-thread run byte for byte (each
// thread has its own renderer and detectors; the cameras are merged in scenario order).
TEST(ThreadsTest, ARunIsTheSameOnAnyNumberOfThreads) {
  const Scenario scenario =
      LoadScenario(std::string(VANTAGE_SOURCE_DIR "/data/scenarios/obstacles_four_targets.yaml"));
  loop::LoopConfig three;
  three.threads = 3;
  ExpectSameRun(RunWith(scenario, loop::LoopConfig{}, 2.5, "one_thread"),
                RunWith(scenario, three, 2.5, "three_threads"));
}

}  // namespace
}  // namespace vantage::report
