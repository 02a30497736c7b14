#include "vantage/sim/visp_tag_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/robot/vpImageSimulator.h>
#include <opencv2/imgproc.hpp>

#include "tag_pattern.h"
#include "vantage/core/error.h"

namespace vantage::sim {
namespace {

// The tag's bitmap as vpImageSimulator's texture. vpImageSimulator looks a plane point (u, v)
// in [0, 1) up at texel floor(u * (width - 1)), so a texture of n + 1 texels per side (the last
// row and column repeated, never read) puts texel c exactly on [c / n, (c + 1) / n): the cell
// edges land where the tag's are, with no resampling of the pattern.
vpImage<unsigned char> TagTexture(const internal::TagPattern& pattern, const VispTagLook& look) {
  const int n = pattern.total_width;
  vpImage<unsigned char> texture(n + 1, n + 1);
  for (int row = 0; row <= n; ++row) {
    for (int col = 0; col <= n; ++col) {
      const bool white =
          pattern.cells.at<uint8_t>(std::min(row, n - 1), std::min(col, n - 1)) > 127;
      texture[row][col] = static_cast<unsigned char>(white ? look.white : look.black);
    }
  }
  return texture;
}

// One point-sampled view: every pixel centre looks the plane up once.
cv::Mat RenderPoint(const CameraIntrinsics& k, const vpImage<unsigned char>& texture,
                    double half_width, const Eigen::Isometry3d& X_CT, int background) {
  vpImageSimulator simulator(vpImageSimulator::GRAY_SCALED);
  simulator.setInterpolationType(vpImageSimulator::SIMPLE);
  // Texture corners top-left, top-right, bottom-right, bottom-left in T (x right, y down):
  // texture rows grow with y and columns with x, as the pattern's cells do.
  vpColVector X[4];
  const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    X[i].resize(3);
    X[i][0] = corners[i][0] * half_width;
    X[i][1] = corners[i][1] * half_width;
    X[i][2] = 0.0;
  }
  simulator.init(texture, X);
  vpHomogeneousMatrix cMt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) cMt[r][c] = X_CT.linear()(r, c);
    cMt[r][3] = X_CT.translation()(r);
  }
  simulator.setCameraPosition(cMt);
  vpImage<unsigned char> image(static_cast<unsigned int>(k.height),
                               static_cast<unsigned int>(k.width),
                               static_cast<unsigned char>(background));
  // vpPixelMeterConversion puts pixel (i, j)'s centre at column j, row i: vantage's convention.
  const vpCameraParameters camera(k.fx, k.fy, k.cx, k.cy);
  simulator.getImage(image, camera);
  cv::Mat out(k.height, k.width, CV_8UC1);
  for (int row = 0; row < k.height; ++row) {
    std::memcpy(out.ptr(row), image[static_cast<unsigned int>(row)], k.width);
  }
  return out;
}

}  // namespace

cv::Mat RenderTagVisp(const CameraIntrinsics& intrinsics, const std::string& family, int id,
                      double tag_size, const Eigen::Isometry3d& X_CT, TagSampling sampling,
                      const VispTagLook& look) {
  ValidateIntrinsics(intrinsics, "intrinsics");
  VANTAGE_THROW_UNLESS(std::isfinite(tag_size) && tag_size > 0.0,
                       "ViSP tag render: tag_size is " << tag_size << " m");
  VANTAGE_THROW_UNLESS(X_CT.matrix().allFinite(), "ViSP tag render: X_CT is not finite");
  VANTAGE_THROW_UNLESS(look.black >= 0 && look.white <= 255 && look.white > look.black,
                       "ViSP tag render: black " << look.black << ", white " << look.white
                                                 << " (expected 0 <= black < white <= 255)");
  VANTAGE_THROW_UNLESS(look.background >= 0 && look.background <= 255,
                       "ViSP tag render: background is " << look.background);
  VANTAGE_THROW_UNLESS(
      look.area_samples >= 1 && look.area_samples <= 16,
      "ViSP tag render: area_samples is " << look.area_samples << " (expected 1..16)");
  const internal::TagPattern pattern = internal::MakeTagPattern(family, id);
  const vpImage<unsigned char> texture = TagTexture(pattern, look);
  const double half_width = 0.5 * tag_size * pattern.total_width / pattern.width_at_border;
  if (sampling == TagSampling::kPoint) {
    return RenderPoint(intrinsics, texture, half_width, X_CT, look.background);
  }
  // Sub-pixel s of pixel u sits at u + (s + 0.5) / n - 0.5; in the n-times image it is pixel
  // n u + s, so that image's principal point is n cx + (n - 1) / 2.
  const int n = look.area_samples;
  CameraIntrinsics fine = intrinsics;
  fine.width = intrinsics.width * n;
  fine.height = intrinsics.height * n;
  fine.fx = intrinsics.fx * n;
  fine.fy = intrinsics.fy * n;
  fine.cx = n * intrinsics.cx + 0.5 * (n - 1);
  fine.cy = n * intrinsics.cy + 0.5 * (n - 1);
  const cv::Mat big = RenderPoint(fine, texture, half_width, X_CT, look.background);
  cv::Mat big_float, small;
  big.convertTo(big_float, CV_32F);
  // INTER_AREA at an integer factor is the exact mean of each block; rounded once.
  cv::resize(big_float, small, cv::Size(intrinsics.width, intrinsics.height), 0, 0, cv::INTER_AREA);
  cv::Mat out;
  small.convertTo(out, CV_8U);
  return out;
}

}  // namespace vantage::sim
