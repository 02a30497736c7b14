// `vantage simulate` as a user runs it: the closed loop on the paper's scenarios (the hallway of
// Fig. 6 and the two objects of Fig. 4) with estimates from rendered images, the same with
// ground truth (--oracle), the files it writes (CSVs, summary, figures, video), batch files and
// bad input. The event sequences and times are read from events.csv, as a user would.
//
// Runtime: each scenario is run once per TEST and the run reused for every assertion about it;
// the whole file takes about 12 s in Release on a loaded 2-core machine, much longer under ASan.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// The paper's hallway (Fig. 6) calls in the second camera at 5.0 s (measured: 5.000 s with
// vision and with the oracle, at 30 Hz and a 0.25 s scheduling period); the tolerance allows a
// couple of scheduling periods of drift from changes to vision, servo or scheduler.
constexpr double kHallwaySwitch = 5.0;    // s
constexpr double kSwitchTolerance = 0.5;  // s
constexpr double kRate = 30.0;            // Hz, both paper scenarios

using test::Csv;
using test::ReadCsv;

// One row of events.csv.
struct Event {
  double time = 0.0;
  std::string event, robot, targets, detail;
};

std::vector<Event> ReadEvents(const fs::path& path) {
  const Csv csv = ReadCsv(path);
  EXPECT_EQ(csv.header,
            (std::vector<std::string>{"time_s", "event", "robot", "targets", "detail"}));
  std::vector<Event> events;
  for (const auto& row : csv.rows) {
    events.push_back(Event{std::stod(row.at("time_s")), row.at("event"), row.at("robot"),
                           row.at("targets"), row.at("detail")});
  }
  return events;
}

std::vector<Event> Select(const std::vector<Event>& events, const std::string& kind,
                          std::optional<double> time = std::nullopt) {
  std::vector<Event> out;
  for (const Event& e : events) {
    if (e.event == kind && (!time || std::abs(e.time - *time) < 1e-6)) out.push_back(e);
  }
  return out;
}

// The time of the first camera_count event after t = 0, if any.
std::optional<Event> FirstCountChange(const std::vector<Event>& events) {
  for (const Event& e : events) {
    if (e.event == "camera_count" && e.time > 1e-6) return e;
  }
  return std::nullopt;
}

// Every event is of a documented type and the times do not decrease.
void ExpectWellFormed(const std::vector<Event>& events) {
  const std::set<std::string> kinds = {"camera_count", "assign",      "release", "handoff",
                                       "target_found", "target_lost", "blocked", "contact"};
  double last = 0.0;
  for (const Event& e : events) {
    EXPECT_TRUE(kinds.count(e.event)) << e.event;
    EXPECT_GE(e.time, last - 1e-9) << e.event;
    last = e.time;
  }
}

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(test::Slurp(path)); }

