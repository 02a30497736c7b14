// The CLI against a hostile user: one table of malformed files, hostile patterns and flags out of
// range across every command. Each must end within a time bound with exit 2 and one report on
// stderr: a "vantage: error: ..." line naming the flag, or the file (and line and key), with its
// value, plus the indented problem lines of that file when there are several; no C++ condition,
// type name, library log line or crash text.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/cli_runner.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string ReadText(const fs::path& path) { return test::Slurp(path); }

// `text` with its first `from` replaced by `to` (the case fails loudly when `from` is missing).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The CRC-32 of PNG chunks (ISO 3309, as zlib's crc32).
std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

std::string BigEndian(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A PNG whose header claims `side` x `side` pixels and holds none of them.
std::string PngClaiming(std::uint32_t side) {
  const std::string ihdr =
      "IHDR" + BigEndian(side) + BigEndian(side) + std::string("\x08\x00\x00\x00\x00", 5);
  const std::string iend = "IEND";
  return std::string("\x89PNG\r\n\x1a\n", 8) + BigEndian(13) + ihdr + BigEndian(Crc32(ihdr)) +
         BigEndian(0) + iend + BigEndian(Crc32(iend));
}

class RobustnessCliTest : public test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    const fs::path data = fs::path(VANTAGE_SOURCE_DIR) / "data";
    scenario_ = ReadText(data / "scenarios/paper_fig4.yaml");
    state_ = ReadText(data / "schedule/paper_fig5_start.json");
    calibration_ = (fs::path(VANTAGE_SOURCE_DIR) / "tests/data/calibration/opencv_camera.yaml");
  }

  // Writes `text` at dir_/name and returns the path, quoted for the shell.
  std::string File(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return "'" + path.string() + "'";
  }
  std::string Scenario(const std::string& name, const std::string& from,
                       const std::string& to) const {
    return File(name, Replaced(scenario_, from, to));
  }
  // A folder of frames, each `bytes`, for footage.
  std::string Frames(const std::string& name, const std::vector<std::string>& bytes) const {
    for (size_t i = 0; i < bytes.size(); ++i)
      File(name + "/f_" + std::to_string(i) + ".png", bytes[i]);
    return "'" + (dir_ / name).string() + "'";
  }
  std::string Footage(const std::string& input) const {
    return "footage " + input + " --camera '" + calibration_.string() + "' --tag-size 0.2";
  }

  // `args` with an --out into the test's folder for the commands that write one.
  std::string WithOut(const std::string& args) const {
    if (args.find(" --out ") != std::string::npos) return args;
    if (args.rfind("render ", 0) == 0) return args + " --out '" + (dir_ / "o.png").string() + "'";
    for (const char* command : {"footage ", "simulate ", "eval-facing"}) {
      if (args.rfind(command, 0) == 0) return args + " --out '" + (dir_ / "o").string() + "'";
    }
    return args;
  }

  // Each case within 60 s, with one report of the shape ExpectOneReport checks.
  template <typename Cases>
  void RunCases(const Cases& cases) const {
    for (const auto& c : cases) {
      SCOPED_TRACE(c.args.substr(0, 160));
      ExpectOneReport(RunWithin(60, WithOut(c.args)), c);
    }
  }

  std::string scenario_, state_;
  fs::path calibration_;
};

struct Case {
  std::string args;  // after "vantage"
  std::string says;  // a part of the report: the flag or key and the value
};

// What the shape of a bad-input report is, whatever the command.
void ExpectOneReport(const test::CliResult& r, const Case& c) {
  EXPECT_EQ(r.exit_code, 2) << r.err;  // 124: the 60 s bound was hit
  std::vector<std::string> lines;
  std::stringstream err(r.err);
  for (std::string line; std::getline(err, line);) lines.push_back(line);
  ASSERT_FALSE(lines.empty());
  int reports = 0;
  for (const std::string& line : lines) {
    if (line.rfind("vantage: error: ", 0) == 0) {
      ++reports;
    } else {
      // The problems of a file, indented under its line; footage's skipped frames, one a line.
      const bool problem = line.rfind("  ", 0) == 0;
      const bool frame = line.rfind("vantage footage: frame ", 0) == 0;
      EXPECT_TRUE(problem || frame) << "stray line: " << line;
    }
    for (const char* noise : {"(requires", "std::", "what()", "terminate", "Assertion", "@ 0x",
                              "WRN:", "cv::", "YAML::", "Segmentation", "Aborted", "bad_alloc"})
      EXPECT_THAT(line, ::testing::Not(HasSubstr(noise)));
  }
  EXPECT_EQ(reports, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(c.says));
}

