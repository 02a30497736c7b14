// Uses the installed vantage::placement: the optimal camera placement (eq. 4) of one target at
// the origin facing +y, d_opt 2 m, is 2 m in front of it, at (0, 2). Exit code 0 when it is.

#include <cmath>
#include <cstdio>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/placement/placement.h"

int main() {
  const double pi = std::acos(-1.0);
  const std::vector<vantage::Pose2> targets = {{0.0, 0.0, pi / 2.0}};  // facing +y
  vantage::EvaluationParams params;
  params.d_opt = 2.0;
  params.sigma = 0.4;
  const vantage::Region region = vantage::MakeBoxRegion(-5.0, -5.0, 5.0, 5.0);
  const vantage::Placement placement = vantage::OptimalPlacement(targets, params, region);
  const double error = std::hypot(placement.p_WC.x() - 0.0, placement.p_WC.y() - 2.0);
  std::printf("consumer: camera at (%.9f, %.9f), E %.6f, %.2e m from (0, 2)\n", placement.p_WC.x(),
              placement.p_WC.y(), placement.value, error);
  return error <= 1e-6 ? 0 : 1;
}
