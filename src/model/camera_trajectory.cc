#include "vantage/model/camera_trajectory.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

void Validate(const CameraTrajectory& trajectory, const std::string& source) {
  VANTAGE_THROW_UNLESS(!trajectory.poses.empty(), source << ": no camera pose");
  for (std::size_t i = 0; i < trajectory.poses.size(); ++i) {
    const TimedCameraPose& p = trajectory.poses[i];
    VANTAGE_THROW_UNLESS(std::isfinite(p.time_s),
                         source << ": camera pose " << i << ": time_s is " << p.time_s);
    VANTAGE_THROW_UNLESS(i == 0 || p.time_s > trajectory.poses[i - 1].time_s,
                         source << ": camera pose " << i << ": time_s " << p.time_s
                                << " is not after the pose before ("
                                << trajectory.poses[i - 1].time_s << ")");
    VANTAGE_THROW_UNLESS(p.X_WC.translation().allFinite(),
                         source << ": camera pose " << i << ": position ("
                                << p.X_WC.translation().transpose() << ") m");
    const Eigen::Matrix3d R = p.X_WC.linear();
    VANTAGE_THROW_UNLESS(R.allFinite() &&
                             (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
                             R.determinant() > 0.0,
                         source << ": camera pose " << i << ": the rotation is not a rotation");
  }
}

std::optional<Eigen::Isometry3d> PoseAt(const CameraTrajectory& trajectory, double time_s) {
  const std::vector<TimedCameraPose>& poses = trajectory.poses;
  if (poses.empty() || !(time_s >= poses.front().time_s) || !(time_s <= poses.back().time_s)) {
    return std::nullopt;
  }
  const auto after =
      std::lower_bound(poses.begin(), poses.end(), time_s,
                       [](const TimedCameraPose& p, double t) { return p.time_s < t; });
  if (after->time_s == time_s) return after->X_WC;
  const TimedCameraPose& b = *after;
  const TimedCameraPose& a = *(after - 1);
  const double s = (time_s - a.time_s) / (b.time_s - a.time_s);
  const Eigen::Quaterniond q_a(a.X_WC.linear()), q_b(b.X_WC.linear());
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = q_a.slerp(s, q_b).toRotationMatrix();
  X_WC.translation() = (1.0 - s) * a.X_WC.translation() + s * b.X_WC.translation();
  return X_WC;
}

}  // namespace vantage
