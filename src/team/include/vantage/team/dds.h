#pragma once

/// @file
/// The team's messages over Eclipse Cyclone DDS (docs/team.md): a participant per process, and
/// typed writers and readers of the messages robots, leader and world exchange. The wire types
/// are IDL compiled by idlc (src/team/idl/vantage_msgs.idl), named as ROS 2 names its own
/// (`vantage_msgs::msg::dds_::Observations_` on topic `rt/vantage/observations`); this header
/// shows only plain C++ values, converted at the boundary. Units: SI and radians, poses planar
/// in the world frame W.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "vantage/core/geometry.h"
#include "vantage/loop/stages.h"
#include "vantage/report/traffic.h"
#include "vantage/schedule/scheduler.h"
#include "vantage/sim/world.h"
#include "vantage/vision/tracker.h"

namespace vantage::team {

/// The DDS domain a team uses unless told otherwise (ROS 2's default, 0).
inline constexpr std::uint32_t kDefaultDomain = 0;

/// What a robot's camera saw in one step (sent every step, `captured` false when its camera was
/// not due), and where the robot believes it is. Plain value.
struct ObservationsMessage {
  double time = 0.0;  ///< the step's start (s), simulated
  long step = 0;      ///< the loop step it belongs to
  int robot_id = 0;   ///< the robot whose camera it is
  Pose2 X_WB;         ///< the robot's believed base pose (m, rad)
  /// Covariance of X_WB's (x, y, theta) (m^2, m rad, rad^2); zero when the robot knows its pose.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double pan = 0.0;       ///< the pan encoder (rad)
  bool captured = false;  ///< its camera was due and took a frame
  int since_full = 0;     ///< search-region frames since a whole one (LoopState::since_full)
  bool missed = false;    ///< a target of its group was not found (LoopState::missed)
  /// The targets seen, as the tracker takes them (camera_id is robot_id, time is `time`).
  std::vector<vision::TargetMeasurement> targets;
  std::vector<loop::WallTagSighting> sightings;  ///< wall tags seen
  int frames_rendered = 0;                       ///< this step
  int frames_processed = 0;                      ///< this step
  double render_s = 0.0, vision_s = 0.0;         ///< wall time spent (s)
};

/// The leader to the robots before they sense: the decision in force, where each robot
/// believes it is, the tracked targets predicted to the step. Plain value.
struct PlanMessage {
  double time = 0.0;  ///< the step's start (s)
  long step = 0;
  bool decided = false;  ///< a decision was made yet
  /// assignments, released, depleted, camera_count and standby (what the robots act on).
  Decision decision;
  /// Per robot in scenario order: X_WB and covariance (the odometry's generator state stays
  /// with the leader); empty when the robots know their poses.
  std::vector<sim::DeadReckoning> belief;
  std::map<int, Pose2> predicted;  ///< target id -> predicted pose (m, rad)
  /// The robots (ids, ascending) the leader counts lost: their camera sees nothing for the
  /// team, and the leader brakes their base, so they send no command.
  std::vector<int> lost;
};

/// The leader to the robots before they act: this step's decision and estimates. Plain value.
struct ActMessage {
  double time = 0.0;  ///< the step's start (s)
  long step = 0;
  bool decided = false;
  Decision decision;                      ///< as in PlanMessage
  std::vector<TargetEstimate> estimates;  ///< the targets the step decided on
  /// As in PlanMessage, once the step's observations are in: a robot lost while the leader
  /// waited for it is here, one that rejoined is not.
  std::vector<int> lost;
};

/// A robot's command for one step. Plain value.
struct CommandMessage {
  double time = 0.0;          ///< the step's start (s)
  long step = 0;              ///< the loop step
  servo::ServoCommand servo;  ///< what its servo commanded, in the frame it believes
  sim::RobotCommand command;  ///< what its base executes (in the true frame)
};

/// The world's true state, what the renderers and the metrics need (simulation only). Plain
/// value.
struct WorldMessage {
  long step = 0;          ///< steps taken
  sim::WorldState world;  ///< time, every robot and target
};

/// A process's traffic (samples written and taken per topic, delivery times), sent to the leader
/// once at the end of a run for summary.json.
using TrafficMessage = report::NodeTraffic;

/// How a topic's samples travel. Plain copyable value.
struct TopicQos {
  /// Reliable delivery (retransmitted until acknowledged), or best effort: what is lost stays
  /// lost, and nothing waits for a slow reader.
  bool reliable = true;
  /// Samples kept per writer for a late or slow reader (keep-last history). >= 1. More bridges
  /// longer stalls at more memory.
  int depth = 16;
  /// Transient-local durability: a writer keeps its last `depth` samples for readers that join
  /// later, so a message written before a peer was found still reaches it. false: volatile,
  /// what was written before a reader matched is not delivered to it.
  bool durable = true;
  /// Liveliness lease (s): a reader counts a writer not alive when the writer's process has
  /// shown no sign of life (Cyclone asserts it automatically while the process runs) for this
  /// long. Shorter detects a dead robot sooner, and a stalled one by mistake more often. > 0.
  double lease = 1.0;
};

/// A process's handle on the team's DDS domain. Without CYCLONEDDS_URI in the environment it
/// configures the domain for this machine alone: the loopback interface, no multicast,
/// unicast discovery of up to 120 processes (docs/team.md gives the configuration for several
/// machines); with it, Cyclone's own configuration applies. Not copyable.
class Participant {
 public:
  /// @throws InputError naming the domain and Cyclone's error when the domain or the
  /// participant cannot be created.
  explicit Participant(std::uint32_t domain = kDefaultDomain);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  std::int32_t handle() const;  ///< the dds_entity_t, for the writers and readers
  std::uint32_t domain() const;

