#include "vantage/src/camera.h"

#include <algorithm>
#include <cmath>

#include "vantage/src/error.h"

namespace vantage {

void ValidateIntrinsics(const CameraIntrinsics& k, const char* name) {
  VANTAGE_THROW_UNLESS(k.width > 0, name << " width is " << k.width << " px");
  VANTAGE_THROW_UNLESS(k.height > 0, name << " height is " << k.height << " px");
  VANTAGE_THROW_UNLESS(std::isfinite(k.fx) && k.fx > 0.0, name << " fx is " << k.fx << " px");
  VANTAGE_THROW_UNLESS(std::isfinite(k.fy) && k.fy > 0.0, name << " fy is " << k.fy << " px");
  VANTAGE_THROW_UNLESS(std::isfinite(k.cx) && k.cx > -0.5 && k.cx < k.width - 0.5,
                       name << " cx is " << k.cx << " px for width " << k.width);
  VANTAGE_THROW_UNLESS(std::isfinite(k.cy) && k.cy > -0.5 && k.cy < k.height - 0.5,
                       name << " cy is " << k.cy << " px for height " << k.height);
}

double HorizontalFov(const CameraIntrinsics& k) {
  const double left = std::atan((k.cx + 0.5) / k.fx);
  const double right = std::atan((k.width - 0.5 - k.cx) / k.fx);
  return 2.0 * std::min(left, right);
}

}  // namespace vantage
