#include "vantage/team/nodes.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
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

// A reader and the messages taken from it for later steps.
template <typename Message>
class Inbox {
 public:
  Inbox(const Participant& participant, const TopicQos& qos) : reader_(participant, qos) {}
  Reader<Message>& reader() { return reader_; }

  // The `count` messages of `step` (earlier ones are dropped, later ones kept), in the order
  // `key` sorts them; throws naming `what` when they do not all come within the timeout.
  template <typename Key>
  std::vector<Message> Gather(long step, int count, std::chrono::milliseconds timeout,
                              const std::string& what, Key key) {
    std::vector<Message> got;
    const auto end = Clock::now() + timeout;
    for (;;) {
      std::vector<Message> keep;
      for (Message& m : pending_) {
        if (m.step == step) {
          got.push_back(std::move(m));
        } else if (m.step > step) {
          keep.push_back(std::move(m));
        }
      }
      pending_ = std::move(keep);
      if (static_cast<int>(got.size()) >= count) break;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      VANTAGE_THROW_UNLESS(left.count() > 0, "team: step " << step << ": " << got.size() << " of "
                                                           << count << " " << what << " within "
                                                           << timeout.count() / 1000.0 << " s");
      reader_.Wait(std::min(left, std::chrono::milliseconds(100)));
      for (Message& m : reader_.Take()) pending_.push_back(std::move(m));
    }
    std::sort(got.begin(), got.end(),
              [&](const Message& a, const Message& b) { return key(a) < key(b); });
    return got;
  }

 private:
  Reader<Message> reader_;
  std::vector<Message> pending_;
};

loop::LoopSetup SetupOf(const Scenario& scenario, const NodeOptions& options) {
  return loop::MakeLoopSetup(scenario, options.loop, options.duration, options.seed);
}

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
  WaitUntil([&] { return world_out.MatchedReaders() >= n + 1; }, options.timeout,
            "leader and robots reading the world");
  sim::WorldState world = loop::StartLoop(setup).world;
  for (long k = 0; k < setup.steps; ++k) {
    world_out.Write({k, world});
    const std::vector<CommandMessage> got = commands.Gather(
        k, n, options.timeout, "robot commands",
        [&](const CommandMessage& m) { return loop::RobotIndex(setup, m.command.robot_id); });
    std::vector<sim::RobotCommand> step_commands;
    for (const CommandMessage& m : got) step_commands.push_back(m.command);
    world = sim::StepWorld(world, setup.scenario, step_commands, setup.dt).first;
  }
  world_out.Write({setup.steps, world});
  // Stay until the leader has the last state (a reader gone means it is done).
  WaitUntil([&] { return world_out.MatchedReaders() == 0; }, options.timeout,
            "end of the leader and robots");
}

// ---- robot ------------------------------------------------------------------------------------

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
  const auto one = [](const auto&) { return 0; };
  for (long k = 0; k < setup.steps; ++k) {
    replica.world = worlds.Gather(k, 1, options.timeout, "world state", one).front().world;
    const PlanMessage plan = plans.Gather(k, 1, options.timeout, "plan", one).front();
    replica.step = static_cast<int>(k);
    replica.decision = plan.decision;
    replica.decided = plan.decided;
    replica.predicted = plan.predicted;
    for (size_t j = 0; j < replica.belief.size() && j < plan.belief.size(); ++j) {
      replica.belief[j].X_WB = plan.belief[j].X_WB;
      replica.belief[j].covariance = plan.belief[j].covariance;
    }
    // Sense with this robot's camera alone.
    const sim::GroundTruth truth = sim::MakeGroundTruth(setup.scenario, replica.world);
    loop::SenseInput in;
    in.X_WC = loop::BelievedCameras(setup, replica, truth);
    in.due = loop::CamerasDue(setup, replica);
    for (size_t j = 0; j < in.due.size(); ++j) in.due[j] = in.due[j] && j == i;
    in.truth = &truth;
    loop::SenseOutput sensed = loop::Sense(setup, perception, replica, in);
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
    observations.Write(seen);
    replica.since_full[i] = sensed.since_full[i];
    replica.missed[i] = sensed.missed[i];
    loop::ToBelievedFrame(setup, replica, truth, sensed.proximity);
    // Act on the leader's decision and estimates, as the loop's act stage.
    const ActMessage act = acts.Gather(k, 1, options.timeout, "decision", one).front();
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
    commands.Write(command);
    replica.servo[i] = acted.servo[i];
    replica.command[i] = acted.command[i];
  }
}

