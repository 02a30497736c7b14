#include "vantage/sim/exposure.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"

namespace vantage::sim {

WorldState Rewound(const WorldState& state, double dt) {
  VANTAGE_THROW_UNLESS(std::isfinite(dt) && dt >= 0.0, "rewind time is " << dt << " s");
  WorldState out = state;
  out.time = state.time - dt;
  for (RobotWorldState& r : out.robots) {
    r.base.x -= r.velocity_W.x() * dt;
    r.base.y -= r.velocity_W.y() * dt;
    r.base.theta -= r.turn_rate * dt;
    r.pan -= r.pan_rate * dt;
  }
  for (TargetState& t : out.targets) {
    if (!t.present) continue;
    t.X_WG.x -= t.velocity.x() * dt;
    t.X_WG.y -= t.velocity.y() * dt;
  }
  return out;
}

int ExposureSamples(const Scenario& scenario, const WorldState& state, size_t robot,
                    double exposure) {
  VANTAGE_THROW_UNLESS(std::isfinite(exposure) && exposure >= 0.0,
                       "exposure is " << exposure << " s");
  VANTAGE_THROW_UNLESS(robot < state.robots.size() && scenario.camera.has_value(),
                       "no camera for robot index " << robot);
  if (exposure == 0.0) return 1;
  const RobotWorldState& r = state.robots[robot];
  const double f = std::max(scenario.camera->fx, scenario.camera->fy);
  // Turning moves every pixel by about f per radian; a point at distance d moving at v across
  // the view moves by f v / d. Nearer than half a metre the target fills the view anyway.
  double motion_px = std::abs(r.turn_rate + r.pan_rate) * f * exposure;
  for (const TargetState& t : state.targets) {
    if (!t.present) continue;
    const double distance = std::max(0.5, (t.X_WG.position() - r.base.position()).norm());
    motion_px = std::max(motion_px, (t.velocity - r.velocity_W).norm() / distance * f * exposure);
  }
  if (motion_px < 0.5) return 1;  // below half a pixel: no visible blur
  return std::clamp(static_cast<int>(std::ceil(motion_px)) + 1, 2, 8);
}

cv::Mat RenderExposure(Renderer& renderer, const Scenario& scenario, const WorldState& state,
                       size_t robot, double exposure, bool rgb) {
  const int n = ExposureSamples(scenario, state, robot, exposure);
  if (n == 1) {
    return renderer.Render(MakeRenderScene(scenario, state),
                           MakeGroundTruth(scenario, state).robots[robot].X_WC, rgb);
  }
  cv::Mat sum;
  for (int k = 0; k < n; ++k) {
    const WorldState at = Rewound(state, exposure * k / (n - 1));
    const cv::Mat image = renderer.Render(MakeRenderScene(scenario, at),
                                          MakeGroundTruth(scenario, at).robots[robot].X_WC, rgb);
    if (sum.empty()) sum = cv::Mat::zeros(image.size(), rgb ? CV_32FC3 : CV_32FC1);
    cv::add(sum, image, sum, cv::noArray(), sum.type());
  }
  cv::Mat out;
  sum.convertTo(out, rgb ? CV_8UC3 : CV_8UC1, 1.0 / n);
  return out;
}

}  // namespace vantage::sim
