#include "vantage/report/plot.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/placement/evaluation.h"
#include "vantage/placement/placement.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

std::vector<unsigned char> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

uint32_t BigEndian32(const std::vector<unsigned char>& bytes, size_t at) {
  return (uint32_t{bytes[at]} << 24) | (uint32_t{bytes[at + 1]} << 16) |
         (uint32_t{bytes[at + 2]} << 8) | uint32_t{bytes[at + 3]};
}

// The checks a PNG decoder would make first: the signature, then the IHDR chunk (always first)
// with the image size. Size > 20 kB stands in for "not a blank page": a white 1000 x 800 PNG
// compresses to a few kB.
void ExpectPng(const fs::path& path, int width, int height) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::vector<unsigned char> bytes = ReadBytes(path);
  ASSERT_GE(bytes.size(), 24u);
  const std::vector<unsigned char> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::vector<unsigned char>(bytes.begin(), bytes.begin() + 8), signature);
  EXPECT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "IHDR");
  EXPECT_EQ(BigEndian32(bytes, 16), static_cast<uint32_t>(width));
  EXPECT_EQ(BigEndian32(bytes, 20), static_cast<uint32_t>(height));
  EXPECT_GT(bytes.size(), 20u * 1024u);
}

// Fig. 2 of the paper: one target at the origin facing +y, d_opt 2 m, sigma 0.4 m. Built once:
// sampling the 161 x 161 grid dominates the test time.
const HeatmapFigure& Fig2() {
  static const HeatmapFigure figure = [] {
    const std::vector<Pose2> targets = {{0.0, 0.0, M_PI / 2}};
    const EvaluationParams params;  // d_opt 2, sigma 0.4
    HeatmapFigure f;
    f.region = MakeBoxRegion(-4.0, -4.0, 4.0, 4.0);
    f.targets = targets;
    f.grid = SampleEvaluation(targets, params, f.region, {{-4.0, -4.0}, {4.0, 4.0}}, 0.05);
    f.optimum = OptimalPlacement(targets, params, f.region);
    return f;
  }();
  return figure;
}

// Fig. 3 style: two targets and an obstacle, so the obstacle, its shadow and eq. 5 are drawn.
HeatmapFigure TwoTargetsWithObstacle() {
  const std::vector<Pose2> targets = {{-1.0, 0.0, M_PI / 2}, {1.0, 0.5, 2.0}};
  const EvaluationParams params;
  HeatmapFigure figure;
  figure.region = MakeBoxRegion(-4.0, -4.0, 4.0, 4.0);
  figure.region.obstacles.push_back(
      MakeObstacle(Polygon{{{-0.5, 1.5}, {0.5, 1.5}, {0.5, 2.5}, {-0.5, 2.5}}}, 1.0, "obstacle 1"));
  figure.targets = targets;
  figure.grid = SampleEvaluation(targets, params, figure.region, {{-4.0, -4.0}, {4.0, 4.0}}, 0.05);
  figure.optimum = OptimalPlacement(targets, params, figure.region);
  return figure;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = std::string("vantage_plot_test_") + std::to_string(::getpid()) + "_" +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every file in the directory, so a test can check no temporary was left behind.
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename());
    }
    return names;
  }

  fs::path dir_;
};

TEST_F(PlotTest, WritesFig2AsPngOfTheRequestedSize) {
  const fs::path png = dir_ / "fig2.png";
  WriteHeatmapPng(Fig2(), png);
  ExpectPng(png, 1000, 800);
  EXPECT_EQ(Files(), std::vector<std::string>{"fig2.png"});
}

TEST_F(PlotTest, CanBeCalledRepeatedlyWithOtherSizes) {
  HeatmapFigure figure = Fig2();
  WriteHeatmapPng(figure, dir_ / "a.png");
  figure.width_px = 1200;
  figure.height_px = 900;
  figure.title = "Fig. 2 #1, again";  // '#' is a PLplot escape; must be drawn literally
  WriteHeatmapPng(figure, dir_ / "b.png");
  ExpectPng(dir_ / "a.png", 1000, 800);
  ExpectPng(dir_ / "b.png", 1200, 900);
}

TEST_F(PlotTest, WritesTwoTargetsWithObstacle) {
  const fs::path png = dir_ / "fig3.png";
  WriteHeatmapPng(TwoTargetsWithObstacle(), png);
  ExpectPng(png, 1000, 800);
}

