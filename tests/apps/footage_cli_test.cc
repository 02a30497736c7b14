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
#include "support/rosbag_writer.h"
#include "vantage/core/frames.h"
#include "vantage/core/numbers.h"
#include "vantage/io/ros_messages.h"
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

// ---- ROS 2 bags

// The rendered walk as a bag's /cam/image_raw (each frame in a different encoding, stamps 0.05 s
// apart from 1700000000 s) and its /cam/camera_info, in `storage` ("sqlite3", or an MCAP
// compression: "", "zstd", "lz4"). Returns the bag folder.
fs::path WriteBag(const fs::path& frames, const fs::path& folder, const std::string& storage) {
  fs::create_directories(folder);
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> messages;  // topic, CDR
  RosCameraInfo info;
  info.header.stamp = {1700000000, 0u};
  info.width = 640;
  info.height = 480;
  info.distortion_model = "plumb_bob";
  info.d = {0, 0, 0, 0, 0};
  info.k = {600, 0, 319.5, 0, 600, 239.5, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {600, 0, 319.5, 0, 0, 600, 239.5, 0, 0, 0, 1, 0};
  messages.push_back({"/cam/camera_info", test::EncodeCameraInfo(info)});
  for (int k = 0; k < kFrames; ++k) {
    char name[64];
    std::snprintf(name, sizeof(name), "img_%04d.png", k);
    const cv::Mat grey = cv::imread((frames / name).string(), cv::IMREAD_GRAYSCALE);
    RosHeader header{{1700000000, static_cast<std::uint32_t>(50'000'000u * k)}, "cam_optical"};
    if (k % 3 == 2) {  // every third frame compressed (PNG), the others raw mono8 or bgr8
      RosCompressedImage c{header, "png", {}};
      cv::imencode(".png", grey, c.data);
      messages.push_back({"/cam/image_raw/compressed", test::EncodeCompressedImage(c)});
      continue;
    }
    RosImage image;
    image.header = header;
    image.height = 480;
    image.width = 640;
    cv::Mat pixels = grey;
    if (k % 3 == 1) cv::cvtColor(grey, pixels, cv::COLOR_GRAY2BGR);
    image.encoding = k % 3 == 1 ? "bgr8" : "mono8";
    image.step = static_cast<std::uint32_t>(pixels.step);
    image.data.assign(pixels.data, pixels.data + pixels.total() * pixels.elemSize());
    messages.push_back({"/cam/image_raw", test::EncodeImage(image)});
  }
  const std::string types[] = {"sensor_msgs/msg/CameraInfo", "sensor_msgs/msg/Image",
                               "sensor_msgs/msg/CompressedImage"};
  const std::string topics[] = {"/cam/camera_info", "/cam/image_raw", "/cam/image_raw/compressed"};
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  if (storage == "sqlite3") {
    test::SqliteBagWriter bag((folder / "walk.db3").string());
    std::map<std::string, int> id;
    for (int i = 0; i < 3; ++i) id[topics[i]] = bag.AddTopic(topics[i], types[i]);
    for (size_t m = 0; m < messages.size(); ++m) {
      bag.Write(id[messages[m].first], t0 + 1000 * static_cast<std::int64_t>(m),
                messages[m].second);
    }
    test::WriteBagMetadata(folder, "sqlite3", {"walk.db3"});
  } else {
    test::McapWriter bag((folder / "walk.mcap").string(), storage, 4);
    std::map<std::string, std::uint16_t> id;
    for (int i = 0; i < 3; ++i) id[topics[i]] = bag.AddChannel(topics[i], types[i]);
    for (size_t m = 0; m < messages.size(); ++m) {
      bag.Write(id[messages[m].first], t0 + 1000 * static_cast<std::int64_t>(m),
                messages[m].second);
    }
    bag.Close();
    test::WriteBagMetadata(folder, "mcap", {"walk.mcap"});
  }
  return folder;
}

// A bag's frames give what the same frames as PNG files give, with the bag's own calibration
// and the header stamps as times, in both storages; the image topic is named or the only one.
TEST_F(FootageCliTest, BagFramesMatchTheSameFramesAsFiles) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  const auto files = Run("footage '" + (dir_ / "frames").string() + "' --camera '" +
                         calib.string() + "' --tag-size 0.2 --out '" + (dir_ / "f").string() + "'");
  ASSERT_EQ(files.exit_code, 0) << files.err;
  const auto reference = ReadCsv(dir_ / "f/detections.csv");
  ASSERT_EQ(reference.size(), static_cast<size_t>(kFrames));
  for (const std::string storage : {"sqlite3", "zstd", "lz4"}) {
    SCOPED_TRACE(storage);
    const fs::path bag = WriteBag(dir_ / "frames", dir_ / ("bag_" + storage), storage);
    const std::string out = (dir_ / ("o_" + storage)).string();
    // Two image topics: the raw and the compressed frames are one stream only when named...
    const auto ambiguous = Run("footage '" + bag.string() + "' --tag-size 0.2 --out '" + out + "'");
    EXPECT_EQ(ambiguous.exit_code, 2);
    EXPECT_THAT(ambiguous.err,
                HasSubstr("has 2 image topics (/cam/image_raw, "
                          "/cam/image_raw/compressed); name one with --image-topic"));
    const auto raw = Run("footage '" + bag.string() +
                         "' --image-topic /cam/image_raw --tag-size "
                         "0.2 --out '" +
                         out + "'");
    ASSERT_EQ(raw.exit_code, 0) << raw.err;
    const auto rows = ReadCsv(fs::path(out) / "detections.csv");
    ASSERT_EQ(rows.size(), 8u);  // frames 0, 1, 3, 4, 6, 7, 9, 10
    for (size_t i = 0; i < rows.size(); ++i) {
      const int k = static_cast<int>(i / 2 * 3 + i % 2);
      const auto& want = reference[k];
      EXPECT_EQ(rows[i].at("frame"), std::to_string(i));
      EXPECT_NEAR(std::stod(rows[i].at("time_s")), 0.05 * k, 1e-6) << "frame " << i;
      for (const char* column : {"u0", "v3", "tx", "tz", "qw", "yaw_deg"}) {
        EXPECT_EQ(rows[i].at(column), want.at(column)) << column << ", frame " << i;
      }
    }
    const auto summary = nlohmann::json::parse(test::Slurp(fs::path(out) / "summary.json"));
    EXPECT_EQ(summary["image_topic"], "/cam/image_raw");
    EXPECT_NEAR(summary["first_stamp_s"].get<double>(), 1700000000.0, 1e-6);
    // The compressed frames through their own topic, the calibration named explicitly.
    const auto png = Run("footage '" + bag.string() +
                         "' --image-topic /cam/image_raw/compressed "
                         "--camera-info-topic /cam/camera_info --tag-size 0.2 --out '" +
                         out + "'");
    ASSERT_EQ(png.exit_code, 0) << png.err;
    const auto compressed = ReadCsv(fs::path(out) / "detections.csv");
    ASSERT_EQ(compressed.size(), 4u);
    EXPECT_EQ(compressed[1].at("tz"), reference[5].at("tz"));
    EXPECT_NEAR(std::stod(compressed[1].at("time_s")), 0.15, 1e-6);  // frames 2 and 5: 0.15 s
  }
}

