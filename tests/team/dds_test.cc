// Tests of the team's DDS layer (team/dds.cc) on this machine's loopback: every message type
// arrives as it was written, numbers exact; and a peer process that dies is seen not alive
// within its liveliness lease, the fault detection the team relies on.

#include "vantage/team/dds.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

extern char** environ;

namespace vantage::team {
namespace {

using Clock = std::chrono::steady_clock;

// Waits until `done` or `timeout`; whether it is done.
template <typename Done>
bool WaitFor(Done done, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Writes `message` once the reader is matched, and returns what the reader takes.
template <typename Message>
std::vector<Message> RoundTrip(const Message& message) {
  Participant participant;
  Writer<Message> writer(participant);
  Reader<Message> reader(participant);
  EXPECT_TRUE(WaitFor([&] { return writer.MatchedReaders() == 1; }, std::chrono::seconds(5)));
  writer.Write(message);
  EXPECT_TRUE(reader.Wait(std::chrono::seconds(5)));
  return reader.Take();
}

TEST(DdsTest, ObservationsArriveAsWritten) {
  ObservationsMessage m;
  m.time = 12.345678901;
  m.step = 370;
  m.robot_id = 4;
  m.X_WB = {1.25, -2.5, 0.75};
  m.covariance << 1e-4, 2e-5, 0, 2e-5, 3e-4, 1e-6, 0, 1e-6, 4e-5;
  m.pan = -0.3;
  m.captured = true;
  m.since_full = 4;
  m.missed = true;
  m.sightings = {{2, {{{1.0, 2.0, 0.5}, Eigen::Matrix3d::Identity() * 1e-4}}}};
  m.frames_rendered = 1;
  m.render_s = 0.002;
  for (int k = 0; k < 2; ++k) {
    vision::TargetMeasurement t;
    t.target_id = 7 + k;
    for (int h = 0; h < 2; ++h) {
      vision::PlanarHypothesis p;
      p.estimate.X_WG = {3.0 + k, 1.0 - h, 2.0 * h - 1.0};
      p.estimate.covariance = Eigen::Matrix3d::Identity() * (1e-3 * (h + 1));
      p.log_likelihood = -1.5 * h;
      t.hypotheses.push_back(p);
    }
    t.pose_covariance(0, 2) = t.pose_covariance(2, 0) = 0.01 * k;
    m.targets.push_back(t);
  }
  const std::vector<ObservationsMessage> got = RoundTrip(m);
  ASSERT_EQ(got.size(), 1u);
  const ObservationsMessage& g = got[0];
  EXPECT_EQ(g.time, m.time);
  EXPECT_EQ(g.step, 370);
  EXPECT_EQ(g.robot_id, 4);
  EXPECT_EQ(g.X_WB.x, 1.25);
  EXPECT_EQ(g.X_WB.y, -2.5);
  EXPECT_EQ(g.X_WB.theta, 0.75);
  EXPECT_EQ(g.covariance, m.covariance);
  EXPECT_EQ(g.pan, -0.3);
  EXPECT_TRUE(g.captured);
  EXPECT_EQ(g.since_full, 4);
  EXPECT_TRUE(g.missed);
  ASSERT_EQ(g.sightings.size(), 1u);
  EXPECT_EQ(g.sightings[0].wall_tag, 2);
  ASSERT_EQ(g.sightings[0].hypotheses.size(), 1u);
  EXPECT_EQ(g.sightings[0].hypotheses[0].X_WB.theta, 0.5);
  EXPECT_EQ(g.frames_rendered, 1);
  EXPECT_EQ(g.render_s, 0.002);
  ASSERT_EQ(g.targets.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(g.targets[k].target_id, m.targets[k].target_id);
    EXPECT_EQ(g.targets[k].camera_id, 4);
    EXPECT_EQ(g.targets[k].time, m.time);
    EXPECT_EQ(g.targets[k].pose_covariance, m.targets[k].pose_covariance);
    ASSERT_EQ(g.targets[k].hypotheses.size(), 2u);
    for (size_t h = 0; h < 2; ++h) {
      const vision::PlanarHypothesis& a = g.targets[k].hypotheses[h];
      const vision::PlanarHypothesis& b = m.targets[k].hypotheses[h];
      EXPECT_EQ(a.estimate.X_WG.x, b.estimate.X_WG.x);
      EXPECT_EQ(a.estimate.X_WG.y, b.estimate.X_WG.y);
      EXPECT_EQ(a.estimate.X_WG.theta, b.estimate.X_WG.theta);
      EXPECT_EQ(a.estimate.covariance, b.estimate.covariance);
      EXPECT_EQ(a.log_likelihood, b.log_likelihood);
    }
  }
}

// A decision of every kind of field, as the plan and the act messages carry it.
Decision SampleDecision() {
  Decision d;
  d.camera_count = 2;
  Assignment a;
  a.robot_id = 3;
  a.target_ids = {1, 2};
  a.goal = {0.5, 1.5, -1.2};
  a.predicted_value = 0.81;
  a.unique = false;
  a.distance = 2.25;
  a.handoff = true;
  a.meet = true;
  a.watching = {5};
  d.assignments = {a, Assignment{}};
  d.released = {1, 6};
  d.depleted = {9};
  d.standby = {{6, {2.0, -1.0}, true, false}};
  return d;
}

void ExpectSampleDecision(const Decision& g) {
  EXPECT_EQ(g.camera_count, 2);
  ASSERT_EQ(g.assignments.size(), 2u);
  EXPECT_EQ(g.assignments[0].robot_id, 3);
  EXPECT_EQ(g.assignments[0].target_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(g.assignments[0].goal.theta, -1.2);
  EXPECT_EQ(g.assignments[0].predicted_value, 0.81);
  EXPECT_FALSE(g.assignments[0].unique);
  EXPECT_EQ(g.assignments[0].distance, 2.25);
  EXPECT_TRUE(g.assignments[0].handoff);
  EXPECT_TRUE(g.assignments[0].meet);
  EXPECT_EQ(g.assignments[0].watching, (std::vector<int>{5}));
  EXPECT_TRUE(g.assignments[1].target_ids.empty());
  EXPECT_EQ(g.released, (std::vector<int>{1, 6}));
  EXPECT_EQ(g.depleted, (std::vector<int>{9}));
  ASSERT_EQ(g.standby.size(), 1u);
  EXPECT_EQ(g.standby[0].robot_id, 6);
  EXPECT_EQ(g.standby[0].p_W, Vector2(2.0, -1.0));
  EXPECT_TRUE(g.standby[0].move);
  EXPECT_FALSE(g.standby[0].watching);
}

TEST(DdsTest, PlansActsCommandsAndWorldStatesArriveAsWritten) {
  PlanMessage plan;
  plan.step = 150;
  plan.decided = true;
  plan.decision = SampleDecision();
  sim::DeadReckoning b;
  b.X_WB = {1.0, -2.0, 0.3};
  b.covariance = Eigen::Vector3d(1e-4, 2e-4, 3e-6).asDiagonal();
  plan.belief = {b, b};
  plan.predicted = {{1, {4.0, 0.5, 0.1}}, {2, {-1.0, 0.0, 3.0}}};
  const std::vector<PlanMessage> plans = RoundTrip(plan);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].step, 150);
  EXPECT_TRUE(plans[0].decided);
  ExpectSampleDecision(plans[0].decision);
  ASSERT_EQ(plans[0].belief.size(), 2u);
  EXPECT_EQ(plans[0].belief[1].X_WB.theta, 0.3);
  EXPECT_EQ(plans[0].belief[1].covariance, b.covariance);
  ASSERT_EQ(plans[0].predicted.size(), 2u);
  EXPECT_EQ(plans[0].predicted.at(2).theta, 3.0);

  ActMessage act;
  act.step = 150;
  act.decision = SampleDecision();
  act.estimates = {{1, {4.0, 0.5, 0.1}, {0.6, 0.0}, false}, {2, {-1.0, 0.0, 3.0}, {0, 0}, true}};
  const std::vector<ActMessage> acts = RoundTrip(act);
  ASSERT_EQ(acts.size(), 1u);
  EXPECT_FALSE(acts[0].decided);
  ExpectSampleDecision(acts[0].decision);
  ASSERT_EQ(acts[0].estimates.size(), 2u);
  EXPECT_EQ(acts[0].estimates[0].velocity, Vector2(0.6, 0.0));
  EXPECT_TRUE(acts[0].estimates[1].searched);

  CommandMessage c;
  c.step = 151;
  c.command = {8, {0.25, -0.5}, 0.3, -0.2, 0.1, true};
  c.servo.velocity_W = {0.26, -0.49};
  c.servo.frame_rate = 5.0;
  c.servo.camera_on = true;
  const std::vector<CommandMessage> commands = RoundTrip(c);
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0].command.robot_id, 8);
  EXPECT_EQ(commands[0].command.velocity_W, Vector2(0.25, -0.5));
  EXPECT_EQ(commands[0].command.forward_speed, 0.3);
  EXPECT_EQ(commands[0].command.turn_rate, -0.2);
  EXPECT_EQ(commands[0].command.pan_rate, 0.1);
  EXPECT_TRUE(commands[0].command.camera_on);
  EXPECT_EQ(commands[0].servo.velocity_W, Vector2(0.26, -0.49));
  EXPECT_EQ(commands[0].servo.frame_rate, 5.0);
  EXPECT_TRUE(commands[0].servo.camera_on);

