// `vantage footage` as a user runs it: a short rendered walk (a target turning in front of a
// still camera) written as a folder of PNGs, a printf pattern and an MP4; the CSVs against the
// renderer's ground truth; a corrupt frame, a corrupt video, a wrong-size calibration and
// missing flags.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "support/cli_runner.h"
#include "vantage/core/frames.h"
#include "vantage/core/numbers.h"
#include "vantage/model/body_frames.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr int kFrames = 12;
constexpr double kTagSize = 0.2;

std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& path) {
  return test::ReadCsv(path).rows;
}

class FootageCliTest : public test::CliTest {
 protected:
  // Frame k: the target at (0, 0) turning from -40 to +40 degrees of relative facing, seen by a
  // level camera 2 m away at the tag's height. Returns the true tag yaw per frame (deg).
  std::vector<double> WriteFrames(const fs::path& folder) {
    fs::create_directories(folder);
    sim::Renderer renderer{CameraIntrinsics{}};
    sim::RenderScene scene;
    scene.region = MakeBoxRegion(-10, -10, 10, 10);
    TargetBody body;
    body.tags.push_back(TagSpec{7, Face::kFront, kTagSize, 1.0});
    scene.targets.push_back(sim::RenderTarget{1, Eigen::Isometry3d::Identity(), body});
    const Eigen::Isometry3d X_WC = CameraPose(Pose2{2.15, 0.0, M_PI}, 0.0, 1.0);
    std::vector<double> yaw_deg;
    for (int k = 0; k < kFrames; ++k) {
      const double phi = (-40.0 + 80.0 * k / (kFrames - 1)) * kRadPerDeg;
      scene.targets[0].X_WG = TargetPose(Pose2{0.0, 0.0, phi});
      char name[64];
      std::snprintf(name, sizeof(name), "img_%04d.png", k);
      cv::imwrite((folder / name).string(), renderer.Render(scene, X_WC));
      X_CT_.push_back(X_WC.inverse() * scene.targets[0].X_WG * TagPoseInTarget(body, body.tags[0]));
      yaw_deg.push_back(phi / kRadPerDeg);
    }
    return yaw_deg;
  }

  fs::path WriteCalibration(int width = 640, int height = 480) {
    const fs::path path = dir_ / "camera.yaml";
    const double f = 600.0 * width / 640.0;
    std::ofstream(path) << "image_width: " << width << "\nimage_height: " << height
                        << "\ncamera_matrix: {rows: 3, cols: 3, data: [" << f << ", 0, "
                        << 0.5 * (width - 1) << ", 0, " << f << ", " << 0.5 * (height - 1)
                        << ", 0, 0, 1]}\n";
    return path;
  }

  std::vector<Eigen::Isometry3d> X_CT_;
};

