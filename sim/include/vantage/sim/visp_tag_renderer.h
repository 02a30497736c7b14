#pragma once

/// @file
/// A second, independent renderer of one AprilTag: ViSP's vpImageSimulator (visp_robot) maps the
/// tag's bitmap onto a plane at an exact pose, so vantage's vision can be checked against images
/// that neither OSMesa nor vantage's own rasteriser made. Frames (docs/notation.md): C camera
/// optical (x right, y down, z forward); T tag, libapriltag's convention (origin at the centre,
/// x right, y down, z into the tag).

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vantage/core/camera.h"

namespace vantage::sim {

/// How a pixel's value is taken from the scene.
enum class TagSampling {
  /// One sample at the pixel centre (vpImageSimulator's SIMPLE, nearest-texel lookup of a bitmap
  /// whose cell edges fall exactly on the tag's): hard, aliased edges, as a renderer without
  /// anti-aliasing draws them.
  kPoint,
  /// The mean of n x n point samples spread evenly over the pixel's area (rendered at n times
  /// the resolution and averaged; n is VispTagLook::area_samples), as a sensor integrates light
  /// over a pixel.
  kArea,
};

/// The look of the rendered tag. Plain value.
struct VispTagLook {
  /// Grey level of the tag's black cells (0..255). Printed black is never 0 on a sensor; a level
  /// above 0 keeps added noise from being clipped on one side only.
  int black = 25;
  /// Grey level of the white cells and the quiet zone (0..255, > black).
  int white = 230;
  /// Grey level everywhere outside the tag's quiet zone (0..255): a surface between the two, so
  /// the quiet zone's outer edge is a real edge, as on a tag printed on a wall.
  int background = 120;
  /// Point samples per pixel side of TagSampling::kArea (1..16; 1 is kPoint). An edge along a
  /// pixel row covers its pixels in steps of 1/n, so the image puts such an edge up to 1/(2n) px
  /// from where it is. Measured on noise-free tags: border lines fitted to the image put the
  /// corners up to 0.048 px from the projection at 4, 0.009 px at 8; vision's refined corners
  /// over eval-facing's sweep are 0.020 px off on average (0.24 px max) at 4, 0.008 (0.14) at 8.
  /// The cost is n^2 point samples per pixel.
  int area_samples = 8;
};

/// The image (CV_8UC1, intrinsics' size; pixel (u, v) centred at (u, v) as in Project) of tag
/// `id` of libapriltag `family`, `tag_size` m across its black border with its white quiet zone,
/// at X_CT, drawn by vpImageSimulator with `sampling`. The camera is the pinhole of `intrinsics`
/// (no distortion). A tag seen from behind, or behind the camera, leaves the background.
/// @throws InputError for an unknown family or id, tag_size not > 0 and finite, a non-finite
/// X_CT, grey levels outside 0..255 or white <= black, or invalid intrinsics.
cv::Mat RenderTagVisp(const CameraIntrinsics& intrinsics, const std::string& family, int id,
                      double tag_size, const Eigen::Isometry3d& X_CT, TagSampling sampling,
                      const VispTagLook& look = {});

}  // namespace vantage::sim
