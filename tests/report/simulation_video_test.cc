// The video of `vantage simulate`: pixels of the top-down view at known world points, the frame
// layout with 0, 1 and 3 cameras, and the MP4 sink's atomic write (read back with
// cv::VideoCapture). Also renders an example hallway frame to /tmp for a look, and times a frame.

#include "vantage/report/simulation_video.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "support/input_error.h"
#include "vantage/core/geometry.h"

namespace vantage::report {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// The documented W -> pixel mapping of DrawTopDown, computed independently of the drawing.
cv::Point ExpectedPixel(const Box2& box, int width, int height, const Vector2& p) {
  const double area_w = width - 2.0 * kTopDownMarginPx;
  const double area_h = height - kTopDownMarginPx - kTopDownTopMarginPx;
  const double s = std::min(area_w / box.width(), area_h / box.height());
  const double col = kTopDownMarginPx + (area_w - s * box.width()) / 2 + s * (p.x() - box.min.x());
  const double row =
      kTopDownTopMarginPx + (area_h - s * box.height()) / 2 + s * (box.max.y() - p.y());
  return {static_cast<int>(std::lround(col)), static_cast<int>(std::lround(row))};
}

cv::Vec3b At(const cv::Mat& image, cv::Point p) { return image.at<cv::Vec3b>(p.y, p.x); }

// BGR colour classes, with room for anti-aliasing at the edges of shapes.
bool IsRed(cv::Vec3b c) { return c[2] > 180 && c[1] < 90 && c[0] < 90; }
bool IsBlue(cv::Vec3b c) { return c[0] > 150 && c[0] > c[2] + 100 && c[0] > c[1] + 60; }
bool IsGrey(cv::Vec3b c) {
  return std::abs(c[0] - c[1]) < 8 && std::abs(c[1] - c[2]) < 8 && c[0] > 100 && c[0] < 220;
}
bool IsOrange(cv::Vec3b c) { return c[2] > 200 && c[1] > 90 && c[1] < 190 && c[0] < 80; }

// [0, 10] x [0, 5] in 400 x 300 px: s = 37.6 px/m, x = 2.5 and y = 2.5 land on whole pixels.
constexpr int kW = 400, kH = 300;
const Box2 kBox{{0.0, 0.0}, {10.0, 5.0}};

TopDownScene BoxScene() {
  TopDownScene scene;
  scene.region = MakeBoxRegion(0.0, 0.0, 10.0, 5.0);
  return scene;
}

TEST(DrawTopDownTest, SizeAndBackground) {
  const cv::Mat image = DrawTopDown(BoxScene(), kW, kH);
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.cols, kW);
  EXPECT_EQ(image.rows, kH);
  // Floor inside, white outside (below the region: it is wider than the canvas' aspect).
  EXPECT_EQ(At(image, ExpectedPixel(kBox, kW, kH, {5.0, 2.5})), cv::Vec3b(232, 232, 232));
  EXPECT_EQ(At(image, {kW / 2, kH - 3}), cv::Vec3b(255, 255, 255));
  // The boundary wall at y = 0 is black.
  const cv::Vec3b wall = At(image, ExpectedPixel(kBox, kW, kH, {5.0, 0.0}));
  EXPECT_LT(wall[0] + wall[1] + wall[2], 150) << wall;
}

TEST(DrawTopDownTest, TargetIsRedAtItsPointWithOrangeEstimate) {
  TopDownScene scene = BoxScene();
  TopDownTarget target;
  target.id = 1;
  target.pose = {2.5, 2.5, M_PI / 2};  // facing +y: the arrow goes up the screen
  target.estimate = Pose2{7.5, 2.5, 0.0};
  scene.targets.push_back(target);
  const cv::Mat image = DrawTopDown(scene, kW, kH);
  const cv::Point dot = ExpectedPixel(kBox, kW, kH, {2.5, 2.5});
  EXPECT_EQ(dot, cv::Point(106, 159));
  EXPECT_TRUE(IsRed(At(image, dot))) << At(image, dot);
  EXPECT_TRUE(IsRed(At(image, dot + cv::Point(0, -14)))) << "arrow up";
  EXPECT_FALSE(IsRed(At(image, dot + cv::Point(0, 14)))) << "no arrow down";
  // The estimate is a hollow ring (radius dot + 2 = 6.5 px here) with the floor inside it.
  const cv::Point estimate = ExpectedPixel(kBox, kW, kH, {7.5, 2.5});
  EXPECT_TRUE(IsOrange(At(image, estimate + cv::Point(-6, 0)))) << At(image, estimate);
  EXPECT_TRUE(IsOrange(At(image, estimate + cv::Point(0, 6)))) << At(image, estimate);
  EXPECT_EQ(At(image, estimate + cv::Point(-2, 2)), cv::Vec3b(232, 232, 232));
}