TEST_F(FootageCliTest, FolderOfImagesGivesTheTagPosesAndFacing) {
  const std::vector<double> yaw = WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  const auto r = Run("footage '" + (dir_ / "frames").string() + "' --camera '" + calib.string() +
                     "' --tag-size 0.2 --out '" + (dir_ / "out_dir").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("12 frames (12 processed, 0 skipped)"));
  const std::string header = test::Slurp(dir_ / "out_dir/detections.csv").substr(0, 200);
  EXPECT_THAT(header, HasSubstr("frame,time_s,tag_id,u0,v0,u1,v1,u2,v2,u3,v3,tx,ty,tz,qw,qx,qy,"
                                "qz,yaw_deg,reproj_err_px"));
  const auto rows = ReadCsv(dir_ / "out_dir/detections.csv");
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames));
  double max_yaw_error = 0.0;
  for (const auto& row : rows) {
    const int k = std::stoi(row.at("frame"));
    EXPECT_EQ(row.at("tag_id"), "7");
    const Eigen::Vector3d t(std::stod(row.at("tx")), std::stod(row.at("ty")),
                            std::stod(row.at("tz")));
    EXPECT_LT((t - X_CT_[k].translation()).norm(), 0.01) << "frame " << k;
    // The camera looks along -x, its image x axis along +y: a target turned by phi > 0 turns
    // its tag toward the camera's +x, a positive yaw (vision/facing.h RelativeYaw): yaw = phi.
    const double error = std::abs(std::stod(row.at("yaw_deg")) - yaw[k]);
    max_yaw_error = std::max(max_yaw_error, error);
    EXPECT_LT(error, 1.0) << "frame " << k;
    EXPECT_LT(std::stod(row.at("reproj_err_px")), 0.3);
    EXPECT_NEAR(std::stod(row.at("time_s")), k / 30.0, 1e-6);
  }
  const auto targets = ReadCsv(dir_ / "out_dir/targets.csv");
  ASSERT_EQ(targets.size(), static_cast<size_t>(kFrames));
  for (const auto& row : targets) {
    const int k = std::stoi(row.at("frame"));
    // Without a bundle the target is the tag itself: its facing against its bearing to the
    // camera, which sits off the tag's normal by the tag's offset from the turning axis.
    const Eigen::Vector3d p_CT = X_CT_[k].translation();
    const double bearing_offset = std::atan2(p_CT.x(), p_CT.z()) / kRadPerDeg;
    EXPECT_NEAR(std::stod(row.at("facing_rel_deg")), yaw[k] + bearing_offset, 0.5) << "frame " << k;
    EXPECT_FALSE(row.at("facing_rel_tracked_deg").empty());
    const double e = std::stod(row.at("evaluation"));
    EXPECT_GT(e, 0.0);
    EXPECT_LE(e, 1.0);
  }
  const auto summary = nlohmann::json::parse(test::Slurp(dir_ / "out_dir/summary.json"));
  EXPECT_EQ(summary["frames"], kFrames);
  EXPECT_GT(summary["frames_per_second"].get<double>(), 0.0);
  EXPECT_GE(summary["pipeline_over_detection"].get<double>(), 1.0);
}

TEST_F(FootageCliTest, PatternVideoAndAnnotation) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  // The same frames as an MP4.
  {
    cv::VideoWriter video((dir_ / "walk.mp4").string(), cv::CAP_FFMPEG,
                          cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0, cv::Size(640, 480),
                          true);
    ASSERT_TRUE(video.isOpened());
    for (int k = 0; k < kFrames; ++k) {
      char name[64];
      std::snprintf(name, sizeof(name), "img_%04d.png", k);
      cv::Mat grey = cv::imread((dir_ / "frames" / name).string(), cv::IMREAD_GRAYSCALE), bgr;
      cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
      video.write(bgr);
    }
  }
  const auto pattern =
      Run("footage '" + (dir_ / "frames").string() + "/img_%04d.png' --camera '" + calib.string() +
          "' --tag-size 0.2 --out '" + (dir_ / "p").string() + "'");
  ASSERT_EQ(pattern.exit_code, 0) << pattern.err;
  EXPECT_EQ(ReadCsv(dir_ / "p/detections.csv").size(), static_cast<size_t>(kFrames));

  const auto video = Run("footage '" + (dir_ / "walk.mp4").string() + "' --camera '" +
                         calib.string() + "' --tag-size 0.2 --out '" + (dir_ / "v").string() +
                         "' --annotate '" + (dir_ / "annotated.mp4").string() + "'");
  ASSERT_EQ(video.exit_code, 0) << video.err;
  // MPEG-4 compression moves corners a little; every frame still yields the tag.
  const auto rows = ReadCsv(dir_ / "v/detections.csv");
  EXPECT_EQ(rows.size(), static_cast<size_t>(kFrames));
  cv::VideoCapture annotated((dir_ / "annotated.mp4").string());
  ASSERT_TRUE(annotated.isOpened());
  int n = 0;
  cv::Mat frame;
  while (annotated.read(frame)) {
    EXPECT_EQ(frame.size(), cv::Size(640, 480));
    ++n;
  }
  EXPECT_EQ(n, kFrames);
  EXPECT_FALSE(fs::exists(dir_ / ".annotated.partial.mp4"));
}

