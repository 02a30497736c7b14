#include "vantage/team/nodes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "vantage/core/error.h"
#include "vantage/loop/stages.h"
#include "vantage/sim/world.h"

namespace vantage::team {
namespace {

using Clock = std::chrono::steady_clock;

// How long the leader waits in a step for a robot process that is rejoining: one slower than
// this joins at a later step, and the team does not stall on it.
constexpr std::chrono::milliseconds kJoinWait{2000};

// How long, at the end of a run, a process waits to hand its traffic to the leader, and the
// leader for every process's: past it the summary lists who reported.
constexpr std::chrono::milliseconds kTrafficWait{3000};

int RobotCount(const loop::LoopSetup& setup) {
  return static_cast<int>(setup.scenario.robots.size());
}

// Waits until `ready` or the timeout; throws naming `what` when it does not come. Returns
// false when `stop` (if given) says to stop first.
template <typename Ready>
bool WaitUntil(Ready ready, std::chrono::milliseconds timeout, const std::string& what,
               const std::function<bool()>& stop = nullptr) {
  const auto end = Clock::now() + timeout;
  while (!ready()) {
    if (stop && stop()) return false;
    VANTAGE_THROW_UNLESS(Clock::now() < end,
                         "team: no " << what << " within " << timeout.count() / 1000.0 << " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// A reader, the messages taken from it for later steps, and which robot each writer is.
template <typename Message>
class Inbox {
 public:
  Inbox(const Participant& participant, const TopicQos& qos) : reader_(participant, qos) {}
  Reader<Message>& reader() { return reader_; }

  // The messages of `step` from every key in `expected` (`key` gives a message's; one per key,
  // the first; earlier steps are dropped, counted late, later ones kept), by key, and from any
  // other key that sent one for the step by then. `check` runs while waiting and may shrink
  // `expected` (a robot found lost) or throw (the leader gone); `enough`, when given, must also
  // hold of what came (a robot rejoining is waited for). Throws naming `what` when they do not
  // all come within the timeout.
  template <typename Key>
  std::map<int, Message> Gather(
      long step, std::set<int>& expected, std::chrono::milliseconds timeout,
      const std::string& what, Key key, const std::function<void(std::set<int>&)>& check = nullptr,
      const std::function<bool(const std::map<int, Message>&)>& enough = nullptr) {
    std::map<int, Message> got;
    const bool complete = Collect(step, expected, Clock::now() + timeout, key, check, enough, got);
    VANTAGE_THROW_UNLESS(complete, "team: step " << step << ": " << got.size() << " of "
                                                 << expected.size() << " " << what << " within "
                                                 << timeout.count() / 1000.0 << " s");
    return got;
  }

  // Free-running: as Gather, but what has not come by `deadline` is counted missing and the
  // step goes on without it.
  template <typename Key>
  std::map<int, Message> GatherBy(
      long step, std::set<int>& expected, Clock::time_point deadline, Key key,
      const std::function<void(std::set<int>&)>& check = nullptr,
      const std::function<bool(const std::map<int, Message>&)>& enough = nullptr) {
    std::map<int, Message> got;
    Collect(step, expected, deadline, key, check, enough, got);
    for (int k : expected) missing_ += got.count(k) > 0 ? 0 : 1;
    return got;
  }

  // Free-running: the message of `step` of a single writer's topic if it comes by `deadline`.
  std::optional<Message> By(long step, Clock::time_point deadline,
                            const std::function<void(std::set<int>&)>& check = nullptr) {
    std::set<int> one = {0};
    std::map<int, Message> got = GatherBy(
        step, one, deadline, [](const Message&) { return 0; }, check);
    if (got.empty()) return std::nullopt;
    return std::move(got.begin()->second);
  }

  // Free-running: the newest message there of a step after `after`, waiting up to `timeout` for
  // one (`check` as in Gather); the steps it skips over are counted missing, older messages
  // dropped.
  Message Next(long after, std::chrono::milliseconds timeout, const std::string& what,
               const std::function<void(std::set<int>&)>& check = nullptr) {
    const auto any = [](const Message&) { return 0; };
    std::set<int> none;
    WaitUntil(
        [&] {
          if (check) check(none);
          for (const Message& m : pending_) {
            if (m.step > after) return true;
          }
          reader_.Wait(std::chrono::milliseconds(2));
          Pull(any);
          return false;
        },
        timeout, what);
    std::vector<Message> keep;
    for (Message& m : pending_) {
      if (keep.empty() || m.step > keep.back().step) {
        keep.assign(1, std::move(m));
      }
    }
    pending_.clear();
    if (after >= 0) missing_ += std::max(0L, static_cast<long>(keep.back().step) - after - 1);
    return std::move(keep.back());
  }

  // Free-running: the newest message there of a step at or before `step`, without waiting;
  // older ones are dropped (superseded), later ones kept.
  std::optional<Message> Latest(long step) {
    Pull([](const Message&) { return 0; });
    std::optional<Message> newest;
    std::vector<Message> keep;
    for (Message& m : pending_) {
      if (m.step > step) {
        keep.push_back(std::move(m));
      } else if (!newest || m.step >= newest->step) {
        newest = std::move(m);
      }
    }
    pending_ = std::move(keep);
    return newest;
  }

  // Free-running: `current` becomes the message of `step` if it comes by `deadline` (By), else
  // the newest there of an earlier step (Latest); with neither it stays as it was.
  void Fresh(long step, Clock::time_point deadline,
             const std::function<void(std::set<int>&)>& check, Message& current) {
    if (std::optional<Message> m = By(step, deadline, check)) {
      current = std::move(*m);
    } else if (std::optional<Message> latest = Latest(step)) {
      current = std::move(*latest);
    }
  }

  // Every message there, oldest first, without waiting (`key` as in Gather).
  template <typename Key>
  std::vector<Message> TakeAll(Key key) {
    Pull(key);
    std::vector<Message> out;
    out.swap(pending_);
    return out;
  }

  // The reader's traffic with the late and missing samples counted here.
  report::TopicTraffic Traffic() const {
    report::TopicTraffic t = reader_.Traffic();
    t.late = late_;
    t.missing = missing_;
    return t;
  }

  // The newest step of the messages there (waiting for the first and, unless it is the run's
  // first step, a moment for the rest of the history a durable writer sends a reader that joins
  // late): where a process that starts in the middle of a run begins.
  long NewestStep(std::chrono::milliseconds timeout, const std::string& what) {
    const auto any = [](const Message&) { return 0; };
    WaitUntil(
        [&] {
          reader_.Wait(std::chrono::milliseconds(20));
          Pull(any);
          return !pending_.empty();
        },
        timeout, what);
    long newest = 0;
    for (const Message& m : pending_) newest = std::max(newest, static_cast<long>(m.step));
    if (newest == 0) return 0;  // the run's start: there is nothing older to wait for
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    Pull(any);
    for (const Message& m : pending_) newest = std::max(newest, static_cast<long>(m.step));
    return newest;
  }

  // One message of `step` (a single writer's topic).
  Message One(long step, std::chrono::milliseconds timeout, const std::string& what,
              const std::function<void(std::set<int>&)>& check = nullptr) {
    std::set<int> one = {0};
    return Gather(
               step, one, timeout, what, [](const Message&) { return 0; }, check)
        .at(0);
  }

  // Collects the messages of `step` (see Gather) until they are all there or `end`; whether
  // they are. On an exception the messages collected go back for whoever gathers again.
  template <typename Key>
  bool Collect(long step, std::set<int>& expected, Clock::time_point end, Key key,
               const std::function<void(std::set<int>&)>& check,
               const std::function<bool(const std::map<int, Message>&)>& enough,
               std::map<int, Message>& got) {
    const auto complete = [&] {
      bool all = !enough || enough(got);
      for (int k : expected) all = all && got.count(k) > 0;
      return all;
    };
    try {
      for (;;) {
        std::vector<Message> keep;
        for (Message& m : pending_) {
          if (m.step == step) {
            got.emplace(key(m), std::move(m));
          } else if (m.step > step) {
            keep.push_back(std::move(m));
          } else {
            ++late_;
          }
        }
        pending_ = std::move(keep);
        if (complete()) return true;  // what is there counts before any news of a peer gone
        if (check) check(expected);
        if (complete()) return true;
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
        if (left.count() <= 0) return false;
        reader_.Wait(std::min(left, std::chrono::milliseconds(20)));
        Pull(key);
      }
    } catch (...) {
      // Whoever catches (a standby leader taking over) gathers the same step again.
      for (auto& [k, m] : got) pending_.push_back(std::move(m));
      throw;
    }
  }

  // Takes what came, noting which key each writer speaks for.
  template <typename Key>
  void Pull(Key key) {
    for (auto& [m, writer] : reader_.TakeWithWriters()) {
      writers_[writer] = key(m);
      newest_[key(m)] = writer;
      pending_.push_back(std::move(m));
    }
  }

  // The keys of the writers that lost liveliness since the last call.
  std::vector<int> Lost() {
    std::vector<int> out;
    for (std::uint64_t w : reader_.TakeLostWriters()) {
      dead_.insert(w);
      const auto it = writers_.find(w);
      if (it != writers_.end()) out.push_back(it->second);
    }
    return out;
  }

  // Whether the newest writer that spoke for `key` has lost liveliness (as Lost() reported).
  bool Dead(int key) const {
    const auto it = newest_.find(key);
    return it != newest_.end() && dead_.count(it->second) > 0;
  }

 private:
  Reader<Message> reader_;
  std::vector<Message> pending_;
  std::map<std::uint64_t, int> writers_;  // writer handle -> key
  std::map<int, std::uint64_t> newest_;   // key -> the writer that last spoke for it
  std::set<std::uint64_t> dead_;          // writers Lost() reported
  long late_ = 0, missing_ = 0;           // see report::TopicTraffic
};

// One process's traffic: its readers' and writers' counts summed per topic.
TrafficMessage Tally(const std::string& node, Clock::time_point since,
                     const std::vector<report::TopicTraffic>& topics) {
  TrafficMessage t;
  t.node = node;
  t.wall_s = std::chrono::duration<double>(Clock::now() - since).count();
  t.topics = report::MergeTopics(topics);
  return t;
}

// Sends a process's traffic to the leader as it ends, and lets it arrive before the process
// exits; a leader already gone gets nothing.
void SendTraffic(const Participant& participant, const TrafficMessage& traffic) {
  Writer<TrafficMessage> out(participant);
  const auto end = Clock::now() + kTrafficWait;
  while (out.MatchedReaders() == 0 && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (out.MatchedReaders() == 0) return;
  out.Write(traffic);
  out.WaitForAcknowledgements(kTrafficWait);
}

loop::LoopSetup SetupOf(const Scenario& scenario, const NodeOptions& options) {
  return loop::MakeLoopSetup(scenario, options.loop, options.duration, options.seed);
}

bool FreeRunning(const NodeOptions& options) { return options.clock == TeamClock::kWall; }

// Free-running: one step of simulated time on the wall clock.
std::chrono::steady_clock::duration Period(const loop::LoopSetup& setup) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(setup.dt));
}

// Free-running: a robot whose command has not come for this many steps is braked by the world
// (a robot on a network would stop when its link goes quiet); until then its last one holds.
constexpr long kHoldSteps = 15;

// ---- the leader's delegates -------------------------------------------------------------------

// The sense stage from the robots' observations, merged as Sense merges its cameras.
loop::SenseOutput MergeObservations(const loop::LoopSetup& setup, const loop::LoopState& state,
                                    const std::vector<ObservationsMessage>& observations) {
  const size_t n = setup.scenario.robots.size();
  loop::SenseOutput out;
  out.frames.resize(n);
  out.since_full = state.since_full;
  out.missed = state.missed;
  out.proximity.resize(n);  // each robot's own, used by its own servo
  out.sightings.resize(state.belief.empty() ? 0 : n);
  for (size_t i = 0; i < n; ++i) {
    const ObservationsMessage& o = observations[i];
    out.frames[i].captured = o.captured;
    out.since_full[i] = o.since_full;
    out.missed[i] = o.missed;
    for (const vision::TargetMeasurement& m : o.targets) out.measurements.push_back(m);
    if (!out.sightings.empty()) out.sightings[i] = o.sightings;
    out.frames_rendered += o.frames_rendered;
    out.frames_processed += o.frames_processed;
    out.render_s += o.render_s;
    out.vision_s += o.vision_s;
  }
  return out;
}

}  // namespace

// ---- world ------------------------------------------------------------------------------------

void RunWorldNode(const Scenario& scenario, const NodeOptions& options) {
  const loop::LoopSetup setup = SetupOf(scenario, options);
  const int n = RobotCount(setup);
  Participant participant(options.domain);
  Writer<WorldMessage> world_out(participant);
  Inbox<CommandMessage> commands(participant, {});
  Inbox<PlanMessage> leader(participant, {});  // only to see the leader go
  WaitUntil([&] { return world_out.MatchedReaders() >= n + 1; }, options.timeout,
            "leader and robots reading the world");
  const auto by_robot = [&](const CommandMessage& m) {
    return static_cast<int>(loop::RobotIndex(setup, m.command.robot_id));
  };
  // The leader speaks for a robot it has lost; without the leader nothing can go on.
  bool leader_lost = false;
  const std::function<void(std::set<int>&)> leader_alive = [&](std::set<int>&) {
    // Its plans are never taken here, so any writer lost on the topic is a leader's; a
    // standby's plan writer alive takes over.
    leader_lost = leader_lost || !leader.reader().TakeLostWriters().empty();
    VANTAGE_THROW_UNLESS(!leader_lost || leader.reader().AliveWriters() > 0,
                         "team: the world lost the leader; stopping");
  };
  sim::WorldState world = loop::StartLoop(setup).world;
  const auto start = Clock::now();
  std::vector<CommandMessage> held(static_cast<size_t>(n));  // free-running: the last used
  for (size_t i = 0; i < held.size(); ++i) {
    held[i].step = -1;
    held[i].command.robot_id = setup.scenario.robots[i].id;
  }
  for (long k = 0; k < setup.steps; ++k) {
    world_out.Write({k, world});
    std::set<int> all;
    for (int i = 0; i < n; ++i) all.insert(i);
    std::vector<sim::RobotCommand> step_commands;
    if (!FreeRunning(options)) {
      const std::map<int, CommandMessage> got =
          commands.Gather(k, all, options.timeout, "robot commands", by_robot, leader_alive);
      for (const auto& [i, m] : got) step_commands.push_back(m.command);
    } else {
      // The step's commands that come within its period; a robot without one keeps its last
      // for a while, then is braked.
      const auto deadline = start + (k + 1) * Period(setup);
      const std::map<int, CommandMessage> got =
          commands.GatherBy(k, all, deadline, by_robot, leader_alive);
      std::this_thread::sleep_until(deadline);
      for (int i = 0; i < n; ++i) {
        CommandMessage& h = held[static_cast<size_t>(i)];
        if (got.count(i)) h = got.at(i);
        if (k - h.step > kHoldSteps) {
          sim::RobotCommand stop;
          stop.robot_id = h.command.robot_id;
          h.command = stop;
        }
        step_commands.push_back(h.command);
      }
    }
    world = sim::StepWorld(world, setup.scenario, step_commands, setup.dt).first;
  }
  world_out.Write({setup.steps, world});
  SendTraffic(participant, Tally("world", start, {world_out.Traffic(), commands.Traffic()}));
  // Stay until the leader has the last state (a reader gone means it is done).
  WaitUntil([&] { return world_out.MatchedReaders() == 0; }, options.timeout,
            "end of the leader and robots");
}

// ---- robot ------------------------------------------------------------------------------------

namespace {

// The robot's own part of the loop's state, brought to step k by the world and the leader.
void Receive(const WorldMessage& world, const PlanMessage& plan, long k, loop::LoopState& replica) {
  replica.world = world.world;
  replica.step = static_cast<int>(k);
  replica.decision = plan.decision;
  replica.decided = plan.decided;
  replica.predicted = plan.predicted;
  for (size_t j = 0; j < replica.belief.size() && j < plan.belief.size(); ++j) {
    replica.belief[j].X_WB = plan.belief[j].X_WB;
    replica.belief[j].covariance = plan.belief[j].covariance;
  }
}

// What robot i's camera saw, as the leader merges it.
ObservationsMessage Observed(const loop::LoopState& replica, const sim::GroundTruth& truth,
                             const loop::SenseOutput& sensed, size_t i, int robot_id, long k) {
  ObservationsMessage seen;
  seen.time = replica.world.time;
  seen.step = k;
  seen.robot_id = robot_id;
  seen.X_WB = replica.belief.empty() ? truth.robots[i].base : replica.belief[i].X_WB;
  if (!replica.belief.empty()) seen.covariance = replica.belief[i].covariance;
  seen.pan = truth.robots[i].pan;
  seen.captured = sensed.frames[i].captured;
  seen.since_full = sensed.since_full[i];
  seen.missed = sensed.missed[i];
  seen.targets = sensed.measurements;
  if (!sensed.sightings.empty()) seen.sightings = sensed.sightings[i];
  seen.frames_rendered = static_cast<int>(sensed.frames_rendered);
  seen.frames_processed = static_cast<int>(sensed.frames_processed);
  seen.render_s = sensed.render_s;
  seen.vision_s = sensed.vision_s;
  return seen;
}

}  // namespace

void RunRobotNode(const Scenario& scenario, int robot_id, const NodeOptions& options) {
  NodeOptions own = options;
  own.loop.threads = 1;  // one camera
  const loop::LoopSetup setup = SetupOf(scenario, own);
  const size_t i = loop::RobotIndex(setup, robot_id);
  loop::Perception perception(setup, !setup.config.oracle);
  loop::LoopState replica = loop::StartLoop(setup);
  Participant participant(options.domain);
  Inbox<WorldMessage> worlds(participant, {});
  Inbox<PlanMessage> plans(participant, {});
  Inbox<ActMessage> acts(participant, {});
  Writer<ObservationsMessage> observations(participant);
  Writer<CommandMessage> commands(participant);
  WaitUntil([&] { return observations.MatchedReaders() >= 1 && commands.MatchedReaders() >= 2; },
            options.timeout, "leader and world reading robot " + std::to_string(robot_id));
  // Without a leader the robot brakes and stops.
  const auto brake = [&](long k) {
    CommandMessage stop;
    stop.step = k;
    stop.command.robot_id = robot_id;
    commands.Write(stop);
  };
  // A robot started in the middle of a run (restarted after a failure) joins at the world's
  // present step; the leader counts it again once its observations come.
  long k = worlds.NewestStep(options.timeout, "world state");
  const auto start = Clock::now();
  bool leader_lost = false;
  const std::function<void(std::set<int>&)> leader_alive = [&](std::set<int>&) {
    leader_lost = leader_lost || !plans.reader().TakeLostWriters().empty();
    if (!leader_lost || plans.reader().AliveWriters() > 0) return;  // a standby leads on
    brake(k);
    VANTAGE_THROW("team: robot " << robot_id << " lost the leader at step " << k
                                 << "; braked and stopped");
  };
  // Free-running: the newest world state, the step's plan if it comes within a quarter period
  // (else the newest), the step's decision within half a period (else the last one).
  const bool free = FreeRunning(options);
  PlanMessage plan;
  ActMessage act;
  act.step = plan.step = -1;
  for (;; ++k) {
    if (!free && k >= setup.steps) break;
    const WorldMessage world =
        free ? worlds.Next(k - 1, options.timeout, "world state", leader_alive)
             : worlds.One(k, options.timeout, "world state", leader_alive);
    k = world.step;
    if (k >= setup.steps) break;  // free-running: the world's last state
    if (options.kill_at >= 0.0 && world.world.time >= options.kill_at - 1e-9) raise(SIGKILL);
    if (!free) {
      plan = plans.One(k, options.timeout, "plan", leader_alive);
    } else {
      plans.Fresh(k, Clock::now() + Period(setup) / 4, leader_alive, plan);
    }
    Receive(world, plan, k, replica);
    // Sense with this robot's camera alone.
    const sim::GroundTruth truth = sim::MakeGroundTruth(setup.scenario, replica.world);
    loop::SenseInput in;
    in.X_WC = loop::BelievedCameras(setup, replica, truth);
    in.due = loop::CamerasDue(setup, replica, in.X_WC);
    for (size_t j = 0; j < in.due.size(); ++j) in.due[j] = in.due[j] && j == i;
    in.truth = &truth;
    loop::SenseOutput sensed = loop::Sense(setup, perception, replica, in);
    observations.Write(Observed(replica, truth, sensed, i, robot_id, k));
    replica.since_full[i] = sensed.since_full[i];
    replica.missed[i] = sensed.missed[i];
    loop::ToBelievedFrame(setup, replica, truth, sensed.proximity);
    // Act on the leader's decision and estimates, as the loop's act stage.
    if (!free) {
      act = acts.One(k, options.timeout, "decision", leader_alive);
    } else {
      acts.Fresh(k, Clock::now() + Period(setup) / 2, leader_alive, act);
    }
    loop::LoopState next = replica;
    next.decision = act.decision;
    next.decided = act.decided;
    const loop::LoopState believed = loop::Localizing(setup) ? loop::AsBelieved(setup, next) : next;
    loop::ActOutput acted = loop::Act(setup, believed, act.estimates, sensed, in.X_WC);
    loop::ToTrueFrame(setup, replica, truth, acted.robot_commands);
    CommandMessage command;
    command.time = replica.world.time;
    command.step = k;
    command.servo = acted.command[i];
    command.command = acted.robot_commands[i];
    // While the leader counts this robot lost it brakes it for the world itself.
    if (std::find(act.lost.begin(), act.lost.end(), robot_id) == act.lost.end()) {
      commands.Write(command);
    }
    replica.servo[i] = acted.servo[i];
    replica.command[i] = acted.command[i];
  }
  SendTraffic(participant, Tally("robot " + std::to_string(robot_id), start,
                                 {worlds.Traffic(), plans.Traffic(), acts.Traffic(),
                                  observations.Traffic(), commands.Traffic()}));
}

// ---- leader -----------------------------------------------------------------------------------

namespace {

// The leader's reader of world states. Free-running, the world does not wait for it: a deeper
// history lets it fall behind by up to 256 steps (8.5 s at 30 Hz) and still take every state.
TopicQos WorldQos(const NodeOptions& options) {
  TopicQos q;
  if (FreeRunning(options)) q.depth = 256;
  return q;
}

// Thrown out of a standby leader's wait when the leader it follows is gone.
struct LeaderGone {};

// The leader's side of the team: its readers and writers, which robots it has lost, and the
// events of losing them. A standby leader follows the leader: it reads what the leader and the
// robots send, computes every step as the leader does and writes nothing, until the leader's
// plan writer loses liveliness; then it takes over at the stage where it was.
struct LeaderLink {
  LeaderLink(const loop::LoopSetup& setup, const Participant& participant, const NodeOptions& o)
      : setup(setup),
        options(o),
        plans(participant),
        acts(participant),
        commands_out(participant),
        observations(participant, {}),
        commands(participant, {}),
        worlds(participant, WorldQos(o)),
        traffic(participant),
        lost(setup.scenario.robots.size(), false),
        following(o.standby) {}

  // A standby, ready to follow: reads the leader's plans and decisions from here. The leader
  // waits for these readers before its first step, so nothing it sends is missed.
  void Follow(const Participant& participant) {
    leader_plans = std::make_unique<Inbox<PlanMessage>>(participant, TopicQos{});
    leader_acts = std::make_unique<Inbox<ActMessage>>(participant, TopicQos{});
    follow_start = Clock::now();
  }

  const loop::LoopSetup& setup;
  NodeOptions options;
  Writer<PlanMessage> plans;
  Writer<ActMessage> acts;
  Writer<CommandMessage> commands_out;  // a lost robot's brake, for the world
  Inbox<ObservationsMessage> observations;
  Inbox<CommandMessage> commands;
  Inbox<WorldMessage> worlds;
  Reader<TrafficMessage> traffic;                    // every process's, at the end
  std::vector<bool> lost;                            // per robot index
  std::vector<loop::LoopEvent> events;               // robot_lost, for the step's record
  double time = 0.0;                                 // the step's start (s)
  bool following = false;                            // a standby that has not taken over
  std::unique_ptr<Inbox<PlanMessage>> leader_plans;  // the followed leader's (standby only)
  std::unique_ptr<Inbox<ActMessage>> leader_acts;
  Clock::time_point follow_start;                 // when the standby began to follow
  std::map<int, CommandMessage> newest_commands;  // free-running: by robot index

  int Index(int robot_id) const { return static_cast<int>(loop::RobotIndex(setup, robot_id)); }

  void MarkLost(size_t i, bool now) {
    if (lost[i] == now) return;
    lost[i] = now;
    const int id = setup.scenario.robots[i].id;
    if (now) {
      events.push_back({time, "robot_lost", id, {}, "its process stopped answering"});
    } else {
      events.push_back({time, "robot_rejoined", id, {}, "its process answers again"});
    }
  }

  // Following: the robots the leader counts lost, as its plan or decision lists them.
  void FollowLost(const std::vector<int>& ids) {
    for (size_t i = 0; i < lost.size(); ++i) {
      MarkLost(i, std::find(ids.begin(), ids.end(), setup.scenario.robots[i].id) != ids.end());
    }
  }

  // Following: throws LeaderGone once the leader's plan writer has lost liveliness (this
  // process's own plan writer never does while it runs), or, a moment after the standby began
  // to follow, when its own is the only plan writer there (the leader died before the first
  // step). Robots' liveliness is the leader's to judge meanwhile; what this process saw of it
  // is kept for a takeover.
  std::function<void(std::set<int>&)> LeaderAlive() {
    return [this](std::set<int>&) {
      observations.Lost();
      commands.Lost();
      if (!leader_plans->reader().TakeLostWriters().empty()) throw LeaderGone{};
      if (Clock::now() - follow_start > kJoinWait && leader_plans->reader().MatchedWriters() <= 1)
        throw LeaderGone{};
    };
  }

  // The standby becomes the leader: it counts lost the robots whose processes it saw go and
  // leads from the stage where it was.
  void TakeOver() {
    following = false;
    events.push_back(
        {time, "leader_takeover", 0, {}, "the leader stopped answering; this standby leads"});
    std::set<int> none;
    CheckLost(none);
    for (size_t i = 0; i < lost.size(); ++i) {
      const int k = static_cast<int>(i);
      if (observations.Dead(k) || commands.Dead(k)) MarkLost(i, true);
    }
  }

  std::vector<int> LostIds() const {
    std::vector<int> out;
    for (size_t i = 0; i < lost.size(); ++i) {
      if (lost[i]) out.push_back(setup.scenario.robots[i].id);
    }
    return out;
  }

  // Whether every robot process rejoining (an observations writer alive beyond the robots
  // counted alive) has sent this step's observations, or `deadline` has passed: one that is
  // slower than that joins at a later step.
  bool Rejoined(const std::map<int, ObservationsMessage>& got, Clock::time_point deadline) {
    int rejoining = 0;
    for (const auto& [i, m] : got) rejoining += lost[static_cast<size_t>(i)] ? 1 : 0;
    const int alive = static_cast<int>(Alive().size());
    return rejoining >= observations.reader().AliveWriters() - alive || Clock::now() > deadline;
  }

  std::set<int> Alive() const {
    std::set<int> out;
    for (size_t i = 0; i < lost.size(); ++i) {
      if (!lost[i]) out.insert(static_cast<int>(i));
    }
    return out;
  }

  // Drops from `expected` every robot whose process lost liveliness on either topic.
  void CheckLost(std::set<int>& expected) {
    std::vector<int> gone = observations.Lost();
    for (int i : commands.Lost()) gone.push_back(i);
    for (int i : gone) {
      MarkLost(static_cast<size_t>(i), true);
      expected.erase(i);
    }
  }

  // The traffic of every process still in the team, the leader's own (since `start`) first;
  // those that do not report within kTrafficWait are left out.
  std::vector<TrafficMessage> Traffic(Clock::time_point start) {
    std::vector<TrafficMessage> out = {
        Tally("leader", start,
              {plans.Traffic(), acts.Traffic(), commands_out.Traffic(), observations.Traffic(),
               commands.Traffic(), worlds.Traffic()})};
    const size_t expected = 2 + Alive().size();  // with the world
    const auto end = Clock::now() + kTrafficWait;
    while (out.size() < expected && Clock::now() < end) {
      traffic.Wait(std::chrono::milliseconds(20));
      for (TrafficMessage& t : traffic.Take()) out.push_back(std::move(t));
    }
    return out;
  }

  std::function<void(std::set<int>&)> Checker() {
    return [this](std::set<int>& expected) { CheckLost(expected); };
  }

  const std::function<int(const ObservationsMessage&)> by_observer = [this](const auto& m) {
    return Index(m.robot_id);
  };
  const std::function<int(const CommandMessage&)> by_commanded = [this](const auto& m) {
    return Index(m.command.robot_id);
  };

  // The step's observations of the robots not lost, in robot order, merged.
  loop::SenseOutput Merge(const loop::LoopState& s, std::map<int, ObservationsMessage>& got) {
    std::vector<ObservationsMessage> ordered(lost.size());
    for (size_t i = 0; i < ordered.size(); ++i) {
      if (lost[i] || got.count(static_cast<int>(i)) == 0) {  // a lost camera sees nothing
        ordered[i].since_full = s.since_full[i];
        ordered[i].missed = s.missed[i];
      } else {
        ordered[i] = std::move(got.at(static_cast<int>(i)));
      }
    }
    return MergeObservations(setup, s, ordered);
  }

  loop::SenseOutput Sense(const loop::LoopState& s) {
    time = s.world.time;
    if (following) {
      try {
        // The leader's decision comes once it has every observation it takes.
        FollowLost(
            leader_acts->One(s.step, options.timeout, "leader's decision", LeaderAlive()).lost);
        std::set<int> expected = Alive();
        std::map<int, ObservationsMessage> got = observations.Gather(
            s.step, expected, options.timeout, "robot observations", by_observer);
        return Merge(s, got);
      } catch (const LeaderGone&) {
        TakeOver();
      }
    }
    PlanMessage plan;
    plan.time = s.world.time;
    plan.step = s.step;
    plan.decided = s.decided;
    plan.decision = s.decision;
    plan.belief = s.belief;
    plan.predicted = s.predicted;
    plan.lost = LostIds();
    plans.Write(plan);
    std::set<int> expected = Alive();
    std::map<int, ObservationsMessage> got;
    if (!FreeRunning(options)) {
      const auto deadline = Clock::now() + kJoinWait;
      got = observations.Gather(
          s.step, expected, options.timeout, "robot observations", by_observer, Checker(),
          [&](const std::map<int, ObservationsMessage>& g) { return Rejoined(g, deadline); });
    } else {  // what comes within a period; the rest is missing, or late
      const auto deadline = Clock::now() + Period(setup);
      got = observations.GatherBy(
          s.step, expected, deadline, by_observer, Checker(),
          [&](const std::map<int, ObservationsMessage>& g) { return Rejoined(g, deadline); });
    }
    for (const auto& [i, m] : got) MarkLost(static_cast<size_t>(i), false);
    return Merge(s, got);
  }

  loop::ActOutput Act(const loop::LoopState& s, const loop::LoopState& believed,
                      const std::vector<TargetEstimate>& estimates) {
    if (following) {
      try {
        // Every robot's command: its own, or the leader's brake for one it counts lost.
        std::set<int> everyone;
        for (size_t i = 0; i < lost.size(); ++i) everyone.insert(static_cast<int>(i));
        const std::map<int, CommandMessage> got = commands.Gather(
            s.step, everyone, options.timeout, "robot commands", by_commanded, LeaderAlive());
        loop::ActOutput out;
        out.servo = s.servo;
        out.command = s.command;
        for (size_t i = 0; i < lost.size(); ++i) {
          const CommandMessage& m = got.at(static_cast<int>(i));
          out.command[i] = m.servo;
          out.robot_commands.push_back(m.command);
        }
        return out;
      } catch (const LeaderGone&) {
        TakeOver();
      }
    }
    ActMessage act;
    act.time = s.world.time;
    act.step = s.step;
    act.decided = believed.decided;
    act.decision = believed.decision;
    act.estimates = estimates;
    act.lost = LostIds();
    acts.Write(act);
    if (FreeRunning(options)) return NewestCommands(s);
    std::set<int> expected = Alive();
    const std::map<int, CommandMessage> got = commands.Gather(
        s.step, expected, options.timeout, "robot commands", by_commanded, Checker());
    loop::ActOutput out;
    out.servo = s.servo;  // each robot keeps its own controller state
    out.command = s.command;
    for (size_t i = 0; i < lost.size(); ++i) {
      const auto it = got.find(static_cast<int>(i));
      CommandMessage m;
      if (lost[i] || it == got.end()) {  // a lost robot brakes, its camera off
        m.step = s.step;
        m.command.robot_id = setup.scenario.robots[i].id;
        commands_out.Write(m);
      } else {
        m = it->second;
      }
      out.command[i] = m.servo;
      out.robot_commands.push_back(m.command);
    }
    return out;
  }

  // Free-running: the robots send their commands to the world, which does not wait for them;
  // the leader records each robot's newest and brakes those it counts lost.
  loop::ActOutput NewestCommands(const loop::LoopState& s) {
    std::set<int> none;
    CheckLost(none);
    for (CommandMessage& m : commands.TakeAll(by_commanded)) {
      const int i = by_commanded(m);
      const auto it = newest_commands.find(i);
      if (it == newest_commands.end() || it->second.step <= m.step) newest_commands[i] = m;
    }
    loop::ActOutput out;
    out.servo = s.servo;
    out.command = s.command;
    for (size_t i = 0; i < lost.size(); ++i) {
      CommandMessage m;
      m.step = s.step;
      m.command.robot_id = setup.scenario.robots[i].id;
      if (lost[i]) {
        commands_out.Write(m);
      } else if (newest_commands.count(static_cast<int>(i))) {
        m = newest_commands.at(static_cast<int>(i));
      }
      out.command[i] = m.servo;
      out.robot_commands.push_back(m.command);
    }
    return out;
  }

  // The world after step `step`; following, also the leader's next plan, for the robots it
  // found lost while it gathered this step's commands.
  sim::WorldState World(long step) {
    sim::WorldState next = worlds.One(step + 1, options.timeout, "world state").world;
    if (following && step + 1 < setup.steps) {
      try {
        FollowLost(
            leader_plans->One(step + 1, options.timeout, "leader's plan", LeaderAlive()).lost);
      } catch (const LeaderGone&) {
        TakeOver();
      }
    }
    return next;
  }
};

// A run stopped before its team was there: nothing to write.
report::SimulationResult Stopped(const Scenario& scenario) {
  report::SimulationResult none;
  none.scenario = scenario.source;
  none.interrupted = true;
  return none;
}

// A leader refuses to start beside another (two would split the team); a standby waits for the
// leader it will follow, and refuses to start beside another standby. False when `stop` says
// to stop first.
bool StartAsLeaderOrStandby(const Participant& participant, const NodeOptions& options,
                            const std::function<bool()>& stop) {
  Reader<PlanMessage> leaders(participant);
  if (!options.standby) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    VANTAGE_THROW_UNLESS(leaders.MatchedWriters() == 0,
                         "team: a leader is already running on DDS domain " << options.domain);
    return true;
  }
  if (!WaitUntil([&] { return leaders.MatchedWriters() >= 1; }, options.timeout, "leader to follow",
                 stop)) {
    return false;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  VANTAGE_THROW_UNLESS(leaders.MatchedWriters() == 1,
                       "team: a standby leader is already running "
                       "on DDS domain "
                           << options.domain);
  return true;
}

}  // namespace

report::SimulationResult RunLeaderNode(const Scenario& scenario, report::SimulationOptions report,
                                       const NodeOptions& options) {
  const loop::LoopSetup setup = SetupOf(scenario, options);
  const int n = RobotCount(setup);
  VANTAGE_THROW_UNLESS(!FreeRunning(options) || (!options.standby && options.standbys == 0),
                       "team: a standby leader follows a lockstep team only (--clock lockstep)");
  Participant participant(options.domain);
  if (!StartAsLeaderOrStandby(participant, options, report.stop)) return Stopped(scenario);
  LeaderLink link(setup, participant, options);
  // The leader waits for its standbys too: they follow from the first step (LeaderLink::Follow).
  const int followers = options.standby ? 0 : options.standbys;
  const bool started = WaitUntil(
      [&] {
        return link.plans.MatchedReaders() >= n && link.acts.MatchedReaders() >= n + followers &&
               link.observations.reader().MatchedWriters() >= n &&
               link.worlds.reader().MatchedWriters() >= 1;
      },
      options.timeout, "world and robots", report.stop);
  if (!started) return Stopped(scenario);
  report.video = false;  // the images stay with the robots
  report.snapshot = -1.0;
  report::RunRecorder recorder(setup, report);
  loop::Perception perception(setup, false);  // senses nothing itself
  loop::LoopState state = loop::StartLoop(setup);
  state.world = link.worlds.One(0, options.timeout, "world state").world;
  if (options.standby) link.Follow(participant);
  long step = 0;
  loop::StepDelegates delegates;
  delegates.sense = [&](const loop::LoopState& s, const loop::SenseInput&) {
    return link.Sense(s);
  };
  delegates.act = [&](const loop::LoopState& s, const loop::LoopState& believed,
                      const std::vector<TargetEstimate>& estimates,
                      const std::vector<Eigen::Isometry3d>&) {
    return link.Act(s, believed, estimates);
  };
  delegates.world = [&](const sim::WorldState&, const std::vector<sim::RobotCommand>&) {
    return link.World(step);
  };
  bool interrupted = false;
  const auto start = Clock::now();
  while (!loop::Finished(setup, state)) {
    if (report.stop && report.stop()) {
      interrupted = true;
      break;
    }
    step = state.step;
    if (options.kill_at >= 0.0 && state.world.time >= options.kill_at - 1e-9) raise(SIGKILL);
    loop::StepResult result = loop::Step(setup, perception, state, {}, delegates);
    // A robot lost this step is left out from the next decision on, at once.
    for (loop::LoopEvent& e : link.events) result.record.events.push_back(std::move(e));
    link.events.clear();
    result.next.lost.clear();
    if (std::find(link.lost.begin(), link.lost.end(), true) != link.lost.end()) {
      result.next.lost = link.lost;
    }
    recorder.Record(result.record);
    state = std::move(result.next);
  }
  const std::vector<TrafficMessage> traffic =
      interrupted ? std::vector<TrafficMessage>{} : link.Traffic(start);
  return recorder.Finish(state, interrupted, std::nan(""), traffic);
}

}  // namespace vantage::team