TEST(DrawTopDownTest, ActiveRobotBlueWithWedgeInactiveGreyWithout) {
  TopDownScene scene = BoxScene();
  TopDownRobot inactive{1, {2.5, 2.5}, -M_PI / 2, 1.0, false, {}};
  TopDownRobot active{2, {7.5, 2.5}, -M_PI / 2, 1.0, true, {}};
  scene.robots = {inactive, active};
  const cv::Mat image = DrawTopDown(scene, kW, kH);
  // The centre pixel is under the view-direction tick; look beside it, inside the square.
  const cv::Point left_of_centre(-3, -2);
  const cv::Point grey = ExpectedPixel(kBox, kW, kH, inactive.position) + left_of_centre;
  const cv::Point blue = ExpectedPixel(kBox, kW, kH, active.position) + left_of_centre;
  EXPECT_TRUE(IsGrey(At(image, grey))) << At(image, grey);
  EXPECT_TRUE(IsBlue(At(image, blue))) << At(image, blue);
  // 1.5 m along the view direction: tinted inside the active wedge, plain floor for the other.
  const cv::Vec3b in_wedge = At(image, ExpectedPixel(kBox, kW, kH, {7.5, 1.0}));
  EXPECT_GT(in_wedge[0], in_wedge[2] + 20) << in_wedge;
  EXPECT_EQ(At(image, ExpectedPixel(kBox, kW, kH, {2.5, 1.0})), cv::Vec3b(232, 232, 232));
}

TEST(DrawTopDownTest, ObstaclesPathsAndObservationLines) {
  TopDownScene scene = BoxScene();
  scene.region = MakeRegion(
      scene.region.boundary,
      {MakeObstacle(Polygon{{{4.0, 3.5}, {6.0, 3.5}, {6.0, 4.5}, {4.0, 4.5}}}, 1.0, "pillar")});
  scene.robots = {TopDownRobot{1, {1.0, 1.0}, 0.0, 0.8, true, {7}}};
  scene.targets = {TopDownTarget{7, {9.0, 1.0, M_PI}, std::nullopt}};
  scene.paths = {{TopDownPath::Kind::kRobot, {{1.0, 4.0}, {1.0, 1.0}}},
                 {TopDownPath::Kind::kTarget, {{9.0, 4.0}, {9.0, 1.0}}}};
  const cv::Mat image = DrawTopDown(scene, kW, kH);
  EXPECT_TRUE(IsGrey(At(image, ExpectedPixel(kBox, kW, kH, {5.0, 4.0})))) << "obstacle fill";
  const cv::Vec3b robot_path = At(image, ExpectedPixel(kBox, kW, kH, {1.0, 3.0}));
  EXPECT_GT(robot_path[0], robot_path[2] + 60) << robot_path;
  const cv::Vec3b target_path = At(image, ExpectedPixel(kBox, kW, kH, {9.0, 3.0}));
  EXPECT_GT(target_path[2], target_path[0] + 60) << target_path;
  // The dashed line along y = 1 between them: some of its pixels are green, some floor.
  int green = 0, floor = 0;
  for (double x = 3.0; x < 6.0; x += 0.02) {
    const cv::Vec3b c = At(image, ExpectedPixel(kBox, kW, kH, {x, 1.0}));
    if (c[1] > c[0] + 40 && c[1] > c[2] + 40) ++green;
    if (c == cv::Vec3b(232, 232, 232)) ++floor;
  }
  EXPECT_GT(green, 20);
  EXPECT_GT(floor, 20);
}

