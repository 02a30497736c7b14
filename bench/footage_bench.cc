// Footage input speed: the frames `vantage footage` reads, through its own FrameSource, from a
// folder of PNG files against the same frames in ROS 2 bags (sqlite3 with raw mono8 images, MCAP
// with zstd and lz4 chunks of raw images, MCAP with PNG-compressed images), each frame decoded
// and turned to grey as footage does. 60 frames of the benchmarks' hallway (640 x 480) rendered
// by vantage's renderer. Goal: bags read at least as fast as the PNG files, in the same run.
//
// Run with --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true on a shared
// machine; the ratios to the PNG folder are printed at the end.

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <zstd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_scene.h"
#include "frame_source.h"
#include "support/rosbag_writer.h"
#include "vantage/core/frames.h"
#include "vantage/io/ros_messages.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 60;
constexpr std::int64_t kStart = 1'700'000'000'000'000'000;  // ns
constexpr std::int64_t kPeriod = 33'333'333;                // ns, 30 Hz

const fs::path& Folder() {
  static const fs::path folder =
      fs::temp_directory_path() / ("vantage_footage_bench_" + std::to_string(::getpid()));
  return folder;
}

std::vector<cv::Mat> RenderFrames() {
  sim::Renderer renderer{CameraIntrinsics{}};
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{1.8, 2.5, -M_PI / 2}, 0.0, 1.0);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < kFrames; ++i) {
    sim::RenderScene scene;
    scene.region = bench::HallwayRegion();
    scene.targets.push_back(
        {1, TargetPose(Pose2{0.8 + i / 30.0, 0.3, M_PI / 2 - 0.2}), bench::Person().body});
    scene.targets.push_back(
        {2, TargetPose(Pose2{3.1 - i / 30.0, -0.2, M_PI / 2 + 0.4}), bench::Cart().body});
    frames.push_back(renderer.Render(scene, X_WC));
  }
  return frames;
}

