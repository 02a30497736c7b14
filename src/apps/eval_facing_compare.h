#pragma once

// `vantage eval-facing --renderer visp|both`: the single-frame accuracy of vantage's pipeline
// (refined corners, its choice among a tag's pose hypotheses) against bare libapriltag corners
// with IPPE's lower-reprojection-error pose, on one tag rendered by OSMesa and by ViSP's
// vpImageSimulator (point-sampled and area-integrated) at the same exact poses.

#include <cstdint>
#include <string>
#include <vector>

namespace vantage::cli {

/// The sweep of the comparison. Plain value; checked by RunComparison.
struct CompareSettings {
  std::vector<double> distances = {1.0, 2.0, 3.0};     ///< camera to tag centre (m), 0.3 .. 50
  std::vector<double> angles = {-60, -30, 0, 30, 60};  ///< relative yaw of the view (deg), |a| < 90
  std::vector<double> noises = {0.0, 2.0};  ///< Gaussian image noise sigmas (grey levels)
  /// Renderers: "osmesa", "visp-point", "visp-area" (each one table).
  std::vector<std::string> renderers = {"visp-point", "visp-area"};
  int frames = 12;                  ///< frames per cell, each a new jittered pose
  double tag_size = 0.2;            ///< across the black border (m)
  std::string family = "tag36h11";  ///< libapriltag family of the tag (id 0)
  /// Each frame's camera is rolled and pitched by up to this (deg, uniform), so tag edges take
  /// every slant and the tag sits off the image centre; 0 keeps the camera level.
  double tilt = 10.0;
  /// Point samples per pixel side of "visp-area" (sim::VispTagLook::area_samples): more is a
  /// closer approximation of a sensor's integral and costs n^2 samples per pixel.
  int area_samples = 8;
  int width = 640;         ///< image width (px); fx = 600 px per 640 px, height 3/4 of it
  std::uint64_t seed = 1;  ///< seeds the poses and the noise (the same for every renderer)
  int threads = 2;         ///< worker threads
};

/// One method's errors over a cell's frames.
struct MethodErrors {
  std::vector<double> corner_px;  ///< |detected - exact projected corner| (px), 4 per frame
  std::vector<double> yaw_deg;    ///< |estimated - true relative yaw| (deg), one per frame
};

/// One cell: a renderer, a noise level, a distance and an angle.
struct CompareCell {
  std::string renderer;
  double noise = 0.0;     ///< grey levels
  double distance = 0.0;  ///< m
  double angle = 0.0;     ///< deg
  int frames = 0;
  int detected = 0;      ///< frames where both methods found the tag
  MethodErrors vantage;  ///< refined corners, the pipeline's first hypothesis
  MethodErrors bare;     ///< libapriltag's corners, IPPE's lower-reprojection-error pose
};

/// Runs every cell (renderer x noise x distance x angle, in that order) on settings.threads.
/// @throws InputError for settings out of range, naming the field and value; or when OSMesa is
/// wanted and not available.
std::vector<CompareCell> RunComparison(const CompareSettings& settings);

/// Mean, max, RMS of a list (NaN when empty).
double MeanOf(const std::vector<double>& v);
double MaxOf(const std::vector<double>& v);
double RmsOf(const std::vector<double>& v);

/// Whether vantage is at least as good as bare in the cell: yaw RMS and max, and mean corner
/// error, each <= bare's (plus `tolerance` in their units, for rounding).
bool VantageNotWorse(const CompareCell& cell, double tolerance = 1e-9);

/// The CSV header and one cell's row of facing_compare.csv.
extern const char* const kCompareHeader;
std::string CompareRow(const CompareCell& cell);

/// Prints one table per renderer and noise (corner mean/max, yaw RMS/max, vantage vs bare) and
/// the verdict; returns the number of cells where vantage is worse.
int PrintComparison(const std::vector<CompareCell>& cells);

}  // namespace vantage::cli