  WorldMessage w;
  w.step = 15;
  w.world.time = 0.1 + 0.2;  // not a round number of nanoseconds: the time goes exactly
  sim::RobotWorldState r;
  r.id = 1;
  r.base = {1.0, 2.0, 3.0};
  r.velocity_W = {0.1, 0.2};
  r.charge = 950.0;
  r.energy = 12.5;
  r.camera_on = true;
  w.world.robots = {r};
  sim::TargetState t;
  t.id = 2;
  t.X_WG = {4.0, 0.0, 0.1};
  t.rng_state = 0xfedcba9876543210ull;
  t.leg = 3;
  t.present = false;
  t.left = true;
  w.world.targets = {t};
  const std::vector<WorldMessage> worlds = RoundTrip(w);
  ASSERT_EQ(worlds.size(), 1u);
  EXPECT_EQ(worlds[0].world.time, 0.1 + 0.2);
  ASSERT_EQ(worlds[0].world.robots.size(), 1u);
  EXPECT_EQ(worlds[0].world.robots[0].base.theta, 3.0);
  EXPECT_EQ(worlds[0].world.robots[0].velocity_W, Vector2(0.1, 0.2));
  EXPECT_EQ(worlds[0].world.robots[0].energy, 12.5);
  EXPECT_TRUE(worlds[0].world.robots[0].camera_on);
  ASSERT_EQ(worlds[0].world.targets.size(), 1u);
  EXPECT_EQ(worlds[0].world.targets[0].rng_state, 0xfedcba9876543210ull);
  EXPECT_EQ(worlds[0].world.targets[0].leg, 3);
  EXPECT_FALSE(worlds[0].world.targets[0].present);
  EXPECT_TRUE(worlds[0].world.targets[0].left);
  EXPECT_EQ(TopicName<WorldMessage>(), "rt/vantage/world");
}

// A peer process on a 0.3 s lease is found and its command read; killed (SIGKILL, no chance to
// say goodbye), it is not alive within the lease plus Cyclone's checking slack (measured
// 0.3-0.4 s; asserted under 1.5 s).
TEST(DdsTest, AKilledPeerIsNotAliveWithinItsLease) {
  Participant participant;
  TopicQos qos;
  qos.lease = 0.3;
  Reader<CommandMessage> reader(participant, qos);
  const std::string peer = VANTAGE_TEAM_PEER;
  std::vector<std::string> args = {peer, "5", "0.3"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, peer.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  ASSERT_TRUE(reader.Wait(std::chrono::seconds(20))) << "no command from the peer";
  const std::vector<CommandMessage> got = reader.Take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].command.robot_id, 5);
  EXPECT_EQ(reader.AliveWriters(), 1);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const auto killed = Clock::now();
  EXPECT_TRUE(WaitFor([&] { return reader.AliveWriters() == 0; }, std::chrono::seconds(5)));
  const double detected = std::chrono::duration<double>(Clock::now() - killed).count();
  EXPECT_LT(detected, 1.5);
  RecordProperty("detection_s", std::to_string(detected));
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
}

}  // namespace
}  // namespace vantage::team