std::vector<std::uint8_t> RawMessage(const cv::Mat& grey, int i) {
  RosImage image;
  image.header.stamp = {1'700'000'000, static_cast<std::uint32_t>(i * kPeriod)};
  image.height = static_cast<std::uint32_t>(grey.rows);
  image.width = static_cast<std::uint32_t>(grey.cols);
  image.encoding = "mono8";
  image.step = static_cast<std::uint32_t>(grey.cols);
  image.data.assign(grey.data, grey.data + grey.total());
  return test::EncodeImage(image);
}

// The same PNG bytes go into the files and the bag, so both decode the same stream.
std::vector<std::uint8_t> PngMessage(const std::vector<std::uint8_t>& png, int i) {
  RosCompressedImage image;
  image.header.stamp = {1'700'000'000, static_cast<std::uint32_t>(i * kPeriod)};
  image.format = "png";
  image.data = png;
  return test::EncodeCompressedImage(image);
}

// zstd as rosbag2's compressor writes it (ZSTD_compress at the library's default level).
std::vector<std::uint8_t> Zstd(const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(data.size()));
  out.resize(ZSTD_compress(out.data(), out.size(), data.data(), data.size(), ZSTD_CLEVEL_DEFAULT));
  return out;
}

std::vector<std::uint8_t> Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The inputs, written once: name -> path.
const std::map<std::string, std::string>& Inputs() {
  static const std::map<std::string, std::string> inputs = [] {
    const std::vector<cv::Mat> frames = RenderFrames();
    fs::create_directories(Folder() / "png");
    std::vector<std::vector<std::uint8_t>> pngs(kFrames);
    for (int i = 0; i < kFrames; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "img_%04d.png", i);
      cv::imencode(".png", frames[i], pngs[i]);
      std::ofstream((Folder() / "png" / name).string(), std::ios::binary)
          .write(reinterpret_cast<const char*>(pngs[i].data()),
                 static_cast<std::streamsize>(pngs[i].size()));
    }
    {
      test::SqliteBagWriter bag((Folder() / "raw.db3").string());
      const int topic = bag.AddTopic("/cam/image_raw", "sensor_msgs/msg/Image");
      for (int i = 0; i < kFrames; ++i)
        bag.Write(topic, kStart + i * kPeriod, RawMessage(frames[i], i));
    }
    // rosbag2's own compression of the same sqlite3 bag: each payload, or the whole file.
    fs::create_directories(Folder() / "message_zstd");
    {
      test::SqliteBagWriter bag((Folder() / "message_zstd" / "raw.db3").string());
      const int topic = bag.AddTopic("/cam/image_raw", "sensor_msgs/msg/Image");
      for (int i = 0; i < kFrames; ++i)
        bag.Write(topic, kStart + i * kPeriod, Zstd(RawMessage(frames[i], i)));
    }
    test::WriteBagMetadata(Folder() / "message_zstd", "sqlite3", {"raw.db3"}, "zstd", "MESSAGE");
    fs::create_directories(Folder() / "file_zstd");
    {
      const std::vector<std::uint8_t> z = Zstd(Slurp(Folder() / "raw.db3"));
      std::ofstream(Folder() / "file_zstd" / "raw.db3.zstd", std::ios::binary)
          .write(reinterpret_cast<const char*>(z.data()), static_cast<std::streamsize>(z.size()));
    }
    test::WriteBagMetadata(Folder() / "file_zstd", "sqlite3", {"raw.db3.zstd"}, "zstd", "FILE");
    for (const std::string compression : {"zstd", "lz4", "png"}) {
      const bool png = compression == "png";
      test::McapWriter bag((Folder() / (compression + ".mcap")).string(),
                           png ? "zstd" : compression, 8, test::McapSummary::kComplete);
      const std::uint16_t channel = bag.AddChannel(
          "/cam/image_raw", png ? "sensor_msgs/msg/CompressedImage" : "sensor_msgs/msg/Image");
      for (int i = 0; i < kFrames; ++i) {
        bag.Write(channel, kStart + i * kPeriod,
                  png ? PngMessage(pngs[i], i) : RawMessage(frames[i], i));
      }
      bag.Close();
    }
    return std::map<std::string, std::string>{
        {"png_folder", (Folder() / "png").string()},
        {"sqlite3_raw", (Folder() / "raw.db3").string()},
        {"sqlite3_message_zstd_raw", (Folder() / "message_zstd").string()},
        {"sqlite3_file_zstd_raw", (Folder() / "file_zstd").string()},
        {"mcap_zstd_raw", (Folder() / "zstd.mcap").string()},
        {"mcap_lz4_raw", (Folder() / "lz4.mcap").string()},
        {"mcap_png", (Folder() / "png.mcap").string()}};
  }();
  return inputs;
}

// Every frame of `input` through FrameSource, to grey as footage does.
void ReadAll(benchmark::State& state, const std::string& name) {
  const std::string path = Inputs().at(name);
  long pixels = 0;
  for (auto _ : state) {
    cli::FrameSource source(path, "");
    int frames = 0;
    while (std::optional<cli::SourceFrame> frame = source.Next()) {
      cv::Mat grey = frame->image;
      if (grey.channels() != 1) cv::cvtColor(frame->image, grey, cv::COLOR_BGR2GRAY);
      pixels += grey.rows;
      ++frames;
    }
    if (frames != kFrames) state.SkipWithError("wrong frame count");
  }
  benchmark::DoNotOptimize(pixels);
  state.counters["ms_per_frame"] = benchmark::Counter(
      kFrames / 1e3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(ReadAll, png_folder, "png_folder")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(ReadAll, sqlite3_raw, "sqlite3_raw")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(ReadAll, sqlite3_message_zstd_raw, "sqlite3_message_zstd_raw")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(ReadAll, sqlite3_file_zstd_raw, "sqlite3_file_zstd_raw")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(ReadAll, mcap_zstd_raw, "mcap_zstd_raw")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(ReadAll, mcap_lz4_raw, "mcap_lz4_raw")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(ReadAll, mcap_png, "mcap_png")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  if (!std::getenv("KEEP")) std::filesystem::remove_all(vantage::Folder(), ec);
  return 0;
}