bool StartsWithPng(const fs::path& path) {
  return test::Slurp(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

class SimulateCliTest : public test::CliTest {
 protected:
  static std::string Scenario(const std::string& name) {
    return std::string("'") + VANTAGE_SOURCE_DIR + "/data/scenarios/" + name + ".yaml'";
  }
  std::string Out(const std::string& name) const {
    return " --out '" + (dir_ / name).string() + "'";
  }
};

TEST_F(SimulateCliTest, HallwayCallsInASecondCameraForObject1AtFiveSeconds) {
  // The default scenario is the hallway; 8 s cover the switch and a few seconds after it.
  const auto r = Run("simulate --no-video --duration 8" + Out("hall"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("paper_fig6_hallway.yaml (paper, seed 1)"));
  const fs::path out = dir_ / "hall";
  const std::vector<Event> events = ReadEvents(out / "events.csv");
  ExpectWellFormed(events);

  // t = 0: one camera for both objects (the paper's first phase), the others released.
  const auto counts0 = Select(events, "camera_count", 0.0);
  ASSERT_EQ(counts0.size(), 1u);
  EXPECT_EQ(counts0[0].detail, "0 -> 1");
  const auto assign0 = Select(events, "assign", 0.0);
  ASSERT_EQ(assign0.size(), 1u);
  EXPECT_EQ(assign0[0].targets, "1 2");
  const std::string first = assign0[0].robot;
  EXPECT_EQ(Select(events, "release", 0.0).size(), 7u);
  // Both objects are found in the first frames (from images, not from ground truth).
  EXPECT_EQ(Select(events, "target_found", 0.0).size(), 2u);

  // The joint evaluation drops below the threshold: 1 -> 2 at 5.0 +- 0.5 s (the first change).
  const auto change = FirstCountChange(events);
  ASSERT_TRUE(change.has_value());
  EXPECT_EQ(change->detail, "1 -> 2");
  EXPECT_NEAR(change->time, kHallwaySwitch, kSwitchTolerance);
  const double t_switch = change->time;
  // The first robot keeps object 2; another is called in for object 1 (a handoff of object 1).
  bool kept = false, called = false;
  std::string second;
  for (const Event& e : Select(events, "assign", t_switch)) {
    if (e.robot == first) {
      kept = true;
      EXPECT_EQ(e.targets, "2");
    } else {
      called = true;
      second = e.robot;
      EXPECT_EQ(e.targets, "1");
    }
  }
  EXPECT_TRUE(kept);
  ASSERT_TRUE(called);
  const auto handoffs = Select(events, "handoff", t_switch);
  ASSERT_EQ(handoffs.size(), 1u);
  EXPECT_EQ(handoffs[0].targets, "1");
  EXPECT_EQ(handoffs[0].robot, second);
  EXPECT_EQ(handoffs[0].detail, "from robot " + first);
  // Object 2 stays with the first robot for the rest of the run (object 1 may pass to a
  // closer robot as its goal moves: measured, robot 3 at 5.0 s, robot 4 at 5.27 s).
  for (const Event& e : events) {
    if (e.time < t_switch - 1e-6) continue;
    if (e.event == "assign" && e.robot != first) {
      EXPECT_EQ(e.targets, "1") << e.time;
    } else if (e.event == "handoff") {
      EXPECT_EQ(e.targets, "1") << e.time;
    } else if (e.event == "release") {
      EXPECT_NE(e.robot, first) << e.time;
    } else if (e.event == "camera_count") {
      EXPECT_NEAR(e.time, t_switch, 1e-6) << e.detail;  // no further change in 8 s
    }
  }

  // summary.json.
  const auto s = ReadJson(out / "summary.json");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["policy"], "paper");
  EXPECT_EQ(s["oracle"], false);
  EXPECT_NEAR(s["duration_s"].get<double>(), 8.0, 1e-6);
  const double mean = s["mean_evaluation"].get<double>();
  EXPECT_GT(mean, 0.0);
  EXPECT_LE(mean, 1.0);
  ASSERT_EQ(s["targets"].size(), 2u);
  for (const auto& t : s["targets"]) {
    for (const char* key : {"id", "mean_evaluation", "time_above_threshold_s",
                            "fraction_above_threshold", "time_unobserved_s"}) {
      EXPECT_TRUE(t.contains(key)) << key;
    }
  }
  ASSERT_EQ(s["robots"].size(), 8u);
  long frames = 0;
  for (const auto& robot : s["robots"]) {
    for (const char* key : {"id", "distance", "energy", "frames"}) {
      EXPECT_TRUE(robot.contains(key)) << key;
    }
    EXPECT_GE(robot["distance"].get<double>(), 0.0);
    EXPECT_GT(robot["energy"].get<double>(), 0.0);  // cameras draw power even when released
    frames += robot["frames"].get<long>();
  }
  // The tracking robot captures every step (30 Hz); released ones at 5 Hz.
  EXPECT_EQ(s["robots"][std::stoi(first) - 1]["frames"], 240);
  EXPECT_EQ(s["handoffs"].get<size_t>(), Select(events, "handoff").size());
  // Facing error of the image estimate: measured mean 0.20 deg, p95 1.67 deg.
  EXPECT_LT(s["facing_error_deg"]["mean"].get<double>(), 1.0);
  EXPECT_LT(s["facing_error_deg"]["p95"].get<double>(), 4.0);
  EXPECT_GT(s["facing_error_deg"]["samples"].get<long>(), 0);
  // Every captured frame is rendered and processed (measured 599).
  EXPECT_EQ(s["frames_rendered"].get<long>(), frames);
  EXPECT_EQ(s["frames_processed"].get<long>(), frames);
  const double wall = s["wall_time_s"].get<double>();
  EXPECT_GT(wall, 0.0);
  EXPECT_NEAR(s["realtime_factor"].get<double>(), 8.0 / wall, 1e-6 * 8.0 / wall);
  double cost = 0.0;
  for (const char* key :
       {"render", "vision", "tracker", "scheduler", "servo", "world", "outputs"}) {
    ASSERT_TRUE(s["step_cost_s"].contains(key)) << key;
    EXPECT_GE(s["step_cost_s"][key].get<double>(), 0.0) << key;
    cost += s["step_cost_s"][key].get<double>();
  }
  EXPECT_GT(s["step_cost_s"]["render"].get<double>(), 0.0);
  EXPECT_GT(s["step_cost_s"]["vision"].get<double>(), 0.0);
  // Render and vision are summed over the threads that ran the cameras.
  const int threads = s["threads"].get<int>();
  EXPECT_GE(threads, 1);
  EXPECT_LE(cost, wall * threads);

  // timeline.csv: one row per step with the documented columns.
  const Csv timeline = ReadCsv(out / "timeline.csv");
  std::vector<std::string> header = {"time_s"};
  for (int id = 1; id <= 8; ++id) {
    for (const char* c :
         {"x", "y", "theta", "pan", "targets", "e_true", "e_est", "charge_j", "camera_hz"})
      header.push_back("r" + std::to_string(id) + "_" + c);
  }
  for (int id = 1; id <= 2; ++id) {
    for (const char* c : {"x", "y", "phi", "est_x", "est_y", "est_phi", "e_true"})
      header.push_back("t" + std::to_string(id) + "_" + c);
  }
  EXPECT_EQ(timeline.header, header);
  ASSERT_EQ(timeline.rows.size(), 240u);
  // The estimate (of the step's start) against the truth (of its end): one step of motion
  // (0.02 m for object 1 at 0.6 m/s) plus the tracker's error. Measured: at most 0.12 m in the
  // first 0.2 s while a new track learns the velocity (it starts at rest), then at most 0.021 m.
  double max_error = 0.0;
  int estimated = 0;
  for (size_t k = 0; k < timeline.rows.size(); ++k) {
    const auto& row = timeline.rows[k];
    const double t = std::stod(row.at("time_s"));
    EXPECT_NEAR(t, (k + 1) / kRate, 1e-6);
    // A row is written at the end of its step; the decision at t_switch shows from the next row.
    EXPECT_EQ(row.at("r" + first + "_targets"), t <= t_switch + 1e-6 ? "1 2" : "2") << t;
    for (const char* id : {"1", "2"}) {
      const std::string p = std::string("t") + id + "_";
      if (row.at(p + "est_x").empty()) continue;
      ++estimated;
      const double error = std::hypot(std::stod(row.at(p + "est_x")) - std::stod(row.at(p + "x")),
                                      std::stod(row.at(p + "est_y")) - std::stod(row.at(p + "y")));
      EXPECT_LT(error, t < 0.3 ? 0.15 : 0.05) << "object " << id << " at " << t << " s";
      if (t >= 0.3) max_error = std::max(max_error, error);
    }
  }
  EXPECT_GT(estimated, 400);  // measured: both objects on every row
  EXPECT_LT(max_error, 0.05);

  // The same run with ground truth instead of images: no frame is processed, and the switch
  // comes within half a second of the vision run's (measured: the same 5.0 s).
  const auto oracle = Run("simulate --oracle --no-video --duration 6" + Out("oracle"));
  ASSERT_EQ(oracle.exit_code, 0) << oracle.err;
  EXPECT_THAT(oracle.out, HasSubstr("oracle"));
  const auto so = ReadJson(dir_ / "oracle/summary.json");
  EXPECT_EQ(so["frames_processed"], 0);
  EXPECT_EQ(so["frames_rendered"], 0);  // no video: nothing to render
  EXPECT_EQ(so["oracle"], true);
  const std::vector<Event> oracle_events = ReadEvents(dir_ / "oracle/events.csv");
  ExpectWellFormed(oracle_events);
  EXPECT_TRUE(Select(oracle_events, "target_found").empty());  // no tracker
  const auto oracle_change = FirstCountChange(oracle_events);
  ASSERT_TRUE(oracle_change.has_value());
  EXPECT_EQ(oracle_change->detail, "1 -> 2");
  EXPECT_NEAR(oracle_change->time, t_switch, 0.5);
}

TEST_F(SimulateCliTest, Fig4KeepsTwoCamerasWithARealFieldOfView) {
  const auto r = Run("simulate " + Scenario("paper_fig4") + " --duration 6 --no-video" + Out("f4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Event> events = ReadEvents(dir_ / "f4/events.csv");
  ExpectWellFormed(events);
  // The paper's first phase: each object its own camera, camera 1 on object 2, camera 2 on 1.
  const auto counts0 = Select(events, "camera_count", 0.0);
  ASSERT_EQ(counts0.size(), 1u);
  EXPECT_EQ(counts0[0].detail, "0 -> 2");
  std::map<std::string, std::string> assigned;
  for (const Event& e : Select(events, "assign", 0.0)) assigned[e.robot] = e.targets;
  EXPECT_EQ(assigned, (std::map<std::string, std::string>{{"1", "2"}, {"2", "1"}}));
  // In the paper (which ignores the field of view) one camera takes both objects after about
  // 5 s. That joint optimum lies between the objects, which face 52 degrees apart: a camera
  // there would need a ~130 degree field of view to see both, so with the scenario's 56 degree
  // camera the scheduler keeps two (data/scenarios/paper_fig4.yaml). No change after t = 0.
  EXPECT_FALSE(FirstCountChange(events).has_value());
  EXPECT_TRUE(Select(events, "handoff").empty());
  EXPECT_TRUE(Select(events, "release").empty());
  const auto s = ReadJson(dir_ / "f4/summary.json");
  EXPECT_GT(s["mean_evaluation"].get<double>(), 0.9);  // measured 0.951
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["handoffs"], 0);
}

// Make before break on the way: in stop_and_go (balanced, oracle) a camera handed its walker
// to another and headed for a group it could not see yet; it turned away at once and the walker
// went 2.5 s unwatched (a broken handoff). Now it keeps the walker in its aim until its new
// group is in view and the new camera looks at the walker: no handoff leaves a target below
// E 0.1 for longer than a period while its old camera could see it.
TEST_F(SimulateCliTest, AHandoffIsMadeBeforeItIsBrokenAlsoOnTheWayToANewGroup) {
  const auto r = Run("simulate " + Scenario("suite/stop_and_go") +
                     " --policy balanced --oracle --no-video --no-plots" + Out("stop"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = ReadJson(dir_ / "stop/summary.json");
  EXPECT_GE(s["handoffs"].get<int>(), 1);
  EXPECT_EQ(s["broken_handoffs"], 0);
  for (const auto& t : s["targets"]) {
    EXPECT_LE(t["longest_handoff_gap_s"].get<double>(), 0.5) << "target " << t["id"];
  }
}

TEST_F(SimulateCliTest, WritesTheVideoAndFiguresOrNoFigures) {
  const auto r = Run("simulate --duration 1" + Out("video"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string mp4 = test::Slurp(dir_ / "video/simulation.mp4");
  ASSERT_GT(mp4.size(), 8u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");  // an MP4 starts with its ftyp box
  EXPECT_TRUE(StartsWithPng(dir_ / "video/topdown.png"));
  EXPECT_TRUE(StartsWithPng(dir_ / "video/evaluation.png"));
  for (const auto& entry : fs::directory_iterator(dir_ / "video"))
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
  // --no-plots (and --no-video): the CSVs and the summary only.
  const auto quiet = Run("simulate --oracle --duration 1 --no-video --no-plots" + Out("quiet"));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir_ / "quiet"))
    files.insert(entry.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"events.csv", "summary.json", "timeline.csv"}));
  EXPECT_EQ(ReadCsv(dir_ / "quiet/timeline.csv").rows.size(), 30u);
  // A second run into the first one's folder leaves none of the first one's files, and no
  // file that is not a run's.
  std::ofstream(dir_ / "video/notes.txt") << "the user's own\n";
  const auto again = Run("simulate --oracle --duration 1 --no-video --no-plots" + Out("video"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(fs::exists(dir_ / "video/simulation.mp4"));
  EXPECT_FALSE(fs::exists(dir_ / "video/topdown.png"));
  EXPECT_FALSE(fs::exists(dir_ / "video/evaluation.png"));
  EXPECT_TRUE(fs::exists(dir_ / "video/notes.txt"));
  for (const auto& entry : fs::directory_iterator(dir_ / "video"))
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
}

// A scenario whose robots localize themselves reports what that cost: the mean evaluation of
// the same run with perfect localization, run beside it, equals that of a --perfect-localization
// run, and the cost is the difference; --no-localization-cost leaves both out.
TEST_F(SimulateCliTest, ALocalizingRunReportsWhatLocalizingCost) {
  const fs::path scenario = dir_ / "localizing.yaml";
  std::ofstream(scenario) << test::Slurp(fs::path(VANTAGE_SOURCE_DIR) /
                                         "data/scenarios/paper_fig6_hallway.yaml")
                          << "\nlocalization:\n  period: 1.0\n"
                          << "  odometry: {heading_sigma_per_metre: 0.05}\n";
  const std::string run = "simulate '" + scenario.string() + "' --oracle --duration 4 --no-video";
  const auto own = Run(run + Out("own"));
  ASSERT_EQ(own.exit_code, 0) << own.err;
  const auto perfect = Run(run + " --perfect-localization" + Out("perfect"));
  ASSERT_EQ(perfect.exit_code, 0) << perfect.err;
  const auto skipped = Run(run + " --no-localization-cost" + Out("skipped"));
  ASSERT_EQ(skipped.exit_code, 0) << skipped.err;
  const nlohmann::json j = ReadJson(dir_ / "own/summary.json");
  const nlohmann::json& localization = j.at("localization");
  const double perfect_e = ReadJson(dir_ / "perfect/summary.json").at("mean_evaluation");
  EXPECT_NEAR(localization.at("mean_evaluation_perfect_localization").get<double>(), perfect_e,
              1e-12);
  EXPECT_NEAR(localization.at("mean_evaluation_cost").get<double>(),
              perfect_e - j.at("mean_evaluation").get<double>(), 1e-12);
  EXPECT_GT(localization.at("position_error_m").at("max").get<double>(), 0.0);
  EXPECT_FALSE(ReadJson(dir_ / "perfect/summary.json").contains("localization"));
  const nlohmann::json skipped_summary = ReadJson(dir_ / "skipped/summary.json");
  const nlohmann::json& quiet = skipped_summary.at("localization");
  EXPECT_FALSE(quiet.contains("mean_evaluation_cost"));
  EXPECT_FALSE(quiet.contains("mean_evaluation_perfect_localization"));
  EXPECT_EQ(ReadJson(dir_ / "skipped/summary.json").at("mean_evaluation"), j.at("mean_evaluation"));
}

// SIGINT and SIGTERM end the run at the next step with everything so far written, exit 130 and
// 143; the summary says it was interrupted, and no partial file is left.
TEST_F(SimulateCliTest, AnInterruptWritesWhatWasDoneAndExits130) {
  for (const auto& [signal, code] : {std::pair<const char*, int>{"INT", 130}, {"TERM", 143}}) {
    const fs::path out = dir_ / signal;
    // A run far longer than the wait; the video keeps a partial file open until the end.
    const auto r = RunInterrupted("simulate --oracle --duration 3000 --no-plots" + Out(signal), out,
                                  "timeline.csv", signal);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_THAT(r.err, HasSubstr("simulate interrupted at t = "));
    const nlohmann::json summary = nlohmann::json::parse(test::Slurp(out / "summary.json"));
    EXPECT_TRUE(summary["interrupted"].get<bool>());
    const double duration = summary["duration_s"].get<double>();
    EXPECT_GT(duration, 0.0);
    EXPECT_LT(duration, 3000.0);
    const auto rows = ReadCsv(out / "timeline.csv").rows;
    ASSERT_FALSE(rows.empty());
    EXPECT_NEAR(std::stod(rows.back().at("time_s")), duration, 1e-6);
    EXPECT_EQ(test::Slurp(out / "simulation.mp4").substr(4, 4), "ftyp");
    for (const auto& entry : fs::directory_iterator(out))
      EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
  }
}

class SimulateBatchTest : public SimulateCliTest {
 protected:
  // A batch file next to a copy of paper_fig4.yaml (paths are relative to the batch file).
  fs::path WriteBatch(const std::string& runs) const {
    fs::copy_file(fs::path(VANTAGE_SOURCE_DIR) / "data/scenarios/paper_fig4.yaml",
                  dir_ / "fig4.yaml", fs::copy_options::overwrite_existing);
    const fs::path path = dir_ / "batch.yaml";
    std::ofstream(path) << "runs:\n" << runs;
    return path;
  }
};

TEST_F(SimulateBatchTest, WritesOneSummaryRowAndFolderPerRun) {
  // --no-plots: figures on two threads are PlotsOnTwoThreads' subject.
  const fs::path batch = WriteBatch(
      "  - {scenario: fig4.yaml, policy: paper, oracle: true, duration: 1}\n"
      "  - {scenario: fig4.yaml, policy: balanced, oracle: true, duration: 1}\n");
  const auto r =
      Run("simulate --batch '" + batch.string() + "' --no-video --no-plots" + Out("batch"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("2 runs on 2 threads"));
  const Csv table = ReadCsv(dir_ / "batch/batch_summary.csv");
  EXPECT_EQ(table.header.front(), "run");
  EXPECT_THAT(table.header, ::testing::Contains("mean_evaluation"));
  EXPECT_THAT(table.header, ::testing::Contains("realtime_factor"));
  ASSERT_EQ(table.rows.size(), 2u);
  std::map<std::string, std::string> policy_of;
  for (const auto& row : table.rows) {
    policy_of[row.at("run")] = row.at("policy");
    EXPECT_EQ(row.at("oracle"), "1");
    EXPECT_NEAR(std::stod(row.at("duration_s")), 1.0, 1e-3);
    EXPECT_EQ(row.at("collisions"), "0");
  }
  EXPECT_EQ(policy_of, (std::map<std::string, std::string>{{"0", "paper"}, {"1", "balanced"}}));
  for (const char* run : {"run_0", "run_1"}) {
    EXPECT_TRUE(fs::exists(dir_ / "batch" / run / "summary.json")) << run;
    EXPECT_TRUE(fs::exists(dir_ / "batch" / run / "events.csv")) << run;
  }
  EXPECT_EQ(ReadJson(dir_ / "batch/run_1/summary.json")["policy"], "balanced");
}

// Two batch runs writing figures at once: PLplot's state is global, so src/plot.cc serialises
// every figure, its device query included (before that, 4 of 20 such batches failed with
// "PLplot has no pngcairo device"). Five batches catch a regression most of the time.
TEST_F(SimulateBatchTest, PlotsOnTwoThreads) {
  const fs::path batch = WriteBatch(
      "  - {scenario: fig4.yaml, oracle: true, duration: 0.5}\n"
      "  - {scenario: fig4.yaml, oracle: true, duration: 0.5}\n");
  for (int i = 0; i < 5; ++i) {
    const auto r = Run("simulate --batch '" + batch.string() + "' --no-video" + Out("plots"));
    ASSERT_EQ(r.exit_code, 0) << "batch " << i << ": " << r.err;
    EXPECT_TRUE(StartsWithPng(dir_ / "plots/run_1/topdown.png"));
  }
}

TEST_F(SimulateBatchTest, AnUnknownKeyOrAMissingScenarioNamesTheLine) {
  const fs::path unknown = WriteBatch(
      "  - {scenario: fig4.yaml, duration: 1}\n"
      "  - {scenario: fig4.yaml, speed: 2}\n");
  const auto r = Run("simulate --batch '" + unknown.string() + "'" + Out("bad"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(unknown.string() + ":3: runs[1].speed: unknown key"));
  EXPECT_FALSE(fs::exists(dir_ / "bad/batch_summary.csv"));

  const fs::path missing = WriteBatch(
      "  - scenario: fig4.yaml\n"
      "  - policy: paper\n"
      "    duration: 1\n");
  const auto m = Run("simulate --batch '" + missing.string() + "'" + Out("bad"));
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_THAT(m.err, HasSubstr(missing.string() + ":3: runs[1]"));
  EXPECT_THAT(m.err, HasSubstr("scenario: missing"));
}

TEST_F(SimulateCliTest, BadInputExitsWithTwo) {
  const auto policy = Run("simulate --policy greedy --duration 1" + Out("p"));
  EXPECT_EQ(policy.exit_code, 2);
  EXPECT_THAT(policy.err, HasSubstr("--policy: greedy not in {paper,balanced}"));

  // A scenario without a camera section (docs/scenario.md: `camera` is optional there).
  const fs::path nocam = dir_ / "nocam.yaml";
  std::ofstream(nocam) << "region:\n"
                          "  boundary: [[-5, -5], [5, -5], [5, 5], [-5, 5]]\n"
                          "parameters: {duration: 1.0}\n"
                          "targets:\n"
                          "  - id: 1\n"
                          "    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}\n"
                          "    trajectory: {type: constant_velocity, start: [0, 0], velocity: "
                          "[0.1, 0]}\n"
                          "robots:\n"
                          "  - id: 1\n"
                          "    start: [2.0, 0.0, 3.141592653589793]\n"
                          "    kinematics: holonomic\n";
  const auto camera = Run("simulate '" + nocam.string() + "'" + Out("c"));
  EXPECT_EQ(camera.exit_code, 2);
  EXPECT_THAT(camera.err, HasSubstr("has no camera section"));

  // --oracle and no outputs, so that a --duration taken as "the scenario's" stays quick.
  const auto negative = Run("simulate --duration -1 --oracle --no-video --no-plots" + Out("d"));
  EXPECT_EQ(negative.exit_code, 2) << negative.out;
  const auto zero = Run("simulate --duration 0" + Out("d"));
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_THAT(zero.err, HasSubstr("--duration"));

  fs::copy_file(fs::path(VANTAGE_SOURCE_DIR) / "data/scenarios/paper_fig4.yaml",
                dir_ / "fig4.yaml");
  std::ofstream(dir_ / "batch.yaml") << "runs:\n  - {scenario: fig4.yaml}\n";
  const auto both = Run("simulate " + Scenario("paper_fig4") + " --batch '" +
                        (dir_ / "batch.yaml").string() + "'" + Out("b"));
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("not both"));
}

}  // namespace
}  // namespace vantage
