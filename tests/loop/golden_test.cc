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

#include <cmath>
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
  options.loop.full_frames = true;  // the reference path, which the files record
  options.duration = 6.0;           // through the hallway's switch from one camera to two at 5 s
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
  double mean_evaluation = 0.0;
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
  const SimulationResult result = Simulate(scenario, options);
  files.frames_rendered = result.frames_rendered;
  files.mean_evaluation = result.mean_evaluation;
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

// An event of events.csv that a decision makes: its time (s) and what it says but the detail
// (the goal's last digits may differ), e.g. "assign,3,1 2".
struct DecisionEvent {
  double time = 0.0;
  std::string what;
};

// The assignments, releases and camera-count changes of an events.csv text.
std::vector<DecisionEvent> DecisionEvents(const std::string& events) {
  std::vector<DecisionEvent> out;
  const std::vector<std::string> lines = Split(events, '\n');
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> f = Split(lines[k], ',');
    if (f.size() < 5) continue;
    if (f[1] == "assign" || f[1] == "release") {
      out.push_back({std::stod(f[0]), f[1] + "," + f[2] + "," + f[3]});
    } else if (f[1] == "camera_count") {
      out.push_back({std::stod(f[0]), f[1] + "," + f[4]});
    }
  }
  return out;
}

// The events of `a` with no like event in `b` within `window` (s), each of b's used once.
std::vector<std::string> Unmatched(const std::vector<DecisionEvent>& a,
                                   const std::vector<DecisionEvent>& b, double window) {
  std::vector<bool> used(b.size(), false);
  std::vector<std::string> missing;
  for (const DecisionEvent& e : a) {
    bool found = false;
    for (size_t k = 0; k < b.size() && !found; ++k) {
      if (!used[k] && b[k].what == e.what && std::abs(b[k].time - e.time) <= window + 1e-6) {
        used[k] = found = true;
      }
    }
    if (!found) missing.push_back(std::to_string(e.time) + " " + e.what);
  }
  return missing;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += "\n  " + line;
  return text;
}

// The fast path (tracking frames rendered inside their search regions, decimated whole-frame
// passes once every target is tracked, quiet released frames skipped) against the reference
// (LoopConfig::full_frames): the same assignments, releases and camera-count changes, each
// within one scheduling period, and a mean evaluation within 0.01, on scenarios with four
// targets and obstacles, low light, and the paper's hallway, where it renders far fewer frames.
struct FastPathRun {
  const char* scenario;
  double duration;    // s
  bool skips_frames;  // every target is tracked for long enough to skip quiet released frames
};

void PrintTo(const FastPathRun& run, std::ostream* os) { *os << run.scenario; }

class FastPathTest : public ::testing::TestWithParam<FastPathRun> {};

TEST_P(FastPathTest, DecidesAsTheReferenceWithinAPeriod) {
  const FastPathRun& run = GetParam();
  const Scenario scenario =
      LoadScenario(std::string(VANTAGE_SOURCE_DIR "/data/scenarios/") + run.scenario + ".yaml");
  loop::LoopConfig reference;
  reference.full_frames = true;
  const RunOutput want = RunWith(scenario, reference, run.duration, "reference");
  const RunOutput got = RunWith(scenario, loop::LoopConfig{}, run.duration, "fast");
  const std::vector<DecisionEvent> a = DecisionEvents(want.events), b = DecisionEvents(got.events);
  ASSERT_FALSE(a.empty());
  const double period = scenario.parameters.period;
  EXPECT_TRUE(Unmatched(a, b, period).empty())
      << "decisions of the reference not made within " << period
      << " s by the fast path:" << Joined(Unmatched(a, b, period));
  EXPECT_TRUE(Unmatched(b, a, period).empty())
      << "decisions of the fast path not made within " << period
      << " s by the reference:" << Joined(Unmatched(b, a, period));
  EXPECT_NEAR(got.mean_evaluation, want.mean_evaluation, 0.01);
  EXPECT_LE(got.frames_rendered, want.frames_rendered);
  if (run.skips_frames) {
    EXPECT_LT(got.frames_rendered, 0.8 * want.frames_rendered);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, FastPathTest,
                         ::testing::Values(FastPathRun{"obstacles_four_targets", 6.0, false},
                                           FastPathRun{"suite/degraded_low_light", 8.0, false},
                                           FastPathRun{"paper_fig6_hallway", 15.0, true}),
                         [](const ::testing::TestParamInfo<FastPathRun>& info) {
                           std::string name = info.param.scenario;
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
