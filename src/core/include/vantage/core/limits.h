#pragma once

/// @file
/// The sizes and counts vantage accepts, checked where input is read, before anything is
/// allocated or looped over for them. docs/limits.md is the table of every limit, with why.

namespace vantage {

/// Longest image side (px): libapriltag's images take sides below 32768, and the renderer's
/// OSMesa buffer is allocated whole.
constexpr int kMaxImageSide = 16384;
/// Most pixels in one image: 8K video (7680 x 4320) is 33.2 million; one 8-bit frame of this size
/// is 40 MB, an RGBA render 160 MB.
constexpr long kMaxImagePixels = 40'000'000;

/// Most vertices of a region, boundary and obstacles together: the navigation layer's visibility
/// graph has a node per vertex and tests its edges against every wall, cubic in this number.
constexpr int kMaxRegionVertices = 512;
/// Most entrances of a region: each is matched against every boundary edge.
constexpr int kMaxEntrances = 512;
/// Most points of one waypoint trajectory: each leg is checked against every wall.
constexpr int kMaxWaypoints = 4096;
/// Most targets in a scenario or a schedule state.
constexpr int kMaxTargets = 256;
/// Most robots in a scenario or a schedule state.
constexpr int kMaxRobots = 256;
/// Most tags in one bundle (docs/bundles.md): a body's pose is fitted to all of its tags' corners
/// every frame; a cube with a 3 x 3 grid on each side has 54.
constexpr int kMaxBundleTags = 64;
/// Most steps in a run (parameters.duration times parameters.rate): a day at 100 Hz.
constexpr long kMaxSteps = 8'640'000;

/// Largest input file read whole (scenario, bundle, calibration, schedule state, batch): the
/// bundled ones are a few kB.
constexpr long kMaxInputFileBytes = 64L << 20;

/// Largest |x| or |y| of a point in the world frame (m), and |value| of any coordinate-like number
/// of a schedule state: no floor the robots drive on is 1000 km across, and beyond it 1e300
/// (finite) would overflow squared distances or drown centimetre tolerances in rounding.
constexpr double kMaxCoordinate = 1e6;
/// The range of a physical length (m): a body's sides, a tag's size and height, a wall, a camera
/// mount. Vehicles and rooms fit; below a millimetre nothing renders or detects.
constexpr double kMinLength = 1e-3;
constexpr double kMaxLength = 100.0;
/// Fastest target or robot (m/s), a highway vehicle.
constexpr double kMaxSpeed = 100.0;
/// Largest robot acceleration (m/s^2).
constexpr double kMaxAcceleration = 1000.0;
/// Fastest turn of a base or a pan head (rad/s).
constexpr double kMaxTurnRate = 100.0;
/// Largest focal length (px): a telephoto lens on a 16384 px sensor is about 1e5.
constexpr double kMaxFocalLength = 1e6;

/// Problems listed in one error message; the rest are counted ("and 12 more").
constexpr int kMaxProblemsListed = 20;

}  // namespace vantage