TEST_F(RobustnessCliTest, HostileScenariosExitTwoNamingTheKey) {
  std::string polygon = "boundary: [";
  for (int i = 0; i < 100000; ++i)
    polygon += (i ? "," : "") + std::string("[") + std::to_string(8.0 * std::cos(i * 6.283e-5)) +
               "," + std::to_string(8.0 * std::sin(i * 6.283e-5)) + "]";
  polygon += "]";
  std::string crowd = "targets:\n";
  for (int i = 1; i <= 2000; ++i)
    crowd += "  - {id: " + std::to_string(i) +
             ", trajectory: {type: constant_velocity, start: [0, 0], velocity: [0, 0]}}\n";
  const std::string box = "boundary: [[-8, -4], [8, -4], [8, 12], [-8, 12]]";
  fs::create_directories(dir_ / "a_folder.yaml");
  const std::vector<Case> cases = {
      {"render --topdown " + Scenario("poly.yaml", box, polygon),
       "region: has 100000 vertices, at most 512"},
      {"simulate " + Scenario("crowd.yaml", "targets:\n", crowd + "old_targets:\n"), "targets"},
      {"simulate " + Scenario("sigma.yaml", "sigma: 0.4 ", "sigma: 1e-308 "),
       "parameters.sigma: must be in [0.01, 100] m, got 1e-308"},
      {"simulate " + Scenario("rate.yaml", "\n  rate: 30.0 ", "\n  rate: 1e9 "),
       "parameters.rate: must be in [1, 1000] Hz, got 1e9"},
      {"simulate " + Scenario("slow.yaml", "\n  rate: 30.0 ", "\n  rate: 1e-300 "),
       "parameters.rate"},
      {"simulate " + Scenario("fps.yaml", "frame_rate: 30.0 ", "frame_rate: 1e9 "),
       "camera.frame_rate"},
      {"simulate " + Scenario("slowfps.yaml", "frame_rate: 30.0 ", "frame_rate: 1e-300 "),
       "camera.frame_rate"},
      {"simulate " + Scenario("period.yaml", "period: 0.25 ", "period: 1e-9 "),
       "parameters.period"},
      {"render --robot 1 " + Scenario("wide.yaml", "width: 640", "width: 100000"), "camera.width"},
      {"simulate " +
           Scenario("huge.yaml", "width: 640\n  height: 480", "width: 100000\n  height: 100000"),
       "camera.width"},
      {"simulate " + Scenario("hex.yaml", "d_opt: 2.0 ", "d_opt: 0x2 "),
       "parameters.d_opt: expected a number, got '0x2'"},
      {"simulate " + Scenario("dup.yaml", "d_opt: 2.0 ", "d_opt: 2.0\n  d_opt: 3.0 "),
       "parameters.d_opt: duplicate key"},
      {"simulate " + Scenario("listkey.yaml", "d_opt: 2.0 ", "[d_opt]: 2.0 "),
       "expected a plain key"},
      {"simulate " + Scenario("typo.yaml", "d_opt: 2.0 ", "d_optimal: 2.0 "),
       "parameters.d_optimal: unknown key"},
      {"render --robot 1 --time 1 " +
           Scenario("blur.yaml", "parameters:\n",
                    "degradations: {defocus_sigma_px: 5000}\nparameters:\n"),
       "defocus_sigma_px"},
      {"simulate " + Scenario("far.yaml", "[-8, 12]]", "[-8, 1e300]]"),
       "region.boundary[3]: each value must be within +-1e+06"},
      {"simulate " + Scenario("fast.yaml", "velocity: [0.2701511529340699,", "velocity: [1e300,"),
       "targets[0].trajectory.velocity: each value must be within +-100"},
      {"simulate " + Scenario("long.yaml", "length: 0.3", "length: 1e300"),
       "targets[0].body.length: must be in [0.001, 100] m"},
      {"simulate " + Scenario("speed.yaml", "max_speed: 0.6 ", "max_speed: 1e300 "),
       "robots[0].max_speed: must be in (0, 100] m/s"},
      {"simulate " + Scenario("mount.yaml", "mount_height: 0.5 ", "mount_height: 1e-300 "),
       "robots[0].mount_height"},
      {"simulate " + Scenario("focal.yaml", "fx: 600.0", "fx: 1e300"), "camera.fx"},
      {"simulate " + File("binary.yaml", std::string("\x00\xff\xfe garbage", 11)), "binary.yaml"},
      {"simulate " + File("empty.yaml", ""), "empty.yaml"},
      {"simulate '" + (dir_ / "a_folder.yaml").string() + "'", "is a folder, not a file"},
      {"simulate '" + (dir_ / "missing.yaml").string() + "'", "missing.yaml"},
  };
  RunCases(cases);
}

