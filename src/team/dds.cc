#include "vantage/team/dds.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include <dds/dds.h>

#include "vantage/core/error.h"
#include "vantage_msgs.h"

namespace vantage::team {
namespace {

// The domain for this machine alone: loopback, unicast discovery of up to 120 participants
// (a leader, a world and robots; each process is one participant).
constexpr const char* kLoopbackConfig =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>120"
    "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

constexpr int kMaxTake = 256;  // samples taken per call to dds_take

std::string DdsError(dds_return_t code) { return dds_strretcode(code); }

// ---- header and poses ---------------------------------------------------------------------

char kFrameId[] = "world";

std_msgs_msg_dds__Header_ Header(double time) {
  std_msgs_msg_dds__Header_ h;
  const double sec = std::floor(time);
  h.stamp.sec = static_cast<int32_t>(sec);
  h.stamp.nanosec = static_cast<uint32_t>(std::lround((time - sec) * 1e9) % 1000000000L);
  h.frame_id = kFrameId;
  return h;
}

double TimeOf(const std_msgs_msg_dds__Header_& h) {
  return static_cast<double>(h.stamp.sec) + 1e-9 * static_cast<double>(h.stamp.nanosec);
}

void PutMatrix(const Eigen::Matrix3d& m, double out[9]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m(r, c);
  }
}

Eigen::Matrix3d GetMatrix(const double in[9]) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = in[3 * r + c];
  }
  return m;
}

vantage_msgs_msg_dds__Pose2WithCovariance_ PoseWire(const Pose2& X, const Eigen::Matrix3d& C) {
  vantage_msgs_msg_dds__Pose2WithCovariance_ p;
  p.x = X.x;
  p.y = X.y;
  p.theta = X.theta;
  PutMatrix(C, p.covariance);
  return p;
}

// A sequence over `storage`, which must outlive the write.
template <typename Sequence, typename T>
Sequence Over(std::vector<T>& storage) {
  Sequence s;
  s._maximum = s._length = static_cast<uint32_t>(storage.size());
  s._buffer = storage.empty() ? nullptr : storage.data();
  s._release = false;
  return s;
}

template <typename T, typename Sequence>
std::vector<T> Elements(const Sequence& s) {
  return std::vector<T>(s._buffer, s._buffer + s._length);
}

// ---- the messages ---------------------------------------------------------------------------

// Each message's wire type, descriptor, topic, and conversions. ToWire fills the wire type with
// pointers into this object's storage, which lives until the write returns.
template <typename Message>
struct Wire;

Pose2 PoseOf(const vantage_msgs_msg_dds__Pose2WithCovariance_& p) {
  return Pose2{p.x, p.y, p.theta};
}

// The decision body shared by the plan and the act messages.
struct DecisionWire {
  std::vector<std::vector<int32_t>> target_ids, watching;
  std::vector<vantage_msgs_msg_dds__Assignment_> assignments;
  std::vector<int32_t> released, depleted;
  std::vector<vantage_msgs_msg_dds__Standby_> standby;

  vantage_msgs_msg_dds__Decision_ ToWire(bool decided, const Decision& d) {
    vantage_msgs_msg_dds__Decision_ c;
    c.decided = decided;
    c.camera_count = d.camera_count;
    target_ids.resize(d.assignments.size());
    watching.resize(d.assignments.size());
    for (size_t k = 0; k < d.assignments.size(); ++k) {
      const Assignment& a = d.assignments[k];
      target_ids[k].assign(a.target_ids.begin(), a.target_ids.end());
      watching[k].assign(a.watching.begin(), a.watching.end());
      vantage_msgs_msg_dds__Assignment_ w;
      w.robot_id = a.robot_id;
      w.target_ids = Over<dds_sequence_int32>(target_ids[k]);
      w.goal_x = a.goal.x;
      w.goal_y = a.goal.y;
      w.goal_theta = a.goal.theta;
      w.predicted_value = a.predicted_value;
      w.unique = a.unique;
      w.distance = a.distance;
      w.handoff = a.handoff;
      w.meet = a.meet;
      w.watching = Over<dds_sequence_int32>(watching[k]);
      assignments.push_back(w);
    }
    c.assignments = Over<dds_sequence_vantage_msgs_msg_dds__Assignment_>(assignments);
    released.assign(d.released.begin(), d.released.end());
    depleted.assign(d.depleted.begin(), d.depleted.end());
    c.released = Over<dds_sequence_int32>(released);
    c.depleted = Over<dds_sequence_int32>(depleted);
    for (const Standby& s : d.standby) {
      standby.push_back({s.robot_id, s.p_W.x(), s.p_W.y(), s.move, s.watching});
    }
    c.standby = Over<dds_sequence_vantage_msgs_msg_dds__Standby_>(standby);
    return c;
  }