TEST_F(FootageCliTest, CorruptFramesAreReportedAndSkipped) {
  WriteFrames(dir_ / "frames");
  std::ofstream(dir_ / "frames/img_0003.png", std::ios::trunc) << "not a png";
  fs::remove(dir_ / "frames/img_0005.png");
  const fs::path calib = WriteCalibration();
  const auto r = Run("footage '" + (dir_ / "frames").string() + "/img_%04d.png' --camera '" +
                     calib.string() + "' --tag-size 0.2 --out '" + (dir_ / "o").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("frame 3: cannot decode"));
  EXPECT_THAT(r.err, HasSubstr("frame 5: missing file"));
  EXPECT_THAT(r.out, HasSubstr("12 frames (10 processed, 2 skipped)"));
  const auto rows = ReadCsv(dir_ / "o/detections.csv");
  EXPECT_EQ(rows.size(), 10u);
  for (const auto& row : rows) {
    EXPECT_NE(row.at("frame"), "3");
    EXPECT_NE(row.at("frame"), "5");
  }
}

TEST_F(FootageCliTest, BadInputsExitTwoWithTheirName) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  std::ofstream(dir_ / "junk.mp4") << std::string(5000, 'x');
  const auto junk = Run("footage '" + (dir_ / "junk.mp4").string() + "' --camera '" +
                        calib.string() + "' --tag-size 0.2 --out '" + (dir_ / "j").string() + "'");
  EXPECT_EQ(junk.exit_code, 2);
  EXPECT_THAT(junk.err, HasSubstr("junk.mp4' cannot be opened as a video"));
  EXPECT_EQ(std::count(junk.err.begin(), junk.err.end(), '\n'), 1) << junk.err;  // no FFmpeg lines

  const auto missing =
      Run("footage '" + (dir_ / "nope.mp4").string() + "' --camera '" + calib.string() +
          "' --tag-size 0.2 --out '" + (dir_ / "m").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("nope.mp4' does not exist"));

  const auto no_camera = Run("footage '" + (dir_ / "frames").string() + "' --tag-size 0.2 --out x");
  EXPECT_EQ(no_camera.exit_code, 2);
  EXPECT_THAT(no_camera.err, HasSubstr("--camera"));

  const auto bad_size =
      Run("footage '" + (dir_ / "frames").string() + "' --camera '" + calib.string() +
          "' --tag-size -1 --out '" + (dir_ / "b").string() + "'");
  EXPECT_EQ(bad_size.exit_code, 2);
  EXPECT_THAT(bad_size.err, HasSubstr("--tag-size is -1 m"));

  // Frames of another size than the calibration are skipped, each reported; with none left the
  // run failed, though its summary says why.
  const fs::path small = WriteCalibration(320, 240);
  const auto wrong = Run("footage '" + (dir_ / "frames").string() + "' --camera '" +
                         small.string() + "' --tag-size 0.2 --out '" + (dir_ / "w").string() + "'");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("frame 0: image is 640x480, the calibration 320x240, skipped"));
  EXPECT_THAT(wrong.out, HasSubstr("(0 processed, 12 skipped)"));
  EXPECT_THAT(wrong.out, ::testing::Not(HasSubstr("nan")));
  EXPECT_THAT(wrong.err, HasSubstr("none of its 12 frames could be used (frame 0: image is"));
  EXPECT_TRUE(fs::exists(dir_ / "w/summary.json"));
}

