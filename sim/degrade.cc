#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "vantage/core/error.h"
#include "vantage/sim/renderer.h"

namespace vantage::sim {
namespace {

// A box filter along the segment from -motion/2 to +motion/2: the average of the scene over an
// exposure during which it moved by `motion` (px). Built by splatting closely spaced samples
// bilinearly, so sub-pixel lengths and any direction come out right. Symmetric about its centre,
// so filter2D's correlation equals the convolution.
cv::Mat MotionKernel(const Eigen::Vector2d& motion) {
  const double length = motion.norm();
  const int radius = static_cast<int>(std::ceil(0.5 * length)) + 1;
  const int size = 2 * radius + 1;
  cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
  const int samples = 2 * static_cast<int>(std::ceil(4.0 * length)) + 1;
  for (int i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / (samples - 1) - 0.5;
    const double x = radius + t * motion.x(), y = radius + t * motion.y();
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    kernel.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    kernel.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  return kernel / cv::sum(kernel)[0];
}

}  // namespace

cv::Mat Degrade(const cv::Mat& image, const Degradations& degradations,
                const Eigen::Vector2d& motion_px, std::uint32_t seed) {
  VANTAGE_THROW_UNLESS(!image.empty() && (image.type() == CV_8UC1 || image.type() == CV_8UC3),
                       "Degrade: the image must be a non-empty CV_8UC1 or CV_8UC3 image; it has "
                       "type "
                           << image.type() << " and size " << image.cols << " x " << image.rows);
  const Degradations& d = degradations;
  VANTAGE_THROW_UNLESS(std::isfinite(d.noise_sigma) && d.noise_sigma >= 0.0,
                       "degradations noise_sigma is " << d.noise_sigma);
  VANTAGE_THROW_UNLESS(std::isfinite(d.defocus_sigma_px) && d.defocus_sigma_px >= 0.0,
                       "degradations defocus_sigma_px is " << d.defocus_sigma_px);
  VANTAGE_THROW_UNLESS(std::isfinite(d.exposure_time) && d.exposure_time >= 0.0,
                       "degradations exposure_time is " << d.exposure_time);
  VANTAGE_THROW_UNLESS(std::isfinite(d.gain) && d.gain > 0.0, "degradations gain is " << d.gain);
  VANTAGE_THROW_UNLESS(motion_px.allFinite(),
                       "Degrade: motion_px is (" << motion_px.transpose() << ")");

  const bool blur = d.exposure_time > 0.0 && motion_px.norm() > 0.0;
  if (!blur && d.defocus_sigma_px == 0.0 && d.gain == 1.0 && d.noise_sigma == 0.0) {
    return image.clone();
  }

  // Float throughout, rounded once at the end: 8-bit intermediates would quantise after each
  // step and bias the noise statistics.
  cv::Mat work;
  image.convertTo(work, CV_32F);
  if (blur)
    cv::filter2D(work, work, -1, MotionKernel(motion_px), cv::Point(-1, -1), 0.0,
                 cv::BORDER_REFLECT);
  if (d.defocus_sigma_px > 0.0) {
    cv::GaussianBlur(work, work, cv::Size(0, 0), d.defocus_sigma_px, d.defocus_sigma_px,
                     cv::BORDER_REFLECT);
  }
  if (d.gain != 1.0) work *= d.gain;
  if (d.noise_sigma > 0.0) {
    // cv::RNG is OpenCV's own generator (not the platform's), so a seed gives the same noise
    // wherever this OpenCV runs. Its state must not be 0; the odd constant keeps it so.
    cv::RNG rng(0x9e3779b97f4a7c15ull ^ seed);
    cv::Mat noise(work.size(), work.type());
    rng.fill(noise, cv::RNG::NORMAL, 0.0, d.noise_sigma);
    work += noise;
  }
  cv::Mat out;
  work.convertTo(out, image.type());  // rounds and saturates to [0, 255]
  return out;
}

}  // namespace vantage::sim