  static Decision FromWire(const vantage_msgs_msg_dds__Decision_& c) {
    Decision d;
    d.camera_count = c.camera_count;
    for (uint32_t k = 0; k < c.assignments._length; ++k) {
      const vantage_msgs_msg_dds__Assignment_& w = c.assignments._buffer[k];
      Assignment a;
      a.robot_id = w.robot_id;
      a.target_ids = Elements<int>(w.target_ids);
      a.goal = Pose2{w.goal_x, w.goal_y, w.goal_theta};
      a.predicted_value = w.predicted_value;
      a.unique = w.unique;
      a.distance = w.distance;
      a.handoff = w.handoff;
      a.meet = w.meet;
      a.watching = Elements<int>(w.watching);
      d.assignments.push_back(std::move(a));
    }
    d.released = Elements<int>(c.released);
    d.depleted = Elements<int>(c.depleted);
    for (uint32_t k = 0; k < c.standby._length; ++k) {
      const vantage_msgs_msg_dds__Standby_& w = c.standby._buffer[k];
      d.standby.push_back({w.robot_id, Vector2(w.x, w.y), w.move, w.watching});
    }
    return d;
  }
};

template <>
struct Wire<ObservationsMessage> {
  using C = vantage_msgs_msg_dds__Observations_;
  static const dds_topic_descriptor_t* Descriptor() {
    return &vantage_msgs_msg_dds__Observations__desc;
  }
  static constexpr const char* kTopic = "rt/vantage/observations";

  std::vector<std::vector<vantage_msgs_msg_dds__TargetHypothesis_>> hypotheses;
  std::vector<vantage_msgs_msg_dds__TargetMeasurement_> targets;
  std::vector<std::vector<vantage_msgs_msg_dds__Pose2WithCovariance_>> sighted;
  std::vector<vantage_msgs_msg_dds__WallTagSighting_> sightings;

  C ToWire(const ObservationsMessage& m) {
    C c;
    c.header = Header(m.time);
    c.time = m.time;
    c.step = m.step;
    c.robot_id = m.robot_id;
    c.base = PoseWire(m.X_WB, m.covariance);
    c.pan = m.pan;
    c.captured = m.captured;
    c.since_full = m.since_full;
    c.missed = m.missed;
    hypotheses.resize(m.targets.size());
    targets.resize(m.targets.size());
    for (size_t k = 0; k < m.targets.size(); ++k) {
      const vision::TargetMeasurement& t = m.targets[k];
      for (const vision::PlanarHypothesis& h : t.hypotheses) {
        vantage_msgs_msg_dds__TargetHypothesis_ w;
        w.pose = PoseWire(h.estimate.X_WG, h.estimate.covariance);
        w.log_likelihood = h.log_likelihood;
        hypotheses[k].push_back(w);
      }
      targets[k].target_id = t.target_id;
      targets[k].hypotheses =
          Over<dds_sequence_vantage_msgs_msg_dds__TargetHypothesis_>(hypotheses[k]);
      PutMatrix(t.pose_covariance, targets[k].pose_covariance);
    }
    c.targets = Over<dds_sequence_vantage_msgs_msg_dds__TargetMeasurement_>(targets);
    sighted.resize(m.sightings.size());
    sightings.resize(m.sightings.size());
    for (size_t k = 0; k < m.sightings.size(); ++k) {
      for (const localization::PoseMeasurement& h : m.sightings[k].hypotheses) {
        sighted[k].push_back(PoseWire(h.X_WB, h.covariance));
      }
      sightings[k].wall_tag = m.sightings[k].wall_tag;
      sightings[k].hypotheses =
          Over<dds_sequence_vantage_msgs_msg_dds__Pose2WithCovariance_>(sighted[k]);
    }
    c.sightings = Over<dds_sequence_vantage_msgs_msg_dds__WallTagSighting_>(sightings);
    c.frames_rendered = m.frames_rendered;
    c.frames_processed = m.frames_processed;
    c.render_s = m.render_s;
    c.vision_s = m.vision_s;
    return c;
  }