// A range beacon is a dark triangle at its place; a wall tag a dark bar along its plate (across
// its facing), not along the facing beyond its tick.
TEST(DrawTopDownTest, LandmarksAreDrawnWhereTheyStand) {
  TopDownScene scene = BoxScene();
  const cv::Mat floor = DrawTopDown(scene, kW, kH);
  scene.landmarks = {{TopDownLandmark::Kind::kRangeBeacon, {2.5, 2.5}, 0.0},
                     {TopDownLandmark::Kind::kWallTag, {7.5, 2.5}, M_PI / 2}};
  const cv::Mat image = DrawTopDown(scene, kW, kH);
  const auto dark = [&](const Vector2& p) {
    const cv::Vec3b c = At(image, ExpectedPixel(kBox, kW, kH, p));
    return c[0] < 120 && c[1] < 120 && c[2] < 120;
  };
  EXPECT_TRUE(dark({2.5, 2.5})) << "beacon";
  EXPECT_TRUE(dark({7.5, 2.5})) << "wall tag centre";
  EXPECT_TRUE(dark({7.7, 2.5})) << "along the plate";
  EXPECT_FALSE(dark({7.5, 2.1})) << "behind the plate";
  EXPECT_EQ(At(floor, ExpectedPixel(kBox, kW, kH, {2.5, 2.5})), cv::Vec3b(232, 232, 232));
}

TEST(DrawTopDownTest, BadInput) {
  TopDownScene scene;
  EXPECT_THAT(test::InputErrorOf([&] { DrawTopDown(scene, kW, kH); }), HasSubstr("boundary"));
  EXPECT_THAT(test::InputErrorOf([&] { DrawTopDown(BoxScene(), 10, kH); }), HasSubstr("10 x 300"));
}

TEST(ComposeVideoFrameTest, SizesWithZeroOneAndThreeCameras) {
  const cv::Mat topdown(480, 960, CV_8UC3, cv::Scalar(232, 232, 232));
  const cv::Mat none = ComposeVideoFrame(topdown, {}, 480);
  EXPECT_EQ(none.type(), CV_8UC3);
  EXPECT_EQ(none.rows, 480);
  EXPECT_EQ(none.cols, 960 + 640);
  // The "no active camera" text is drawn in the empty panel.
  cv::Mat panel_grey;
  cv::cvtColor(none(cv::Rect(960, 0, 640, 480)), panel_grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(panel_grey > 100), 100);

  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(200));
  const cv::Mat one = ComposeVideoFrame(topdown, {{"R1 -> T1", grey}}, 480);
  EXPECT_EQ(one.rows, 480);
  EXPECT_EQ(one.cols % 2, 0);
  EXPECT_EQ(one.cols, 1600);
  EXPECT_EQ(one.at<cv::Vec3b>(300, 960 + 320), cv::Vec3b(200, 200, 200)) << "the camera image";
  EXPECT_EQ(one.at<cv::Vec3b>(240, 480), cv::Vec3b(232, 232, 232)) << "the top-down view";

  // Odd top-down width, a smaller height (top-down scaled), mixed types and sizes.
  const cv::Mat odd(241, 483, CV_8UC3, cv::Scalar(10, 20, 30));
  const std::vector<std::pair<std::string, cv::Mat>> three{
      {"R1 -> T1", grey},
      {"R2 -> T1 T2", cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 255))},
      {"R3", cv::Mat(720, 1280, CV_8UC1, cv::Scalar(50))}};
  const cv::Mat frame = ComposeVideoFrame(odd, three, 360);
  EXPECT_EQ(frame.rows, 360);
  EXPECT_EQ(frame.cols % 2, 0);
  EXPECT_GE(frame.cols, 722 + 480);
  EXPECT_LE(frame.cols, 722 + 480 + 1);
}

TEST(ComposeVideoFrameTest, BadInput) {
  EXPECT_THAT(test::InputErrorOf([] { ComposeVideoFrame(cv::Mat(), {}, 480); }),
              HasSubstr("top-down"));
  const cv::Mat topdown(100, 100, CV_8UC3);
  EXPECT_THAT(test::InputErrorOf([&] {
                ComposeVideoFrame(topdown, {{"R1", cv::Mat(10, 10, CV_32FC1)}}, 480);
              }),
              HasSubstr("R1"));
  EXPECT_THAT(test::InputErrorOf([&] { ComposeVideoFrame(topdown, {}, 0); }),
              HasSubstr("height is 0"));
}

