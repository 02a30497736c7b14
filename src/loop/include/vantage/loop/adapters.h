#pragma once

/// @file
/// The loop's conversions between modules that never see each other: the simulator's world and
/// the vision tracker's tracks into the scheduler's inputs.

#include <vector>

#include "vantage/model/scenario.h"
#include "vantage/schedule/scheduler.h"
#include "vantage/sim/world.h"
#include "vantage/vision/tracker.h"

namespace vantage::loop {

/// The true states of the targets present as the scheduler's estimates: id, planar X_WG (m, rad),
/// velocity (m/s). What `--oracle` runs decide from.
std::vector<TargetEstimate> TrueTargetEstimates(const sim::WorldState& state);

/// The robots as the scheduler sees them: id, pose = base position with the camera's view
/// direction (base heading + pan, wrapped; m, rad), max_speed (m/s), charge (J) and energy
/// model.
/// @throws InputError when the state does not belong to the scenario.
std::vector<RobotState> SchedulerRobots(const Scenario& scenario, const sim::WorldState& state);

/// The scheduler's inputs (id, pose, velocity) for the tracked targets that are not lost, and for
/// at most `max_searched` of those lost less than `search_time` (s) ago, the most recently lost
/// first, a search: where the tracker lost them and facing as they faced then (its prediction
/// `lost_after` (s) after the last measurement), standing still, `searched`, so that a camera
/// keeps looking there. search_time 0
/// leaves lost targets out.
std::vector<TargetEstimate> SchedulerEstimates(const std::vector<vision::TrackedTarget>& targets,
                                               double lost_after = 0.0, double search_time = 0.0,
                                               int max_searched = 0);

}  // namespace vantage::loop