  static ObservationsMessage FromWire(const C& c) {
    ObservationsMessage m;
    m.time = c.time;
    m.step = static_cast<long>(c.step);
    m.robot_id = c.robot_id;
    m.X_WB = PoseOf(c.base);
    m.covariance = GetMatrix(c.base.covariance);
    m.pan = c.pan;
    m.captured = c.captured;
    m.since_full = c.since_full;
    m.missed = c.missed;
    for (uint32_t k = 0; k < c.targets._length; ++k) {
      const vantage_msgs_msg_dds__TargetMeasurement_& w = c.targets._buffer[k];
      vision::TargetMeasurement t;
      t.target_id = w.target_id;
      t.camera_id = m.robot_id;
      t.time = m.time;
      t.pose_covariance = GetMatrix(w.pose_covariance);
      for (uint32_t h = 0; h < w.hypotheses._length; ++h) {
        const vantage_msgs_msg_dds__TargetHypothesis_& wh = w.hypotheses._buffer[h];
        vision::PlanarHypothesis p;
        p.estimate.X_WG = PoseOf(wh.pose);
        p.estimate.covariance = GetMatrix(wh.pose.covariance);
        p.log_likelihood = wh.log_likelihood;
        t.hypotheses.push_back(p);
      }
      m.targets.push_back(std::move(t));
    }
    for (uint32_t k = 0; k < c.sightings._length; ++k) {
      const vantage_msgs_msg_dds__WallTagSighting_& w = c.sightings._buffer[k];
      loop::WallTagSighting s;
      s.wall_tag = w.wall_tag;
      for (uint32_t h = 0; h < w.hypotheses._length; ++h) {
        s.hypotheses.push_back(
            {PoseOf(w.hypotheses._buffer[h]), GetMatrix(w.hypotheses._buffer[h].covariance)});
      }
      m.sightings.push_back(std::move(s));
    }
    m.frames_rendered = c.frames_rendered;
    m.frames_processed = c.frames_processed;
    m.render_s = c.render_s;
    m.vision_s = c.vision_s;
    return m;
  }
};

template <>
struct Wire<PlanMessage> {
  using C = vantage_msgs_msg_dds__Plan_;
  static const dds_topic_descriptor_t* Descriptor() { return &vantage_msgs_msg_dds__Plan__desc; }
  static constexpr const char* kTopic = "rt/vantage/plan";

  DecisionWire decision;
  std::vector<vantage_msgs_msg_dds__Belief_> beliefs;
  std::vector<vantage_msgs_msg_dds__PredictedTarget_> predicted;
  std::vector<int32_t> lost;

  C ToWire(const PlanMessage& m) {
    C c;
    c.header = Header(m.time);
    c.step = m.step;
    c.decision = decision.ToWire(m.decided, m.decision);
    for (size_t i = 0; i < m.belief.size(); ++i) {
      beliefs.push_back(
          {static_cast<int32_t>(i), PoseWire(m.belief[i].X_WB, m.belief[i].covariance)});
    }
    c.beliefs = Over<dds_sequence_vantage_msgs_msg_dds__Belief_>(beliefs);
    for (const auto& [id, X] : m.predicted) predicted.push_back({id, X.x, X.y, X.theta});
    c.predicted = Over<dds_sequence_vantage_msgs_msg_dds__PredictedTarget_>(predicted);
    lost.assign(m.lost.begin(), m.lost.end());
    c.lost = Over<dds_sequence_int32>(lost);
    return c;
  }

