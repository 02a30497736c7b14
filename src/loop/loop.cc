#include "vantage/loop/loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <tuple>
#include <utility>

#include "vantage/core/error.h"
#include "vantage/core/random.h"
#include "vantage/loop/stages.h"
#include "vantage/model/body_frames.h"
#include "vantage/sim/renderer.h"

namespace vantage::loop {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

LoopSetup MakeLoopSetup(const Scenario& scenario, const LoopConfig& config, double duration,
                        long long seed) {
  LoopSetup setup;
  setup.scenario = scenario;
  setup.config = config;
  ScenarioParameters& parameters = setup.scenario.parameters;
  if (duration >= 0.0) {
    VANTAGE_THROW_UNLESS(std::isfinite(duration) && duration > 0.0,
                         "--duration is " << duration << " s, expected > 0");
    parameters.duration = duration;
  }
  if (seed >= 0) parameters.seed = static_cast<std::uint32_t>(seed);
  VANTAGE_THROW_UNLESS(scenario.camera.has_value(),
                       scenario.source << " has no camera section; simulate renders the cameras");
  VANTAGE_THROW_UNLESS(!scenario.robots.empty(), scenario.source << " has no robots");
  ValidateScenario(setup.scenario);
  VANTAGE_THROW_UNLESS(config.full_frame_every >= 1,
                       "full_frame_every is " << config.full_frame_every << ", expected >= 1");
  VANTAGE_THROW_UNLESS(std::isfinite(config.roi_margin_px) && config.roi_margin_px >= 0.0,
                       "roi_margin_px is " << config.roi_margin_px << " px, expected >= 0");
  VANTAGE_THROW_UNLESS(std::isfinite(config.decimate) && config.decimate >= 1.0,
                       "decimate is " << config.decimate << ", expected >= 1");
  VANTAGE_THROW_UNLESS(
      std::isfinite(config.quiet_survey_period) && config.quiet_survey_period >= 0.0,
      "quiet_survey_period is " << config.quiet_survey_period << " s, expected >= 0");
  VANTAGE_THROW_UNLESS(config.threads >= 1 && config.threads <= 64,
                       "threads is " << config.threads << ", expected 1 .. 64");
  VANTAGE_THROW_UNLESS(std::isfinite(config.robot_radius) && config.robot_radius > 0.0,
                       "robot_radius is " << config.robot_radius << " m, expected > 0");
  sim::Validate(config.proximity);
  VANTAGE_THROW_UNLESS(std::isfinite(config.search_time) && config.search_time >= 0.0,
                       "search_time is " << config.search_time << " s, expected >= 0");

  setup.camera = CameraModelFromScenario(scenario);
  setup.fov = HorizontalFov(*scenario.camera);
  setup.dt = 1.0 / parameters.rate;
  setup.steps = static_cast<int>(std::ceil(parameters.duration * parameters.rate - 1e-9));

  setup.scheduler.policy = config.policy;
  setup.scheduler.evaluation = parameters.evaluation;
  setup.scheduler.evaluation.fov = setup.fov;
  // Optimal positions where a robot's body fits, so that they can be reached.
  setup.scheduler.evaluation.clearance = config.robot_radius;
  setup.scheduler.threshold = parameters.threshold;
  setup.scheduler.period = parameters.period;
  setup.scheduler.preposition = config.preposition;
  Validate(setup.scheduler);
  setup.servo.tracking_frame_rate = scenario.frame_rate;
  setup.servo.released_frame_rate = scenario.released_frame_rate;
  setup.servo.navigation.robot_radius = config.robot_radius;
  servo::Validate(setup.servo);

  setup.bundles = BundlesFromScenario(setup.scenario);
  std::set<std::string> families;
  for (const TagBundle& b : setup.bundles) families.insert(b.family);
  if (Localizing(setup)) {
    const std::vector<WallTagSpec>& walls = setup.scenario.localization.wall_tags;
    for (size_t k = 0; k < walls.size(); ++k) {
      const WallTagPlate plate = WallTagPlateOf(walls[k]);
      TargetSpec as_target;
      as_target.id = static_cast<int>(k);
      as_target.body = plate.body;
      TagBundle bundle = BundleFromTarget(as_target);
      bundle.name = walls[k].name;
      setup.wall_tag_bundles.push_back(bundle);
      setup.wall_tag_poses.push_back(plate.X_WV);
      families.insert(bundle.family);
    }
  }
  setup.families.assign(families.begin(), families.end());
  // The height of each target's aim point: its first tag's centre.
  for (const TargetSpec& t : scenario.targets) {
    setup.aim_height[t.id] = t.body.tags.empty() ? 1.0 : t.body.tags[0].center_height;
  }
  return setup;
}

LoopState StartLoop(const LoopSetup& setup) {
  const size_t n = setup.scenario.robots.size();
  LoopState state;
  state.world = sim::StartWorld(setup.scenario);
  state.servo.resize(n);
  state.command.resize(n);
  state.frames.assign(n, 0);
  state.since_full.assign(n, 0);
  state.missed.assign(n, true);
  state.blocked.assign(n, false);
  state.density =
      MakeTransitDensity(setup.scenario.region, setup.scenario.entrances, setup.config.density);
  state.belief = StartBeliefs(setup, state.world);
  for (const sim::DeadReckoning& b : state.belief) {
    state.last_fix.push_back({b.X_WB.position(), b.covariance.topLeftCorner<2, 2>()});
    state.next_sighting.push_back(0.0);
  }
  state.next_fix = setup.scenario.localization.period;
  state.ranging_rng = Mix64(setup.scenario.parameters.seed ^ 0x72616E67696E67ull);  // "ranging"
  // Before the first decision every camera surveys at the full frame rate, pan still.
  for (servo::ServoCommand& c : state.command) {
    c.camera_on = true;
    c.frame_rate = setup.scenario.frame_rate;
  }
  return state;
}

struct Perception::Impl {
  struct Unit {
    std::unique_ptr<sim::Renderer> renderer;
    std::map<std::string, vision::TagDetector> detectors;
  };
  std::vector<Unit> units;
  const Unit& At(int unit) const {
    VANTAGE_DEMAND(unit >= 0 && unit < static_cast<int>(units.size()));
    return units[static_cast<size_t>(unit)];
  }
};

Perception::Perception(const LoopSetup& setup, bool render) : impl_(std::make_unique<Impl>()) {
  // No more units than cameras: a thread beyond them would have nothing to do.
  const int cameras = static_cast<int>(setup.scenario.robots.size());
  impl_->units.resize(
      static_cast<size_t>(std::clamp(setup.config.threads, 1, std::max(1, cameras))));
  for (Impl::Unit& unit : impl_->units) {
    for (const std::string& family : setup.families) {
      vision::DetectorConfig c;
      c.family = family;
      c.max_hamming = vision::FittingMaxHamming(family, c.max_hamming);
      unit.detectors.emplace(family, vision::TagDetector(c));
    }
    if (render) unit.renderer = std::make_unique<sim::Renderer>(setup.camera.intrinsics);
  }
}

Perception::~Perception() = default;
Perception::Perception(Perception&&) noexcept = default;
Perception& Perception::operator=(Perception&&) noexcept = default;

int Perception::units() const { return static_cast<int>(impl_->units.size()); }

sim::Renderer& Perception::renderer(int unit) {
  const Impl::Unit& u = impl_->At(unit);
  VANTAGE_THROW_UNLESS(u.renderer != nullptr,
                       "this run was set up without a renderer (an oracle run keeping no images)");
  return *u.renderer;
}

const vision::TagDetector& Perception::detector(const std::string& family, int unit) const {
  const Impl::Unit& u = impl_->At(unit);
  const auto it = u.detectors.find(family);
  VANTAGE_THROW_UNLESS(it != u.detectors.end(), "no detector for tag family " << family);
  return it->second;
}

StepResult Step(const LoopSetup& setup, Perception& perception, const LoopState& state,
                const StepRequest& request) {
  return Step(setup, perception, state, request, StepDelegates{});
}

StepResult Step(const LoopSetup& setup, Perception& perception, const LoopState& state,
                const StepRequest& request, const StepDelegates& delegates) {
  StepResult result;
  LoopState& next = result.next;
  StepRecord& record = result.record;
  next = state;
  record.step = state.step;
  record.time_before = state.world.time;
  record.truth_before = sim::MakeGroundTruth(setup.scenario, state.world);

  SenseInput sense_in;
  sense_in.X_WC = BelievedCameras(setup, state, record.truth_before);
  sense_in.due = CamerasDue(setup, state, sense_in.X_WC);
  sense_in.keep_images = request.keep_images;
  sense_in.truth = &record.truth_before;
  SenseOutput sensed = delegates.sense ? delegates.sense(state, sense_in)
                                       : Sense(setup, perception, state, sense_in);
  ToBelievedFrame(setup, state, record.truth_before, sensed.proximity);
  for (size_t i = 0; i < sense_in.due.size(); ++i) next.frames[i] += sense_in.due[i] ? 1 : 0;
  next.since_full = sensed.since_full;
  next.missed = sensed.missed;

  auto t0 = Clock::now();
  EstimateOutput estimated = Estimate(setup, state, sensed.measurements);
  next.tracker = std::move(estimated.tracker);
  next.target_known = std::move(estimated.target_known);
  next.predicted = std::move(estimated.predicted);
  record.cost.tracker = Seconds(Clock::now() - t0);

  t0 = Clock::now();
  // The scheduler and the controllers work with the robots where they believe they are.
  DecideOutput decided =
      Decide(setup, Localizing(setup) ? AsBelieved(setup, state) : state, estimated.estimates);
  next.decision = decided.decision;
  next.decided = state.decided || decided.decided_now;
  next.memory = std::move(decided.memory);
  next.next_schedule = decided.next_schedule;
  next.observer = std::move(decided.observer);
  next.density = std::move(decided.density);
  record.cost.scheduler = Seconds(Clock::now() - t0);

  t0 = Clock::now();
  const LoopState believed = Localizing(setup) ? AsBelieved(setup, next) : next;
  ActOutput acted;
  if (delegates.act) {
    acted = delegates.act(state, believed, estimated.estimates, sense_in.X_WC);
  } else {
    acted = Act(setup, believed, estimated.estimates, sensed, sense_in.X_WC);
    ToTrueFrame(setup, state, record.truth_before, acted.robot_commands);
  }
  next.servo = std::move(acted.servo);
  next.command = acted.command;
  record.cost.servo = Seconds(Clock::now() - t0);

  t0 = Clock::now();
  sim::WorldState world;
  sim::GroundTruth truth;
  if (delegates.world) {
    world = delegates.world(state.world, acted.robot_commands);
    truth = sim::MakeGroundTruth(setup.scenario, world);
  } else {
    std::tie(world, truth) =
        sim::StepWorld(state.world, setup.scenario, acted.robot_commands, setup.dt);
  }
  next.world = std::move(world);
  record.cost.world = Seconds(Clock::now() - t0);

  LocalizeOutput localized = Localize(setup, state, sensed.sightings, record.truth_before, truth);
  next.belief = localized.belief;
  next.last_fix = localized.last_fix;
  next.next_sighting = localized.next_sighting;
  next.next_fix = localized.next_fix;
  next.ranging_rng = localized.ranging_rng;

  MeasureOutput measured =
      Measure(setup, state, next.world, record.truth_before, truth, next.decision,
              estimated.estimates, acted.robot_commands, decided.handed_over);
  next.blocked = measured.blocked;
  next.open_handoffs = std::move(measured.open_handoffs);
  next.step = state.step + 1;

  record.time = next.world.time;
  record.world = next.world;
  record.truth = std::move(truth);
  record.decision = next.decision;
  record.decided_now = decided.decided_now;
  record.schedule_time = next.next_schedule - setup.scenario.parameters.period;
  record.estimates = std::move(estimated.estimates);
  record.command = std::move(acted.command);
  record.frames = std::move(sensed.frames);
  record.robots = std::move(measured.robots);
  record.sample = std::move(measured.sample);
  for (auto* events : {&estimated.events, &decided.events, &measured.events}) {
    for (LoopEvent& e : *events) record.events.push_back(std::move(e));
  }
  record.facing_errors = std::move(measured.facing_errors);
  record.frames_rendered = sensed.frames_rendered;
  record.frames_processed = sensed.frames_processed;
  record.cost.render = sensed.render_s;
  record.cost.vision = sensed.vision_s;
  record.belief = std::move(localized.belief);
  record.fixed_now = localized.fixed;
  record.sightings_fused = localized.sightings_fused;
  return result;
}

}  // namespace vantage::loop
