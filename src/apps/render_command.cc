#include "render_command.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cli_util.h"
#include "vantage/core/error.h"
#include "vantage/io/scenario_io.h"
#include "vantage/report/plot.h"
#include "vantage/sim/exposure.h"
#include "vantage/sim/renderer.h"
#include "vantage/sim/world.h"

namespace vantage::cli {
namespace {

struct RenderFlags {
  std::string scenario;
  int robot = -1;
  double time = 0.0;
  std::string out;
  bool topdown = false;
  bool rgb = false;
  bool clean = false;
};

size_t RobotIndex(const Scenario& scenario, int id) {
  for (size_t i = 0; i < scenario.robots.size(); ++i) {
    if (scenario.robots[i].id == id) return i;
  }
  std::string ids;
  for (const RobotSpec& r : scenario.robots)
    ids += (ids.empty() ? "" : ", ") + std::to_string(r.id);
  VANTAGE_THROW("--robot " << id << ": " << scenario.source << " has no robot " << id
                           << " (robots: " << (ids.empty() ? "none" : ids) << ")");
  return 0;
}

void RenderCamera(const Scenario& scenario, const sim::WorldState& world, const RenderFlags& f) {
  VANTAGE_THROW_UNLESS(scenario.camera.has_value(),
                       scenario.source << " has no camera section; a view needs the intrinsics");
  const size_t index = RobotIndex(scenario, f.robot);
  const sim::GroundTruth truth = sim::MakeGroundTruth(scenario, world);
  sim::Renderer renderer(*scenario.camera);
  cv::Mat image;
  if (f.clean) {
    image = renderer.Render(sim::MakeRenderScene(scenario, world), truth.robots[index].X_WC, f.rgb);
  } else {
    // As the loop's cameras see it: the targets blur by their motion over the exposure (the
    // robots stand still in a world without commands), then the other degradations.
    image = sim::RenderExposure(renderer, scenario, world, index,
                                scenario.degradations.exposure_time, f.rgb);
    Degradations rest = scenario.degradations;
    rest.exposure_time = 0.0;
    const std::uint32_t seed =
        scenario.parameters.seed * 7919u + static_cast<std::uint32_t>(f.robot) * 104729u +
        static_cast<std::uint32_t>(std::lround(f.time * scenario.frame_rate));
    image = sim::Degrade(image, rest, Eigen::Vector2d::Zero(), seed);
  }
  WriteImageAtomically(f.out, image);
  std::printf("wrote %s: robot %d's camera at t = %.3f s (%dx%d, %s%s)\n", f.out.c_str(), f.robot,
              f.time, image.cols, image.rows, f.rgb ? "colour" : "grey",
              f.clean ? ", no degradations" : "");
}

void RenderMap(const Scenario& scenario, const sim::WorldState& world, const RenderFlags& f) {
  MapFigure map;
  map.scene.region = scenario.region;
  const double fov = scenario.camera ? HorizontalFov(*scenario.camera) : 0.0;
  map.fov_range = scenario.parameters.evaluation.d_opt + 2.0 * scenario.parameters.evaluation.sigma;
  for (const sim::RobotWorldState& r : world.robots) {
    map.scene.robots.push_back(
        {r.id, r.base.position(), WrapAngle(r.base.theta + r.pan), fov, true, {}});
  }
  for (const sim::TargetState& t : world.targets) {
    map.scene.targets.push_back({t.id, t.X_WG, std::nullopt});
  }
  char title[256];
  const std::string name = std::filesystem::path(scenario.source).filename().string();
  std::snprintf(title, sizeof(title), "%s at t = %.2f s", name.c_str(), f.time);
  map.scene.title = title;
  WriteMapPng(map, f.out);
  std::printf("wrote %s: top-down map at t = %.3f s\n", f.out.c_str(), f.time);
}

void Run(const RenderFlags& f) {
  VANTAGE_THROW_UNLESS(std::isfinite(f.time) && f.time >= 0.0,
                       "--time is " << f.time << " s, expected a finite time >= 0");
  VANTAGE_THROW_UNLESS(f.topdown != (f.robot >= 0),
                       "pass exactly one of --robot N (a camera view) and --topdown (a map)");
  CheckImagePath(f.out);  // before the scenario is read and rendered
  const Scenario scenario = LoadScenario(f.scenario);
  const sim::WorldState world = sim::WorldAt(scenario, f.time);
  if (f.topdown) {
    RenderMap(scenario, world, f);
  } else {
    RenderCamera(scenario, world, f);
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a robot camera's view (OSMesa) or a top-down map of a scenario at a time. Robots "
      "stay at their start poses; targets follow their trajectories.");
  cmd->add_option("scenario", flags->scenario, "Scenario YAML (docs/scenario.md)")->required();
  cmd->add_option("--robot", flags->robot, "Render this robot's camera view (robot id)")
      ->check(DecimalNumber(true));
  cmd->add_flag("--topdown", flags->topdown,
                "Render a top-down map: region, obstacles, targets with facing arrows, robots "
                "with their fields of view");
  cmd->add_option("--time", flags->time, "Simulated time (s) [default 0]")->check(DecimalNumber());
  cmd->add_option("--out", flags->out, "Output PNG")->required();
  cmd->add_flag("--rgb", flags->rgb, "Colour image instead of grey");
  cmd->add_flag("--clean", flags->clean, "Skip the scenario's image degradations");
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace vantage::cli