  static PlanMessage FromWire(const C& c) {
    PlanMessage m;
    m.time = TimeOf(c.header);
    m.step = static_cast<long>(c.step);
    m.decided = c.decision.decided;
    m.decision = DecisionWire::FromWire(c.decision);
    for (uint32_t k = 0; k < c.beliefs._length; ++k) {
      sim::DeadReckoning b;
      b.X_WB = PoseOf(c.beliefs._buffer[k].base);
      b.covariance = GetMatrix(c.beliefs._buffer[k].base.covariance);
      m.belief.push_back(b);
    }
    for (uint32_t k = 0; k < c.predicted._length; ++k) {
      const vantage_msgs_msg_dds__PredictedTarget_& w = c.predicted._buffer[k];
      m.predicted[w.target_id] = Pose2{w.x, w.y, w.phi};
    }
    m.lost = Elements<int>(c.lost);
    return m;
  }
};

template <>
struct Wire<ActMessage> {
  using C = vantage_msgs_msg_dds__Act_;
  static const dds_topic_descriptor_t* Descriptor() { return &vantage_msgs_msg_dds__Act__desc; }
  static constexpr const char* kTopic = "rt/vantage/act";

  DecisionWire decision;
  std::vector<vantage_msgs_msg_dds__TargetEstimate_> estimates;
  std::vector<int32_t> lost;

  C ToWire(const ActMessage& m) {
    C c;
    c.header = Header(m.time);
    c.step = m.step;
    c.decision = decision.ToWire(m.decided, m.decision);
    for (const TargetEstimate& e : m.estimates) {
      estimates.push_back(
          {e.id, e.pose.x, e.pose.y, e.pose.theta, e.velocity.x(), e.velocity.y(), e.searched});
    }
    c.estimates = Over<dds_sequence_vantage_msgs_msg_dds__TargetEstimate_>(estimates);
    lost.assign(m.lost.begin(), m.lost.end());
    c.lost = Over<dds_sequence_int32>(lost);
    return c;
  }

  static ActMessage FromWire(const C& c) {
    ActMessage m;
    m.time = TimeOf(c.header);
    m.step = static_cast<long>(c.step);
    m.decided = c.decision.decided;
    m.decision = DecisionWire::FromWire(c.decision);
    for (uint32_t k = 0; k < c.estimates._length; ++k) {
      const vantage_msgs_msg_dds__TargetEstimate_& w = c.estimates._buffer[k];
      TargetEstimate e;
      e.id = w.target_id;
      e.pose = Pose2{w.x, w.y, w.phi};
      e.velocity = Vector2(w.velocity_x, w.velocity_y);
      e.searched = w.searched;
      m.estimates.push_back(e);
    }
    m.lost = Elements<int>(c.lost);
    return m;
  }
};

template <>
struct Wire<CommandMessage> {
  using C = vantage_msgs_msg_dds__VelocityCommand_;
  static const dds_topic_descriptor_t* Descriptor() {
    return &vantage_msgs_msg_dds__VelocityCommand__desc;
  }
  static constexpr const char* kTopic = "rt/vantage/command";

  C ToWire(const CommandMessage& m) {
    const sim::RobotCommand& r = m.command;
    const servo::ServoCommand& s = m.servo;
    C c;
    c.header = Header(m.time);
    c.robot_id = r.robot_id;
    c.step = m.step;
    c.velocity_x = r.velocity_W.x();
    c.velocity_y = r.velocity_W.y();
    c.forward_speed = r.forward_speed;
    c.turn_rate = r.turn_rate;
    c.pan_rate = r.pan_rate;
    c.camera_on = r.camera_on;
    c.servo_velocity_x = s.velocity_W.x();
    c.servo_velocity_y = s.velocity_W.y();
    c.servo_forward_speed = s.forward_speed;
    c.servo_turn_rate = s.turn_rate;
    c.servo_pan_rate = s.pan_rate;
    c.servo_camera_on = s.camera_on;
    c.frame_rate = s.frame_rate;
    return c;
  }

