// Uses the installed vantage::loop: runs the closed loop on a scenario (argument 1) for one
// simulated second, from rendered images, printing every event and each camera's evaluation at
// the end. Exit code 0 when the scheduler assigned a camera (the README's library example).

#include <cstdio>

#include "vantage/io/scenario_io.h"
#include "vantage/loop/loop.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vantage_loop_consumer SCENARIO.yaml\n");
    return 2;
  }
  namespace loop = vantage::loop;
  const vantage::Scenario scenario = vantage::LoadScenario(argv[1]);
  loop::LoopConfig config;  // policy paper, from images
  const loop::LoopSetup setup = loop::MakeLoopSetup(scenario, config, /*duration=*/1.0);
  loop::Perception perception(setup, /*render=*/true);
  loop::LoopState state = loop::StartLoop(setup);
  int assignments = 0;
  loop::StepRecord last;
  while (!loop::Finished(setup, state)) {
    loop::StepResult step = loop::Step(setup, perception, state);
    for (const loop::LoopEvent& e : step.record.events) {
      std::printf("%.3f s  %s  robot %d  %s\n", e.time, e.kind.c_str(), e.robot_id,
                  e.detail.c_str());
      assignments += e.kind == "assign" ? 1 : 0;
    }
    last = std::move(step.record);
    state = std::move(step.next);
  }
  for (size_t i = 0; i < last.robots.size(); ++i) {
    if (last.robots[i].assigned) {
      std::printf("robot %d: E %.3f (from the estimates %.3f)\n", scenario.robots[i].id,
                  last.robots[i].e_true, last.robots[i].e_est);
    }
  }
  return assignments > 0 ? 0 : 1;
}
