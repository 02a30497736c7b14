#include "vantage/sim/render_scene.h"

#include <cmath>

#include "vantage/core/error.h"

namespace vantage::sim {
Eigen::Vector2d Project(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& p_C) {
  VANTAGE_THROW_UNLESS(p_C.z() > 0.0,
                       "Project: point (" << p_C.transpose() << ") is not in front of the camera");
  return {intrinsics.fx * p_C.x() / p_C.z() + intrinsics.cx,
          intrinsics.fy * p_C.y() / p_C.z() + intrinsics.cy};
}

}  // namespace vantage::sim
