#include "placement_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "vantage/core/error.h"
#include "vantage/io/scenario_io.h"
#include "vantage/placement/placement.h"
#include "vantage/report/plot.h"

namespace vantage::cli {

const char* const kPlacementValueFlags[] = {"--target",     "--d-opt", "--sigma", "--bounds",
                                            "--view-angle", "--fov",   nullptr};

namespace {

struct PlacementFlags {
  std::vector<std::string> targets;
  std::optional<double> d_opt;
  std::optional<double> sigma;
  std::optional<double> view_angle;
  std::optional<double> fov;
  std::string bounds;
  std::string scenario;
  std::string heatmap;
  double heatmap_step = 0.0;
  bool json = false;
};

void CheckPositive(const std::optional<double>& value, const char* flag) {
  if (!value) return;
  VANTAGE_THROW_UNLESS(std::isfinite(*value) && *value > 0.0,
                       flag << " is " << *value << ", expected a finite number > 0");
}

std::vector<Pose2> ParseTargets(const std::vector<std::string>& texts) {
  VANTAGE_THROW_UNLESS(!texts.empty(), "no --target given; the target list is empty");
  std::vector<Pose2> targets;
  for (const std::string& text : texts) {
    const std::vector<double> v = ParseNumberList(text, 3, "--target");
    targets.push_back({v[0], v[1], v[2]});
  }
  return targets;
}

// Without --bounds or a scenario, the region is the targets' bounding box grown by d_opt plus
// four sigma, which holds every camera position with a non-negligible evaluation.
Region DefaultRegion(const std::vector<Pose2>& targets, const EvaluationParams& params) {
  Vector2 lo = targets.front().position();
  Vector2 hi = lo;
  for (const Pose2& t : targets) {
    lo = lo.cwiseMin(t.position());
    hi = hi.cwiseMax(t.position());
  }
  const double margin = params.d_opt + 4.0 * params.sigma;
  return MakeBoxRegion(lo.x() - margin, lo.y() - margin, hi.x() + margin, hi.y() + margin);
}

nlohmann::json MaximumJson(const LocalMaximum& m) {
  return {{"x", m.p_WC.x()}, {"y", m.p_WC.y()}, {"aim", m.aim}, {"value", m.value}};
}

void PrintText(const Placement& placement, const std::vector<Pose2>& targets) {
  std::printf("optimal camera position: x = %.4f m, y = %.4f m, aim = %.4f rad (%.1f deg)\n",
              placement.p_WC.x(), placement.p_WC.y(), placement.aim, placement.aim / kRadPerDeg);
  std::printf("evaluation E = %.4f for %zu target%s (%s)\n", placement.value, targets.size(),
              targets.size() == 1 ? "" : "s",
              placement.closed_form ? "closed form, eq. 4" : "global search, eq. 4 and 5");
  if (placement.unique) {
    std::printf("single global maximum: yes\n");
  } else {
    std::printf("single global maximum: no (%zu maxima within tolerance)\n",
                placement.maxima.size());
    for (size_t i = 1; i < placement.maxima.size(); ++i) {
      const LocalMaximum& m = placement.maxima[i];
      std::printf("  also: x = %.4f m, y = %.4f m, E = %.4f\n", m.p_WC.x(), m.p_WC.y(), m.value);
    }
  }
}

void Run(const PlacementFlags& flags) {
  CheckPositive(flags.d_opt, "--d-opt");
  CheckPositive(flags.sigma, "--sigma");
  if (flags.view_angle) {
    VANTAGE_THROW_UNLESS(std::isfinite(*flags.view_angle),
                         "--view-angle is " << *flags.view_angle << ", expected a finite angle");
  }
  if (flags.fov) {
    VANTAGE_THROW_UNLESS(std::isfinite(*flags.fov) && *flags.fov >= 0.0 && *flags.fov < 2 * M_PI,
                         "--fov is " << *flags.fov << " rad, expected 0 (off) up to 2 pi");
  }
  VANTAGE_THROW_UNLESS(flags.bounds.empty() || flags.scenario.empty(),
                       "--bounds and --scenario both give the region; pass one");

  std::optional<Scenario> scenario;
  if (!flags.scenario.empty()) scenario = LoadScenario(flags.scenario);
  EvaluationParams params = scenario ? scenario->parameters.evaluation : EvaluationParams{};
  if (scenario && scenario->camera) params.fov = HorizontalFov(*scenario->camera);
  if (flags.d_opt) params.d_opt = *flags.d_opt;
  if (flags.sigma) params.sigma = *flags.sigma;
  if (flags.view_angle) params.view_angle = *flags.view_angle;
  if (flags.fov) params.fov = *flags.fov;

  const std::vector<Pose2> targets = ParseTargets(flags.targets);
  Region region;
  if (scenario) {
    region = scenario->region;
  } else if (!flags.bounds.empty()) {
    const std::vector<double> b = ParseNumberList(flags.bounds, 4, "--bounds");
    VANTAGE_THROW_UNLESS(b[0] < b[2] && b[1] < b[3],
                         "--bounds '" << flags.bounds << "' is inverted or empty, expected "
                                      << "xmin,ymin,xmax,ymax with xmin < xmax and ymin < ymax");
    region = MakeBoxRegion(b[0], b[1], b[2], b[3]);
  } else {
    region = DefaultRegion(targets, params);
  }

  const Placement placement = OptimalPlacement(targets, params, region);

  if (!flags.heatmap.empty()) {
    const Box2 box = BoundingBox(region.boundary);
    const double step =
        flags.heatmap_step > 0.0 ? flags.heatmap_step : std::max(box.width(), box.height()) / 400.0;
    HeatmapFigure figure;
    figure.grid = SampleEvaluation(targets, params, region, box, step);
    figure.targets = targets;
    figure.region = region;
    figure.optimum = placement;
    WriteHeatmapPng(figure, flags.heatmap);
  }

  if (flags.json) {
    nlohmann::json out = MaximumJson(
        placement.maxima.empty() ? LocalMaximum{placement.p_WC, placement.aim, placement.value}
                                 : placement.maxima.front());
    out["unique"] = placement.unique;
    out["closed_form"] = placement.closed_form;
    out["maxima"] = nlohmann::json::array();
    for (const LocalMaximum& m : placement.maxima) out["maxima"].push_back(MaximumJson(m));
    out["targets"] = nlohmann::json::array();
    for (const Pose2& t : targets)
      out["targets"].push_back({{"x", t.x}, {"y", t.y}, {"phi", t.theta}});
    out["parameters"] = {{"d_opt", params.d_opt},
                         {"sigma", params.sigma},
                         {"view_angle", params.view_angle},
                         {"fov", params.fov}};
    if (!flags.heatmap.empty()) out["heatmap"] = flags.heatmap;
    std::cout << out.dump() << std::endl;
  } else {
    PrintText(placement, targets);
    if (!flags.heatmap.empty()) std::printf("heatmap written to %s\n", flags.heatmap.c_str());
  }
}

}  // namespace

void AddPlacementCommand(CLI::App& app) {
  auto flags = std::make_shared<PlacementFlags>();
  CLI::App* cmd = app.add_subcommand(
      "placement",
      "Optimal camera placement for one or more targets (paper eqs. 1-5): where one camera should "
      "stand, and whether that optimum is unique.");
  cmd->add_option("--target", flags->targets,
                  "A target as x,y,phi (m, m, rad; phi is the direction it faces). Repeatable.")
      ->allow_extra_args(false)
      ->take_all();
  cmd->add_option("--d-opt", flags->d_opt,
                  "Optimal camera-target distance d_opt (m), eq. 1 "
                  "[default 2, or the scenario's]")
      ->check(DecimalNumber());
  cmd->add_option("--sigma", flags->sigma,
                  "Distance tolerance sigma (m), eq. 1 "
                  "[default 0.4, or the scenario's]")
      ->check(DecimalNumber());
  cmd->add_option("--bounds", flags->bounds,
                  "Region S as xmin,ymin,xmax,ymax (m) [default: the targets' box grown by "
                  "d_opt + 4 sigma]");
  cmd->add_option("--scenario", flags->scenario,
                  "Scenario YAML giving the region, obstacles, camera and parameters "
                  "(docs/scenario.md)");
  cmd->add_option("--view-angle", flags->view_angle,
                  "Desired viewing angle (rad) counter-clockwise from the target's facing "
                  "direction: 0 frontal, 1.5708 left profile [default 0]")
      ->check(DecimalNumber());
  cmd->add_option("--fov", flags->fov,
                  "Horizontal field of view (rad) that must hold every target; 0 turns the FOV "
                  "term off [default: the scenario camera's, else 0]")
      ->check(DecimalNumber());
  cmd->add_flag("--json", flags->json, "Print exactly one JSON object instead of text");
  cmd->add_option("--heatmap", flags->heatmap, "Write the evaluation over the plane as a PNG");
  cmd->add_option("--heatmap-step", flags->heatmap_step,
                  "Heatmap grid spacing (m) [default: 1/400 of the region's longer side]")
      ->check(DecimalNumber() & Within(0, HUGE_VAL, true));
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace vantage::cli
