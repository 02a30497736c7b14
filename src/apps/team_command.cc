#include "team_command.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "vantage/core/error.h"
#include "vantage/io/scenario_io.h"
#include "vantage/team/nodes.h"

extern char** environ;

namespace vantage::cli {
namespace {

// What every node of a run is told alike, and the command line that tells it.
struct RunFlags {
  std::string scenario;
  std::string policy = "paper";
  bool oracle = false;
  double duration = -1.0;
  long long seed = -1;
  long long domain = -1;  // -1: 0 for a node, one from the process id for a team
  double timeout = 60.0;
  std::string clock = "lockstep";

  team::NodeOptions Options() const {
    team::NodeOptions o;
    o.clock = clock == "wall" ? team::TeamClock::kWall : team::TeamClock::kLockstep;
    o.domain = static_cast<std::uint32_t>(domain < 0 ? 0 : domain);
    o.loop.policy = ParsePolicy(policy);
    o.loop.oracle = oracle;
    o.duration = duration;
    o.seed = seed;
    o.timeout = std::chrono::milliseconds(std::llround(timeout * 1000.0));
    return o;
  }

  std::vector<std::string> Arguments() const {
    std::vector<std::string> a = {scenario,
                                  "--policy",
                                  policy,
                                  "--domain",
                                  std::to_string(domain),
                                  "--timeout",
                                  FormatNumber(timeout, 6),
                                  "--clock",
                                  clock};
    if (oracle) a.push_back("--oracle");
    if (duration >= 0.0) a.insert(a.end(), {"--duration", FormatNumber(duration, 17)});
    if (seed >= 0) a.insert(a.end(), {"--seed", std::to_string(seed)});
    return a;
  }
};

void AddRunOptions(CLI::App* cmd, RunFlags* f) {
  cmd->add_option("--policy", f->policy, "Scheduling policy: paper or balanced [default paper]")
      ->check(CLI::IsMember({"paper", "balanced"}));
  cmd->add_flag("--oracle", f->oracle,
                "Use ground-truth target estimates instead of vision (for comparison)");
  cmd->add_option("--duration", f->duration, "Simulated time (s) [default: the scenario's]")
      ->check(DecimalNumber() & Within(0.0, HUGE_VAL, /*above=*/true));
  cmd->add_option("--seed", f->seed, "Seed [default: the scenario's]")
      ->check(DecimalNumber(true) & Within(0.0, UINT32_MAX));
  cmd->add_option("--domain", f->domain,
                  "DDS domain of the team, 0-230 [default: 0 for a node; for a team one of "
                  "1-200 from its process id, so that teams on one machine stay apart]")
      ->check(DecimalNumber(true) & Within(-1, 230));
  cmd->add_option("--clock", f->clock,
                  "lockstep: every step waits for every message (the same run as `vantage "
                  "simulate`); wall: free-running, the world steps on the wall clock and late or "
                  "missing messages are counted [default lockstep]")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  cmd->add_option("--timeout", f->timeout,
                  "Seconds a node waits for its peers, and then for any message it needs, "
                  "before it gives up [default 60]")
      ->check(DecimalNumber() & Within(0.0, 86400.0, /*above=*/true));
}

struct NodeFlags {
  RunFlags run;
  std::string role;
  int id = -1;
  double kill_at = -1.0;
  std::string out = "out/team";
  bool no_plots = false;
  bool standby = false;
  int standbys = 0;
};

void RunNode(const NodeFlags& f) {
  const Scenario scenario = LoadScenario(f.run.scenario);
  team::NodeOptions options = f.run.Options();
  options.kill_at = f.kill_at;
  options.standby = f.standby;
  options.standbys = f.standbys;
  if (f.role == "world") {
    team::RunWorldNode(scenario, options);
  } else if (f.role == "robot") {
    bool known = false;
    for (const RobotSpec& r : scenario.robots) known = known || r.id == f.id;
    VANTAGE_THROW_UNLESS(known,
                         "--id " << f.id << ": no robot " << f.id << " in " << f.run.scenario);
    team::RunRobotNode(scenario, f.id, options);
  } else {
    InstallInterruptHandlers();
    report::SimulationOptions report;
    report.out = f.out;
    report.plots = !f.no_plots;
    report.progress = false;
    report.stop = [] { return InterruptSignal() != 0; };
    const report::SimulationResult r = team::RunLeaderNode(scenario, report, options);
    if (r.interrupted && r.duration <= 0.0) {
      throw Interrupted(InterruptSignal(),
                        "team leader stopped before its team was there; nothing written");
    }
    std::printf(
        "team %s (%s%s, seed %u): %.1f s simulated in %.1f s (%.2fx real time), %ld frames "
        "rendered\n  mean evaluation %.3f, time above threshold %.0f %%, handoffs %d, energy %.0f "
        "J\n  wrote %s/: timeline.csv, events.csv, summary.json%s\n",
        std::filesystem::path(r.scenario).filename().c_str(), r.policy.c_str(),
        r.oracle ? ", oracle" : "", r.seed, r.duration, r.wall_time, r.realtime_factor,
        r.frames_rendered, r.mean_evaluation, 100.0 * r.fraction_above, r.handoffs, r.total_energy,
        f.out.c_str(), report.plots ? ", topdown.png, evaluation.png" : "");
    if (r.interrupted) {
      throw Interrupted(InterruptSignal(),
                        "team leader interrupted at t = " + FormatNumber(r.duration, 4) +
                            " s; everything up to there is written");
    }
  }
}

// ---- vantage team: the processes on this machine ------------------------------------------------

struct TeamFlags {
  RunFlags run;
  std::string out = "out/team";
  bool no_plots = false;
  std::vector<std::string> kills;  // ROBOT@TIME
  double restart = -1.0;           // start a robot that fails again after this (s); < 0 never
  bool standby = false;            // start a standby leader too
};

// How often `--restart` starts one robot again before the team goes on without it.
constexpr int kMaxRestarts = 3;

// --kill ROBOT@TIME or leader@TIME: the process's name ("robot 3", "leader") and the simulated
// time (s).
std::pair<std::string, double> ParseKill(const std::string& text, const Scenario& scenario) {
  const size_t at = text.find('@');
  int id = 0;
  double time = -1.0;
  bool ok = at != std::string::npos;
  const bool leader = ok && text.substr(0, at) == "leader";
  try {
    size_t used = 0;
    if (ok && !leader) id = std::stoi(text.substr(0, at), &used);
    ok = ok && (leader || used == at);
    if (ok) time = std::stod(text.substr(at + 1), &used);
    ok = ok && used == text.size() - at - 1 && std::isfinite(time) && time >= 0.0;
  } catch (const std::exception&) {
    ok = false;
  }
  VANTAGE_THROW_UNLESS(ok, "--kill " << text << ": expected ROBOT@TIME or leader@TIME, e.g. 3@6.5");
  if (leader) return {"leader", time};
  bool known = false;
  for (const RobotSpec& r : scenario.robots) known = known || r.id == id;
  VANTAGE_THROW_UNLESS(known, "--kill " << text << ": no robot " << id << " in the scenario");
  return {"robot " + std::to_string(id), time};
}

struct Child {
  std::string name;  // "world", "leader", "robot 3"
  pid_t pid = 0;
  std::vector<std::string> restart_args;  // a robot's command line when it is started again
  bool running = true;
  int status = 0;
  int restarts = 0;
  std::chrono::steady_clock::time_point restart_at;  // when a robot that failed starts again
  bool restart_due = false;
};

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ);
  VANTAGE_THROW_UNLESS(
      rc == 0, "team: cannot start '" << args[1] << " " << args[2] << "': " << std::strerror(rc));
  return pid;
}