// ---- leader -----------------------------------------------------------------------------------

report::SimulationResult RunLeaderNode(const Scenario& scenario, report::SimulationOptions report,
                                       const NodeOptions& options) {
  const loop::LoopSetup setup = SetupOf(scenario, options);
  const int n = RobotCount(setup);
  Participant participant(options.domain);
  {
    // A second leader would split the team: refuse to be one.
    Reader<PlanMessage> other(participant);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    VANTAGE_THROW_UNLESS(other.MatchedWriters() == 0,
                         "team: a leader is already running on DDS domain " << options.domain);
  }
  Writer<PlanMessage> plans(participant);
  Writer<ActMessage> acts(participant);
  Inbox<ObservationsMessage> observations(participant, {});
  Inbox<CommandMessage> commands(participant, {});
  Inbox<WorldMessage> worlds(participant, {});
  const bool started = WaitUntil(
      [&] {
        return plans.MatchedReaders() >= n && acts.MatchedReaders() >= n &&
               observations.reader().MatchedWriters() >= n && worlds.reader().MatchedWriters() >= 1;
      },
      options.timeout, "world and robots", report.stop);
  if (!started) {  // stopped before the team was there: nothing to write
    report::SimulationResult none;
    none.scenario = scenario.source;
    none.interrupted = true;
    return none;
  }
  report.video = false;  // the images stay with the robots
  report.snapshot = -1.0;
  report::RunRecorder recorder(setup, report);
  loop::Perception perception(setup, false);  // senses nothing itself
  loop::LoopState state = loop::StartLoop(setup);
  const auto one = [](const auto&) { return 0; };
  state.world = worlds.Gather(0, 1, options.timeout, "world state", one).front().world;
  const auto by_robot = [&](const auto& m) { return m.robot_id; };
  loop::StepDelegates delegates;
  delegates.sense = [&](const loop::LoopState& s, const loop::SenseInput&) {
    PlanMessage plan;
    plan.time = s.world.time;
    plan.step = s.step;
    plan.decided = s.decided;
    plan.decision = s.decision;
    plan.belief = s.belief;
    plan.predicted = s.predicted;
    plans.Write(plan);
    std::vector<ObservationsMessage> got =
        observations.Gather(s.step, n, options.timeout, "robot observations", by_robot);
    std::vector<ObservationsMessage> ordered(got.size());
    for (ObservationsMessage& m : got) ordered[loop::RobotIndex(setup, m.robot_id)] = std::move(m);
    return MergeObservations(setup, s, ordered);
  };
  delegates.act = [&](const loop::LoopState& s, const loop::LoopState& believed,
                      const std::vector<TargetEstimate>& estimates,
                      const std::vector<Eigen::Isometry3d>&) {
    ActMessage act;
    act.time = s.world.time;
    act.step = s.step;
    act.decided = believed.decided;
    act.decision = believed.decision;
    act.estimates = estimates;
    acts.Write(act);
    const std::vector<CommandMessage> got = commands.Gather(
        s.step, n, options.timeout, "robot commands",
        [&](const CommandMessage& m) { return loop::RobotIndex(setup, m.command.robot_id); });
    loop::ActOutput out;
    out.servo = s.servo;  // each robot keeps its own controller state
    out.command = s.command;
    for (size_t i = 0; i < got.size(); ++i) {
      out.command[i] = got[i].servo;
      out.robot_commands.push_back(got[i].command);
    }
    return out;
  };
  long step = 0;
  delegates.world = [&](const sim::WorldState&, const std::vector<sim::RobotCommand>&) {
    return worlds.Gather(step + 1, 1, options.timeout, "world state", one).front().world;
  };
  bool interrupted = false;
  while (!loop::Finished(setup, state)) {
    if (report.stop && report.stop()) {
      interrupted = true;
      break;
    }
    step = state.step;
    loop::StepResult result = loop::Step(setup, perception, state, {}, delegates);
    recorder.Record(result.record);
    state = std::move(result.next);
  }
  return recorder.Finish(state, interrupted);
}

}  // namespace vantage::team