TEST_F(PlotTest, OverwritesAnExistingFile) {
  const fs::path png = dir_ / "fig2.png";
  std::ofstream(png) << "stale";
  WriteHeatmapPng(Fig2(), png);
  ExpectPng(png, 1000, 800);
}

TEST_F(PlotTest, EmptyGridThrowsAndWritesNothing) {
  HeatmapFigure figure = Fig2();
  figure.grid = EvaluationGrid{};
  EXPECT_THROW(WriteHeatmapPng(figure, dir_ / "empty.png"), InputError);
  EXPECT_TRUE(Files().empty());
}

TEST_F(PlotTest, GridWithTooFewValuesThrows) {
  HeatmapFigure figure = Fig2();
  figure.grid.values.pop_back();
  EXPECT_THROW(WriteHeatmapPng(figure, dir_ / "short.png"), InputError);
}

TEST_F(PlotTest, UnwritablePathThrowsNamingThePath) {
  const std::string path = "/nonexistent_dir/x.png";
  try {
    WriteHeatmapPng(Fig2(), path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

// The temporary file can be created beside `path` but the rename onto a directory fails: the
// error names the path and the temporary is removed.
TEST_F(PlotTest, FailedRenameThrowsAndRemovesTheTemporary) {
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "child");
  try {
    WriteHeatmapPng(Fig2(), target);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Files(), std::vector<std::string>{"occupied"});
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

MapFigure Hallway() {
  MapFigure f;
  f.scene.region = MakeBoxRegion(-8, -2, 10, 4);
  f.scene.region.obstacles.push_back(
      MakeObstacle(Polygon{{{2, 1}, {3, 1}, {3, 2}, {2, 2}}}, 1.0, "obstacle 1"));
  for (int i = 0; i < 8; ++i) {
    f.scene.robots.push_back({i + 1, {-6.0 + 2 * i, 3.0}, -M_PI / 2, 0.98, i != 3, {}});
  }
  f.scene.targets = {{1, {-6, 0, 0}, std::nullopt}, {2, {-5.5, 0.3, 0}, std::nullopt}};
  f.scene.paths.push_back({TopDownPath::Kind::kTarget, {{-6, 0}, {-3, 0}, {0, 0.2}}});
  return f;
}

TEST_F(PlotTest, WritesATopDownMap) {
  const fs::path png = dir_ / "map.png";
  MapFigure figure = Hallway();
  figure.width_px = 900;
  figure.height_px = 500;
  WriteMapPng(figure, png);
  ExpectPng(png, 900, 500);
  EXPECT_EQ(Files(), std::vector<std::string>{"map.png"});
}

TEST_F(PlotTest, MapNeedsARegion) {
  MapFigure figure = Hallway();
  figure.scene.region.boundary.vertices.clear();
  try {
    WriteMapPng(figure, dir_ / "map.png");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("map region boundary has 0 vertices"));
  }
  EXPECT_TRUE(Files().empty());
}

}  // namespace
}  // namespace vantage

// ---- Line figures --------------------------------------------------------------------------

namespace vantage {
namespace {

// A decoded 8-bit RGB or RGBA PNG, non-interlaced: what pngcairo writes.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<unsigned char> data;  // rows top to bottom, `channels` bytes a pixel
  std::array<int, 3> Rgb(int x, int y) const {
    const unsigned char* p = &data[(static_cast<size_t>(y) * width + x) * channels];
    return {p[0], p[1], p[2]};
  }
};

// A minimal inflate (RFC 1951) after Mark Adler's puff.c, since plot_test links no image
// library: slow bit by bit decoding, plenty for a test image. Throws std::runtime_error on
// malformed data.
class Inflater {
 public:
  explicit Inflater(const std::vector<unsigned char>& in) : in_(in) {}

  std::vector<unsigned char> Run() {
    pos_ = 2;  // the zlib header; the Adler-32 trailer is not checked
    int last = 0;
    do {
      last = Bits(1);
      const int type = Bits(2);
      if (type == 0) {
        Stored();
      } else if (type == 1) {
        Fixed();
      } else if (type == 2) {
        Dynamic();
      } else {
        throw std::runtime_error("bad deflate block type");
      }
    } while (!last);
    return std::move(out_);
  }

 private:
  static constexpr int kMaxBits = 15;
  struct Huffman {
    std::vector<int> count = std::vector<int>(kMaxBits + 1);
    std::vector<int> symbol;
  };