TEST_F(FootageCliTest, BagTopicsAreListed) {
  const std::string talker = VANTAGE_TEST_DATA_DIR "/rosbag2/talker_sqlite3";
  const auto text = Run("footage '" + talker + "' --list");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("sqlite3 bag, 20 messages\n"));
  EXPECT_THAT(text.out, HasSubstr("/topic  std_msgs/msg/String  10\n"));
  EXPECT_THAT(text.out, HasSubstr("/rosout  rcl_interfaces/msg/Log  10\n"));
  const auto json = Run("footage '" VANTAGE_TEST_DATA_DIR "/rosbag2/talker_mcap' --list --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto listed = nlohmann::json::parse(json.out);
  EXPECT_EQ(listed["storage"], "mcap");
  std::map<std::string, std::pair<std::string, long>> topics;
  for (const auto& t : listed["topics"]) {
    topics[t["name"]] = {t["type"].get<std::string>(), t["count"].get<long>()};
  }
  EXPECT_EQ(topics["/topic"], (std::pair<std::string, long>{"std_msgs/msg/String", 10}));
  EXPECT_EQ(topics["/rosout"], (std::pair<std::string, long>{"rcl_interfaces/msg/Log", 10}));

  // A bag without images, a topic that is not one, --list on a folder of images.
  const auto none =
      Run("footage '" + talker + "' --tag-size 0.2 --out '" + (dir_ / "n").string() + "'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("has no image topic (sensor_msgs/msg/Image or "
                                  "sensor_msgs/msg/CompressedImage); its topics: "));
  EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  const auto wrong = Run("footage '" + talker + "' --image-topic /topic --tag-size 0.2 --out '" +
                         (dir_ / "n").string() + "'");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("--image-topic '/topic' of bag '" + talker +
                                   "' is std_msgs/msg/String, not sensor_msgs/msg/Image"));
  WriteFrames(dir_ / "frames");
  const auto not_bag = Run("footage '" + (dir_ / "frames").string() + "' --list");
  EXPECT_EQ(not_bag.exit_code, 2);
  EXPECT_THAT(not_bag.err, HasSubstr("--list: INPUT '"));
}

