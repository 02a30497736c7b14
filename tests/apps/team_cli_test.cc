// `vantage team` and `vantage node` as a user runs them: the hallway as a team of processes over
// DDS on loopback in lockstep makes the same run as `vantage simulate`, a killed robot's targets
// go to another robot, every process exits and none is left behind; bad input is one line and
// exit 2.

#include <dirent.h>
#include <unistd.h>

#include <fstream>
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

const std::string kHallway =
    std::string("'") + VANTAGE_SOURCE_DIR + "/data/scenarios/paper_fig6_hallway.yaml'";

// A DDS domain of this test process, so that tests running side by side stay apart (each test
// runs in a process of its own under ctest; two that drew the same domain would fail loudly,
// the second leader refused, never mix).
std::string Domain(int offset) { return std::to_string(1 + (getpid() * 7 + 31 * offset) % 230); }

// Processes whose command line holds `needle` (a team's domain flag), other than this one.
int ProcessesWith(const std::string& needle) {
  int found = 0;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return -1;
  while (dirent* e = readdir(proc)) {
    const std::string pid = e->d_name;
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream file("/proc/" + pid + "/cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find(" node ") != std::string::npos && cmdline.find(needle) != std::string::npos)
      ++found;
  }
  closedir(proc);
  return found;
}

class TeamCliTest : public test::CliTest {};

// The hallway from images for 6 s (the second camera is called in at 5.0 s): ten processes
// (world, leader, eight robots each rendering and detecting its own camera) give the events and
// the timeline of `vantage simulate`, byte for byte, and the same mean evaluation.
TEST_F(TeamCliTest, TheHallwayAsATeamIsTheSimulateRun) {
  const std::string domain = Domain(0);
  const auto team = RunWithin(600, "team " + kHallway + " --duration 6 --no-plots --domain " +
                                       domain + " --out '" + (dir_ / "team").string() + "'");
  ASSERT_EQ(team.exit_code, 0) << team.err;
  EXPECT_THAT(team.out, HasSubstr("wrote"));
  const auto simulate = Run("simulate " + kHallway + " --duration 6 --no-plots --no-video --out '" +
                            (dir_ / "simulate").string() + "'");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  const std::string events = test::Slurp(dir_ / "team/events.csv");
  EXPECT_THAT(events, HasSubstr("camera_count"));
  EXPECT_EQ(events, test::Slurp(dir_ / "simulate/events.csv"));
  EXPECT_EQ(test::Slurp(dir_ / "team/timeline.csv"), test::Slurp(dir_ / "simulate/timeline.csv"));
  const auto json = [&](const char* run) {
    return nlohmann::json::parse(test::Slurp(dir_ / run / "summary.json"));
  };
  EXPECT_EQ(json("team").at("mean_evaluation"), json("simulate").at("mean_evaluation"));
  EXPECT_EQ(ProcessesWith("--domain " + domain + " "), 0) << "a node was left behind";
  // Every process reported its traffic: 180 steps at 30 Hz, one world state per step and the
  // first (the last to the leader alone), one plan and one decision per step to each of eight
  // robots, each robot's
  // observations to the leader and its command to the leader and the world.
  const nlohmann::json traffic = json("team").at("team");
  EXPECT_EQ(traffic.at("nodes_reporting").size(), 10u);
  const nlohmann::json& topics = traffic.at("topics");
  const auto counts = [&](const char* topic) {
    return std::make_pair(topics.at(topic).at("written").get<long>(),
                          topics.at(topic).at("received").get<long>());
  };
  EXPECT_EQ(counts("rt/vantage/world"), std::make_pair(181L, 181L + 8 * 180L));
  EXPECT_EQ(counts("rt/vantage/plan"), std::make_pair(180L, 8 * 180L));
  EXPECT_EQ(counts("rt/vantage/act"), std::make_pair(180L, 8 * 180L));
  EXPECT_EQ(counts("rt/vantage/observations"), std::make_pair(8 * 180L, 8 * 180L));
  EXPECT_EQ(counts("rt/vantage/command"), std::make_pair(8 * 180L, 2 * 8 * 180L));
  for (const auto& [name, t] : topics.items()) {
    const nlohmann::json& ms = t.at("latency_ms");
    EXPECT_GT(ms.at("p50").get<double>(), 0.0) << name;
    EXPECT_LE(ms.at("p50").get<double>(), ms.at("p99").get<double>()) << name;
    EXPECT_LE(ms.at("p99").get<double>(), ms.at("max").get<double>()) << name;
  }
}

// Robot 4 watches object 1 from 5.0 s; its process is killed (SIGKILL) at 7.0 s. The leader
// loses it at 7.0 s (when its lease runs out, while the team waits for it), and the next step
// gives object 1 to another robot, well within two scheduling periods (0.5 s); the team goes
// on to its end, and no process is left behind.
TEST_F(TeamCliTest, AKilledRobotsTargetsAreReassignedWithinTwoPeriods) {
  const std::string domain = Domain(2);
  const auto team =
      RunWithin(600, "team " + kHallway + " --duration 8 --kill 4@7 --no-plots --domain " + domain +
                         " --out '" + (dir_ / "team").string() + "'");
  ASSERT_EQ(team.exit_code, 0) << team.err;
  EXPECT_THAT(team.err, HasSubstr("robot 4 was killed by signal 9"));
  const test::Csv events = test::ReadCsv(dir_ / "team/events.csv");
  double lost = -1.0, reassigned = -1.0;
  bool watched_before = false;
  for (const auto& e : events.rows) {
    const double t = std::stod(e.at("time_s"));
    if (e.at("event") == "assign" && e.at("robot") == "4" && e.at("targets") == "1" && t < 7.0)
      watched_before = true;
    if (e.at("event") == "robot_lost" && e.at("robot") == "4" && lost < 0.0) lost = t;
    if (e.at("event") == "assign" && e.at("robot") != "4" && e.at("targets").find('1') == 0 &&
        t >= 7.0 && reassigned < 0.0)
      reassigned = t;
  }
  EXPECT_TRUE(watched_before) << "robot 4 did not watch object 1 before the kill";
  EXPECT_NEAR(lost, 7.0, 1.0 / 30.0 + 1e-9);
  ASSERT_GE(reassigned, 7.0) << "object 1 was never reassigned";
  EXPECT_LE(reassigned - 7.0, 2 * 0.25);
  EXPECT_EQ(ProcessesWith("--domain " + domain + " "), 0) << "a node was left behind";
}

// Robot 4's process is killed at 3.0 s and started again 0.5 s (wall clock) later by the
// supervisor: the leader loses it at 3.0 s (when the old process's lease runs out), and counts
// it again once the new process, joining at the world's present step, sends its observations;
// the run goes on to its end.
TEST_F(TeamCliTest, ARestartedRobotRejoins) {
  const std::string domain = Domain(4);
  const auto team = RunWithin(
      600, "team " + kHallway + " --oracle --duration 15 --kill 4@3 --restart 0.5 --no-plots " +
               "--domain " + domain + " --out '" + (dir_ / "team").string() + "'");
  ASSERT_EQ(team.exit_code, 0) << team.err;
  EXPECT_THAT(team.err, HasSubstr("robot 4 was killed by signal 9; starting it again in 0.5 s"));
  double lost = -1.0, rejoined = -1.0;
  for (const auto& e : test::ReadCsv(dir_ / "team/events.csv").rows) {
    if (e.at("robot") != "4") continue;
    if (e.at("event") == "robot_lost") lost = std::stod(e.at("time_s"));
    if (e.at("event") == "robot_rejoined") rejoined = std::stod(e.at("time_s"));
  }
  EXPECT_NEAR(lost, 3.0, 1.0 / 30.0 + 1e-9);
  EXPECT_GE(rejoined, lost);  // the same step when it is back before its lease runs out
  EXPECT_LT(rejoined, 15.0);
  // Once back it moves again (braked while lost): its pan or its base changes after the rejoin.
  const test::Csv timeline = test::ReadCsv(dir_ / "team/timeline.csv");
  std::string at_rejoin;
  for (const auto& row : timeline.rows) {
    if (std::stod(row.at("time_s")) >= rejoined && at_rejoin.empty())
      at_rejoin = row.at("r4_pan") + " " + row.at("r4_x") + " " + row.at("r4_y");
  }
  const auto& last = timeline.rows.back();
  EXPECT_NE(last.at("r4_pan") + " " + last.at("r4_x") + " " + last.at("r4_y"), at_rejoin);
  const nlohmann::json summary = nlohmann::json::parse(test::Slurp(dir_ / "team/summary.json"));
  EXPECT_EQ(summary.at("team").at("nodes_reporting").size(), 10u);
  EXPECT_EQ(ProcessesWith("--domain " + domain + " "), 0) << "a node was left behind";
}

// With a standby leader, the leader's process killed at 4.0 s: the standby, which computed
// every step as the leader did, takes over where it was, and its run is `vantage simulate`'s
// byte for byte but for the takeover event.
TEST_F(TeamCliTest, AStandbyLeaderTakesOverSeamlessly) {
  const std::string domain = Domain(5);
  const auto team = RunWithin(
      600, "team " + kHallway + " --oracle --duration 8 --standby --kill leader@4 --no-plots " +
               "--domain " + domain + " --out '" + (dir_ / "team").string() + "'");
  ASSERT_EQ(team.exit_code, 0) << team.err;
  EXPECT_THAT(team.err, HasSubstr("leader was killed by signal 9; the standby leader goes on"));
  const auto simulate =
      Run("simulate " + kHallway + " --oracle --duration 8 --no-plots --no-video --out '" +
          (dir_ / "simulate").string() + "'");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  std::istringstream events(test::Slurp(dir_ / "team/standby/events.csv"));
  std::string line, others;
  double takeover = -1.0;
  while (std::getline(events, line)) {
    if (line.find(",leader_takeover,") != std::string::npos) {
      takeover = std::stod(line);
    } else {
      others += line + "\n";
    }
  }
  EXPECT_GE(takeover, 4.0 - 1.0 / 30.0 - 1e-9);  // where the standby was when the leader went
  EXPECT_LE(takeover, 4.0 + 1e-9);
  EXPECT_EQ(others, test::Slurp(dir_ / "simulate/events.csv"));
  EXPECT_EQ(test::Slurp(dir_ / "team/standby/timeline.csv"),
            test::Slurp(dir_ / "simulate/timeline.csv"));
  EXPECT_EQ(ProcessesWith("--domain " + domain + " "), 0) << "a node was left behind";
}

// Free-running on the wall clock: the world steps every 1/30 s of wall time whatever the
// others do, and every process goes on at its deadlines with what came. The run keeps real time,
// stays near the lockstep run, and counts what came late or not at all on every topic.
TEST_F(TeamCliTest, AFreeRunningTeamKeepsRealTimeAndCountsLateMessages) {
  const std::string domain = Domain(6);
  const auto team = RunWithin(600, "team " + kHallway +
                                       " --oracle --duration 6 --clock wall --no-plots --domain " +
                                       domain + " --out '" + (dir_ / "team").string() + "'");
  ASSERT_EQ(team.exit_code, 0) << team.err;
  const auto simulate =
      Run("simulate " + kHallway + " --oracle --duration 6 --no-plots --no-video --out '" +
          (dir_ / "simulate").string() + "'");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  const auto json = [&](const char* run) {
    return nlohmann::json::parse(test::Slurp(dir_ / run / "summary.json"));
  };
  const nlohmann::json free = json("team");
  EXPECT_GE(free.at("wall_time_s").get<double>(), 6.0 * 0.98);  // the world's clock is the wall's
  EXPECT_NEAR(free.at("mean_evaluation").get<double>(),
              json("simulate").at("mean_evaluation").get<double>(), 0.15);
  const nlohmann::json& topics = free.at("team").at("topics");
  EXPECT_EQ(topics.at("rt/vantage/world").at("written").get<long>(), 181);
  for (const auto& [name, t] : topics.items()) {
    EXPECT_GE(t.at("late").get<long>(), 0) << name;
    EXPECT_LE(t.at("late").get<long>(), t.at("received").get<long>()) << name;
    EXPECT_GE(t.at("missing").get<long>(), 0) << name;
  }
  // The leader takes each of the 180 steps' observations from eight robots, or counts it missing.
  const nlohmann::json& observations = topics.at("rt/vantage/observations");
  EXPECT_GE(observations.at("received").get<long>() + observations.at("missing").get<long>(),
            8 * 180L);
  EXPECT_EQ(ProcessesWith("--domain " + domain + " "), 0) << "a node was left behind";
}

// The leader killed mid-run: every robot sees it go within its lease, brakes and stops, the
// world stops, and `vantage team` names the leader and exits 1 with nothing left behind.
TEST_F(TeamCliTest, ADeadLeaderStopsTheRobots) {
  const std::string domain = Domain(3);
  std::ofstream(dir_ / "kill_leader.sh")
      << "'" << VANTAGE_BINARY << "' team " << kHallway << " --no-plots --domain " << domain
      << " --out '" << (dir_ / "team").string() << "' > '" << (dir_ / "out").string() << "' 2> '"
      << (dir_ / "err").string() << "' &\nteam=$!\n"
      << "until [ -n \"$(ls "
      << "'" << (dir_ / "team").string() << "'/.partial-*/timeline.csv 2>/dev/null)\" ] && "
      << "[ $(cat '" << (dir_ / "team").string()
      << "'/.partial-*/timeline.csv | wc -l) -gt 20 ]; do sleep 0.05; done\n"
      << "pkill -KILL -f 'node leader .*--domain " << domain << " '\nwait $team\n";
  const int status = std::system(("bash '" + (dir_ / "kill_leader.sh").string() + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = test::Slurp(dir_ / "err");
  EXPECT_THAT(err, HasSubstr("lost the leader at step"));
  EXPECT_THAT(err, HasSubstr("braked and stopped"));
  EXPECT_THAT(err, HasSubstr("team: leader was killed by signal 9; stopped the others"));
  EXPECT_EQ(ProcessesWith("--domain " + domain + " "), 0) << "a node was left behind";
}

TEST_F(TeamCliTest, BadInputIsOneLineAndExitTwo) {
  // Each command line, and what its one line of error must name.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"node flier " + kHallway, "flier"},
      {"node robot --id 99 " + kHallway, "--id 99: no robot 99 in"},
      {"node robot " + kHallway, "a robot node needs --id ROBOT"},
      {"team " + kHallway + " --kill 4-7", "--kill 4-7: expected ROBOT@TIME"},
      {"team " + kHallway + " --kill 12@1", "--kill 12@1: no robot 12 in the scenario"},
      {"node world " + kHallway + " --kill-at 3", "--kill-at is for a robot or a leader node"},
      {"node robot --id 1 --standby " + kHallway, "--standby and --standbys are for a leader node"},
      {"team " + kHallway + " --kill leader@soon",
       "--kill leader@soon: expected ROBOT@TIME or leader@TIME"},
      {"team " + kHallway + " --clock wall --standby",
       "--standby: a standby leader follows a lockstep team"},
      {"team " + kHallway + " --clock sundial", "--clock"},
      {"team " + kHallway + " --restart -1", "--restart"},
      {"team '" + (dir_ / "none.yaml").string() + "'", "none.yaml"},
  };
  for (const auto& [command, message] : cases) {
    const auto r = Run(command);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_THAT(r.err, HasSubstr(message)) << command;
  }
  // A second leader on the domain of a first, which waits for its team.
  const std::string domain = Domain(1);
  const std::string leader = "'" + std::string(VANTAGE_BINARY) + "' node leader " + kHallway +
                             " --domain " + domain + " --timeout 20 --out ";
  std::ofstream(dir_ / "second_leader.sh")
      << leader << "'" << (dir_ / "first").string() << "' > /dev/null 2>&1 &\n"
      << "first=$!\nsleep 1\n"
      << leader << "'" << (dir_ / "second").string() << "' > '" << (dir_ / "out").string()
      << "' 2> '" << (dir_ / "err").string() << "'\n"
      << "rc=$?\nkill $first\nwait $first\nexit $rc\n";
  const int status = std::system(("bash '" + (dir_ / "second_leader.sh").string() + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = test::Slurp(dir_ / "err");
  EXPECT_THAT(err, HasSubstr("a leader is already running on DDS domain " + domain));
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace vantage
