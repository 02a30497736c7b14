#include "vantage/model/scenario.h"

#include "vantage/core/error.h"

namespace vantage {

CameraModel CameraModelFromScenario(const Scenario& scenario) {
  VANTAGE_THROW_UNLESS(scenario.camera.has_value(),
                       scenario.source << ": camera: missing; the scenario gives no intrinsics");
  CameraModel model = CameraModelFromIntrinsics(*scenario.camera);
  model.distortion = scenario.camera_distortion;
  ValidateCameraModel(model, scenario.source + ": camera");
  return model;
}

}  // namespace vantage