  int Bits(int n) {
    while (bit_count_ < n) {
      if (pos_ >= in_.size()) throw std::runtime_error("deflate data ends early");
      bit_buffer_ |= static_cast<uint32_t>(in_[pos_++]) << bit_count_;
      bit_count_ += 8;
    }
    const int value = static_cast<int>(bit_buffer_ & ((1u << n) - 1));
    bit_buffer_ >>= n;
    bit_count_ -= n;
    return value;
  }

  static Huffman Build(const int* lengths, int n) {
    Huffman h;
    h.symbol.resize(n);
    for (int s = 0; s < n; ++s) ++h.count[lengths[s]];
    std::vector<int> offsets(kMaxBits + 1, 0);
    for (int len = 1; len < kMaxBits; ++len) offsets[len + 1] = offsets[len] + h.count[len];
    for (int s = 0; s < n; ++s) {
      if (lengths[s] != 0) h.symbol[offsets[lengths[s]]++] = s;
    }
    return h;
  }

  int Decode(const Huffman& h) {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len <= kMaxBits; ++len) {
      code |= Bits(1);
      const int count = h.count[len];
      if (code - count < first) return h.symbol[index + (code - first)];
      index += count;
      first = (first + count) << 1;
      code <<= 1;
    }
    throw std::runtime_error("bad Huffman code");
  }

  void Stored() {
    bit_buffer_ = 0;
    bit_count_ = 0;
    if (pos_ + 4 > in_.size()) throw std::runtime_error("stored block ends early");
    const size_t len = in_[pos_] | (in_[pos_ + 1] << 8);
    pos_ += 4;
    if (pos_ + len > in_.size()) throw std::runtime_error("stored block ends early");
    out_.insert(out_.end(), in_.begin() + pos_, in_.begin() + pos_ + len);
    pos_ += len;
  }

  void Codes(const Huffman& lengths, const Huffman& distances) {
    static constexpr int kLengthBase[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                            15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                            67, 83, 99, 115, 131, 163, 195, 227, 258};
    static constexpr int kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                             2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static constexpr int kDistanceBase[30] = {
        1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
        193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static constexpr int kDistanceExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                               6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    for (;;) {
      int symbol = Decode(lengths);
      if (symbol < 256) {
        out_.push_back(static_cast<unsigned char>(symbol));
        continue;
      }
      if (symbol == 256) return;
      symbol -= 257;
      if (symbol >= 29) throw std::runtime_error("bad length code");
      const int len = kLengthBase[symbol] + Bits(kLengthExtra[symbol]);
      symbol = Decode(distances);
      if (symbol >= 30) throw std::runtime_error("bad distance code");
      const size_t distance = kDistanceBase[symbol] + Bits(kDistanceExtra[symbol]);
      if (distance > out_.size()) throw std::runtime_error("distance too far back");
      for (int k = 0; k < len; ++k) out_.push_back(out_[out_.size() - distance]);
    }
  }

  void Fixed() {
    int lengths[288 + 30];
    for (int s = 0; s < 288; ++s) lengths[s] = s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8;
    for (int s = 0; s < 30; ++s) lengths[288 + s] = 5;
    Codes(Build(lengths, 288), Build(lengths + 288, 30));
  }

  void Dynamic() {
    static constexpr int kOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                       11, 4,  12, 3, 13, 2, 14, 1, 15};
    const int n_length = Bits(5) + 257;
    const int n_distance = Bits(5) + 1;
    const int n_code = Bits(4) + 4;
    int lengths[320] = {};
    for (int k = 0; k < n_code; ++k) lengths[kOrder[k]] = Bits(3);
    const Huffman code_lengths = Build(lengths, 19);
    int index = 0;
    while (index < n_length + n_distance) {
      int symbol = Decode(code_lengths);
      if (symbol < 16) {
        lengths[index++] = symbol;
        continue;
      }
      int len = 0;
      if (symbol == 16) {
        if (index == 0) throw std::runtime_error("repeat with no length");
        len = lengths[index - 1];
        symbol = 3 + Bits(2);
      } else if (symbol == 17) {
        symbol = 3 + Bits(3);
      } else {
        symbol = 11 + Bits(7);
      }
      if (index + symbol > n_length + n_distance) throw std::runtime_error("too many lengths");
      while (symbol-- > 0) lengths[index++] = len;
    }
    Codes(Build(lengths, n_length), Build(lengths + n_length, n_distance));
  }

