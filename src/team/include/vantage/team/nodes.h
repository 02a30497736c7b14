#pragma once

/// @file
/// The team's processes (docs/team.md): a world that steps the simulation, one robot per camera
/// that renders its own view, runs vision on it and drives its own servos, a leader that fuses
/// the observations, schedules and writes the run's files, and optionally a standby leader that
/// follows it. In lockstep each step goes
/// world -> leader (plan) -> robots (observations) -> leader (act) -> robots (commands) ->
/// world, every process running the loop's own stages (vantage/loop/stages.h) on what the
/// messages carry, so a team run makes the same decisions as `vantage simulate`.

#include <chrono>
#include <cstdint>

#include "vantage/loop/loop.h"
#include "vantage/report/run_report.h"
#include "vantage/team/dds.h"

namespace vantage::team {

/// How a team's processes keep time.
enum class TeamClock {
  /// Each step waits for every message it needs (the world for every command, the leader for
  /// every observation): deterministic, the same run as `vantage simulate`, at the pace of the
  /// slowest process.
  kLockstep,
  /// Free-running: the world steps on the wall clock (one step per period, dt of wall time) with
  /// each robot's newest command, and every process goes on at each step's deadline with what
  /// has come, counting what came late or not at all; as robots on a network run.
  kWall,
};

/// What every node of one team run is given alike. Plain copyable value.
struct NodeOptions {
  std::uint32_t domain = kDefaultDomain;   ///< the team's DDS domain
  TeamClock clock = TeamClock::kLockstep;  ///< every node of a team must use the same
  loop::LoopConfig loop;                   ///< policy, oracle, search regions (as simulate's)
  double duration = -1.0;                  ///< simulated time (s); < 0 keeps the scenario's
  long long seed = -1;                     ///< < 0 keeps the scenario's
  /// How long a node waits for its peers to appear, and then for any one message it needs, before
  /// giving up with an error naming what it waited for. Longer rides out a slow start (each
  /// robot loads OSMesa and its detectors); shorter reports a dead peer sooner.
  std::chrono::milliseconds timeout{60000};
  /// A robot node kills its own process (SIGKILL, no goodbye) at the first step at or after this
  /// simulated time (s), for tests and demonstrations of a robot that fails; < 0 never.
  double kill_at = -1.0;
  /// A leader node: follow the team's leader as its standby (compute every step as it does,
  /// write nothing) and take over when the leader's process loses liveliness. false: be the
  /// leader.
  bool standby = false;
  /// The leader: how many standby leaders it waits for before the first step (they follow from
  /// there); 0 starts without any.
  int standbys = 0;
};

/// The world: publishes the world's state, then each step waits for every robot's command and
/// steps the simulation (sim::StepWorld); free-running (TeamClock::kWall), it steps once per
/// period of wall time with each robot's newest command, holding a robot's last one for up to
/// 15 steps and braking it after. Sends its traffic to the leader at the end, and returns once
/// the leaders are done. Without a leader alive (a standby's counts) it stops with an error.
/// @throws InputError for a scenario the loop cannot run, or when a peer does not answer in time.
void RunWorldNode(const Scenario& scenario, const NodeOptions& options);

/// Robot `robot_id`: each step renders and senses with its own camera on the world and plan it
/// receives, publishes its observations, then runs its servo on the leader's decision and
/// estimates and publishes its command (none while the leader counts it lost: the leader brakes
/// it). Started in the middle of a run (restarted) it joins at the world's newest step.
/// Free-running it takes the newest world state and waits for the step's plan and decision only
/// until their deadlines (a quarter and half a period), else uses the newest it has. When no
/// leader is left alive it brakes (a zero command) and stops with an error.
/// @throws InputError as RunWorldNode, or for a robot id not in the scenario.
void RunRobotNode(const Scenario& scenario, int robot_id, const NodeOptions& options);

/// The leader: runs the loop with sensing, acting and the world delegated to the other processes
/// and records it as `vantage simulate` does (`report` options: output folder, plots; no video:
/// the images stay with the robots), with every process's traffic in summary.json's `team`. A
/// robot whose process loses liveliness (dies, or hangs longer than the lease,
/// TopicQos::lease) is lost: the event `robot_lost`, its camera sees nothing and its base brakes
/// from then on, and the scheduler leaves it out at once (LoopState::lost), reassigning its
/// targets; one whose process answers again (restarted) is counted again (`robot_rejoined`).
/// With NodeOptions::standby it follows the team's leader and takes over where it was when the
/// leader's process loses liveliness (`leader_takeover`); a lockstep team's run then goes on as
/// if nothing happened. A second leader, or a second standby, on the domain is refused.
/// @throws InputError as RunWorldNode, when another leader (or standby) is on the domain, or
/// for a standby of a free-running team.
report::SimulationResult RunLeaderNode(const Scenario& scenario, report::SimulationOptions report,
                                       const NodeOptions& options);

}  // namespace vantage::team