// A frame in an encoding vantage cannot read is skipped; a bag cut short keeps the frames before
// the damage and exits 2 naming it.
TEST_F(FootageCliTest, DamagedBagsKeepTheFramesBefore) {
  WriteFrames(dir_ / "frames");
  const fs::path bag = WriteBag(dir_ / "frames", dir_ / "bag", "zstd");
  const fs::path mcap = bag / "walk.mcap";
  std::string bytes = test::Slurp(mcap);
  fs::resize_file(mcap, bytes.size() * 2 / 3);
  const auto cut = Run("footage '" + bag.string() +
                       "' --image-topic /cam/image_raw --tag-size "
                       "0.2 --out '" +
                       (dir_ / "c").string() + "'");
  EXPECT_EQ(cut.exit_code, 2) << cut.err;
  EXPECT_THAT(cut.err, HasSubstr("walk.mcap"));
  EXPECT_THAT(cut.err, HasSubstr("frames before it are written"));
  EXPECT_EQ(std::count(cut.err.begin(), cut.err.end(), '\n'), 1) << cut.err;
  const auto rows = ReadCsv(dir_ / "c/detections.csv");
  EXPECT_GE(rows.size(), 2u);
  EXPECT_LT(rows.size(), 8u);

  // yuv422 is not an encoding vantage reads: that frame alone is skipped.
  test::SqliteBagWriter writer((dir_ / "odd.db3").string());
  const int topic = writer.AddTopic("/cam/image_raw", "sensor_msgs/msg/Image");
  for (int k = 0; k < 2; ++k) {
    RosImage image;
    image.header.stamp = {1, static_cast<std::uint32_t>(k * 1000)};
    image.height = 480;
    image.width = 640;
    image.encoding = k == 0 ? "yuv422" : "mono8";
    image.step = k == 0 ? 1280 : 640;
    const cv::Mat grey = cv::imread((dir_ / "frames/img_0000.png").string(), cv::IMREAD_GRAYSCALE);
    image.data.assign(image.step * 480, 128);
    if (k == 1) image.data.assign(grey.data, grey.data + grey.total());
    writer.Write(topic, 10 + k, test::EncodeImage(image));
  }
  const auto odd =
      Run("footage '" + (dir_ / "odd.db3").string() + "' --camera '" + WriteCalibration().string() +
          "' --tag-size 0.2 --out '" + (dir_ / "odd").string() + "'");
  EXPECT_EQ(odd.exit_code, 0) << odd.err;
  EXPECT_THAT(odd.err, HasSubstr("frame 0: "));
  EXPECT_THAT(odd.err, HasSubstr("yuv422"));
  EXPECT_THAT(odd.out, HasSubstr("2 frames (1 processed, 1 skipped)"));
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

// ---- A moving camera

// A still target (id 1) with one front tag (id 7) for a camera to circle: X_WT is the tag.
struct OrbitScene {
  OrbitScene() {
    scene.region = MakeBoxRegion(-10, -10, 10, 10);
    TargetBody body;
    body.tags.push_back(TagSpec{7, Face::kFront, kTagSize, 1.0});
    scene.targets.push_back(sim::RenderTarget{1, TargetPose(X_WG), body});
    X_WT = TargetPose(X_WG) * TagPoseInTarget(body, body.tags[0]);
  }
  sim::RenderScene scene;
  Pose2 X_WG{0.5, -0.3, 0.2};
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
};

// The camera circles a still target, its poses recorded beside the frames: the target's world
// position and facing stay where they are, though the camera sees it move; frames the poses do
// not cover are skipped and reported.
TEST_F(FootageCliTest, AMovingCameraGivesWorldEstimates) {
  fs::create_directories(dir_ / "orbit");
  sim::Renderer renderer{CameraIntrinsics{}};
  const OrbitScene orbit;
  const sim::RenderScene& scene = orbit.scene;
  const Pose2& X_WG = orbit.X_WG;
  const Eigen::Isometry3d& X_WT = orbit.X_WT;
  std::ofstream poses(dir_ / "poses.csv");
  poses << "time_s,x,y,z,qw,qx,qy,qz\n";
  for (int k = 0; k < kFrames; ++k) {
    // Around the tag at 2 m, from 35 degrees on one side of its normal to 35 on the other.
    const double bearing = X_WG.theta + (-35.0 + 70.0 * k / (kFrames - 1)) * kRadPerDeg;
    const Vector2 p_WT = X_WT.translation().head<2>();
    const Pose2 base{p_WT.x() + 2.0 * std::cos(bearing), p_WT.y() + 2.0 * std::sin(bearing),
                     bearing + M_PI};
    const Eigen::Isometry3d X_WC = CameraPose(base, 0.0, 1.0);
    char name[64];
    std::snprintf(name, sizeof(name), "img_%04d.png", k);
    cv::imwrite((dir_ / "orbit" / name).string(), renderer.Render(scene, X_WC));
    if (k == kFrames - 1) continue;  // the last frame has no pose
    const Eigen::Quaterniond q(X_WC.linear());
    poses << FormatNumber(k / 30.0, 12) << "," << FormatNumber(X_WC.translation().x(), 12) << ","
          << FormatNumber(X_WC.translation().y(), 12) << ","
          << FormatNumber(X_WC.translation().z(), 12) << "," << FormatNumber(q.w(), 12) << ","
          << FormatNumber(q.x(), 12) << "," << FormatNumber(q.y(), 12) << ","
          << FormatNumber(q.z(), 12) << "\n";
  }
  poses.close();
  const fs::path calib = WriteCalibration();
  const auto r = Run("footage '" + (dir_ / "orbit").string() + "' --camera '" + calib.string() +
                     "' --tag-size 0.2 --camera-poses '" + (dir_ / "poses.csv").string() +
                     "' --out '" + (dir_ / "o").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("frame 11: no camera pose at 0.366666667 s (--camera-poses covers "
                               "0 to 0.333333333 s), skipped"));
  const auto targets = ReadCsv(dir_ / "o/targets.csv");
  // One of the steepest views (frame 10, 29 degrees) yields no detection (measured, not
  // explained); the others all do.
  ASSERT_GE(targets.size(), static_cast<size_t>(kFrames - 2));
  double worst_position = 0.0, worst_facing = 0.0;
  for (const auto& row : targets) {
    EXPECT_LT(std::stoi(row.at("frame")), kFrames - 1);
    const Vector2 p(std::stod(row.at("world_x")), std::stod(row.at("world_y")));
    worst_position = std::max(worst_position, (p - X_WT.translation().head<2>()).norm());
    const double facing = std::stod(row.at("world_facing_deg")) * kRadPerDeg;
    worst_facing = std::max(worst_facing, std::abs(WrapAngle(facing - X_WG.theta)));
    // The camera stays 2 m from the tag at the tag's height, so E is the facing term alone.
    EXPECT_GT(std::stod(row.at("evaluation")), 0.5);
  }
  EXPECT_LT(worst_position, 0.02);            // m
  EXPECT_LT(worst_facing, 1.5 * kRadPerDeg);  // rad
  const auto bad = Run("footage '" + (dir_ / "orbit").string() + "' --camera '" + calib.string() +
                       "' --tag-size 0.2 --camera-poses '" + calib.string() + "' --out '" +
                       (dir_ / "b").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("camera.yaml:1: time_s: missing from the header"));
}

// The orbit of AMovingCameraGivesWorldEstimates recorded as a robot would record it: the frames
// on /cam/image_raw, the base's odometry on /odom (odom -> base_link) and the camera's mount on
// /tf_static (base_link -> camera_optical_frame). The bag's poses place the target where the
// same poses as a CSV beside the same frames as files do, also as the second of two robots'
// bags with topics and frames of their own (each flag given per input); a bag topic that holds
// no poses is refused on one line.
TEST_F(FootageCliTest, ABagsOdometryAndTfStaticPlaceTheCameraAsItsCsvDoes) {
  fs::create_directories(dir_ / "orbit");
  fs::create_directories(dir_ / "bag");
  sim::Renderer renderer{CameraIntrinsics{}};
  const OrbitScene orbit;
  const sim::RenderScene& scene = orbit.scene;
  const Pose2& X_WG = orbit.X_WG;
  const Eigen::Isometry3d& X_WT = orbit.X_WT;
  // The camera 0.1 m ahead of the base and 0.3 m above it, looking along the base's x.
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  X_BC.translation() = Eigen::Vector3d(0.1, 0.0, 0.3);
  // The same recording as a second robot's bag: its topics under /r2, its frames r2_*.
  struct RobotBag {
    RobotBag(const fs::path& path, const std::string& ns, const std::string& frames)
        : bag(path.string()), ns(ns), frames(frames) {
      images = bag.AddTopic(ns + "/cam/image_raw", "sensor_msgs/msg/Image");
      infos = bag.AddTopic(ns + "/cam/camera_info", "sensor_msgs/msg/CameraInfo");
      odom = bag.AddTopic(ns + "/odom", "nav_msgs/msg/Odometry");
      tf_static = bag.AddTopic("/tf_static", "tf2_msgs/msg/TFMessage");
    }
    test::SqliteBagWriter bag;
    std::string ns, frames;
    int images = 0, infos = 0, odom = 0, tf_static = 0;
  };
  RobotBag robots[2] = {{dir_ / "bag" / "orbit.db3", "", ""},
                        {dir_ / "bag" / "orbit_r2.db3", "/r2", "r2_"}};
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  RosCameraInfo info;
  info.width = 640;
  info.height = 480;
  info.k = {600, 0, 319.5, 0, 600, 239.5, 0, 0, 1};
  for (RobotBag& r : robots) {
    r.bag.Write(r.infos, t0, test::EncodeCameraInfo(info));
    RosFramePose mount;
    mount.header.frame_id = r.frames + "base_link";
    mount.child_frame_id = r.frames + "camera_optical_frame";
    mount.X_PB = X_BC;
    r.bag.Write(r.tf_static, t0, test::EncodeTFMessage({mount}));
  }
  std::ofstream poses(dir_ / "poses.csv");
  poses << "time_s,x,y,z,qw,qx,qy,qz\n";
  // One pose beyond the last frame, so that every frame lies between two poses.
  for (int k = 0; k <= kFrames; ++k) {
    const double bearing = X_WG.theta + (-35.0 + 70.0 * k / (kFrames - 1)) * kRadPerDeg;
    const Vector2 p_WT = X_WT.translation().head<2>();
    const Pose2 base{p_WT.x() + 2.0 * std::cos(bearing), p_WT.y() + 2.0 * std::sin(bearing),
                     bearing + M_PI};
    const Eigen::Isometry3d X_WC = CameraPose(base, 0.0, 1.0);
    const std::int64_t ns = static_cast<std::int64_t>(std::llround(k * 1e9 / 30.0));
    const RosTime stamp{1700000000, static_cast<std::uint32_t>(ns)};
    for (RobotBag& r : robots) {
      RosFramePose odometry;
      odometry.header = {stamp, r.frames + "odom"};
      odometry.child_frame_id = r.frames + "base_link";
      odometry.X_PB = X_WC * X_BC.inverse();  // X_OB, the base in odom
      r.bag.Write(r.odom, t0 + ns + 1, test::EncodeOdometry(odometry));
    }
    const Eigen::Quaterniond q(X_WC.linear());
    poses << FormatNumber(k / 30.0, 17) << "," << FormatNumber(X_WC.translation().x(), 17) << ","
          << FormatNumber(X_WC.translation().y(), 17) << ","
          << FormatNumber(X_WC.translation().z(), 17) << "," << FormatNumber(q.w(), 17) << ","
          << FormatNumber(q.x(), 17) << "," << FormatNumber(q.y(), 17) << ","
          << FormatNumber(q.z(), 17) << "\n";
    if (k == kFrames) continue;
    const cv::Mat grey = renderer.Render(scene, X_WC);
    char name[64];
    std::snprintf(name, sizeof(name), "img_%04d.png", k);
    cv::imwrite((dir_ / "orbit" / name).string(), grey);
    const cv::Mat png = cv::imread((dir_ / "orbit" / name).string(), cv::IMREAD_GRAYSCALE);
    for (RobotBag& r : robots) {
      RosImage image;
      image.header = {stamp, r.frames + "camera_optical_frame"};
      image.height = 480;
      image.width = 640;
      image.encoding = "mono8";
      image.step = 640;
      image.data.assign(png.data, png.data + png.total());
      r.bag.Write(r.images, t0 + ns, test::EncodeImage(image));
    }
  }
  poses.close();
  const fs::path calib = WriteCalibration();
  const auto files = Run("footage '" + (dir_ / "orbit").string() + "' --camera '" + calib.string() +
                         "' --tag-size 0.2 --camera-poses '" + (dir_ / "poses.csv").string() +
                         "' --out '" + (dir_ / "f").string() + "'");
  ASSERT_EQ(files.exit_code, 0) << files.err;
  const auto reference = ReadCsv(dir_ / "f/targets.csv");
  ASSERT_GE(reference.size(), static_cast<size_t>(kFrames - 2));
  const std::string bag_path = (dir_ / "bag" / "orbit.db3").string();
  const Eigen::Quaterniond q_BC(X_BC.linear());
  const std::string mount_text = "0.1,0,0.3," + FormatNumber(q_BC.x(), 17) + "," +
                                 FormatNumber(q_BC.y(), 17) + "," + FormatNumber(q_BC.z(), 17) +
                                 "," + FormatNumber(q_BC.w(), 17);
  // The mount from /tf_static, then from --camera-mount.
  for (const std::string& mount_flag : {std::string(), " --camera-mount " + mount_text}) {
    SCOPED_TRACE(mount_flag);
    const auto r = Run("footage '" + bag_path +
                       "' --image-topic /cam/image_raw --tag-size 0.2 "
                       "--camera-pose-topic /odom" +
                       mount_flag + " --out '" + (dir_ / "b").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = ReadCsv(dir_ / "b/targets.csv");
    ASSERT_EQ(rows.size(), reference.size());
    for (size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i].at("frame"), reference[i].at("frame"));
      for (const char* column : {"world_x", "world_y", "world_facing_deg", "tx", "tz"}) {
        EXPECT_NEAR(std::stod(rows[i].at(column)), std::stod(reference[i].at(column)), 1e-6)
            << column << ", frame " << rows[i].at("frame");
      }
    }
  }
  // Both robots' bags as two inputs, each flag once per input (the first robot's mount from
  // --camera-mount, the second's from its /tf_static: an empty value is the flag's default).
  const std::string r2_path = (dir_ / "bag" / "orbit_r2.db3").string();
  const std::string two =
      "footage '" + bag_path + "' '" + r2_path +
      "' --image-topic /cam/image_raw --image-topic /r2/cam/image_raw "
      "--camera-pose-topic /odom --camera-pose-topic /r2/odom "
      "--camera-frame camera_optical_frame --camera-frame r2_camera_optical_frame "
      "--world-frame odom --world-frame r2_odom --camera-mount " +
      mount_text + " --camera-mount '' --tag-size 0.2 --out '" + (dir_ / "two").string() + "'";
  const auto fused = Run(two);
  ASSERT_EQ(fused.exit_code, 0) << fused.err;
  const auto fused_rows = ReadCsv(dir_ / "two/targets.csv");
  ASSERT_EQ(fused_rows.size(), 2 * reference.size());
  for (const auto& row : fused_rows) {
    const auto same = std::find_if(reference.begin(), reference.end(), [&](const auto& ref) {
      return ref.at("frame") == row.at("frame");
    });
    ASSERT_NE(same, reference.end()) << row.at("frame");
    for (const char* column : {"world_x", "world_y", "tx", "tz"}) {
      EXPECT_NEAR(std::stod(row.at(column)), std::stod(same->at(column)), 1e-6)
          << column << ", camera " << row.at("camera") << ", frame " << row.at("frame");
    }
  }
  const auto three_topics = Run(two + " --image-topic /cam/image_raw");
  EXPECT_EQ(three_topics.exit_code, 2);
  EXPECT_THAT(three_topics.err,
              HasSubstr("3 --image-topic for 2 inputs: give one for all or one per input"));
  const auto not_poses = Run("footage '" + bag_path +
                             "' --image-topic /cam/image_raw --tag-size "
                             "0.2 --camera-pose-topic /cam/camera_info --out '" +
                             (dir_ / "n").string() + "'");
  EXPECT_EQ(not_poses.exit_code, 2);
  EXPECT_THAT(not_poses.err, HasSubstr("orbit.db3' topic /cam/camera_info: type "
                                       "sensor_msgs/msg/CameraInfo is not a pose type"));
  EXPECT_EQ(std::count(not_poses.err.begin(), not_poses.err.end(), '\n'), 1) << not_poses.err;
  const auto bad_mount = Run("footage '" + bag_path +
                             "' --image-topic /cam/image_raw --tag-size "
                             "0.2 --camera-pose-topic /odom --camera-mount 1,2,3 --out '" +
                             (dir_ / "n").string() + "'");
  EXPECT_EQ(bad_mount.exit_code, 2);
  EXPECT_THAT(bad_mount.err,
              HasSubstr("--camera-mount '1,2,3': expected x,y,z,qx,qy,qz,qw (7 numbers)"));
  const auto both = Run("footage '" + bag_path +
                        "' --image-topic /cam/image_raw --tag-size 0.2 "
                        "--camera-pose-topic /odom --camera-poses '" +
                        (dir_ / "poses.csv").string() + "' --out '" + (dir_ / "n").string() + "'");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err,
              HasSubstr("--camera-poses and --camera-pose-topic both give the camera's poses"));
  const auto files_topic =
      Run("footage '" + (dir_ / "orbit").string() + "' --camera '" + calib.string() +
          "' --tag-size 0.2 --camera-pose-topic /odom "
          "--out '" +
          (dir_ / "n").string() + "'");
  EXPECT_EQ(files_topic.exit_code, 2);
  EXPECT_THAT(files_topic.err, HasSubstr("--camera-pose-topic '/odom': INPUT '"));
  EXPECT_THAT(files_topic.err, HasSubstr("orbit' is not a ROS 2 bag"));
}