  const std::vector<unsigned char>& in_;
  size_t pos_ = 0;
  uint32_t bit_buffer_ = 0;
  int bit_count_ = 0;
  std::vector<unsigned char> out_;
};

int Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

// Decodes the PNG at `path`: chunks, inflate of the joined IDATs, then the row filters.
Image DecodePng(const fs::path& path) {
  const std::vector<unsigned char> bytes = ReadBytes(path);
  Image image;
  int bit_depth = 0, colour_type = 0, interlace = 0;
  std::vector<unsigned char> compressed;
  for (size_t at = 8; at + 12 <= bytes.size();) {
    const size_t length = BigEndian32(bytes, at);
    const std::string type(bytes.begin() + at + 4, bytes.begin() + at + 8);
    const size_t data = at + 8;
    if (data + length + 4 > bytes.size()) throw std::runtime_error("PNG chunk ends early");
    if (type == "IHDR") {
      image.width = static_cast<int>(BigEndian32(bytes, data));
      image.height = static_cast<int>(BigEndian32(bytes, data + 4));
      bit_depth = bytes[data + 8];
      colour_type = bytes[data + 9];
      interlace = bytes[data + 12];
    } else if (type == "IDAT") {
      compressed.insert(compressed.end(), bytes.begin() + data, bytes.begin() + data + length);
    }
    at = data + length + 4;
  }
  if (bit_depth != 8 || interlace != 0 || (colour_type != 2 && colour_type != 6)) {
    throw std::runtime_error("not an 8-bit non-interlaced RGB(A) PNG");
  }
  image.channels = colour_type == 6 ? 4 : 3;
  const std::vector<unsigned char> raw = Inflater(compressed).Run();
  const size_t stride = static_cast<size_t>(image.width) * image.channels;
  if (raw.size() < (stride + 1) * image.height) throw std::runtime_error("PNG data too short");
  image.data.resize(stride * image.height);
  const int bpp = image.channels;
  for (int y = 0; y < image.height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* in = &raw[y * (stride + 1) + 1];
    unsigned char* row = &image.data[y * stride];
    const unsigned char* up = y > 0 ? row - stride : nullptr;
    for (size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<size_t>(bpp) ? row[i - bpp] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= static_cast<size_t>(bpp)) ? up[i - bpp] : 0;
      const int predictor = filter == 0   ? 0
                            : filter == 1 ? a
                            : filter == 2 ? b
                            : filter == 3 ? (a + b) / 2
                                          : Paeth(a, b, c);
      row[i] = static_cast<unsigned char>(in[i] + predictor);
    }
  }
  return image;
}

// Pixels within a small distance of `rgb` (antialiased edges blend into the background).
int CountNear(const Image& image, const std::array<int, 3>& rgb, int tolerance = 12) {
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::array<int, 3> p = image.Rgb(x, y);
      if (std::abs(p[0] - rgb[0]) <= tolerance && std::abs(p[1] - rgb[1]) <= tolerance &&
          std::abs(p[2] - rgb[2]) <= tolerance) {
        ++count;
      }
    }
  }
  return count;
}

// Okabe-Ito, as the palette's first three.
constexpr std::array<int, 3> kBlue = {0, 114, 178};
constexpr std::array<int, 3> kVermillion = {213, 94, 0};
constexpr std::array<int, 3> kBluishGreen = {0, 158, 115};

// Coverage over time for two robots, with a threshold and handoffs: what the scheduler's
// figures show; plus a log-scale panel and an empty one.
LineFigure CoverageFigure() {
  LineFigure figure;
  figure.title = "Coverage #1 (two robots)";  // '#' is drawn literally
  figure.columns = 2;
  figure.width_px = 1200;
  figure.height_px = 700;
  LinePanel coverage;
  coverage.title = "Evaluation over time";
  coverage.x_label = "t [s]";
  coverage.y_label = "E";
  PlotSeries r1{"robot 1", {}, 0};
  PlotSeries r2{"robot 2", {}, 1, true, true};
  PlotSeries combined{"combined", {}, 2, true, false, true};
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.5 * k;
    r1.points.push_back({t, 0.5 + 0.4 * std::sin(0.3 * t)});
    if (k % 4 == 0) r2.points.push_back({t, 0.5 + 0.4 * std::cos(0.3 * t)});
    combined.points.push_back({t, 0.6 + 0.3 * std::sin(0.2 * t)});
  }
  coverage.series = {r1, r2, combined, PlotSeries{"no samples yet", {}, 3}};
  coverage.horizontal_lines = {{0.3, "threshold E = 0.3"}};
  coverage.vertical_marks = {{5.0, "handoff R1 > R2"}, {12.5, "handoff R2 > R1"}};
  LinePanel energy;
  energy.title = "Battery";
  energy.x_label = "t [s]";
  energy.y_label = "energy [J]";
  energy.log_y = true;
  PlotSeries battery{"robot 1", {}, 0};
  for (int k = 0; k <= 20; ++k) battery.points.push_back({1.0 * k, 5000.0 * std::exp(-0.2 * k)});
  energy.series = {battery};
  LinePanel flat;
  flat.title = "Constant";
  flat.series = {PlotSeries{"", {{0.0, 2.0}, {1.0, 2.0}, {2.0, 2.0}}, 4}};
  LinePanel empty;
  empty.title = "No data";
  figure.panels = {coverage, energy, flat, empty};
  return figure;
}