// A fresh folder for one test, removed at the end.
class VideoSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vantage_video_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }
  static cv::Mat Frame(int i, cv::Size size = {320, 240}) {
    cv::Mat frame(size, CV_8UC3, cv::Scalar(40, 40, 40));
    cv::circle(frame, {20 + 25 * i, size.height / 2}, 15, cv::Scalar(0, 0, 255), cv::FILLED);
    return frame;
  }
  fs::path dir_;
};

TEST_F(VideoSinkTest, WritesAtomicallyAndReadsBack) {
  const std::string path = (dir_ / "video.mp4").string();
  VideoSink sink(path, 10.0);
  for (int i = 0; i < 9; ++i) sink.Write(Frame(i));
  sink.Write(Frame(9, {640, 480}));  // another size: resized to the first
  EXPECT_EQ(sink.frames(), 10);
  EXPECT_FALSE(fs::exists(path)) << "no file at the path before Finish";
  ASSERT_EQ(Entries().size(), 1u);
  EXPECT_EQ(Entries()[0][0], '.') << Entries()[0];
  sink.Finish();
  EXPECT_EQ(Entries(), std::vector<std::string>{"video.mp4"}) << "no temporary left";
  sink.Finish();  // a second call is a no-op

  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 320);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 240);
  int count = 0;
  cv::Mat image;
  while (capture.read(image)) {
    EXPECT_EQ(image.size(), cv::Size(320, 240));
    ++count;
  }
  EXPECT_EQ(count, 10);
}

TEST_F(VideoSinkTest, OddFirstFramePaddedToEven) {
  const std::string path = (dir_ / "odd.mp4").string();
  VideoSink sink(path, 30.0);
  for (int i = 0; i < 3; ++i) sink.Write(Frame(i, {321, 241}));
  sink.Finish();
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 322);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 242);
}

TEST_F(VideoSinkTest, DestructorWithoutFinishLeavesNothing) {
  {
    VideoSink sink((dir_ / "video.mp4").string(), 25.0);
    sink.Write(Frame(0));
    sink.Write(Frame(1));
    EXPECT_EQ(Entries().size(), 1u);
  }
  EXPECT_TRUE(Entries().empty());
}

TEST_F(VideoSinkTest, NothingWrittenMakesNoFile) {
  VideoSink sink((dir_ / "video.mp4").string(), 25.0);
  sink.Finish();
  EXPECT_TRUE(Entries().empty());
}

TEST_F(VideoSinkTest, MovedSinkKeepsItsFile) {
  const std::string path = (dir_ / "moved.mp4").string();
  VideoSink target((dir_ / "other.mp4").string(), 25.0);
  target.Write(Frame(0));
  {
    VideoSink source(path, 25.0);
    source.Write(Frame(0));
    VideoSink moved(std::move(source));
    moved.Write(Frame(1));
    target = std::move(moved);  // discards other.mp4's temporary
  }                             // the moved-from sinks remove nothing
  target.Finish();
  EXPECT_EQ(Entries(), std::vector<std::string>{"moved.mp4"});
  EXPECT_EQ(target.frames(), 2);
}

TEST_F(VideoSinkTest, BadInput) {
  const std::string path = (dir_ / "video.mp4").string();
  EXPECT_THAT(test::InputErrorOf([&] { VideoSink(path, 0.0); }), HasSubstr("fps is 0"));
  EXPECT_THAT(test::InputErrorOf([&] { VideoSink(path, 241.0); }), HasSubstr(path));
  EXPECT_THAT(test::InputErrorOf([&] { VideoSink(path, NAN); }), HasSubstr("fps is nan"));
  EXPECT_NO_THROW(VideoSink(path, 240.0));
  EXPECT_THAT(test::InputErrorOf([] { VideoSink("", 30.0); }), HasSubstr("empty"));

  const std::string missing = (dir_ / "no_such_folder" / "video.mp4").string();
  VideoSink sink(missing, 30.0);
  EXPECT_THAT(test::InputErrorOf([&] { sink.Write(Frame(0)); }), HasSubstr(missing));
  EXPECT_THAT(test::InputErrorOf([&] { sink.Write(cv::Mat()); }), HasSubstr("empty"));
  EXPECT_TRUE(Entries().empty());
}