  static CommandMessage FromWire(const C& c) {
    CommandMessage m;
    m.time = TimeOf(c.header);
    m.step = static_cast<long>(c.step);
    m.command.robot_id = c.robot_id;
    m.command.velocity_W = Vector2(c.velocity_x, c.velocity_y);
    m.command.forward_speed = c.forward_speed;
    m.command.turn_rate = c.turn_rate;
    m.command.pan_rate = c.pan_rate;
    m.command.camera_on = c.camera_on;
    m.servo.velocity_W = Vector2(c.servo_velocity_x, c.servo_velocity_y);
    m.servo.forward_speed = c.servo_forward_speed;
    m.servo.turn_rate = c.servo_turn_rate;
    m.servo.pan_rate = c.servo_pan_rate;
    m.servo.camera_on = c.servo_camera_on;
    m.servo.frame_rate = c.frame_rate;
    return m;
  }
};

template <>
struct Wire<WorldMessage> {
  using C = vantage_msgs_msg_dds__WorldState_;
  static const dds_topic_descriptor_t* Descriptor() {
    return &vantage_msgs_msg_dds__WorldState__desc;
  }
  static constexpr const char* kTopic = "rt/vantage/world";

  std::vector<vantage_msgs_msg_dds__RobotTruth_> robots;
  std::vector<vantage_msgs_msg_dds__TargetTruth_> targets;

  C ToWire(const WorldMessage& m) {
    C c;
    c.header = Header(m.world.time);
    c.time = m.world.time;
    c.step = m.step;
    for (const sim::RobotWorldState& r : m.world.robots) {
      robots.push_back({r.id, r.base.x, r.base.y, r.base.theta, r.pan, r.velocity_W.x(),
                        r.velocity_W.y(), r.forward_speed, r.turn_rate, r.pan_rate, r.charge,
                        r.distance, r.pan_travel, r.energy, r.camera_on});
    }
    for (const sim::TargetState& t : m.world.targets) {
      targets.push_back({t.id, t.X_WG.x, t.X_WG.y, t.X_WG.theta, t.velocity.x(), t.velocity.y(),
                         t.leg, t.heading, t.rng_state, t.present, t.left});
    }
    c.robots = Over<dds_sequence_vantage_msgs_msg_dds__RobotTruth_>(robots);
    c.targets = Over<dds_sequence_vantage_msgs_msg_dds__TargetTruth_>(targets);
    return c;
  }

  static WorldMessage FromWire(const C& c) {
    WorldMessage m;
    m.world.time = c.time;
    m.step = static_cast<long>(c.step);
    for (uint32_t k = 0; k < c.robots._length; ++k) {
      const vantage_msgs_msg_dds__RobotTruth_& w = c.robots._buffer[k];
      sim::RobotWorldState r;
      r.id = w.robot_id;
      r.base = Pose2{w.x, w.y, w.theta};
      r.pan = w.pan;
      r.velocity_W = Vector2(w.velocity_x, w.velocity_y);
      r.forward_speed = w.forward_speed;
      r.turn_rate = w.turn_rate;
      r.pan_rate = w.pan_rate;
      r.charge = w.charge;
      r.distance = w.distance;
      r.pan_travel = w.pan_travel;
      r.energy = w.energy;
      r.camera_on = w.camera_on;
      m.world.robots.push_back(r);
    }
    for (uint32_t k = 0; k < c.targets._length; ++k) {
      const vantage_msgs_msg_dds__TargetTruth_& w = c.targets._buffer[k];
      sim::TargetState t;
      t.id = w.target_id;
      t.X_WG = Pose2{w.x, w.y, w.phi};
      t.velocity = Vector2(w.velocity_x, w.velocity_y);
      t.leg = w.leg;
      t.heading = w.heading;
      t.rng_state = w.rng_state;
      t.present = w.present;
      t.left = w.left;
      m.world.targets.push_back(t);
    }
    return m;
  }
};

template <>
struct Wire<TrafficMessage> {
  using C = vantage_msgs_msg_dds__Traffic_;
  static const dds_topic_descriptor_t* Descriptor() { return &vantage_msgs_msg_dds__Traffic__desc; }
  static constexpr const char* kTopic = "rt/vantage/traffic";