// One thick series of markers in palette entry `colour`, and nothing else in colour.
LineFigure OneSeries(int colour) {
  LineFigure figure;
  figure.width_px = 400;
  figure.height_px = 300;
  LinePanel panel;
  PlotSeries series{"s", {}, colour, true, true};
  for (int k = 0; k <= 10; ++k) series.points.push_back({1.0 * k, 1.0 * (k % 3)});
  panel.series = {series};
  figure.panels = {panel};
  return figure;
}

TEST_F(PlotTest, WritesALineFigureAsPngOfTheRequestedSize) {
  const fs::path png = dir_ / "lines.png";
  WriteLineFigurePng(CoverageFigure(), png);
  ExpectPng(png, 1200, 700);
  EXPECT_EQ(Files(), std::vector<std::string>{"lines.png"});
  const Image image = DecodePng(png);
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 700);
}

// Empty series, a panel with no data, all-equal data, one point, explicit ranges that cut the
// data: PLplot says nothing on stderr (it warns there about bad windows or viewports).
TEST_F(PlotTest, LineFigureEdgeCasesDrawWithoutPlplotWarnings) {
  LineFigure figure;
  figure.columns = 3;
  LinePanel empty;
  LinePanel only_legend;
  only_legend.series = {PlotSeries{"empty", {}, 5}};
  LinePanel flat;
  flat.series = {PlotSeries{"zero", {{1.0, 0.0}, {1.0, 0.0}}, 6}};
  LinePanel log_flat;
  log_flat.log_y = true;
  log_flat.series = {PlotSeries{"one point", {{3.0, 42.0}}, 7, false, true}};
  LinePanel cut;
  cut.x_range = std::make_pair(0.2, 0.4);
  cut.y_range = std::make_pair(-1.0, 1.0);
  cut.series = {PlotSeries{"wraps", {{0.0, -5.0}, {1.0, 5.0}}, -3}};
  cut.horizontal_lines = {{0.9, "near the top"}};
  cut.vertical_marks = {{0.3, ""}};
  figure.panels = {empty, only_legend, flat, log_flat, cut};
  ::testing::internal::CaptureStderr();
  WriteLineFigurePng(figure, dir_ / "edge.png");
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(warnings, "");
  const Image image = DecodePng(dir_ / "edge.png");
  EXPECT_EQ(image.width, 1000);
  EXPECT_EQ(image.height, 800);
}

// The palette entry is drawn, and no other: vermillion for 1 (and for 9, which wraps), none of
// it for 2, which is bluish green.
TEST_F(PlotTest, LineFigureDrawsASeriesInItsPaletteColour) {
  WriteLineFigurePng(OneSeries(1), dir_ / "one.png");
  WriteLineFigurePng(OneSeries(9), dir_ / "nine.png");
  WriteLineFigurePng(OneSeries(2), dir_ / "two.png");
  const Image one = DecodePng(dir_ / "one.png");
  const Image nine = DecodePng(dir_ / "nine.png");
  const Image two = DecodePng(dir_ / "two.png");
  EXPECT_GT(CountNear(one, kVermillion), 200);
  EXPECT_EQ(CountNear(one, kBluishGreen), 0);
  EXPECT_EQ(CountNear(one, kBlue), 0);
  EXPECT_EQ(CountNear(nine, kVermillion), CountNear(one, kVermillion));
  EXPECT_GT(CountNear(two, kBluishGreen), 200);
  EXPECT_EQ(CountNear(two, kVermillion), 0);
  // The background is white where nothing is drawn: the top left corner.
  EXPECT_EQ(one.Rgb(1, 1), (std::array<int, 3>{255, 255, 255}));
}