// Two recordings of the same walk from two cameras, each with its poses, fused in one tracker:
// both place the target at the same world position, each sees it at its own relative facing.
TEST_F(FootageCliTest, TwoRecordingsAreFusedInOneWorld) {
  sim::Renderer renderer{CameraIntrinsics{}};
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-10, -10, 10, 10);
  TargetBody body;
  body.tags.push_back(TagSpec{7, Face::kFront, kTagSize, 1.0});
  scene.targets.push_back(sim::RenderTarget{1, Eigen::Isometry3d::Identity(), body});
  const double bearings[2] = {-25.0 * kRadPerDeg, 30.0 * kRadPerDeg};  // from the target
  std::vector<Eigen::Isometry3d> X_WT(kFrames);
  Vector2 p_WC[2];
  for (int c = 0; c < 2; ++c) {
    const Pose2 base{2.2 * std::cos(bearings[c]), 2.2 * std::sin(bearings[c]), bearings[c] + M_PI};
    const Eigen::Isometry3d X_WC = CameraPose(base, 0.0, 1.0);
    p_WC[c] = X_WC.translation().head<2>();
    const fs::path folder = dir_ / ("cam" + std::to_string(c));
    fs::create_directories(folder);
    for (int k = 0; k < kFrames; ++k) {
      const Pose2 X_WG{0.02 * k, 0.0, 0.01 * k};  // walking slowly, turning a little
      scene.targets[0].X_WG = TargetPose(X_WG);
      X_WT[k] = TargetPose(X_WG) * TagPoseInTarget(body, body.tags[0]);
      char name[64];
      std::snprintf(name, sizeof(name), "img_%04d.png", k);
      cv::imwrite((folder / name).string(), renderer.Render(scene, X_WC));
    }
    const Eigen::Quaterniond q(X_WC.linear());
    std::ofstream poses(dir_ / ("poses" + std::to_string(c) + ".csv"));
    poses << "time_s,x,y,z,qw,qx,qy,qz\n";
    for (double t : {0.0, 100.0}) {
      poses << t << "," << FormatNumber(X_WC.translation().x(), 12) << ","
            << FormatNumber(X_WC.translation().y(), 12) << ","
            << FormatNumber(X_WC.translation().z(), 12) << "," << FormatNumber(q.w(), 12) << ","
            << FormatNumber(q.x(), 12) << "," << FormatNumber(q.y(), 12) << ","
            << FormatNumber(q.z(), 12) << "\n";
    }
  }
  const fs::path calib = WriteCalibration();
  const std::string inputs = "footage '" + (dir_ / "cam0").string() + "' '" +
                             (dir_ / "cam1").string() + "' --camera '" + calib.string() +
                             "' --tag-size 0.2 --out '" + (dir_ / "o").string() + "'";
  const auto r = Run(inputs + " --camera-poses '" + (dir_ / "poses0.csv").string() +
                     "' --camera-poses '" + (dir_ / "poses1.csv").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("24 frames (24 processed, 0 skipped)"));
  const auto targets = ReadCsv(dir_ / "o/targets.csv");
  ASSERT_EQ(targets.size(), 24u);
  int per_camera[2] = {0, 0};
  double worst = 0.0;
  for (const auto& row : targets) {
    const int c = std::stoi(row.at("camera"));
    const int k = std::stoi(row.at("frame"));
    ++per_camera[c];
    const Vector2 p(std::stod(row.at("world_x")), std::stod(row.at("world_y")));
    worst = std::max(worst, (p - X_WT[k].translation().head<2>()).norm());
    // Relative facing: the target's facing (0.01 k) against its bearing to that camera.
    const Vector2 to_camera = p_WC[c] - X_WT[k].translation().head<2>();
    const double want = WrapAngle(0.01 * k - std::atan2(to_camera.y(), to_camera.x()));
    const double relative = std::stod(row.at("facing_rel_deg")) * kRadPerDeg;
    EXPECT_NEAR(relative, want, 1.5 * kRadPerDeg) << "camera " << c << " frame " << k;
    // One track fed by both cameras: its facing, seen from either, is the target's.
    ASSERT_FALSE(row.at("facing_rel_tracked_deg").empty());
    EXPECT_NEAR(std::stod(row.at("facing_rel_tracked_deg")) * kRadPerDeg, want, 3.0 * kRadPerDeg)
        << "camera " << c << " frame " << k;
  }
  EXPECT_EQ(per_camera[0], kFrames);
  EXPECT_EQ(per_camera[1], kFrames);
  EXPECT_LT(worst, 0.02);  // m
  const auto summary = nlohmann::json::parse(test::Slurp(dir_ / "o/summary.json"));
  EXPECT_EQ(summary["inputs"].size(), 2u);

  const auto no_poses = Run(inputs);
  EXPECT_EQ(no_poses.exit_code, 2);
  EXPECT_THAT(no_poses.err, HasSubstr("2 inputs need --camera-poses for each"));
  const auto three = Run(inputs + " --camera '" + calib.string() + "' --camera '" + calib.string() +
                         "' --camera-poses '" + (dir_ / "poses0.csv").string() +
                         "' --camera-poses '" + (dir_ / "poses1.csv").string() + "'");
  EXPECT_EQ(three.exit_code, 2);
  EXPECT_THAT(three.err, HasSubstr("3 --camera for 2 inputs"));
}