  std::string node;
  std::vector<std::string> names;
  std::vector<std::vector<vantage_msgs_msg_dds__LatencyBin_>> bins;
  std::vector<vantage_msgs_msg_dds__TopicTraffic_> topics;

  C ToWire(const TrafficMessage& m) {
    C c;
    c.header = Header(0.0);
    node = m.node;
    c.node = node.data();
    c.wall_s = m.wall_s;
    names.resize(m.topics.size());
    bins.resize(m.topics.size());
    for (size_t k = 0; k < m.topics.size(); ++k) {
      const report::TopicTraffic& t = m.topics[k];
      names[k] = t.topic;
      for (const auto& [bin, count] : t.latency.bins()) bins[k].push_back({bin, count});
      vantage_msgs_msg_dds__TopicTraffic_ w;
      w.topic = names[k].data();
      w.written = t.written;
      w.received = t.received;
      w.late = t.late;
      w.missing = t.missing;
      w.latency_max = t.latency.max();
      w.latency = Over<dds_sequence_vantage_msgs_msg_dds__LatencyBin_>(bins[k]);
      topics.push_back(w);
    }
    c.topics = Over<dds_sequence_vantage_msgs_msg_dds__TopicTraffic_>(topics);
    return c;
  }

  static TrafficMessage FromWire(const C& c) {
    TrafficMessage m;
    m.node = c.node ? c.node : "";
    m.wall_s = c.wall_s;
    for (uint32_t k = 0; k < c.topics._length; ++k) {
      const vantage_msgs_msg_dds__TopicTraffic_& w = c.topics._buffer[k];
      report::TopicTraffic t;
      t.topic = w.topic ? w.topic : "";
      t.written = static_cast<long>(w.written);
      t.received = static_cast<long>(w.received);
      t.late = static_cast<long>(w.late);
      t.missing = static_cast<long>(w.missing);
      for (uint32_t b = 0; b < w.latency._length; ++b) {
        t.latency.AddBin(w.latency._buffer[b].bin, static_cast<long>(w.latency._buffer[b].count),
                         w.latency_max);
      }
      m.topics.push_back(std::move(t));
    }
    return m;
  }
};

dds_qos_t* MakeQos(const TopicQos& q) {
  VANTAGE_THROW_UNLESS(q.depth >= 1, "topic QoS depth is " << q.depth << ", expected >= 1");
  VANTAGE_THROW_UNLESS(std::isfinite(q.lease) && q.lease > 0.0,
                       "topic QoS lease is " << q.lease << " s, expected > 0");
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  dds_qset_durability(qos, q.durable ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC,
                      static_cast<dds_duration_t>(std::llround(q.lease * 1e9)));
  return qos;
}

template <typename Message>
dds_entity_t MakeTopic(const Participant& participant) {
  const dds_entity_t topic = dds_create_topic(participant.handle(), Wire<Message>::Descriptor(),
                                              Wire<Message>::kTopic, nullptr, nullptr);
  VANTAGE_THROW_UNLESS(topic > 0, "DDS topic " << Wire<Message>::kTopic
                                               << " cannot be created: " << DdsError(topic));
  return topic;
}

}  // namespace

// ---- participant ----------------------------------------------------------------------------

namespace {

// The domains this process configured itself, and how many participants use each: the last one
// out deletes the domain, so nothing of Cyclone outlives the participants.
std::mutex domains_lock;
std::map<std::uint32_t, std::pair<dds_entity_t, int>> own_domains;

void AcquireDomain(std::uint32_t domain) {
  std::lock_guard<std::mutex> guard(domains_lock);
  auto it = own_domains.find(domain);
  if (it != own_domains.end()) {
    ++it->second.second;
  } else if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    const dds_entity_t d = dds_create_domain(domain, kLoopbackConfig);
    VANTAGE_THROW_UNLESS(d > 0, "DDS domain " << domain << " cannot be created: " << DdsError(d));
    own_domains[domain] = {d, 1};
  }
}

