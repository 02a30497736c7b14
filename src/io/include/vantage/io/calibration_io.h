#pragma once

/// @file
/// The camera model of the vision module (pinhole intrinsics plus OpenCV's lens distortion) and
/// its loaders: ViSP's XML camera files, OpenCV/ROS YAML calibration files and the scenario's
/// intrinsics.
///
/// Image convention (docs/notation.md): pixel (0, 0) is the centre of the top-left pixel. ViSP
/// (vpCameraParameters), OpenCV (calibrateCamera) and ROS (camera_calibration, which runs
/// OpenCV) all put the principal point in that convention, so u0/v0 and cx/cy are taken as they
/// are.
///
/// Distortion follows OpenCV's model (docs.opencv.org, "Camera Calibration and 3D
/// Reconstruction"): for normalised coordinates (x, y) = (X/Z, Y/Z) and r^2 = x^2 + y^2,
///   x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
///        + 2 p1 x y + p2 (r^2 + 2 x^2) [+ thin-prism s1..s4, tilt tx, ty],
///   y' likewise, and u = fx x' + cx, v = fy y' + cy.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vantage/core/camera.h"

namespace vantage {

/// Which projection model of a ViSP camera to load.
enum class VispProjection {
  /// The most general lens the camera has: ProjWithKannalaBrandtDistortion, else
  /// perspectiveProjWithDistortion, else perspectiveProjWithoutDistortion.
  kPreferDistortion,
  kWithDistortion,     ///< perspectiveProjWithDistortion only
  kWithoutDistortion,  ///< perspectiveProjWithoutDistortion only
  kKannalaBrandt,      ///< ProjWithKannalaBrandtDistortion only
};

/// Which camera of a calibration file to load, and for which images.
struct CalibrationOptions {
  /// The camera to load from a file that holds several: a ViSP XML camera's <name>, a Kalibr
  /// camchain's `cam0`, `cam1`, ...; in a ROS YAML it must equal the file's `camera_name`. Empty
  /// loads the file's only camera (an error when it holds several).
  std::string camera_name;
  /// The images were rectified (ROS image_proc's `image_rect`): the camera is the projection
  /// matrix P's fx, fy, cx, cy with no distortion, instead of K with the distortion, which
  /// would otherwise be applied a second time. Only ROS YAML (and CameraInfo) holds P.
  bool rectified = false;
};

/// Parses a ViSP camera file (the format vpXmlParserCamera reads and writes; ViSP 3.5,
/// modules/core/include/visp3/core/vpXmlParserCamera.h):
///
///     <root><camera><name>cam</name><image_width>640</image_width>
///       <image_height>480</image_height>
///       <model><type>perspectiveProjWithoutDistortion</type>
///         <px>..</px><py>..</py><u0>..</u0><v0>..</v0></model>
///       <model><type>perspectiveProjWithDistortion</type>
///         <px>..</px><py>..</py><u0>..</u0><v0>..</v0><kud>..</kud><kdu>..</kdu></model>
///     </camera></root>
///
/// px, py become fx, fy and u0, v0 become cx, cy. Distortion (vpCameraParameters): ViSP projects
/// with u = u0 + px x (1 + kud r^2), exactly OpenCV's model with k1 = kud and k2 = p1 = p2 = 0,
/// so the result's distortion is {kud, 0, 0, 0}. kdu is ViSP's separately fitted approximation of
/// the inverse mapping (pixels to normalised coordinates, r^2 taken from the distorted point);
/// OpenCV inverts the forward model iteratively instead, so kdu is read, checked finite, and not
/// used. ProjWithKannalaBrandtDistortion (fields px py u0 v0 k1 k2 k3 k4 k5) is the equidistant
/// fisheye model (DistortionModel::kEquidistant) with distortion {k1, k2, k3, k4}: ViSP 3.5
/// projects with r_d = theta + k1 theta^3 + k2 theta^5 + k3 theta^7 + k4 theta^9 and reads k5
/// without using it; so does vantage.
///
/// @param xml_text the file's contents. @param source names it in messages (a path).
/// @param camera_name the <name> to select; empty selects the file's only camera.
/// @param projection which <model> to load.
/// @throws InputError "<source>:<line>: <field>: <problem>" for malformed XML, a missing or
/// ambiguous camera, a missing model, a missing, duplicated or non-numeric field, or values that
/// fail ValidateCameraModel.
CameraModel ParseVispCameraXml(const std::string& xml_text, const std::string& source,
                               const std::string& camera_name = "",
                               VispProjection projection = VispProjection::kPreferDistortion);

/// Reads a ViSP camera file and parses it as ParseVispCameraXml (the path names it in messages).
/// @throws InputError when the file cannot be read, or as ParseVispCameraXml.
CameraModel LoadVispCameraXml(const std::string& path, const std::string& camera_name = "",
                              VispProjection projection = VispProjection::kPreferDistortion);

/// Parses a YAML calibration as ROS camera_calibration writes it (camera_info_manager's
/// format), as OpenCV's calibration sample writes it through cv::FileStorage, or as Kalibr
/// writes a camchain.
///
/// ROS and OpenCV:
///
///     image_width: 640
///     image_height: 480
///     camera_name: narrow_stereo             # optional; matched against options.camera_name
///     camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}
///     distortion_model: plumb_bob            # optional: plumb_bob, rational_polynomial,
///                                            # equidistant (fisheye k1 k2 k3 k4)
///     distortion_coefficients: {rows: 1, cols: 5, data: [k1, k2, p1, p2, k3]}
///     projection_matrix: {rows: 3, cols: 4, data: [fx', 0, cx', Tx, 0, fy', cy', Ty, 0, 0, 1, 0]}
///
/// OpenCV's "%YAML:1.0" first line and its "!!opencv-matrix" tags (with a `dt` field of "d" or
/// "f") are accepted. The camera matrix must have zero skew and last row (0, 0, 1);
/// distortion_coefficients is optional (no distortion when absent); rows * cols must equal the
/// number of data values. projection_matrix is read only for rectified images
/// (options.rectified), which it describes with no distortion; Tx and Ty (a stereo pair's
/// baseline) are not used, poses being in the camera's own frame. Other keys are ignored.
///
/// Kalibr (a camchain, "cam0:", "cam1:", ... at the top, one chosen by options.camera_name):
///
///     cam0: {camera_model: pinhole, intrinsics: [fu, fv, pu, pv], resolution: [w, h],
///            distortion_model: radtan, distortion_coeffs: [k1, k2, r1, r2]}
///
/// radtan is OpenCV's k1 k2 p1 p2, equidistant the fisheye model, none no distortion; camera
/// models other than pinhole (omni, ds, eucm) are rejected.
/// @param yaml_text the file's contents. @param source names it in messages (a path).
/// @throws InputError "<source>:<line>: <field>: <problem>" for malformed YAML, a missing or
/// mistyped field, a camera name not in the file, or values that fail ValidateCameraModel.
CameraModel ParseCameraYaml(const std::string& yaml_text, const std::string& source,
                            const CalibrationOptions& options = {});

/// Reads a YAML calibration file and parses it as ParseCameraYaml (the path names it).
/// @throws InputError when the file cannot be read, or as ParseCameraYaml.
CameraModel LoadCameraYaml(const std::string& path, const CalibrationOptions& options = {});

/// Loads a calibration file by its extension: ".xml" as a ViSP camera file (LoadVispCameraXml,
/// the most general lens model the camera has), anything else as YAML (LoadCameraYaml).
/// @throws InputError as those, and for rectified images with a ViSP file (which has no P).
CameraModel LoadCalibration(const std::string& path, const CalibrationOptions& options = {});

}  // namespace vantage