// ---- Live sources

// A GStreamer pipeline that plays the rendered frames from files, as a camera would deliver
// them: the frames that arrive while one is processed are dropped and counted, none lost.
TEST_F(FootageCliTest, LivePipelinesDropAndCountWhatProcessingMisses) {
  WriteFrames(dir_ / "frames");
  const fs::path calib = WriteCalibration();
  const std::string pipeline = "multifilesrc location=" + (dir_ / "frames").string() +
                               "/img_%04d.png caps=image/png,framerate=30/1 ! pngdec ! "
                               "videoconvert ! appsink";
  const auto r = Run("footage '" + pipeline + "' --camera '" + calib.string() +
                     "' --tag-size 0.2 --out '" + (dir_ / "live").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(test::Slurp(dir_ / "live/summary.json"));
  EXPECT_TRUE(summary["live"].get<bool>());
  const long processed = summary["processed"].get<long>();
  const long dropped = summary["dropped"].get<long>();
  EXPECT_GE(processed, 1);
  EXPECT_EQ(processed + dropped, kFrames);  // every frame delivered is either processed or counted
  EXPECT_THAT(r.out, HasSubstr(std::to_string(dropped) + " live frames dropped"));
  const auto rows = ReadCsv(dir_ / "live/detections.csv");
  EXPECT_EQ(static_cast<long>(rows.size()), processed);  // the tag in every processed frame
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GT(std::stod(rows[i].at("time_s")), std::stod(rows[i - 1].at("time_s")));  // arrival
  }

  // Ctrl-C on a source that never ends: the frames so far are written, exit 130.
  const std::string looping = "multifilesrc location=" + (dir_ / "frames").string() +
                              "/img_%04d.png loop=true caps=image/png,framerate=30/1 ! pngdec ! "
                              "videoconvert ! appsink";
  const fs::path out = dir_ / "forever";
  const auto stopped = RunInterrupted("footage '" + looping + "' --camera '" + calib.string() +
                                          "' --tag-size 0.2 --out '" + out.string() + "'",
                                      out, "detections.csv", "INT");
  EXPECT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_TRUE(nlohmann::json::parse(test::Slurp(out / "summary.json"))["interrupted"].get<bool>());

  const auto no_camera = Run("footage /dev/video97 --camera '" + calib.string() +
                             "' --tag-size 0.2 --out '" + (dir_ / "v").string() + "'");
  EXPECT_EQ(no_camera.exit_code, 2);
  EXPECT_THAT(no_camera.err, HasSubstr("INPUT '/dev/video97' cannot be opened as a V4L2 camera"));
  EXPECT_EQ(std::count(no_camera.err.begin(), no_camera.err.end(), '\n'), 1) << no_camera.err;
  const auto bad_pipeline = Run("footage 'nosuchsrc ! appsink' --camera '" + calib.string() +
                                "' --tag-size 0.2 --out '" + (dir_ / "v").string() + "'");
  EXPECT_EQ(bad_pipeline.exit_code, 2);
  EXPECT_THAT(bad_pipeline.err, HasSubstr("cannot be opened as a GStreamer pipeline"));
  EXPECT_EQ(std::count(bad_pipeline.err.begin(), bad_pipeline.err.end(), '\n'), 1)
      << bad_pipeline.err;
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