void ReleaseDomain(std::uint32_t domain) {
  std::lock_guard<std::mutex> guard(domains_lock);
  auto it = own_domains.find(domain);
  if (it != own_domains.end() && --it->second.second == 0) {
    dds_delete(it->second.first);
    own_domains.erase(it);
  }
}

}  // namespace

Participant::Participant(std::uint32_t domain) : domain_(domain) {
  AcquireDomain(domain);
  participant_ = dds_create_participant(domain, nullptr, nullptr);
  if (participant_ <= 0) {
    const dds_entity_t failed = participant_;
    participant_ = 0;
    ReleaseDomain(domain);
    VANTAGE_THROW("DDS participant on domain " << domain
                                               << " cannot be created: " << DdsError(failed));
  }
}

Participant::~Participant() {
  if (participant_ > 0) dds_delete(participant_);
  ReleaseDomain(domain_);
}

std::int32_t Participant::handle() const { return participant_; }
std::uint32_t Participant::domain() const { return domain_; }

// ---- writer ---------------------------------------------------------------------------------

template <typename Message>
Writer<Message>::Writer(const Participant& participant, const TopicQos& qos) {
  topic_ = MakeTopic<Message>(participant);
  dds_qos_t* q = MakeQos(qos);
  writer_ = dds_create_writer(participant.handle(), topic_, q, nullptr);
  dds_delete_qos(q);
  VANTAGE_THROW_UNLESS(writer_ > 0, "DDS writer of "
                                        << Wire<Message>::kTopic
                                        << " cannot be created: " << DdsError(writer_));
}

template <typename Message>
Writer<Message>::~Writer() {
  if (writer_ > 0) dds_delete(writer_);
  if (topic_ > 0) dds_delete(topic_);
}

template <typename Message>
void Writer<Message>::Write(const Message& message) {
  Wire<Message> wire;
  const typename Wire<Message>::C sample = wire.ToWire(message);
  const dds_return_t rc = dds_write(writer_, &sample);
  VANTAGE_THROW_UNLESS(rc == DDS_RETCODE_OK,
                       "DDS write on " << Wire<Message>::kTopic << " failed: " << DdsError(rc));
  ++written_;
}

template <typename Message>
bool Writer<Message>::WaitForAcknowledgements(std::chrono::milliseconds timeout) {
  return dds_wait_for_acks(writer_, static_cast<dds_duration_t>(timeout.count()) * 1000000) ==
         DDS_RETCODE_OK;
}

template <typename Message>
report::TopicTraffic Writer<Message>::Traffic() const {
  report::TopicTraffic t;
  t.topic = Wire<Message>::kTopic;
  t.written = written_;
  return t;
}