// The paper's hallway (Fig. 6) a few seconds in: eight robots along the upper wall, two of them
// active, two targets with estimates and paths. Written for a look, and timed.
TopDownScene HallwayScene() {
  TopDownScene scene;
  scene.region = MakeRegion(
      Polygon{{{-8.0, -2.0}, {10.0, -2.0}, {10.0, 4.0}, {-8.0, 4.0}}},
      {MakeObstacle(Polygon{{{3.0, -2.0}, {4.0, -2.0}, {4.0, -1.2}, {3.0, -1.2}}}, 1.0, "bench")});
  const double fov = 2.0 * std::atan(320.0 / 600.0);
  for (int i = 0; i < 8; ++i) {
    TopDownRobot robot;
    robot.id = i + 1;
    robot.position = {-6.0 + 2.0 * i, 3.0};
    robot.view_direction = -M_PI / 2;
    robot.fov = fov;
    scene.robots.push_back(robot);
    scene.paths.push_back({TopDownPath::Kind::kRobot, {robot.position}});
  }
  // Robots 1 and 2 followed the targets for 6 s, down and to the right.
  for (int r = 0; r < 2; ++r) {
    TopDownRobot& robot = scene.robots[r];
    robot.active = true;
    for (int k = 1; k <= 120; ++k) {
      const double t = k * 0.05;
      robot.position = Vector2(-6.0 + 2.0 * r + 0.35 * t, 3.0 - 0.18 * t);
      scene.paths[r].points.push_back(robot.position);
    }
  }
  scene.robots[0].view_direction = -M_PI / 2 - 0.35;
  scene.robots[0].target_ids = {1};
  scene.robots[1].view_direction = -M_PI / 2 - 0.45;
  scene.robots[1].target_ids = {2};
  const double t = 6.0;
  scene.targets.push_back(TopDownTarget{1, {-6.0 + 0.6 * t, 0.0, 0.0}, Pose2{-2.3, 0.12, 0.15}});
  scene.targets.push_back(TopDownTarget{2, {-5.5 + 0.3 * t, 0.3, 0.0}, Pose2{-3.8, 0.2, -0.2}});
  scene.paths.push_back(
      {TopDownPath::Kind::kTarget, {{-6.0, 0.0}, scene.targets[0].pose.position()}});
  scene.paths.push_back(
      {TopDownPath::Kind::kTarget, {{-5.5, 0.3}, scene.targets[1].pose.position()}});
  scene.time = t;
  scene.title = "paper_fig6_hallway  policy paper";
  return scene;
}

TEST(SimulationVideoExample, HallwayFrameAndTiming) {
  const TopDownScene scene = HallwayScene();
  cv::Mat camera(480, 640, CV_8UC1);
  cv::randu(camera, 0, 255);
  const std::vector<std::pair<std::string, cv::Mat>> cameras{{"R1 -> T1", camera},
                                                             {"R2 -> T2", camera}};
  const cv::Mat topdown = DrawTopDown(scene, 960, 480);
  ASSERT_TRUE(cv::imwrite("/tmp/topdown_example.png", topdown));
  const cv::Mat frame = ComposeVideoFrame(topdown, cameras, 480);
  ASSERT_TRUE(cv::imwrite("/tmp/video_frame_example.png", frame));

  constexpr int kRuns = 200;
  double draw = 0.0, compose = 0.0;
  for (int i = 0; i < kRuns; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat td = DrawTopDown(scene, 960, 480);
    const auto t1 = std::chrono::steady_clock::now();
    const cv::Mat f = ComposeVideoFrame(td, cameras, 480);
    const auto t2 = std::chrono::steady_clock::now();
    draw += std::chrono::duration<double, std::milli>(t1 - t0).count();
    compose += std::chrono::duration<double, std::milli>(t2 - t1).count();
    ASSERT_EQ(f.rows, 480);
  }
  std::printf("DrawTopDown 960x480: %.3f ms, ComposeVideoFrame (2 cameras 640x480 grey): %.3f ms\n",
              draw / kRuns, compose / kRuns);
}

}  // namespace
}  // namespace vantage::report