std::string Describe(const Child& c) {
  if (WIFSIGNALED(c.status))
    return c.name + " was killed by signal " + std::to_string(WTERMSIG(c.status));
  return c.name + " exited with " + std::to_string(WEXITSTATUS(c.status));
}

// Ends every child still running: SIGTERM, then SIGKILL after a grace period.
void StopAll(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  for (Child& c : children) {
    while (c.running) {
      if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) {
        c.running = false;
      } else if (std::chrono::steady_clock::now() > end) {
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &c.status, 0);
        c.running = false;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
}

bool Succeeded(const Child& c) { return WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0; }
bool IsRobot(const Child& c) { return c.name.rfind("robot", 0) == 0; }

// Starts the team's processes: the world, the robots, the leader and its standby.
std::vector<Child> StartTeam(const TeamFlags& f, const Scenario& scenario) {
  std::map<std::string, double> kill_at;
  for (const std::string& k : f.kills) kill_at.insert(ParseKill(k, scenario));
  std::vector<Child> children;
  const std::vector<std::string> common = f.run.Arguments();
  const auto command_line = [&](std::vector<std::string> role) {
    std::vector<std::string> args = {"vantage", "node"};
    args.insert(args.end(), role.begin(), role.end());
    args.insert(args.end(), common.begin(), common.end());
    return args;
  };
  const auto start = [&](const std::string& name, const std::vector<std::string>& role) {
    std::vector<std::string> first = role;
    if (kill_at.count(name))
      first.insert(first.end(), {"--kill-at", FormatNumber(kill_at[name], 17)});
    Child c;
    c.name = name;
    c.pid = Spawn(command_line(first));
    if (f.restart >= 0.0 && IsRobot(c)) c.restart_args = command_line(role);
    children.push_back(std::move(c));
  };
  try {
    start("world", {"world"});
    for (const RobotSpec& r : scenario.robots) {
      start("robot " + std::to_string(r.id), {"robot", "--id", std::to_string(r.id)});
    }
    std::vector<std::string> leader = {"leader", "--out", f.out};
    if (f.no_plots) leader.push_back("--no-plots");
    std::vector<std::string> primary = leader;
    if (f.standby) primary.insert(primary.end(), {"--standbys", "1"});
    start("leader", primary);
    if (f.standby) {
      leader[2] = (std::filesystem::path(f.out) / "standby").string();
      leader.push_back("--standby");
      start("standby leader", leader);
    }
  } catch (...) {
    StopAll(children);
    throw;
  }
  return children;
}

// Supervises the team until its leaders end: a robot that fails is started again (--restart)
// or left to the leader, a leader that fails is left to the standby while it runs; the first
// other failure is returned, and ends the team.
std::string Supervise(std::vector<Child>& children, const TeamFlags& f) {
  const auto leading = [&] {
    for (const Child& c : children) {
      if (c.running && c.name.find("leader") != std::string::npos) return true;
    }
    return false;
  };
  const auto others_lead = [&](const Child& gone) {
    for (const Child& c : children) {
      if (&c != &gone && c.running && c.name.find("leader") != std::string::npos) return true;
    }
    return false;
  };
  std::string failure;
  while (leading() && failure.empty()) {
    if (InterruptSignal() != 0) {
      for (Child& c : children) {  // the leaders write what they have
        if (c.running && c.name.find("leader") != std::string::npos) kill(c.pid, SIGINT);
      }
      for (Child& c : children) {
        if (c.running && c.name.find("leader") != std::string::npos) {
          waitpid(c.pid, &c.status, 0);
          c.running = false;
        }
      }
      break;
    }
    for (Child& c : children) {
      if (c.restart_due && std::chrono::steady_clock::now() >= c.restart_at) {
        c.restart_due = false;
        c.pid = Spawn(c.restart_args);
        c.running = true;
        ++c.restarts;
      }
      if (!c.running || waitpid(c.pid, &c.status, WNOHANG) != c.pid) continue;
      c.running = false;
      if (Succeeded(c)) continue;
      if (!c.restart_args.empty() && c.restarts < kMaxRestarts) {  // it rejoins
        std::fprintf(stderr, "team: %s; starting it again in %s s\n", Describe(c).c_str(),
                     FormatNumber(f.restart, 3).c_str());
        c.restart_due = true;
        c.restart_at = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(std::llround(f.restart * 1000.0));
      } else if (IsRobot(c)) {  // the leader goes on without it
        std::fprintf(stderr, "team: %s; the leader goes on without it\n", Describe(c).c_str());
      } else if (c.name == "leader" && others_lead(c)) {
        std::fprintf(stderr, "team: %s; the standby leader goes on (its files: %s)\n",
                     Describe(c).c_str(),
                     (std::filesystem::path(f.out) / "standby").string().c_str());
      } else if (failure.empty()) {
        failure = Describe(c);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // After the leaders, or a failure, the others end by themselves (robots brake without a
  // leader); give them a moment before stopping them.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (Child& c : children) {
    while (c.running && std::chrono::steady_clock::now() < end) {
      if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) {
        c.running = false;
        if (failure.empty() && !Succeeded(c) && c.name == "world") failure = Describe(c);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
  return failure;
}

void RunTeam(TeamFlags f) {
  InstallInterruptHandlers();
  const Scenario scenario = LoadScenario(f.run.scenario);  // bad input fails before any process
  for (const std::string& k : f.kills) ParseKill(k, scenario);
  VANTAGE_THROW_UNLESS(!f.standby || f.run.clock == "lockstep",
                       "--standby: a standby leader follows a lockstep team only (--clock "
                       "lockstep), not --clock "
                           << f.run.clock);
  if (f.run.domain < 0) f.run.domain = 1 + getpid() % 200;
  std::vector<Child> children = StartTeam(f, scenario);
  const std::string failure = Supervise(children, f);
  StopAll(children);
  if (InterruptSignal() != 0) {
    throw Interrupted(InterruptSignal(),
                      "team interrupted; the leader wrote what it had to " + f.out);
  }
  if (!failure.empty()) throw TeamFailure("team: " + failure + "; stopped the others");
  for (const Child& c : children) {
    if (c.name.find("leader") != std::string::npos && Succeeded(c)) return;
  }
  for (const Child& c : children) {
    if (c.name == "leader") throw TeamFailure("team: " + Describe(c));
  }
}

}  // namespace

void AddTeamCommands(CLI::App& app) {
  auto node = std::make_shared<NodeFlags>();
  CLI::App* n = app.add_subcommand(
      "node",
      "One process of a team over DDS (docs/team.md): the world (steps the simulation), a "
      "robot (renders its camera, runs vision and its servos) or the leader (fuses, schedules, "
      "writes timeline.csv, events.csv and summary.json). `vantage team` starts them all.");
  n->add_option("role", node->role, "world, leader or robot")
      ->required()
      ->check(CLI::IsMember({"world", "leader", "robot"}));
  n->add_option("scenario", node->run.scenario, "Scenario YAML (docs/scenario.md)")->required();
  n->add_option("--id", node->id, "The robot's id (a robot node)");
  n->add_option("--out", node->out, "Output folder of the leader [default out/team]");
  n->add_flag("--no-plots", node->no_plots, "Leader: skip the PNG figures");
  n->add_option("--kill-at", node->kill_at,
                "Robot or leader: kill this process (SIGKILL) at this simulated time (s), a "
                "process that fails, for tests and demonstrations")
      ->check(DecimalNumber() & Within(0.0, HUGE_VAL));
  n->add_flag("--standby", node->standby,
              "Leader: follow the team's leader as its standby (compute every step as it does, "
              "write nothing) and take over if its process dies");
  n->add_option("--standbys", node->standbys,
                "Leader: standby leaders to wait for before the first step [default 0]")
      ->check(CLI::Range(0, 8));
  AddRunOptions(n, &node->run);
  n->callback([node] {
    VANTAGE_THROW_UNLESS(node->role == "robot" || node->id == -1,
                         "--id is for a robot node, not a " << node->role);
    VANTAGE_THROW_UNLESS(node->role != "world" || node->kill_at < 0.0,
                         "--kill-at is for a robot or a leader node, not the world");
    VANTAGE_THROW_UNLESS(node->role == "leader" || (!node->standby && node->standbys == 0),
                         "--standby and --standbys are for a leader node, not a " << node->role);
    VANTAGE_THROW_UNLESS(node->role != "robot" || node->id != -1, "a robot node needs --id ROBOT");
    RunNode(*node);
  });

  auto team = std::make_shared<TeamFlags>();
  CLI::App* t = app.add_subcommand(
      "team",
      "Run a scenario as a team of processes over DDS on this machine: one world, one leader "
      "and one process per robot, supervised; in lockstep, the same run as `vantage simulate` "
      "(docs/team.md). Without a scenario: the paper's hallway.");
  t->add_option("scenario", team->run.scenario,
                "Scenario YAML [default data/scenarios/paper_fig6_hallway.yaml]");
  t->add_option("--out", team->out, "Output folder [default out/team]");
  t->add_flag("--no-plots", team->no_plots, "Skip the PNG figures");
  t->add_option("--kill", team->kills,
                "ROBOT@TIME: kill robot ROBOT's process at simulated time TIME (s), a robot "
                "that fails; the leader loses it and reassigns its targets (repeatable); "
                "leader@TIME kills the leader");
  t->add_flag("--standby", team->standby,
              "Also start a standby leader, which follows the leader and takes over if its "
              "process dies; it writes its files into OUT/standby");
  t->add_option("--restart", team->restart,
                "SECONDS: start a robot process that fails again this long (wall clock) after, "
                "up to 3 times, as a supervisor on a robot would; it joins at the world's "
                "present step and the leader counts it again")
      ->check(DecimalNumber() & Within(0.0, 3600.0));
  AddRunOptions(t, &team->run);
  t->callback([team] {
    TeamFlags f = *team;
    if (f.run.scenario.empty()) f.run.scenario = DataDir() + "/scenarios/paper_fig6_hallway.yaml";
    RunTeam(f);
  });
}

}  // namespace vantage::cli