// A RealSense's camera.xml (ViSP's tutorials) holds several cameras; --camera-name picks one.
// Per-tag sizes scale each tag's pose; a tag with no size is reported without one. Detector
// settings reach libapriltag.
TEST_F(FootageCliTest, CameraNamesTagSizesAndDetectorSettings) {
  WriteFrames(dir_ / "frames");
  const auto camera = [](const char* name, int w, int h, double f) {
    std::ostringstream xml;
    xml << "  <camera>\n    <name>" << name << "</name>\n    <image_width>" << w
        << "</image_width>\n    <image_height>" << h << "</image_height>\n    <model>\n"
        << "      <type>perspectiveProjWithoutDistortion</type>\n      <px>" << f
        << "</px>\n      <py>" << f << "</py>\n      <u0>" << 0.5 * (w - 1) << "</u0>\n      <v0>"
        << 0.5 * (h - 1) << "</v0>\n    </model>\n  </camera>\n";
    return xml.str();
  };
  const fs::path xml = dir_ / "camera.xml";
  std::ofstream(xml) << "<?xml version=\"1.0\"?>\n<root>\n"
                     << camera("color_camera", 640, 480, 600.0)
                     << camera("depth_camera", 848, 480, 421.0)
                     << camera("infrared_camera", 848, 480, 421.0) << "</root>\n";
  const std::string frames = "footage '" + (dir_ / "frames").string() + "' --camera '" +
                             xml.string() + "' --out '" + (dir_ / "o").string() + "'";
  const auto unnamed = Run(frames + " --tag-size 0.2");
  EXPECT_EQ(unnamed.exit_code, 2);
  EXPECT_THAT(unnamed.err, HasSubstr("3 cameras (\"color_camera\", \"depth_camera\", "
                                     "\"infrared_camera\"); name the one to load"));
  const auto unknown = Run(frames + " --tag-size 0.2 --camera-name rgb");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("no camera named \"rgb\""));

  // The true size by id, then twice it: the pose scales with the size (same image).
  const auto tz_of = [&](const std::string& flags) {
    const auto r = Run(frames + " --camera-name color_camera " + flags);
    EXPECT_EQ(r.exit_code, 0) << flags << ": " << r.err;
    std::vector<double> tz;
    for (const auto& row : ReadCsv(dir_ / "o/detections.csv")) {
      tz.push_back(row.at("tz").empty() ? 0.0 : std::stod(row.at("tz")));
    }
    return tz;
  };
  const std::vector<double> own = tz_of("--tag-sizes 7=0.2");
  ASSERT_EQ(own.size(), static_cast<size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) EXPECT_NEAR(own[k], X_CT_[k].translation().z(), 0.01);
  const std::vector<double> doubled = tz_of("--tag-size 0.2 --tag-sizes 7=0.4,3=0.1");
  ASSERT_EQ(doubled.size(), static_cast<size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) EXPECT_NEAR(doubled[k], 2.0 * own[k], 1e-3 * own[k]);
  const std::vector<double> unsized = tz_of("--tag-sizes 3=0.2");
  ASSERT_EQ(unsized.size(), static_cast<size_t>(kFrames));
  for (double tz : unsized) EXPECT_EQ(tz, 0.0);  // detected, no pose: the tz cell is empty

  // A decision margin no tag reaches drops every detection; the other settings still find it.
  EXPECT_TRUE(tz_of("--tag-size 0.2 --min-margin 400").empty());
  EXPECT_EQ(tz_of("--tag-size 0.2 --max-hamming 0 --blur 0.8 --no-refine-edges "
                  "--decode-sharpening 0.5")
                .size(),
            static_cast<size_t>(kFrames));

  const struct {
    std::string flags, message;
  } bad[] = {
      {"--tag-sizes 7=0", "--tag-sizes '7=0': tag 7 size is 0 m, expected > 0"},
      {"--tag-sizes 7", "--tag-sizes '7': '7' is not ID=SIZE"},
      {"--tag-sizes 7=0.2,7=0.3", "tag 7 is given twice"},
      {"--tag-sizes 1.5=0.2", "'1.5=0.2' is not ID=SIZE"},
      {"", "--tag-size or --tag-sizes is required"},
      {"--tag-size 0.2 --max-hamming 4", "--max-hamming: "},
      {"--tag-size 0.2 --decode-sharpening -1", "decode_sharpening"},
  };
  for (const auto& c : bad) {
    const auto r = Run(frames + " --camera-name color_camera " + c.flags);
    EXPECT_EQ(r.exit_code, 2) << c.flags;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.flags;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// Patterns are parsed, never given to printf: only one integer conversion is a frame index.
TEST_F(FootageCliTest, HostilePatternsAndFlagsExitTwo) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  const std::string tail =
      "' --camera '" + calib.string() + "' --tag-size 0.2 --out '" + (dir_ / "p").string() + "'";
  const std::string frames = (dir_ / "frames").string();
  const struct {
    std::string input, message;
  } cases[] = {
      {frames + "/%s%s%s%s%s%s.png", "'%s' is not a frame index"},
      {frames + "/img_%n%04d.png", "'%n' is not a frame index"},
      {frames + "/img_%04d_%d.png", "has more than one frame index"},
      {frames + "/img_%5.2f.png", "'%5.2f' is not a frame index"},
      {frames + "/img_%", "'%' is not a frame index"},
      // No conversion: a literal name, which does not exist (it listed frames forever before).
      {frames + "/good%%.png", "good%%.png' does not exist"},
  };
  for (const auto& c : cases) {
    const auto r = Run("footage '" + c.input + tail);
    EXPECT_EQ(r.exit_code, 2) << c.input << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.input;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // %% in a pattern is a percent sign.
  fs::create_directories(dir_ / "pct");
  fs::copy_file(dir_ / "frames/img_0000.png", dir_ / "pct/100%_0000.png");
  const auto pct = Run("footage '" + (dir_ / "pct").string() + "/100%%_%04d.png" + tail);
  EXPECT_EQ(pct.exit_code, 0) << pct.err;
  EXPECT_THAT(pct.out, HasSubstr("1 frames (1 processed, 0 skipped)"));
  for (const std::string flag : {"--limit -5", "--limit 0x10", "--threads 100000", "--fps nan"}) {
    const auto r = Run("footage '" + frames + tail + " " + flag);
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_THAT(r.err, HasSubstr(flag.substr(0, flag.find(' ')) + ": ")) << r.err;
  }
}

// Ctrl-C ends the run after the current frame with the rows so far, a summary that says so, and
// exit 130.
TEST_F(FootageCliTest, AnInterruptKeepsTheFramesDone) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  fs::create_directories(dir_ / "long");
  for (int k = 0; k < 2000; ++k) {  // the same frames over and over, as hard links
    char name[64];
    std::snprintf(name, sizeof(name), "img_%05d.png", k);
    fs::create_hard_link(dir_ / "frames" / ("img_000" + std::to_string(k % 10) + ".png"),
                         dir_ / "long" / name);
  }
  const fs::path out = dir_ / "i";
  const auto r =
      RunInterrupted("footage '" + (dir_ / "long").string() + "' --camera '" + calib.string() +
                         "' --tag-size 0.2 --out '" + out.string() + "'",
                     out, "detections.csv", "INT");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_THAT(r.err, HasSubstr("footage interrupted after "));
  const nlohmann::json summary = nlohmann::json::parse(test::Slurp(out / "summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  const long frames = summary["frames"].get<long>();
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 2000);
  EXPECT_EQ(static_cast<long>(ReadCsv(out / "detections.csv").size()), frames);  // a tag a frame
}

// A video cut in half: whatever FFmpeg recovers is processed, the rest reported; never a crash.
TEST_F(FootageCliTest, TruncatedVideoEndsCleanly) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  {
    cv::VideoWriter video((dir_ / "walk.avi").string(), cv::CAP_FFMPEG,
                          cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(640, 480),
                          true);
    ASSERT_TRUE(video.isOpened());
    for (int k = 0; k < kFrames; ++k) {
      char name[64];
      std::snprintf(name, sizeof(name), "img_%04d.png", k);
      video.write(cv::imread((dir_ / "frames" / name).string(), cv::IMREAD_COLOR));
    }
  }
  const auto size = fs::file_size(dir_ / "walk.avi");
  fs::resize_file(dir_ / "walk.avi", size / 2);
  const auto r = Run("footage '" + (dir_ / "walk.avi").string() + "' --camera '" + calib.string() +
                     "' --tag-size 0.2 --out '" + (dir_ / "t").string() + "'");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << r.exit_code << r.err;
  if (r.exit_code == 0) {
    const auto rows = ReadCsv(dir_ / "t/detections.csv");
    EXPECT_GT(rows.size(), 0u);
    EXPECT_LT(rows.size(), static_cast<size_t>(kFrames));
  } else {
    EXPECT_THAT(r.err, HasSubstr("walk.avi"));
  }
}

}  // namespace
}  // namespace vantage