TEST_F(RobustnessCliTest, HostileFootageAndCalibrationsExitTwo) {
  const cv::Mat small(240, 320, CV_8UC1, cv::Scalar(128));
  std::vector<unsigned char> png;
  cv::imencode(".png", small, png);
  const std::string small_png(png.begin(), png.end());
  const std::string calibration = ReadText(calibration_);
  std::string bomb = "<?xml version=\"1.0\"?>\n<!DOCTYPE root [<!ENTITY a \"aaaaaaaaaa\">";
  for (int k = 1; k < 9; ++k)
    bomb += "<!ENTITY " + std::string(1, 'a' + k) + " \"" + [&] {
      std::string x;
      for (int j = 0; j < 10; ++j) x += "&" + std::string(1, 'a' + k - 1) + ";";
      return x;
    }() + "\">";
  bomb += "]>\n<root><camera><name>&i;</name></camera></root>\n";
  const std::string frames = "'" + (dir_ / "frames").string() + "/f_%d.png'";
  Frames("frames", {small_png});
  const std::vector<Case> cases = {
      {Footage("'" + (dir_ / "frames").string() + "/%s%s%s%s.png'"), "INPUT"},
      {Footage("'" + (dir_ / "frames").string() + "/img_%n%04d.png'"), "INPUT"},
      {Footage("'" + (dir_ / "frames").string() + "/good%%.png'"), "INPUT"},
      {Footage(Frames("empty", {"", ""})), "could be used"},
      {Footage(Frames("text", {"this is not an image\n"})), "could be used"},
      {Footage(Frames("claims", {PngClaiming(100000)})), "could be used"},
      {Footage(Frames("sized", {small_png})), "could be used"},  // 320x240 against 640x480
      {Footage(File("broken.mp4", std::string("\0\0\0\x18"
                                              "ftypisom",
                                              12) +
                                      std::string(4000, 'x'))),
       "broken.mp4"},
      {Footage(frames) + " --limit -5", "--limit"},
      {Footage(frames) + " --limit 0x10", "--limit"},
      {Footage(frames) + " --fps nan", "--fps"},
      {"footage " + frames + " --camera " + File("bomb.xml", bomb) + " --tag-size 0.2", "bomb.xml"},
      {"footage " + frames + " --camera " +
           File("dup.yaml",
                Replaced(calibration, "image_width: 640", "image_width: 640\nimage_width: 320")) +
           " --tag-size 0.2",
       "dup.yaml"},
      {"footage " + frames + " --camera " +
           File("hex.yaml", Replaced(calibration, "image_width: 640", "image_width: 0x280")) +
           " --tag-size 0.2",
       "hex.yaml"},
      {"footage " + frames + " --camera '" + dir_.string() + "' --tag-size 0.2", "is a folder"},
  };
  RunCases(cases);
}

TEST_F(RobustnessCliTest, FlagsOutOfRangeAndHostileStatesExitTwo) {
  const std::string fig4 =
      "'" + (fs::path(VANTAGE_SOURCE_DIR) / "data/scenarios/paper_fig4.yaml").string() + "'";
  std::string crowd_state = state_;
  {
    std::string targets = "\"targets\": [";
    for (int i = 1; i <= 100000; ++i)
      targets += (i > 1 ? "," : "") + std::string("{\"id\": ") + std::to_string(i) +
                 ", \"pose\": {\"x\": 0, \"y\": 0, \"phi\": 0}}";
    crowd_state = Replaced(state_, "\"targets\": [", targets + ",");
  }
  const std::vector<Case> cases = {
      {"placement --target 0x10,0,0", "--target"},
      {"placement --target 0,0", "--target"},
      {"placement --target 0,0,0 --d-opt nan", "--d-opt"},
      {"render --topdown " + fig4 + " --heatmap-step 0", "--heatmap-step"},
      {"render --topdown " + fig4 + " --heatmap-step -1", "--heatmap-step"},
      {"render --topdown " + fig4 + " --heatmap-step nan", "--heatmap-step"},
      {"render --robot 9 " + fig4, "9"},
      {"render --robot 1 " + fig4 + " --out '" + (dir_ / "view").string() + "'",
       "is not an image format (use .png or .jpg)"},
      {"simulate " + fig4 + " --threads 100000", "--threads"},
      {"simulate " + fig4 + " --duration -1", "--duration"},
      {"simulate " + fig4 + " --policy fastest", "--policy: fastest"},
      {"simulate --batch " + File("batch.yaml", "runs:\n  - {[a]: 1, scenario: x.yaml}\n"),
       "batch.yaml:2: runs[0]: expected a plain key"},
      {"simulate --batch " + File("nobatch.yaml", "runs: []\n"), "nobatch.yaml"},
      {"eval-facing --distances nan", "--distances"},
      {"eval-facing --frames 0x10", "--frames"},
      {"schedule " + File("crowd.json", crowd_state), "crowd.json"},
      {"schedule " + File("hex.json", Replaced(state_, "\"d_opt\": 2.0", "\"d_opt\": 0x2")),
       "hex.json"},
      {"schedule " + File("truncated.json", state_.substr(0, state_.size() / 2)), "truncated.json"},
      {"schedule '" + dir_.string() + "'", "is a folder"},
  };
  RunCases(cases);
}

}  // namespace
}  // namespace vantage
