#pragma once

/// @file
/// The JSON world state of `vantage schedule` and the decision it prints (docs/schedule.md).
/// Reading is strict, as for scenarios: unknown keys, repeated keys, wrong types and values out
/// of range are all errors, each message starting with the source and the JSON path of the field
/// (`state.json: robots[1].pose.x: missing`).

#include <string>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/schedule/scheduler.h"

namespace vantage {

/// One scheduling step's input, as a state file gives it. Plain value; positions in the world
/// frame W (m), angles counter-clockwise from +x (rad), energies in J.
struct ScheduleState {
  /// "parameters": the policy and the operation parameters, the defaults of SchedulerConfig for
  /// every key absent; validated.
  SchedulerConfig config;
  /// "region": the region S. When the file has none, the box around every robot and target grown
  /// by d_opt + 4 sigma, which holds every camera position with a non-negligible evaluation.
  Region region;
  std::vector<RobotState> robots;       ///< "robots", in file order
  std::vector<TargetEstimate> targets;  ///< "targets", in file order
  SchedulerMemory memory;               ///< "memory": the previous decision's observers
  /// Problems that do not stop the step, one sentence each: a robot outside the region or
  /// inside an obstacle ("robot 3 at (1, 2) is inside obstacle 1"; obstacles counted from 1).
  std::vector<std::string> warnings;
};

/// Parses the JSON text of a state. `source` names it in messages ("state.json", "(stdin)").
/// @throws InputError on the first problem, as "<source>: <JSON path>: <problem>" (the path is
/// "(document)" for the top level), or "<source>: JSON syntax error at byte N (line L, column
/// C): ..." when the text is not JSON.
ScheduleState ParseScheduleState(const std::string& json_text, const std::string& source);

/// Reads and parses a state file; `path` "-" reads standard input, named "(stdin)" in messages.
/// @throws InputError when the file is a directory or cannot be read, or as ParseScheduleState.
ScheduleState LoadScheduleState(const std::string& path);

/// The decision as one line of JSON (docs/schedule.md, "Output"): the policy, the camera count,
/// every group (observed or not, sorted), the assignments (goal in W, m and rad), the released,
/// depleted and unobserved robots and groups, `warnings` as given, and the memory for the next
/// step. Keys in the documented order; no trailing newline.
std::string ScheduleResultToJson(const ScheduleResult& result, Policy policy,
                                 const std::vector<std::string>& warnings);

}  // namespace vantage
