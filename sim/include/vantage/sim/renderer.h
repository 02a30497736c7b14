#pragma once

/// @file
/// The OSMesa renderer: off-screen OpenGL on the CPU (no display, no X) that draws a RenderScene
/// through a pinhole camera with exactly the given intrinsics.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vantage/core/camera.h"
#include "vantage/model/scenario.h"
#include "vantage/sim/render_scene.h"

namespace vantage::sim {

/// Renders views of one camera model. Holds an OSMesa context, its colour buffer and a cache of
/// tag textures per (family, id); not copyable, movable. One renderer per thread: it is bound to
/// its context only inside Render, so it may be handed from one thread to another between calls.
class Renderer {
 public:
  /// Loads libOSMesa at run time (libOSMesa.so.8, or the library the environment variable
  /// VANTAGE_OSMESA_LIBRARY names; nothing links it) and creates an off-screen context. llvmpipe
  /// reads LP_NUM_THREADS once per process: when it is unset, the first renderer sets it to 0,
  /// rasterising on the calling thread.
  /// @throws InputError for invalid intrinsics, or with a clear message when OSMesa is not
  /// available or its context cannot be made.
  explicit Renderer(const CameraIntrinsics& intrinsics);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The camera's view of `scene` from X_WC (the optical frame C in W, m): an 8-bit image of the
  /// intrinsics' size, one channel (grey) or three (BGR, OpenCV's order) when `rgb`; the grey
  /// image is exactly cv::cvtColor of the BGR one. Row 0 is the top of the image; pixel (u, v)
  /// has its centre at (u, v) in the pinhole model, and a tag's border edges fall where Project
  /// puts them (anti-aliased over one pixel, like a camera's pixel-area integration). The same
  /// scene and pose give the same bytes from any renderer. Surfaces nearer than 5 cm are clipped.
  /// @throws InputError for a non-finite X_WC, an unknown tag family or id, a body or tag size
  /// that is not positive, or a polygon that cannot be triangulated.
  cv::Mat Render(const RenderScene& scene, const Eigen::Isometry3d& X_WC, bool rgb = false);

  /// The same view rendered only inside `regions` (pixel rectangles; each clipped to the image,
  /// empty ones ignored), for a reader that looks at those pixels only, as a tracking camera's
  /// search does: the pixels inside any region are exactly Render's (the scene is drawn once per
  /// region with the GL scissor test, which only discards fragments outside it), every other
  /// pixel is 0. The cost of shading, clearing and converting scales with the regions' area.
  /// @throws InputError as Render.
  cv::Mat RenderRegions(const RenderScene& scene, const Eigen::Isometry3d& X_WC,
                        const std::vector<cv::Rect>& regions, bool rgb = false);

  /// The intrinsics it renders with.
  const CameraIntrinsics& intrinsics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Applies degradations to a rendered image, in order: motion blur along `motion_px` (the image
/// displacement of the scene over the exposure, px; only when degradations.exposure_time > 0),
/// defocus, gain, Gaussian noise (seeded: the same seed gives the same noise). Computed in float
/// and rounded once. Returns a new image of the same type, CV_8UC1 or CV_8UC3.
/// @throws InputError for another image type, an empty image, a non-finite motion or a
/// degradation out of range (negative sigma or exposure, gain <= 0).
cv::Mat Degrade(const cv::Mat& image, const Degradations& degradations,
                const Eigen::Vector2d& motion_px, std::uint32_t seed);

}  // namespace vantage::sim