template <typename Message>
int Writer<Message>::MatchedReaders() const {
  dds_publication_matched_status_t status;
  if (dds_get_publication_matched_status(writer_, &status) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(status.current_count);
}

// ---- reader ---------------------------------------------------------------------------------

template <typename Message>
struct Reader<Message>::Lost {
  std::mutex lock;
  std::vector<std::uint64_t> handles;
  static void OnChange(dds_entity_t, const dds_liveliness_changed_status_t status, void* self) {
    if (status.not_alive_count_change <= 0 && status.alive_count_change >= 0) return;
    Lost& lost = *static_cast<Lost*>(self);
    std::lock_guard<std::mutex> guard(lost.lock);
    lost.handles.push_back(status.last_publication_handle);
  }
};

template <typename Message>
Reader<Message>::Reader(const Participant& participant, const TopicQos& qos)
    : created_(dds_time()), lost_(std::make_unique<Lost>()) {
  topic_ = MakeTopic<Message>(participant);
  dds_qos_t* q = MakeQos(qos);
  dds_listener_t* listener = dds_create_listener(lost_.get());
  dds_lset_liveliness_changed(listener, &Lost::OnChange);
  reader_ = dds_create_reader(participant.handle(), topic_, q, listener);
  dds_delete_listener(listener);
  dds_delete_qos(q);
  VANTAGE_THROW_UNLESS(reader_ > 0, "DDS reader of "
                                        << Wire<Message>::kTopic
                                        << " cannot be created: " << DdsError(reader_));
  waitset_ = dds_create_waitset(participant.handle());
  condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
  VANTAGE_THROW_UNLESS(waitset_ > 0 && condition_ > 0 &&
                           dds_waitset_attach(waitset_, condition_, reader_) == DDS_RETCODE_OK,
                       "DDS wait set of " << Wire<Message>::kTopic << " cannot be created");
}

template <typename Message>
Reader<Message>::~Reader() {
  for (dds_entity_t e : {condition_, waitset_, reader_, topic_}) {
    if (e > 0) dds_delete(e);
  }
}

template <typename Message>
std::vector<Message> Reader<Message>::Take() {
  std::vector<Message> out;
  for (auto& [message, writer] : TakeWithWriters()) out.push_back(std::move(message));
  return out;
}

template <typename Message>
std::vector<std::uint64_t> Reader<Message>::TakeLostWriters() {
  std::lock_guard<std::mutex> guard(lost_->lock);
  std::vector<std::uint64_t> out;
  out.swap(lost_->handles);
  return out;
}

template <typename Message>
std::vector<std::pair<Message, std::uint64_t>> Reader<Message>::TakeWithWriters() {
  std::vector<std::pair<Message, std::uint64_t>> out;
  for (;;) {
    void* samples[kMaxTake] = {nullptr};
    dds_sample_info_t infos[kMaxTake];
    const dds_return_t n = dds_take(reader_, samples, infos, kMaxTake, kMaxTake);
    VANTAGE_THROW_UNLESS(n >= 0,
                         "DDS take on " << Wire<Message>::kTopic << " failed: " << DdsError(n));
    const dds_time_t now = dds_time();
    for (dds_return_t k = 0; k < n; ++k) {
      if (infos[k].valid_data) {
        ++received_;
        // History a durable writer kept for a late reader is as old as the run, not a delivery.
        if (infos[k].source_timestamp >= created_) {
          latency_.Add(1e-9 * static_cast<double>(now - infos[k].source_timestamp));
        }
        out.emplace_back(
            Wire<Message>::FromWire(*static_cast<const typename Wire<Message>::C*>(samples[k])),
            infos[k].publication_handle);
      }
    }
    if (n > 0) dds_return_loan(reader_, samples, n);
    if (n < kMaxTake) return out;
  }
}

template <typename Message>
bool Reader<Message>::Wait(std::chrono::milliseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0,
                                          static_cast<dds_duration_t>(timeout.count()) * 1000000);
  return n > 0;
}

template <typename Message>
int Reader<Message>::AliveWriters() const {
  dds_liveliness_changed_status_t status;
  if (dds_get_liveliness_changed_status(reader_, &status) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(status.alive_count);
}

template <typename Message>
int Reader<Message>::NotAliveWriters() const {
  dds_liveliness_changed_status_t status;
  if (dds_get_liveliness_changed_status(reader_, &status) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(status.not_alive_count);
}

template <typename Message>
int Reader<Message>::MatchedWriters() const {
  dds_subscription_matched_status_t status;
  if (dds_get_subscription_matched_status(reader_, &status) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(status.current_count);
}

template <typename Message>
report::TopicTraffic Reader<Message>::Traffic() const {
  report::TopicTraffic t;
  t.topic = Wire<Message>::kTopic;
  t.received = received_;
  t.latency = latency_;
  return t;
}

template <typename Message>
std::string TopicName() {
  return Wire<Message>::kTopic;
}

template class Writer<ObservationsMessage>;
template class Writer<PlanMessage>;
template class Writer<ActMessage>;
template class Writer<CommandMessage>;
template class Writer<WorldMessage>;
template class Writer<TrafficMessage>;
template class Reader<ObservationsMessage>;
template class Reader<PlanMessage>;
template class Reader<ActMessage>;
template class Reader<CommandMessage>;
template class Reader<WorldMessage>;
template class Reader<TrafficMessage>;
template std::string TopicName<ObservationsMessage>();
template std::string TopicName<PlanMessage>();
template std::string TopicName<ActMessage>();
template std::string TopicName<CommandMessage>();
template std::string TopicName<WorldMessage>();
template std::string TopicName<TrafficMessage>();

}  // namespace vantage::team