 private:
  std::int32_t participant_ = 0;
  std::uint32_t domain_ = 0;
};

/// Writes messages of one type on its topic. Not copyable.
template <typename Message>
class Writer {
 public:
  /// @throws InputError when the topic or the writer cannot be created.
  Writer(const Participant& participant, const TopicQos& qos = {});
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Sends one message. @throws InputError with Cyclone's error when it cannot be written.
  void Write(const Message& message);
  /// How many readers of the topic this writer has found.
  int MatchedReaders() const;
  /// Waits until every reader found has acknowledged what was written (a process about to exit
  /// lets its last messages arrive first); whether they did within `timeout`.
  bool WaitForAcknowledgements(std::chrono::milliseconds timeout);
  /// The samples written so far on the topic.
  report::TopicTraffic Traffic() const;

 private:
  std::int32_t topic_ = 0;
  std::int32_t writer_ = 0;
  long written_ = 0;
};

/// Reads messages of one type from its topic. Not copyable.
template <typename Message>
class Reader {
 public:
  /// @throws InputError when the topic or the reader cannot be created.
  Reader(const Participant& participant, const TopicQos& qos = {});
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Every message received and not yet taken, oldest first.
  std::vector<Message> Take();
  /// The same, each with the DDS instance handle of the writer that sent it (one per writer,
  /// for as long as it lives: a process's identity on the topic).
  std::vector<std::pair<Message, std::uint64_t>> TakeWithWriters();
  /// The writers (their handles) seen to lose liveliness since the last call: their process
  /// died, or hung for longer than the lease, or closed its writer.
  std::vector<std::uint64_t> TakeLostWriters();
  /// Waits until a message is there to take or `timeout` has passed; whether one is.
  bool Wait(std::chrono::milliseconds timeout);
  /// The writers of the topic alive now (liveliness), and those found and since lost.
  int AliveWriters() const;
  int NotAliveWriters() const;
  /// How many writers of the topic this reader has found, alive or not.
  int MatchedWriters() const;
  /// The samples taken so far, and how long each took from its writer's write to the take (on
  /// the wall clock: on several machines, as far apart as their clocks are); samples written
  /// before this reader was created (durable history) are counted but not timed.
  report::TopicTraffic Traffic() const;

 private:
  std::int64_t created_ = 0;  // dds_time_t (ns) at construction
  long received_ = 0;
  report::LatencyHistogram latency_;
  std::int32_t topic_ = 0;
  std::int32_t reader_ = 0;
  std::int32_t waitset_ = 0;
  std::int32_t condition_ = 0;
  struct Lost;                  // the handles the liveliness listener reported
  std::unique_ptr<Lost> lost_;  // outlives the reader entity, which is deleted first
};

/// The topic a message type travels on ("rt/vantage/observations" and so on).
template <typename Message>
std::string TopicName();

}  // namespace vantage::team
