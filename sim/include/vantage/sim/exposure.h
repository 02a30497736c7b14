#pragma once

/// @file
/// Motion blur as a camera makes it: the scene rendered at several instants while the shutter is
/// open and averaged, so a moving target, a panning camera and a driving base each blur by their
/// own image motion (a single blur kernel for the whole image cannot do that).

#include <cstddef>

#include <opencv2/core.hpp>

#include "vantage/model/scenario.h"
#include "vantage/sim/renderer.h"
#include "vantage/sim/world.h"

namespace vantage::sim {

/// The world `dt` seconds (>= 0) before `state`, each robot and present target moved back along
/// its velocity over the last step: base position along velocity_W, heading along turn_rate, pan
/// along pan_rate, target position along its velocity (facings kept). Over an exposure, which is
/// at most one frame period, those velocities are what moved the scene. Only poses and time
/// change.
/// @throws InputError when dt is negative or not finite.
WorldState Rewound(const WorldState& state, double dt);

/// How many instants RenderExposure renders for robot `robot`'s camera: one per pixel of the
/// largest image motion over `exposure` (s), bounded by the camera's own turn (|turn_rate +
/// pan_rate| fx) and each present target's motion relative to the base across its distance, at
/// least 2 and at most 8; 1 when `exposure` is 0 or nothing moves.
int ExposureSamples(const Scenario& scenario, const WorldState& state, size_t robot,
                    double exposure);

/// Robot `robot`'s camera view of `state` exposed for `exposure` (s) up to state.time: the
/// scene of Rewound(state, exposure k / (n - 1)), k = 0 .. n - 1 with n = ExposureSamples,
/// rendered from that world's camera pose and averaged with equal weights (a global shutter,
/// open all of `exposure`), rounded once. n = 1 is exactly renderer.Render of `state`.
/// @throws InputError as Renderer::Render, for a robot index out of range, or a negative or
/// non-finite exposure.
cv::Mat RenderExposure(Renderer& renderer, const Scenario& scenario, const WorldState& state,
                       size_t robot, double exposure, bool rgb = false);

}  // namespace vantage::sim
