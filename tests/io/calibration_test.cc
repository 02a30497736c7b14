// Tests of camera models and calibration files (vision/calibration.cc): ViSP XML and ROS/OpenCV
// YAML files written to a temporary folder and loaded exactly, ViSP's distortion converted to
// OpenCV's, projection through the distortion, and error messages naming file, line and field.

#include "vantage/io/calibration_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpMeterPixelConversion.h>

#include "support/input_error.h"

#include "vantage/core/error.h"
#include "vantage/io/scenario_io.h"

namespace vantage::vision {
namespace {

using ::testing::HasSubstr;

using vantage::test::InputErrorOf;

// Writes `text` to a file in the test temp folder; returns its path. The name holds the process
// and the test, so that tests run in parallel (ctest -j) never read each other's half-written
// files.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path =
      ::testing::TempDir() + "vantage_calibration_test_" + std::to_string(::getpid()) + "_" +
      ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// ---------------------------------------------------------------------------------------------
// ViSP XML

// As vpXmlParserCamera::save writes it (ViSP 3.5), with both perspective models.
// Line numbers: <camera> is line 8, the second <model> line 22.
const char* const kVispXml =
    "<?xml version=\"1.0\"?>\n"                                                    // 1
    "<root>\n"                                                                     // 2
    "  <!--This file stores intrinsic camera parameters used\n"                    // 3
    "   in the vpCameraParameters Class of ViSP available\n"                       // 4
    "   at https://visp.inria.fr/download/ .\n"                                    // 5
    "   It can be read with the parse method of\n"                                 // 6
    "   the vpXmlParserCamera class.-->\n"                                         // 7
    "  <camera>\n"                                                                 // 8
    "    <!--Name of the camera-->\n"                                              // 9
    "    <name>Camera</name>\n"                                                    // 10
    "    <!--Size of the image on which camera calibration was performed-->\n"     // 11
    "    <image_width>640</image_width>\n"                                         // 12
    "    <image_height>480</image_height>\n"                                       // 13
    "    <!--Intrinsic camera parameters computed for each projection model-->\n"  // 14
    "    <model>\n"                                                                // 15
    "      <type>perspectiveProjWithoutDistortion</type>\n"                        // 16
    "      <px>615.1674805</px>\n"                                                 // 17
    "      <py>615.1675415</py>\n"                                                 // 18
    "      <u0>312.1889954</u0>\n"                                                 // 19
    "      <v0>243.4373779</v0>\n"                                                 // 20
    "    </model>\n"                                                               // 21
    "    <model>\n"                                                                // 22
    "      <type>perspectiveProjWithDistortion</type>\n"                           // 23
    "      <px>1089.9</px>\n"                                                      // 24
    "      <py>1090.1</py>\n"                                                      // 25
    "      <u0>326.1</u0>\n"                                                       // 26
    "      <v0>230.5</v0>\n"                                                       // 27
    "      <kud>-0.196</kud>\n"                                                    // 28
    "      <kdu>0.204</kdu>\n"                                                     // 29
    "    </model>\n"                                                               // 30
    "  </camera>\n"                                                                // 31
    "</root>\n";                                                                   // 32

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(CalibrationTest, VispXmlWithoutDistortionIsExact) {
  const std::string path = WriteTemp("visp.xml", kVispXml);
  const CameraModel m = LoadVispCameraXml(path, "Camera", VispProjection::kWithoutDistortion);
  EXPECT_EQ(m.intrinsics.width, 640);
  EXPECT_EQ(m.intrinsics.height, 480);
  EXPECT_EQ(m.intrinsics.fx, 615.1674805);
  EXPECT_EQ(m.intrinsics.fy, 615.1675415);
  EXPECT_EQ(m.intrinsics.cx, 312.1889954);
  EXPECT_EQ(m.intrinsics.cy, 243.4373779);
  EXPECT_TRUE(m.distortion.empty());
}

TEST(CalibrationTest, VispXmlWithDistortionBecomesOpenCvK1) {
  const std::string path = WriteTemp("visp.xml", kVispXml);
  for (VispProjection p : {VispProjection::kPreferDistortion, VispProjection::kWithDistortion}) {
    const CameraModel m = LoadVispCameraXml(path, "", p);
    EXPECT_EQ(m.intrinsics.fx, 1089.9);
    EXPECT_EQ(m.intrinsics.fy, 1090.1);
    EXPECT_EQ(m.intrinsics.cx, 326.1);
    EXPECT_EQ(m.intrinsics.cy, 230.5);
    EXPECT_EQ(m.distortion, (std::vector<double>{-0.196, 0.0, 0.0, 0.0}));
  }
}

TEST(CalibrationTest, VispDistortionProjectsAsViSPDoes) {
  // vpMeterPixelConversion::convertPointWithDistortion: u = u0 + px x (1 + kud r^2).
  const CameraModel m = ParseVispCameraXml(kVispXml, "visp.xml");
  const double px = 1089.9, py = 1090.1, u0 = 326.1, v0 = 230.5, kud = -0.196;
  for (const Eigen::Vector3d& p_C :
       {Eigen::Vector3d(0.1, -0.05, 1.0), Eigen::Vector3d(-0.3, 0.2, 1.5),
        Eigen::Vector3d(0.0, 0.0, 2.0)}) {
    const double x = p_C.x() / p_C.z(), y = p_C.y() / p_C.z();
    const double factor = 1.0 + kud * (x * x + y * y);
    const Eigen::Vector2d expected(u0 + px * x * factor, v0 + py * y * factor);
    EXPECT_LT((Project(m, p_C) - expected).norm(), 1e-9) << p_C.transpose();
  }
}

TEST(CalibrationTest, VispPrefersDistortionOnlyWhenPresent) {
  std::string without_only = kVispXml;  // lines 22-30 removed
  const auto begin = without_only.find("    <model>\n      <type>perspectiveProjWithDistortion");
  without_only.erase(begin, without_only.find("  </camera>") - begin);
  const CameraModel m = ParseVispCameraXml(without_only, "a.xml");
  EXPECT_EQ(m.intrinsics.fx, 615.1674805);
  EXPECT_TRUE(m.distortion.empty());
  EXPECT_THAT(InputErrorOf([&] {
                ParseVispCameraXml(without_only, "a.xml", "", VispProjection::kWithDistortion);
              }),
              HasSubstr("a.xml:8: root/camera/model: no perspectiveProjWithDistortion model"));
}

TEST(CalibrationTest, VispCameraIsSelectedByName) {
  const std::string two = Replace(kVispXml, "</root>",
                                  "  <camera><name>Side</name><image_width>320</image_width>"
                                  "<image_height>240</image_height><model>"
                                  "<type>perspectiveProjWithoutDistortion</type><px>300</px>"
                                  "<py>301</py><u0>160</u0><v0>120</v0></model></camera>\n</root>");
  const CameraModel side = ParseVispCameraXml(two, "two.xml", "Side");
  EXPECT_EQ(side.intrinsics.width, 320);
  EXPECT_EQ(side.intrinsics.fy, 301.0);
  EXPECT_EQ(ParseVispCameraXml(two, "two.xml", "Camera").intrinsics.width, 640);
  EXPECT_THAT(InputErrorOf([&] { ParseVispCameraXml(two, "two.xml"); }),
              HasSubstr("two.xml:32: root/camera: 2 cameras (\"Camera\", \"Side\"); name the one"));
  EXPECT_THAT(InputErrorOf([&] { ParseVispCameraXml(two, "two.xml", "Front"); }),
              HasSubstr("no camera named \"Front\" (cameras: \"Camera\", \"Side\")"));
}

TEST(CalibrationTest, VispErrorsNameFileLineAndField) {
  struct Case {
    std::string xml;
    std::string expected;
  };
  const std::string s = kVispXml;
  const Case cases[] = {
      {Replace(s, "      <px>1089.9</px>\n", ""),
       "f.xml:22: root/camera/model[perspectiveProjWithDistortion]/px: missing"},
      {Replace(s, "<kdu>0.204</kdu>", "<kdu>0.2x</kdu>"),
       "f.xml:29: root/camera/model[perspectiveProjWithDistortion]/kdu: \"0.2x\" is not a number"},
      {Replace(s, "<py>1090.1</py>", "<py>-1090.1</py>"),
       "f.xml:22: root/camera/model[perspectiveProjWithDistortion]/py: is -1090.1"},
      {Replace(s, "<u0>326.1</u0>", "<u0>700</u0>"),
       "f.xml:22: root/camera/model[perspectiveProjWithDistortion]/u0: is 700 px, outside"},
      {Replace(s, "<image_width>640</image_width>", "<image_width>640.5</image_width>"),
       "f.xml:12: root/camera/image_width: \"640.5\" is not a positive integer"},
      {Replace(s, "    <image_height>480</image_height>\n", ""),
       "f.xml:8: root/camera/image_height: missing"},
      {Replace(s, "<kud>-0.196</kud>", "<kud>-0.196</kud><k2>0.1</k2>"),
       "f.xml:28: root/camera/model[perspectiveProjWithDistortion]/k2: unknown element"},
      {Replace(s, "<v0>230.5</v0>", "<v0>230.5</v0><v0>231</v0>"),
       "f.xml:27: root/camera/model[perspectiveProjWithDistortion]/v0: appears again (first on "
       "line 27)"},
      {Replace(s, "<type>perspectiveProjWithoutDistortion</type>", "<type>orthographic</type>"),
       "f.xml:16: root/camera/model/type: \"orthographic\" is not perspectiveProjWithout"},
      {Replace(s, "</camera>", "</kamera>"), "f.xml:31: (document): malformed XML"},
      {Replace(Replace(s, "<root>", "<cameras>"), "</root>", "</cameras>"),
       "f.xml:2: cameras: the top element must be <root>"},
      // A billion laughs, small: entities are never expanded.
      {Replace(Replace(s, "<root>",
                       "<!DOCTYPE root [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;\">]>\n"
                       "<root>"),
               "<name>Camera</name>", "<name>&b;&b;</name>"),
       "(document): a DOCTYPE is not part of a ViSP camera file"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(InputErrorOf([&] { ParseVispCameraXml(c.xml, "f.xml"); }), HasSubstr(c.expected));
  }
}

// As vpXmlParserCamera::save writes a Kannala-Brandt camera (ViSP 3.5), beside a perspective
// model of the same lens.
const char* const kVispKannalaBrandtXml =
    "<?xml version=\"1.0\"?>\n<root>\n  <camera>\n    <name>fish</name>\n"
    "    <image_width>1280</image_width>\n    <image_height>800</image_height>\n"
    "    <model>\n      <type>perspectiveProjWithoutDistortion</type>\n      <px>300</px>\n"
    "      <py>300</py>\n      <u0>640</u0>\n      <v0>400</v0>\n    </model>\n"
    "    <model>\n      <type>ProjWithKannalaBrandtDistortion</type>\n      <px>286.1809</px>\n"
    "      <py>286.3972</py>\n      <u0>642.5232</u0>\n      <v0>401.8314</v0>\n"
    "      <k1>-0.00897</k1>\n      <k2>0.04536</k2>\n      <k3>-0.04199</k3>\n"
    "      <k4>0.00826</k4>\n      <k5>0</k5>\n    </model>\n  </camera>\n</root>\n";

TEST(CalibrationTest, VispKannalaBrandtIsTheEquidistantModel) {
  const CameraModel m = ParseVispCameraXml(kVispKannalaBrandtXml, "kb.xml");
  EXPECT_EQ(m.distortion_model, DistortionModel::kEquidistant);
  EXPECT_EQ(m.distortion, (std::vector<double>{-0.00897, 0.04536, -0.04199, 0.00826}));
  EXPECT_EQ(m.intrinsics.fx, 286.1809);
  EXPECT_EQ(m.intrinsics.cy, 401.8314);
  // Asked for, the perspective model is still there.
  const CameraModel pinhole =
      ParseVispCameraXml(kVispKannalaBrandtXml, "kb.xml", "", VispProjection::kWithoutDistortion);
  EXPECT_EQ(pinhole.distortion_model, DistortionModel::kRadialTangential);
  EXPECT_EQ(pinhole.intrinsics.fx, 300.0);
  EXPECT_THAT(InputErrorOf([&] {
                ParseVispCameraXml(kVispKannalaBrandtXml, "kb.xml", "",
                                   VispProjection::kWithDistortion);
              }),
              HasSubstr("kb.xml:3: root/camera/model: no perspectiveProjWithDistortion model"));
  EXPECT_THAT(InputErrorOf([&] {
                ParseVispCameraXml(Replace(kVispKannalaBrandtXml, "<k4>0.00826</k4>", ""),
                                   "kb.xml");
              }),
              HasSubstr("kb.xml:14: root/camera/model[ProjWithKannalaBrandtDistortion]/k4: "
                        "missing"));
}

// The reference path: ViSP's own projection of a Kannala-Brandt camera
// (vpMeterPixelConversion) against vantage's, over seeded rays up to 80 degrees off the axis.
TEST(CalibrationTest, KannalaBrandtProjectsAsVispDoes) {
  const CameraModel m = ParseVispCameraXml(kVispKannalaBrandtXml, "kb.xml");
  vpCameraParameters visp;
  visp.initProjWithKannalaBrandtDistortion(m.intrinsics.fx, m.intrinsics.fy, m.intrinsics.cx,
                                           m.intrinsics.cy,
                                           {-0.00897, 0.04536, -0.04199, 0.00826, 0.0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 80.0 * M_PI / 180.0), around(-M_PI, M_PI);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double theta = angle(rng), psi = around(rng);
    const Eigen::Vector3d p_C(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi),
                              std::cos(theta));
    double u = 0.0, v = 0.0;
    vpMeterPixelConversion::convertPoint(visp, p_C.x() / p_C.z(), p_C.y() / p_C.z(), u, v);
    worst = std::max(worst, (Project(m, 2.5 * p_C) - Eigen::Vector2d(u, v)).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(CalibrationTest, UndistortInvertsBothLensModels) {
  CameraModel fisheye = ParseVispCameraXml(kVispKannalaBrandtXml, "kb.xml");
  CameraModel radtan{CameraIntrinsics{800, 600, 610.0, 605.0, 402.3, 297.8},
                     {-0.28, 0.09, 0.0012, -0.0007, -0.012}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-0.6, 0.6);
  for (const CameraModel* m : {&fisheye, &radtan}) {
    double worst = 0.0;
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3d p_C(coordinate(rng), coordinate(rng), 1.0);
      const CameraIntrinsics& k = m->intrinsics;
      const Eigen::Vector2d pinhole(k.fx * p_C.x() + k.cx, k.fy * p_C.y() + k.cy);
      const Eigen::Vector2d ideal = Undistort(*m, {Project(*m, p_C)}).front();
      worst = std::max(worst, (ideal - pinhole).norm());
    }
    EXPECT_LT(worst, 1e-6) << (m == &fisheye ? "fisheye" : "radial-tangential");
  }
  CameraModel bad = fisheye;
  bad.distortion.push_back(0.0);
  EXPECT_THAT(InputErrorOf([&] { ValidateCameraModel(bad, "cam"); }),
              HasSubstr("cam has 5 equidistant (fisheye) distortion coefficients, not 4"));
}

TEST(CalibrationTest, MissingFilesNameThePath) {
  EXPECT_THAT(InputErrorOf([] { LoadVispCameraXml("/nonexistent/camera.xml"); }),
              HasSubstr("camera file '/nonexistent/camera.xml' does not exist"));
  EXPECT_THAT(InputErrorOf([] { LoadCameraYaml("/nonexistent/camera.yaml"); }),
              HasSubstr("camera file '/nonexistent/camera.yaml' does not exist"));
}

// ---------------------------------------------------------------------------------------------
// ROS / OpenCV YAML

// As ROS camera_calibration writes it (camera_info_manager's format).
const char* const kRosYaml =
    "image_width: 752\n"                                                 // 1
    "image_height: 480\n"                                                // 2
    "camera_name: narrow_stereo\n"                                       // 3
    "camera_matrix:\n"                                                   // 4
    "  rows: 3\n"                                                        // 5
    "  cols: 3\n"                                                        // 6
    "  data: [431.1245, 0, 375.8541, 0, 432.6512, 239.1029, 0, 0, 1]\n"  // 7
    "distortion_model: plumb_bob\n"                                      // 8
    "distortion_coefficients:\n"                                         // 9
    "  rows: 1\n"                                                        // 10
    "  cols: 5\n"                                                        // 11
    "  data: [-0.300945, 0.09142, -0.000211, 0.000349, -0.012]\n"        // 12
    "rectification_matrix:\n"                                            // 13
    "  rows: 3\n"                                                        // 14
    "  cols: 3\n"                                                        // 15
    "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"                              // 16
    "projection_matrix:\n"                                               // 17
    "  rows: 3\n"                                                        // 18
    "  cols: 4\n"                                                        // 19
    "  data: [360.4, 0, 380.1, 0, 0, 393.5, 240.3, 0, 0, 0, 1, 0]\n";    // 20

TEST(CalibrationTest, RosYamlIsExact) {
  const CameraModel m = LoadCameraYaml(WriteTemp("ros.yaml", kRosYaml));
  EXPECT_EQ(m.intrinsics.width, 752);
  EXPECT_EQ(m.intrinsics.height, 480);
  EXPECT_EQ(m.intrinsics.fx, 431.1245);
  EXPECT_EQ(m.intrinsics.fy, 432.6512);
  EXPECT_EQ(m.intrinsics.cx, 375.8541);
  EXPECT_EQ(m.intrinsics.cy, 239.1029);
  EXPECT_EQ(m.distortion, (std::vector<double>{-0.300945, 0.09142, -0.000211, 0.000349, -0.012}));
}

TEST(CalibrationTest, OpenCvFileStorageYamlIsRead) {
  // As OpenCV's calibration sample writes it through cv::FileStorage.
  const char* const yaml =
      "%YAML:1.0\n"
      "---\n"
      "calibration_time: \"Mon 01 Jan 2024\"\n"
      "image_width: 640\n"
      "image_height: 480\n"
      "camera_matrix: !!opencv-matrix\n"
      "   rows: 3\n"
      "   cols: 3\n"
      "   dt: d\n"
      "   data: [ 6.5746697944293521e+02, 0., 3.1950000000000000e+02, 0.,\n"
      "       6.5746697944293521e+02, 2.3950000000000000e+02, 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n"
      "   rows: 5\n"
      "   cols: 1\n"
      "   dt: d\n"
      "   data: [ -4.1802327176423804e-01, 5.0715244063187526e-01, 0., 0.,\n"
      "       -5.7843597214487474e-01 ]\n";
  const CameraModel m = LoadCameraYaml(WriteTemp("opencv.yaml", yaml));
  EXPECT_EQ(m.intrinsics.fx, 6.5746697944293521e+02);
  EXPECT_EQ(m.intrinsics.cx, 319.5);
  EXPECT_EQ(m.intrinsics.cy, 239.5);
  EXPECT_EQ(m.distortion, (std::vector<double>{-4.1802327176423804e-01, 5.0715244063187526e-01, 0.0,
                                               0.0, -5.7843597214487474e-01}));
}

TEST(CalibrationTest, RationalPolynomialAndNoDistortion) {
  const std::string rational =
      Replace(Replace(Replace(kRosYaml, "plumb_bob", "rational_polynomial"), "cols: 5", "cols: 8"),
              "-0.012]", "-0.012, 0.1, 0.02, -0.003]");
  EXPECT_EQ(ParseCameraYaml(rational, "r.yaml").distortion.size(), 8u);
  const std::string none =
      "image_width: 64\nimage_height: 48\ncamera_matrix: {rows: 3, cols: 3, "
      "data: [50, 0, 31.5, 0, 50, 23.5, 0, 0, 1]}\n";
  const CameraModel m = ParseCameraYaml(none, "n.yaml");
  EXPECT_TRUE(m.distortion.empty());
  EXPECT_EQ(m.intrinsics.cx, 31.5);
}

TEST(CalibrationTest, YamlErrorsNameFileLineAndField) {
  struct Case {
    std::string yaml;
    std::string expected;
  };
  const std::string s = kRosYaml;
  const Case cases[] = {
      {Replace(s, "image_width: 752\n", ""), "c.yaml:1: image_width: missing"},
      {Replace(s, "image_height: 480", "image_height: tall"),
       "c.yaml:2: image_height: is not a positive integer"},
      {Replace(s, "431.1245, 0, 375.8541", "431.1245, 0.5, 375.8541"),
       "c.yaml:7: camera_matrix.data[1]: is 0.5, not 0 (a pinhole matrix"},
      {Replace(s, "0, 0, 1]\ndistortion", "0, 0]\ndistortion"),
       "c.yaml:7: camera_matrix.data: has 8 values for rows 3 x cols 3"},
      {Replace(s, "432.6512", "fast"), "c.yaml:7: camera_matrix.data[4]: is not a number"},
      {Replace(s, "  rows: 3\n  cols: 3\n  data: [431", "  rows: 3\n  cols: 2\n  data: [431"),
       "c.yaml:7: camera_matrix.data: has 9 values for rows 3 x cols 2"},
      {Replace(s, "plumb_bob", "fisheye"),
       "c.yaml:8: distortion_model: \"fisheye\" is not plumb_bob, rational_polynomial or "
       "equidistant"},
      {Replace(s, "plumb_bob", "equidistant"),
       "c.yaml:10: distortion_coefficients: has 5 values for equidistant (k1 k2 k3 k4)"},
      {Replace(Replace(s, "cols: 5", "cols: 3"), "-0.000211, 0.000349, -0.012]", "-0.000211]"),
       "c.yaml:10: distortion_coefficients: has 3 values, not 4, 5, 8, 12 or 14"},
      {Replace(s, "375.8541", "900"), "c.yaml:5: camera_matrix.cx: is 900 px, outside"},
      {Replace(s, "camera_matrix:\n", "camera_matrix: [1, 2]\nunused:\n"),
       "c.yaml:4: camera_matrix: is not a mapping {rows, cols, data}"},
      {"image_width: [640\n", "c.yaml:2: (document): malformed YAML"},
      {"- 1\n- 2\n", "c.yaml:1: (document): is not a mapping"},
      // Hex is a typing mistake, not 615; a repeated key would hide one of the two values.
      {Replace(s, "375.8541", "0x267"), "c.yaml:7: camera_matrix.data[2]: is not a number"},
      {s + "camera_matrix: {rows: 3, cols: 3, data: [1, 0, 1, 0, 1, 1, 0, 0, 1]}\n",
       "c.yaml:21: camera_matrix: duplicate key"},
      {Replace(s, "  cols: 5\n", "  cols: 5\n  cols: 4\n"),
       "c.yaml:12: distortion_coefficients.cols: duplicate key"},
      {Replace(s, "image_width: 752", "image_width: 100000"),
       "c.yaml:1: image_width: is 100000, more than 16384 (docs/limits.md)"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(InputErrorOf([&] { ParseCameraYaml(c.yaml, "c.yaml"); }), HasSubstr(c.expected));
  }
}

// ---------------------------------------------------------------------------------------------
// Models from intrinsics and scenarios; projection; validation

TEST(CalibrationTest, RosEquidistantIsTheFisheyeModel) {
  const std::string yaml =
      Replace(Replace(Replace(kRosYaml, "plumb_bob", "equidistant"), "cols: 5", "cols: 4"),
              "-0.300945, 0.09142, -0.000211, 0.000349, -0.012", "0.011, -0.004, 0.0021, -0.0003");
  const CameraModel m = ParseCameraYaml(yaml, "fish.yaml");
  EXPECT_EQ(m.distortion_model, DistortionModel::kEquidistant);
  EXPECT_EQ(m.distortion, (std::vector<double>{0.011, -0.004, 0.0021, -0.0003}));
}

// Rectified images (image_rect) are the projection matrix's pinhole: distorting them again with
// K's coefficients would move the corners.
TEST(CalibrationTest, RectifiedImagesUseTheProjectionMatrix) {
  CalibrationOptions rectified;
  rectified.rectified = true;
  const CameraModel m = ParseCameraYaml(kRosYaml, "ros.yaml", rectified);
  EXPECT_EQ(m.intrinsics.fx, 360.4);
  EXPECT_EQ(m.intrinsics.cx, 380.1);
  EXPECT_EQ(m.intrinsics.fy, 393.5);
  EXPECT_EQ(m.intrinsics.cy, 240.3);
  EXPECT_EQ(m.intrinsics.width, 752);
  EXPECT_TRUE(m.distortion.empty());
  const std::string no_p = kRosYaml;
  EXPECT_THAT(InputErrorOf([&] {
                ParseCameraYaml(no_p.substr(0, no_p.find("projection_matrix")), "ros.yaml",
                                rectified);
              }),
              HasSubstr("ros.yaml:1: projection_matrix: missing; rectified images need the "
                        "projection matrix P"));
  EXPECT_THAT(InputErrorOf([&] {
                ParseCameraYaml(Replace(kRosYaml, "0, 0, 1, 0]", "0, 0, 1, 2]"), "ros.yaml",
                                rectified);
              }),
              HasSubstr("ros.yaml:20: projection_matrix.data[11]: is 2, not 0"));
  const std::string xml = WriteTemp("cam.xml", kVispXml);
  EXPECT_THAT(InputErrorOf([&] { LoadCalibration(xml, rectified); }),
              HasSubstr("a ViSP camera file holds no rectified projection"));
}

TEST(CalibrationTest, RosCameraNameMustMatch) {
  CalibrationOptions named;
  named.camera_name = "narrow_stereo";
  EXPECT_EQ(ParseCameraYaml(kRosYaml, "ros.yaml", named).intrinsics.fx, 431.1245);
  named.camera_name = "wide";
  EXPECT_THAT(InputErrorOf([&] { ParseCameraYaml(kRosYaml, "ros.yaml", named); }),
              HasSubstr("ros.yaml:3: camera_name: is \"narrow_stereo\", not \"wide\""));
}

// As Kalibr writes a stereo camchain (camchain-*.yaml), the second camera a fisheye.
const char* const kKalibrCamchain =
    "cam0:\n"                                                                       // 1
    "  T_cam_imu:\n"                                                                // 2
    "  - [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975]\n"  // 3
    "  - [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768]\n"      // 4
    "  - [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949]\n"  // 5
    "  - [0.0, 0.0, 0.0, 1.0]\n"                                                    // 6
    "  cam_overlaps: [1]\n"                                                         // 7
    "  camera_model: pinhole\n"                                                     // 8
    "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"  // 9
    "  distortion_model: radtan\n"                                                  // 10
    "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"                          // 11
    "  resolution: [752, 480]\n"                                                    // 12
    "  rostopic: /cam0/image_raw\n"                                                 // 13
    "cam1:\n"                                                                       // 14
    "  cam_overlaps: [0]\n"                                                         // 15
    "  camera_model: pinhole\n"                                                     // 16
    "  distortion_coeffs: [0.0034, -0.0021, 0.0011, -0.0002]\n"                     // 17
    "  distortion_model: equidistant\n"                                             // 18
    "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n"                          // 19
    "  resolution: [752, 480]\n"                                                    // 20
    "  rostopic: /cam1/image_raw\n";                                                // 21

TEST(CalibrationTest, KalibrCamchainCamerasAreChosenByName) {
  CalibrationOptions options;
  options.camera_name = "cam0";
  const CameraModel cam0 = ParseCameraYaml(kKalibrCamchain, "chain.yaml", options);
  EXPECT_EQ(cam0.distortion_model, DistortionModel::kRadialTangential);
  EXPECT_EQ(cam0.distortion,
            (std::vector<double>{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}));
  EXPECT_EQ(cam0.intrinsics.fx, 458.654);
  EXPECT_EQ(cam0.intrinsics.fy, 457.296);
  EXPECT_EQ(cam0.intrinsics.cx, 367.215);
  EXPECT_EQ(cam0.intrinsics.cy, 248.375);
  EXPECT_EQ(cam0.intrinsics.width, 752);
  EXPECT_EQ(cam0.intrinsics.height, 480);
  options.camera_name = "cam1";
  const CameraModel cam1 = ParseCameraYaml(kKalibrCamchain, "chain.yaml", options);
  EXPECT_EQ(cam1.distortion_model, DistortionModel::kEquidistant);
  EXPECT_EQ(cam1.intrinsics.cx, 379.999);

  EXPECT_THAT(InputErrorOf([&] { ParseCameraYaml(kKalibrCamchain, "chain.yaml"); }),
              HasSubstr("chain.yaml:1: (document): 2 cameras (cam0, cam1); name the one to load"));
  options.camera_name = "cam2";
  EXPECT_THAT(InputErrorOf([&] { ParseCameraYaml(kKalibrCamchain, "chain.yaml", options); }),
              HasSubstr("no camera named \"cam2\" (cameras: cam0, cam1)"));
  options.camera_name = "cam1";
  EXPECT_THAT(InputErrorOf([&] {
                ParseCameraYaml(Replace(kKalibrCamchain, "pinhole\n  distortion_coeffs: [0.0034",
                                        "omni\n  distortion_coeffs: [0.0034"),
                                "chain.yaml", options);
              }),
              HasSubstr("chain.yaml:16: cam1.camera_model: \"omni\" is not pinhole"));
  EXPECT_THAT(InputErrorOf([&] {
                ParseCameraYaml(Replace(kKalibrCamchain, "379.999, 255.238", "379.999"),
                                "chain.yaml", options);
              }),
              HasSubstr("chain.yaml:19: cam1.intrinsics: is not a list of 4 numbers"));
  EXPECT_THAT(InputErrorOf([&] {
                ParseCameraYaml(Replace(kKalibrCamchain, "equidistant", "fov"), "chain.yaml",
                                options);
              }),
              HasSubstr("chain.yaml:18: cam1.distortion_model: \"fov\" is not radtan, "
                        "equidistant or none"));
}

TEST(CalibrationTest, FromScenarioIntrinsics) {
  const Scenario scenario = ParseScenario(
      "region:\n  boundary: [[0, 0], [4, 0], [4, 3], [0, 3]]\n"
      "camera:\n  width: 800\n  height: 600\n  fx: 700.5\n  fy: 701.25\n  cx: 400.25\n"
      "  cy: 290.75\n",
      "s.yaml");
  const CameraModel m = CameraModelFromScenario(scenario);
  EXPECT_EQ(m.intrinsics.width, 800);
  EXPECT_EQ(m.intrinsics.fy, 701.25);
  EXPECT_EQ(m.intrinsics.cy, 290.75);
  EXPECT_TRUE(m.distortion.empty());

  const Scenario bare =
      ParseScenario("region:\n  boundary: [[0, 0], [4, 0], [4, 3], [0, 3]]\n", "bare.yaml");
  EXPECT_THAT(InputErrorOf([&] { CameraModelFromScenario(bare); }),
              HasSubstr("bare.yaml: camera: missing"));
  CameraIntrinsics bad;
  bad.fy = -1.0;
  EXPECT_THAT(InputErrorOf([&] { CameraModelFromIntrinsics(bad); }), HasSubstr("camera fy is -1"));
}

TEST(CalibrationTest, ProjectFollowsOpenCvsDistortionModel) {
  const double k1 = -0.28, k2 = 0.09, p1 = 0.0012, p2 = -0.0007, k3 = -0.012;
  const CameraModel m{CameraIntrinsics{800, 600, 610.0, 605.0, 402.3, 297.8}, {k1, k2, p1, p2, k3}};
  for (const Eigen::Vector3d& p_C :
       {Eigen::Vector3d(0.2, -0.1, 1.0), Eigen::Vector3d(-0.5, 0.4, 2.0),
        Eigen::Vector3d(0.0, 0.0, 3.0)}) {
    const double x = p_C.x() / p_C.z(), y = p_C.y() / p_C.z(), r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
    const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    const Eigen::Vector2d expected(610.0 * xd + 402.3, 605.0 * yd + 297.8);
    EXPECT_LT((Project(m, p_C) - expected).norm(), 1e-9) << p_C.transpose();
  }
  EXPECT_THAT(InputErrorOf([&] { Project(m, Eigen::Vector3d(0.0, 0.0, -1.0)); }),
              HasSubstr("point to project is"));
}

TEST(CalibrationTest, ValidateCameraModelNamesTheProblem) {
  CameraModel m;
  EXPECT_NO_THROW(ValidateCameraModel(m, "cam"));
  m.distortion = {0.1, 0.2};
  EXPECT_THAT(InputErrorOf([&] { ValidateCameraModel(m, "cam"); }),
              HasSubstr("cam has 2 distortion coefficients, not 0, 4, 5, 8, 12 or 14"));
  m.distortion = {0.1, 0.2, 0.0, NAN};
  EXPECT_THAT(InputErrorOf([&] { ValidateCameraModel(m, "cam"); }),
              HasSubstr("cam distortion coefficient 3 is nan"));
  m.distortion.clear();
  m.intrinsics.width = 0;
  EXPECT_THAT(InputErrorOf([&] { ValidateCameraModel(m, "cam"); }), HasSubstr("cam width is 0"));
}

}  // namespace
}  // namespace vantage::vision
