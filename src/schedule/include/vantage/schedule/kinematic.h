#pragma once

/// @file
/// A kinematic team run (no rendering): point targets move, the scheduler decides every period,
/// holonomic robots drive straight to their goals at their speed limit, batteries drain. It is
/// the test bed of the scheduling policies: the estimates are the true states, so it
/// measures the scheduler alone, not vision or servoing.

#include <cstdint>
#include <vector>

#include "vantage/schedule/metrics.h"
#include "vantage/schedule/scheduler.h"

namespace vantage {

/// A scene to run. Plain value.
struct KinematicScene {
  Region region;                        ///< where robots and targets move
  std::vector<RobotState> robots;       ///< initial robot states
  std::vector<TargetEstimate> targets;  ///< initial target states; velocity is held (m/s)
  SchedulerConfig scheduler;            ///< policy and parameters; period is the scheduling dT
  double dt = 0.1;                      ///< integration step (s), <= scheduler.period. > 0.
  double duration = 20.0;               ///< simulated time (s). > 0.
  /// Random manoeuvring: the standard deviation of the heading change per second (rad/s^0.5);
  /// 0 keeps constant velocities. Targets face their direction of travel and turn back at walls.
  double manoeuvre = 0.0;
  std::uint32_t seed = 1;  ///< seeds the manoeuvres
};

/// The state of a run between steps. Plain value.
struct KinematicState {
  double time = 0.0;                    ///< s
  std::vector<RobotState> robots;       ///< current robot states (charge drains)
  std::vector<TargetEstimate> targets;  ///< current target states
  std::vector<Assignment> assignments;  ///< the jobs in force
  SchedulerMemory memory;               ///< for the next scheduling step
  double next_schedule = 0.0;           ///< time of the next scheduling step (s)
  std::uint64_t rng_state = 1;          ///< the manoeuvre generator's state
};

/// What one step records.
struct KinematicRecord {
  double time = 0.0;       ///< time at the end of the step (s)
  bool scheduled = false;  ///< whether the scheduler ran at the start of the step
  Decision decision;       ///< the decision, when scheduled
  MetricsSample sample;    ///< what the metrics need
};

/// The initial state of a scene.
/// @throws InputError for an invalid scene (naming the field).
KinematicState StartKinematic(const KinematicScene& scene);

/// Advances the run by scene.dt: schedules when due, moves robots and targets, draws energy and
/// evaluates each target by its best observing camera (ETotal with line of sight).
std::pair<KinematicState, KinematicRecord> StepKinematic(const KinematicState& state,
                                                         const KinematicScene& scene);

/// A whole run: the per-step records and the summary.
struct KinematicRun {
  std::vector<KinematicRecord> records;
  MetricsSummary summary;
};

/// Runs the scene from start to duration.
/// @throws InputError as StartKinematic.
KinematicRun RunKinematic(const KinematicScene& scene);

}  // namespace vantage