TEST_F(PlotTest, LineFigureRejectsBadInputNamingIt) {
  using ::testing::HasSubstr;
  const fs::path png = dir_ / "bad.png";
  auto error_of = [&](auto change) {
    LineFigure figure = OneSeries(0);
    figure.panels[0].series[0].label = "a";
    change(figure);
    return test::InputErrorOf([&] { WriteLineFigurePng(figure, png); });
  };
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels.clear(); }),
              HasSubstr("line figure has no panels"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.columns = 0; }),
              HasSubstr("line figure columns is 0"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.width_px = 0; }),
              HasSubstr("line figure width_px is 0"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.height_px = 20000; }),
              HasSubstr("line figure height_px is 20000"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels[0].series[0].points[1].x() = NAN; }),
              HasSubstr("line figure panel 0 series 0 ('a') point 1 is (nan, 1)"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels[0].series[0].points[2].y() = INFINITY; }),
              HasSubstr("line figure panel 0 series 0 ('a') point 2 is (2, inf)"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels[0].x_range = std::make_pair(2.0, 1.0); }),
              HasSubstr("line figure panel 0 x_range is [2, 1]"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels[0].y_range = std::make_pair(1.0, 1.0); }),
              HasSubstr("line figure panel 0 y_range is [1, 1]"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels[0].y_range = std::make_pair(0.0, INFINITY); }),
              HasSubstr("line figure panel 0 y_range is [0, inf]"));
  EXPECT_THAT(error_of([](LineFigure& f) { f.panels[0].log_y = true; }),
              HasSubstr("line figure panel 0 has log_y but series 0 ('a') point 0 has y = 0"));
  EXPECT_THAT(error_of([](LineFigure& f) {
                f.panels[0].series.clear();
                f.panels[0].log_y = true;
                f.panels[0].y_range = std::make_pair(0.0, 1.0);
              }),
              HasSubstr("line figure panel 0 has log_y but y_range starts at 0"));
  EXPECT_THAT(error_of([](LineFigure& f) {
                f.panels[0].series.clear();
                f.panels[0].log_y = true;
                f.panels[0].horizontal_lines = {{-1.0, "threshold"}};
              }),
              HasSubstr("line figure panel 0 horizontal line 'threshold' is at y = -1 on a log_y"));
  EXPECT_THAT(error_of([](LineFigure& f) {
                f.panels[0].vertical_marks = {{NAN, "handoff"}};
              }),
              HasSubstr("line figure panel 0 vertical mark 'handoff' is at x = nan"));
  LineFigure second_panel = OneSeries(0);
  second_panel.panels.push_back(second_panel.panels[0]);
  second_panel.panels[1].series[0].points[0].y() = NAN;
  EXPECT_THAT(test::InputErrorOf([&] { WriteLineFigurePng(second_panel, png); }),
              HasSubstr("line figure panel 1 series 0 ('s') point 0 is (0, nan)"));
  EXPECT_THAT(test::InputErrorOf([&] { WriteLineFigurePng(OneSeries(0), ""); }),
              HasSubstr("line figure PNG path is empty"));
  EXPECT_TRUE(Files().empty());
}

TEST_F(PlotTest, LineFigureUnwritablePathThrowsNamingThePath) {
  const std::string path = "/nonexistent_dir/lines.png";
  const std::string message = test::InputErrorOf([&] { WriteLineFigurePng(OneSeries(0), path); });
  EXPECT_THAT(message, ::testing::HasSubstr("cannot write line figure PNG '" + path + "'"));
  EXPECT_FALSE(fs::exists(path));
}

// As for heatmaps: the rename onto a directory fails after the PNG was drawn, and the temporary
// goes, so nothing but the directory is at the target path.
TEST_F(PlotTest, LineFigureFailedRenameLeavesNoFileAtTheTarget) {
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "child");
  const std::string message =
      test::InputErrorOf([&] { WriteLineFigurePng(CoverageFigure(), target); });
  EXPECT_THAT(message, ::testing::HasSubstr(target.string()));
  EXPECT_EQ(Files(), std::vector<std::string>{"occupied"});
  EXPECT_TRUE(fs::is_directory(target));
}

}  // namespace
}  // namespace vantage
