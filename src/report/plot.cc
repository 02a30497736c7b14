#include "vantage/report/plot.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <plplot/plplot.h>

#include "vantage/core/error.h"

namespace vantage {
namespace {

// cmap0 indices; PLplot paints the page with index 0.
enum Colour0 : PLINT {
  kWhite = 0,
  kBlack = 1,
  kTargetRed = 2,
  kObstacleGrey = 3,
  kObstacleEdge = 4,
  kLabelBox = 5,
  kRobotBlue = 6,
  kFovFill = 7,
  kReleasedGrey = 8,
  kOptimumGreen = 9,
  kFloor = 10,
  kGridGrey = 11,
  kMarkGrey = 12,
  kInvisible = 13,  // alpha 0: draws nothing, to measure a legend
  kSeries0 = 14,    // the 8 line-chart series colours follow
  kColour0Count = kSeries0 + 8,
};
constexpr int kSeriesColours = kColour0Count - kSeries0;

// Sizes of the overlays as fractions of the larger plot extent, so a 2 m and a 50 m region read
// alike; the arrow is ~0.5 m on the paper's 8 m figure.
constexpr double kArrowFraction = 0.06;
constexpr double kTargetDotFraction = 0.012;
constexpr double kOptimumStarFraction = 0.028;
constexpr double kOtherMaximumFraction = 0.017;
constexpr double kLabelScale = 0.9;  // annotation text relative to the axis labels

constexpr int kMaxPagePx = 16384;  // beyond this cairo's image surface fails

// PLplot keeps its state in process-wide globals (the current stream), so two figures drawn at
// once from different threads would draw into each other; they also share a temporary name.
std::mutex& PlplotMutex() {
  static std::mutex mutex;
  return mutex;
}

// A PLplot stream of our own, so a caller's stream (and its options) survive, and the call can
// repeat in one process. Ends and frees the stream even when drawing throws.
class OwnStream {
 public:
  OwnStream() {
    plgstrm(&previous_);
    PLINT created = 0;
    plmkstrm(&created);
  }
  ~OwnStream() {
    plend1();  // also closes the output file, which is when cairo's PNG is complete
    plsstrm(previous_);
  }
  OwnStream(const OwnStream&) = delete;
  OwnStream& operator=(const OwnStream&) = delete;

 private:
  PLINT previous_ = 0;
};

// Removes the temporary file unless it was renamed into place, so failures leave nothing behind.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  ~TempFile() {
    if (!kept_) std::remove(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }
  void Keep() { kept_ = true; }

 private:
  std::string path_;
  bool kept_ = false;
};

void ValidateFigure(const HeatmapFigure& figure) {
  const EvaluationGrid& grid = figure.grid;
  VANTAGE_THROW_UNLESS(grid.nx > 0 && grid.ny > 0,
                       "heatmap grid is empty: nx " << grid.nx << ", ny " << grid.ny);
  VANTAGE_THROW_UNLESS(grid.values.size() == static_cast<size_t>(grid.nx) * grid.ny,
                       "heatmap grid has " << grid.values.size() << " values for nx " << grid.nx
                                           << " x ny " << grid.ny);
  VANTAGE_THROW_UNLESS(std::isfinite(grid.step) && grid.step > 0.0,
                       "heatmap grid step is " << grid.step);
  VANTAGE_THROW_UNLESS(figure.width_px > 0 && figure.width_px <= kMaxPagePx,
                       "heatmap width_px is " << figure.width_px);
  VANTAGE_THROW_UNLESS(figure.height_px > 0 && figure.height_px <= kMaxPagePx,
                       "heatmap height_px is " << figure.height_px);
}

// PLplot would otherwise fall back to prompting on stdin for a device, then exit the process.
bool HasPngCairo() {
  constexpr int kMaxDevices = 256;
  std::array<const char*, kMaxDevices> menus{};
  std::array<const char*, kMaxDevices> names{};
  const char** menus_ptr = menus.data();
  const char** names_ptr = names.data();
  int count = kMaxDevices;
  plgDevs(&menus_ptr, &names_ptr, &count);
  for (int i = 0; i < count; ++i) {
    if (names[i] != nullptr && std::strcmp(names[i], "pngcairo") == 0) return true;
  }
  return false;
}

// PLplot retries a file it cannot open, then prompts on stdin and calls exit(); creating the
// file first turns a missing directory or a permission problem into an exception instead.
void CreateEmptyFile(const std::string& temp_path, const std::string& path, const char* what) {
  std::FILE* file = std::fopen(temp_path.c_str(), "wb");
  const int error = errno;
  VANTAGE_THROW_UNLESS(file != nullptr, "cannot write " << what << " PNG '" << path
                                                        << "' (temporary '" << temp_path
                                                        << "'): " << std::strerror(error));
  std::fclose(file);
}

bool HasPngSignature(const std::string& file_path) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::FILE* file = std::fopen(file_path.c_str(), "rb");
  if (file == nullptr) return false;
  unsigned char header[8] = {};
  const size_t read = std::fread(header, 1, sizeof(header), file);
  std::fclose(file);
  return read == sizeof(header) && std::memcmp(header, kSignature, sizeof(header)) == 0;
}

// '#' starts a PLplot text escape; a caller's title is literal text.
std::string EscapeText(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    escaped += c;
    if (c == '#') escaped += '#';
  }
  return escaped;
}

std::string TitleOf(const HeatmapFigure& figure) {
  if (!figure.title.empty()) return EscapeText(figure.title);
  const size_t n = figure.targets.size();
  if (n == 0) return "Evaluation E";
  if (n == 1) return "Evaluation E#dtotal#u (eq. 3), one target";
  std::ostringstream title;
  title << "Evaluation E#dcombined#u (eq. 5), " << n << " targets";
  return title.str();
}

void SetColourMaps() {
  // White background, black ink; the rest are the overlays, chosen to read on viridis' dark
  // violet and bright yellow alike.
  // The series colours are Okabe and Ito's qualitative palette (Color Universal Design, 2008),
  // which stays distinguishable under the common colour-vision deficiencies; the ones that read
  // best on white come first, yellow (faint on white) last.
  struct Rgba {
    PLINT r, g, b;
    PLFLT alpha;
  };
  static constexpr Rgba kColours[] = {
      {255, 255, 255, 1.0},  // kWhite
      {0, 0, 0, 1.0},        // kBlack
      {230, 40, 40, 1.0},    // kTargetRed
      {170, 170, 170, 1.0},  // kObstacleGrey
      {60, 60, 60, 1.0},     // kObstacleEdge
      {255, 255, 255, 0.8},  // kLabelBox
      {30, 90, 200, 1.0},    // kRobotBlue
      {70, 140, 230, 0.35},  // kFovFill
      {150, 150, 150, 1.0},  // kReleasedGrey
      {20, 150, 60, 1.0},    // kOptimumGreen
      {245, 243, 235, 1.0},  // kFloor
      {228, 228, 228, 1.0},  // kGridGrey
      {120, 120, 120, 1.0},  // kMarkGrey
      {255, 255, 255, 0.0},  // kInvisible
      {0, 114, 178, 1.0},    // kSeries0: blue
      {213, 94, 0, 1.0},     // vermillion
      {0, 158, 115, 1.0},    // bluish green
      {204, 121, 167, 1.0},  // reddish purple
      {230, 159, 0, 1.0},    // orange
      {86, 180, 233, 1.0},   // sky blue
      {0, 0, 0, 1.0},        // black
      {240, 228, 66, 1.0},   // yellow
  };
  static_assert(sizeof(kColours) / sizeof(kColours[0]) == kColour0Count);
  PLINT r[kColour0Count], g[kColour0Count], b[kColour0Count];
  PLFLT alpha[kColour0Count];
  for (int k = 0; k < kColour0Count; ++k) {
    r[k] = kColours[k].r;
    g[k] = kColours[k].g;
    b[k] = kColours[k].b;
    alpha[k] = kColours[k].alpha;
  }
  plscmap0a(r, g, b, alpha, kColour0Count);

  // Viridis (van der Walt and Smith, matplotlib) at nine points: perceptually uniform, ordered
  // in lightness, so E reads correctly in greyscale and for colour-blind readers.
  const PLFLT pos[] = {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0};
  const PLFLT red[] = {68, 71, 59, 44, 33, 40, 94, 173, 253};
  const PLFLT green[] = {1, 44, 82, 114, 145, 174, 201, 220, 231};
  const PLFLT blue[] = {84, 122, 139, 142, 140, 128, 98, 48, 37};
  constexpr int kPoints = sizeof(pos) / sizeof(pos[0]);
  PLFLT r1[kPoints], g1[kPoints], b1[kPoints];
  for (int k = 0; k < kPoints; ++k) {
    r1[k] = red[k] / 255.0;
    g1[k] = green[k] / 255.0;
    b1[k] = blue[k] / 255.0;
  }
  plscmap1n(256);
  plscmap1l(/*itype=*/1, kPoints, pos, r1, g1, b1, nullptr);
}

void StartPage(int width_px, int height_px, const std::string& file_path) {
  std::ostringstream geometry;
  geometry << width_px << "x" << height_px;
  VANTAGE_DEMAND(plsetopt("geometry", geometry.str().c_str()) == 0);
  plsdev("pngcairo");
  plsfnam(file_path.c_str());
  SetColourMaps();
  plinit();
  pladv(0);
}

// Each node is the centre of its cell, so the cells reach half a step beyond the nodes.
Box2 CellExtent(const EvaluationGrid& grid) {
  const Vector2 half = Vector2::Constant(0.5 * grid.step);
  return {grid.Node(0, 0) - half, grid.Node(grid.nx - 1, grid.ny - 1) + half};
}

// The region's boundary and the grid's nodes, so neither the walls nor the map are cut off;
// without a boundary, the whole cells, so a coarse grid shows its edge cells in full.
Box2 PlotWindow(const HeatmapFigure& figure) {
  const EvaluationGrid& grid = figure.grid;
  if (figure.region.boundary.vertices.size() < 3) return CellExtent(grid);
  const Box2 bounds = BoundingBox(figure.region.boundary);
  return {bounds.min.cwiseMin(grid.Node(0, 0)),
          bounds.max.cwiseMax(grid.Node(grid.nx - 1, grid.ny - 1))};
}

void SetViewport(const Box2& window) {
  // Margins hold the tick labels and axis labels (left, bottom), the title (top) and the colour
  // bar with its ticks (right); plvpas keeps one metre the same length on both axes.
  plvpas(0.13, 0.86, 0.12, 0.89, window.height() / window.width());
  plwind(window.min.x(), window.max.x(), window.min.y(), window.max.y());
}

// Where plimagefr's cell (0, 0) starts, and the cell size.
struct CellMap {
  Vector2 origin;
  double step;
};

// PLplot versions differ in how they spread an image over [xmin, xmax] without a transform (nx or
// nx - 1 cells wide), so a transform pins the cells to the grid's nodes.
void CellCorner(PLFLT i, PLFLT j, PLFLT* x, PLFLT* y, PLPointer data) {
  const CellMap& map = *static_cast<const CellMap*>(data);
  *x = map.origin.x() + i * map.step;
  *y = map.origin.y() + j * map.step;
}

void DrawEvaluation(const EvaluationGrid& grid) {
  // plimagefr wants idata[i][j] (x index first); the grid stores values[j * nx + i].
  std::vector<PLFLT> transposed(grid.values.size());
  std::vector<const PLFLT*> columns(grid.nx);
  for (int i = 0; i < grid.nx; ++i) {
    for (int j = 0; j < grid.ny; ++j) transposed[i * grid.ny + j] = grid.values[j * grid.nx + i];
    columns[i] = &transposed[i * grid.ny];
  }
  const Box2 extent = CellExtent(grid);
  CellMap map{extent.min, grid.step};
  // The colour scale is fixed to [0, 1] so figures of different scenarios compare directly.
  plimagefr(columns.data(), grid.nx, grid.ny, extent.min.x(), extent.max.x(), extent.min.y(),
            extent.max.y(), 0.0, 0.0, 0.0, 1.0, CellCorner, &map);
}

void ToArrays(const std::vector<Vector2>& points, bool closed, std::vector<PLFLT>* x,
              std::vector<PLFLT>* y) {
  x->clear();
  y->clear();
  for (const Vector2& p : points) {
    x->push_back(p.x());
    y->push_back(p.y());
  }
  if (closed && !points.empty()) {
    x->push_back(points.front().x());
    y->push_back(points.front().y());
  }
}

void FillPolygon(const std::vector<Vector2>& points, PLINT fill, PLINT edge, PLFLT edge_width) {
  std::vector<PLFLT> x, y;
  ToArrays(points, /*closed=*/true, &x, &y);
  plcol0(fill);
  plfill(static_cast<PLINT>(points.size()), x.data(), y.data());
  plcol0(edge);
  plwidth(edge_width);
  plline(static_cast<PLINT>(x.size()), x.data(), y.data());
}

void DrawPolyline(const std::vector<Vector2>& points, PLINT colour, PLFLT width) {
  std::vector<PLFLT> x, y;
  ToArrays(points, /*closed=*/false, &x, &y);
  plcol0(colour);
  plwidth(width);
  plline(static_cast<PLINT>(x.size()), x.data(), y.data());
}

void DrawRegion(const Region& region) {
  for (const Obstacle& obstacle : region.obstacles) {
    if (obstacle.polygon.vertices.size() >= 3) {
      FillPolygon(obstacle.polygon.vertices, kObstacleGrey, kObstacleEdge, 2.0);
    }
  }
  if (region.boundary.vertices.size() >= 2) {
    std::vector<Vector2> outline = region.boundary.vertices;
    outline.push_back(outline.front());
    DrawPolyline(outline, kBlack, 2.5);
  }
}

std::vector<Vector2> Circle(const Vector2& centre, double radius) {
  constexpr int kSides = 32;
  std::vector<Vector2> points;
  for (int k = 0; k < kSides; ++k) {
    points.push_back(centre + radius * UnitVector(2.0 * M_PI * k / kSides));
  }
  return points;
}

std::vector<Vector2> Star(const Vector2& centre, double radius) {
  constexpr int kTips = 5;
  std::vector<Vector2> points;
  for (int k = 0; k < 2 * kTips; ++k) {
    const double r = (k % 2 == 0) ? radius : 0.42 * radius;
    points.push_back(centre + r * UnitVector(M_PI / 2 + M_PI * k / kTips));
  }
  return points;
}

// A line with a filled head, drawn twice (wide black, then narrow colour) so it keeps a dark
// rim on the bright parts of the map and a coloured core on the dark parts.
void DrawArrow(const Vector2& from, double angle, double length, PLINT colour) {
  const Vector2 along = UnitVector(angle);
  const Vector2 across = UnitVector(angle + M_PI / 2);
  const double head = 0.35 * length;
  const Vector2 tip = from + length * along;
  const Vector2 base = tip - head * along;
  DrawPolyline({from, base}, kBlack, 5.0);
  DrawPolyline({from, base}, colour, 2.5);
  FillPolygon({tip, base + 0.45 * head * across, base - 0.45 * head * across}, colour, kBlack, 1.2);
}

void DrawTargets(const std::vector<Pose2>& targets, double extent) {
  for (const Pose2& target : targets) {
    DrawArrow(target.position(), target.theta, kArrowFraction * extent, kTargetRed);
    FillPolygon(Circle(target.position(), kTargetDotFraction * extent), kTargetRed, kBlack, 1.5);
  }
}

// Text sizes are known in mm only; the aspect is equal, so one factor serves both axes.
double WorldPerMm() {
  PLFLT sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1, wx0, wx1, wy0, wy1;
  plgspa(&sx0, &sx1, &sy0, &sy1);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  return (wx1 - wx0) / ((vx1 - vx0) * (sx1 - sx0));
}

std::string OptimumLabel(const Placement& optimum) {
  std::ostringstream label;
  label.setf(std::ios::fixed);
  label.precision(2);
  label << "max E = " << optimum.value << " at (" << optimum.p_WC.x() << ", " << optimum.p_WC.y()
        << ")";
  if (!optimum.unique) label << ", not unique";
  return label.str();
}

Box2 BoxAround(const Vector2& p, double reach) {
  return {p - Vector2::Constant(reach), p + Vector2::Constant(reach)};
}

double OverlapArea(const Box2& a, const Box2& b) {
  const Vector2 lo = a.min.cwiseMax(b.min);
  const Vector2 hi = a.max.cwiseMin(b.max);
  return std::max(0.0, hi.x() - lo.x()) * std::max(0.0, hi.y() - lo.y());
}

// What the label must not cover: targets, maxima and their arrows, obstacles.
std::vector<Box2> LabelObstructions(const HeatmapFigure& figure, double extent) {
  std::vector<Box2> boxes;
  const double reach = (kArrowFraction + kTargetDotFraction) * extent;
  for (const Pose2& target : figure.targets) boxes.push_back(BoxAround(target.position(), reach));
  if (figure.optimum) {
    // The star's own box is the same for every corner; its aim arrow is what tells them apart.
    for (const LocalMaximum& maximum : figure.optimum->maxima) {
      const Vector2 tip = maximum.p_WC + kArrowFraction * extent * UnitVector(maximum.aim);
      const Box2 arrow{maximum.p_WC.cwiseMin(tip), maximum.p_WC.cwiseMax(tip)};
      const double pad = kOptimumStarFraction * extent;
      boxes.push_back({arrow.min - Vector2::Constant(pad), arrow.max + Vector2::Constant(pad)});
    }
  }
  for (const Obstacle& obstacle : figure.region.obstacles) {
    if (obstacle.polygon.vertices.size() >= 3) boxes.push_back(BoundingBox(obstacle.polygon));
  }
  return boxes;
}

// Text outside the viewport is clipped, so a label box that sticks out is moved back in.
Box2 ShiftInside(Box2 box, const Box2& window) {
  const Vector2 shift = (window.min - box.min).cwiseMax(0.0) - (box.max - window.max).cwiseMax(0.0);
  box.min += shift;
  box.max += shift;
  return box;
}

// Of the four corners around the star (each shifted into the window), the one covering the least
// of the star, the targets, maxima and obstacles; ties keep the first: right and above.
Box2 PlaceLabel(const Vector2& anchor, const Vector2& size, double offset, const Box2& window,
                const std::vector<Box2>& obstructions) {
  Box2 best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 4; ++corner) {
    const Vector2 sign((corner % 2 == 0) ? 1.0 : -1.0, (corner < 2) ? 1.0 : -1.0);
    const Vector2 near = anchor + offset * sign;
    const Vector2 far = near + sign.cwiseProduct(size);
    const Box2 box = ShiftInside({near.cwiseMin(far), near.cwiseMax(far)}, window);
    // Covering the star itself, which a shift into the window can do, is worst of all.
    double cost = 10.0 * OverlapArea(box, BoxAround(anchor, offset));
    for (const Box2& obstruction : obstructions) cost += OverlapArea(box, obstruction);
    if (cost < best_cost) {
      best_cost = cost;
      best = box;
    }
  }
  return best;
}

// On a translucent white box so it reads on any colour of the map.
void DrawOptimumLabel(const std::string& text, const Vector2& anchor, double offset,
                      const Box2& window, const std::vector<Box2>& obstructions) {
  plschr(0.0, kLabelScale);
  PLFLT default_mm = 0.0, height_mm = 0.0;
  plgchr(&default_mm, &height_mm);
  const double height = height_mm * WorldPerMm();
  // plstrl, which measures text, is not public; 0.7 em is a little over the mean advance of
  // DejaVu Sans digits and punctuation, the widest of the usual sans fonts, so the box errs large.
  const double pad = 0.35 * height;
  const Vector2 size(0.7 * height * text.size() + 2 * pad, height + 2 * pad);
  const Box2 box = PlaceLabel(anchor, size, offset, window, obstructions);
  FillPolygon({box.min, {box.max.x(), box.min.y()}, box.max, {box.min.x(), box.max.y()}}, kLabelBox,
              kBlack, 1.0);
  plcol0(kBlack);
  // plptex's reference point is the middle of the text height.
  plptex(box.center().x(), box.center().y(), 1.0, 0.0, 0.5, text.c_str());
  plschr(0.0, 1.0);
}

void DrawOptimum(const Placement& optimum, const Box2& window, double extent,
                 const std::vector<Box2>& obstructions) {
  // The label first: where it cannot avoid the markers, they stay visible on top of it.
  DrawOptimumLabel(OptimumLabel(optimum), optimum.p_WC, kOptimumStarFraction * extent, window,
                   obstructions);
  for (size_t k = 1; k < optimum.maxima.size(); ++k) {
    const LocalMaximum& other = optimum.maxima[k];
    DrawArrow(other.p_WC, other.aim, 0.6 * kArrowFraction * extent, kWhite);
    FillPolygon(Star(other.p_WC, kOtherMaximumFraction * extent), kWhite, kBlack, 1.5);
  }
  DrawArrow(optimum.p_WC, optimum.aim, kArrowFraction * extent, kWhite);
  FillPolygon(Star(optimum.p_WC, kOptimumStarFraction * extent), kWhite, kBlack, 2.0);
}

void DrawAxes(const std::string& title) {
  plcol0(kBlack);
  plwidth(1.5);
  plschr(0.0, 1.1);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pllab("x [m]", "y [m]", "");
  plschr(0.0, 1.3);
  plmtex("t", 1.6, 0.5, 0.5, title.c_str());
  plschr(0.0, 1.0);
}

void DrawColourBar() {
  PLINT label_opts[] = {PL_COLORBAR_LABEL_TOP};
  const char* labels[] = {"E"};
  const char* axis_opts[] = {"bcvtm"};
  PLFLT ticks[] = {0.2};
  PLINT sub_ticks[] = {2};
  // An image bar rather than PL_COLORBAR_GRADIENT: PLplot's cairo driver leaks the gradient
  // pattern on every call.
  constexpr int kSteps = 256;
  std::array<PLFLT, kSteps> steps;
  for (int k = 0; k < kSteps; ++k) steps[k] = static_cast<PLFLT>(k) / (kSteps - 1);
  PLINT n_values[] = {kSteps};
  const PLFLT* values[] = {steps.data()};
  PLFLT width = 0.0, height = 0.0;
  plcol0(kBlack);
  plwidth(1.0);
  plschr(0.0, 1.1);
  plcolorbar(&width, &height, PL_COLORBAR_IMAGE | PL_COLORBAR_LABEL_TOP,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.03, 0.0, 0.04, 1.0,
             kWhite, kBlack, 1, 0.0, 0.0, kBlack, 1.0, 1, label_opts, labels, 1, axis_opts, ticks,
             sub_ticks, n_values, values);
  plschr(0.0, 1.0);
}

void DrawFigure(const HeatmapFigure& figure) {
  const Box2 window = PlotWindow(figure);
  const double extent = std::max(window.width(), window.height());
  SetViewport(window);
  DrawEvaluation(figure.grid);
  DrawRegion(figure.region);
  DrawTargets(figure.targets, extent);
  if (figure.optimum) {
    DrawOptimum(*figure.optimum, window, extent, LabelObstructions(figure, extent));
  }
  DrawAxes(TitleOf(figure));
  DrawColourBar();
}

void Render(const HeatmapFigure& figure, const std::string& file_path) {
  OwnStream stream;
  StartPage(figure.width_px, figure.height_px, file_path);
  DrawFigure(figure);
}

// Writes through a temporary name and renames it into place, so an interrupted run leaves no
// partial PNG; `what` names the figure in messages.
template <typename Draw>
void WritePng(const std::string& path, const char* what, const Draw& draw) {
  VANTAGE_THROW_UNLESS(!path.empty(), what << " PNG path is empty");
  // Held from the device query (PLplot's device list is global state too: queried from two
  // threads at once it came back without pngcairo) until the rename (the temporary's name is
  // per process, not per call).
  std::lock_guard<std::mutex> lock(PlplotMutex());
  VANTAGE_THROW_UNLESS(HasPngCairo(),
                       "PLplot has no pngcairo device; install "
                       "plplot-driver-cairo to write "
                           << what << " PNGs");
  TempFile temp(path + ".tmp" + std::to_string(::getpid()));
  CreateEmptyFile(temp.path(), path, what);
  draw(temp.path());
  VANTAGE_THROW_UNLESS(HasPngSignature(temp.path()), "PLplot wrote no PNG for "
                                                         << what << " '" << path
                                                         << "' (see its messages above)");
  const int renamed = std::rename(temp.path().c_str(), path.c_str());
  const int error = errno;
  VANTAGE_THROW_UNLESS(renamed == 0, "cannot write " << what << " PNG '" << path
                                                     << "': rename from '" << temp.path()
                                                     << "' failed: " << std::strerror(error));
  temp.Keep();
}

void DrawFovWedge(const TopDownRobot& robot, double range) {
  constexpr int kSteps = 24;
  std::vector<Vector2> wedge = {robot.position};
  for (int k = 0; k <= kSteps; ++k) {
    const double a = robot.view_direction - 0.5 * robot.fov + robot.fov * k / kSteps;
    wedge.push_back(robot.position + range * UnitVector(a));
  }
  FillPolygon(wedge, kFovFill, kRobotBlue, 0.8);
}

void DrawLabel(const Vector2& at, const std::string& text, PLINT colour) {
  plcol0(colour);
  plschr(0.0, 0.8);
  plptex(at.x(), at.y(), 1.0, 0.0, 0.0, text.c_str());
  plschr(0.0, 1.0);
}

void DrawMapPaths(const std::vector<TopDownPath>& paths) {
  for (const TopDownPath& path : paths) {
    if (path.points.size() < 2) continue;
    if (path.kind == TopDownPath::Kind::kBelief) {
      pllsty(2);  // short dashes
      DrawPolyline(path.points, kRobotBlue, 0.8);
      pllsty(1);
      continue;
    }
    const PLINT colour = path.kind == TopDownPath::Kind::kTarget  ? kTargetRed
                         : path.kind == TopDownPath::Kind::kRobot ? kRobotBlue
                                                                  : kOptimumGreen;
    DrawPolyline(path.points, colour, 1.5);
  }
}

void DrawLandmarks(const std::vector<TopDownLandmark>& landmarks, double half) {
  for (const TopDownLandmark& l : landmarks) {
    const Vector2& p = l.position;
    if (l.kind == TopDownLandmark::Kind::kRangeBeacon) {
      FillPolygon({p + Vector2(-half, -0.8 * half), p + Vector2(half, -0.8 * half),
                   p + Vector2(0.0, 0.9 * half)},
                  kBlack, kBlack, 1.0);
      continue;
    }
    const Vector2 n = UnitVector(l.facing), along(-n.y(), n.x());
    DrawPolyline({p - 1.2 * half * along, p + 1.2 * half * along}, kBlack, 3.0);
    DrawPolyline({p, p + 1.2 * half * n}, kBlack, 1.2);
  }
}

void DrawMap(const MapFigure& figure) {
  const TopDownScene& scene = figure.scene;
  Box2 window = BoundingBox(scene.region.boundary);
  const double margin = 0.04 * std::max(window.width(), window.height());
  window.min -= Vector2::Constant(margin);
  window.max += Vector2::Constant(margin);
  const double extent = std::max(window.width(), window.height());
  plvpas(0.13, 0.95, 0.1, 0.9, window.height() / window.width());
  plwind(window.min.x(), window.max.x(), window.min.y(), window.max.y());
  FillPolygon(scene.region.boundary.vertices, kFloor, kFloor, 0.0);
  // Wedges first, so obstacles (which block the view) and paths stay legible on top of them.
  const double range = figure.fov_range > 0.0 ? figure.fov_range : 0.15 * extent;
  for (const TopDownRobot& robot : scene.robots) {
    if (robot.active && robot.fov > 0.0) DrawFovWedge(robot, range);
  }
  DrawRegion(scene.region);
  const double half = 0.012 * extent;
  DrawLandmarks(scene.landmarks, half);
  DrawMapPaths(scene.paths);
  for (const TopDownRobot& robot : scene.robots) {
    const Vector2 d(half, half);
    const Vector2 p = robot.position;
    FillPolygon({p - d, p + Vector2(half, -half), p + d, p + Vector2(-half, half)},
                robot.active ? kRobotBlue : kReleasedGrey, kBlack, 1.2);
    DrawLabel(p + Vector2(0.0, -3.2 * half), "R" + std::to_string(robot.id), kBlack);
  }
  for (const TopDownTarget& target : scene.targets) {
    DrawArrow(target.pose.position(), target.pose.theta, kArrowFraction * extent, kTargetRed);
    FillPolygon(Circle(target.pose.position(), kTargetDotFraction * extent), kTargetRed, kBlack,
                1.5);
    DrawLabel(target.pose.position() + Vector2(0.0, -3.2 * half), "T" + std::to_string(target.id),
              kTargetRed);
  }
  DrawAxes(scene.title.empty() ? "Top-down map" : EscapeText(scene.title));
}

// ---- Line figures -------------------------------------------------------------------------

constexpr double kRangeMargin = 0.05;  // of the data's span, each side
constexpr PLINT kSeriesDashStyle = 3;  // pllsty: long dashes, told apart from the marks' short
constexpr PLINT kMarkDashStyle = 2;    // pllsty: short dashes
constexpr PLFLT kSeriesWidth = 2.2;
constexpr PLFLT kMarkWidth = 1.3;
// U+25CF BLACK CIRCLE: in DejaVu Sans, which cairo picks for "sans"; a string rather than a
// Hershey code so pllegend draws the same marker.
constexpr const char* kMarker = "\u25cf";
constexpr PLFLT kMarkerScale = 0.7;  // of the character height
// Advance of a character in PLplot character heights: cairo's glyphs are larger than PLplot's
// nominal height, a digit of DejaVu Sans is about 0.8 of it, letters a little less on average.
constexpr double kDigitEmPerChar = 0.8;
constexpr double kTextEmPerChar = 0.75;

// Characters, not bytes, of UTF-8 text: what its drawn length follows.
size_t TextChars(const std::string& text) {
  return std::count_if(text.begin(), text.end(),
                       [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
}

// The character scale at which `text` fits in `width_mm`, at most `scale`; `char_mm` is the
// character height at scale 1.
double FitScale(const std::string& text, double scale, double width_mm, double char_mm) {
  const double length_mm = kTextEmPerChar * TextChars(text) * char_mm;
  return length_mm * scale > width_mm ? width_mm / length_mm : scale;
}

PLINT SeriesColour(int colour) {
  return kSeries0 + ((colour % kSeriesColours) + kSeriesColours) % kSeriesColours;
}

std::string SeriesName(size_t index, const PlotSeries& series) {
  std::ostringstream name;
  name << "series " << index;
  if (!series.label.empty()) name << " ('" << series.label << "')";
  return name.str();
}

void ValidateRange(const std::optional<std::pair<double, double>>& range, size_t panel,
                   const char* axis, bool log) {
  if (!range) return;
  const double lo = range->first, hi = range->second;
  VANTAGE_THROW_UNLESS(
      std::isfinite(lo) && std::isfinite(hi) && lo < hi,
      "line figure panel " << panel << " " << axis << " is [" << lo << ", " << hi << "]");
  VANTAGE_THROW_UNLESS(!log || lo > 0.0, "line figure panel " << panel << " has log_y but " << axis
                                                              << " starts at " << lo);
}

void ValidateLineFigure(const LineFigure& figure) {
  VANTAGE_THROW_UNLESS(!figure.panels.empty(), "line figure has no panels");
  VANTAGE_THROW_UNLESS(figure.columns >= 1, "line figure columns is " << figure.columns);
  VANTAGE_THROW_UNLESS(figure.width_px > 0 && figure.width_px <= kMaxPagePx,
                       "line figure width_px is " << figure.width_px);
  VANTAGE_THROW_UNLESS(figure.height_px > 0 && figure.height_px <= kMaxPagePx,
                       "line figure height_px is " << figure.height_px);
  for (size_t k = 0; k < figure.panels.size(); ++k) {
    const LinePanel& panel = figure.panels[k];
    ValidateRange(panel.x_range, k, "x_range", false);
    ValidateRange(panel.y_range, k, "y_range", panel.log_y);
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      for (size_t i = 0; i < series.points.size(); ++i) {
        const Vector2& p = series.points[i];
        VANTAGE_THROW_UNLESS(p.allFinite(), "line figure panel "
                                                << k << " " << SeriesName(s, series) << " point "
                                                << i << " is (" << p.x() << ", " << p.y() << ")");
        VANTAGE_THROW_UNLESS(!panel.log_y || p.y() > 0.0,
                             "line figure panel " << k << " has log_y but " << SeriesName(s, series)
                                                  << " point " << i << " has y = " << p.y());
      }
    }
    for (const PlotMark& mark : panel.vertical_marks) {
      VANTAGE_THROW_UNLESS(std::isfinite(mark.value), "line figure panel "
                                                          << k << " vertical mark '" << mark.label
                                                          << "' is at x = " << mark.value);
    }
    for (const PlotMark& mark : panel.horizontal_lines) {
      VANTAGE_THROW_UNLESS(std::isfinite(mark.value) && (!panel.log_y || mark.value > 0.0),
                           "line figure panel " << k << " horizontal line '" << mark.label
                                                << "' is at y = " << mark.value
                                                << (panel.log_y ? " on a log_y axis" : ""));
    }
  }
}

// An axis range in plot units: data units, or log10 of them on a logarithmic axis.
struct AxisRange {
  double min = 0.0;
  double max = 1.0;
};

AxisRange RangeOf(const std::optional<std::pair<double, double>>& given,
                  const std::vector<double>& values, bool log) {
  auto to_axis = [log](double v) { return log ? std::log10(v) : v; };
  if (given) return {to_axis(given->first), to_axis(given->second)};
  // Nothing to show: [0, 1], or one decade [1, 10] on a log axis (both 0 to 1 in plot units).
  if (values.empty()) return {0.0, 1.0};
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = to_axis(*lo_it), hi = to_axis(*hi_it);
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  // A span this small next to the values would give PLplot ticks it cannot label apart.
  if (hi - lo <= 1e-9 * std::max(1.0, magnitude)) {
    const double half = log ? 0.5 : (magnitude > 0.0 ? 0.1 * magnitude : 0.5);
    return {lo - half, hi + half};
  }
  const double margin = kRangeMargin * (hi - lo);
  AxisRange range{lo - margin, hi + margin};
  // PLplot labels a log axis at decades only; without one inside the range it would have no
  // numbers at all, so the range grows to the decades around it.
  if (log && std::floor(range.max) < range.min) {
    range.min = std::floor(range.min);
    range.max = std::ceil(range.max);
  }
  return range;
}

// The x and y ranges of a panel in plot units: the data are the points and the marks, so a
// threshold or an event outside the data is still drawn.
std::pair<AxisRange, AxisRange> PanelRanges(const LinePanel& panel) {
  std::vector<double> xs, ys;
  for (const PlotSeries& series : panel.series) {
    for (const Vector2& p : series.points) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
  }
  for (const PlotMark& mark : panel.vertical_marks) xs.push_back(mark.value);
  for (const PlotMark& mark : panel.horizontal_lines) ys.push_back(mark.value);
  return {RangeOf(panel.x_range, xs, false), RangeOf(panel.y_range, ys, panel.log_y)};
}

// The widest y tick label, in characters, for the left margin: PLplot does not say before it
// draws. Decimals follow a tick step of about a fifth of the span, as PLplot's are.
int YTickChars(const AxisRange& range, bool log) {
  if (log) return 4;  // "10" with a superscript exponent
  const double span = range.max - range.min;
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(span / 5.0))), 0, 6);
  int chars = 1;
  for (double v : {range.min, range.max}) {
    char text[64];
    std::snprintf(text, sizeof(text), "%.*f", decimals, v);
    chars = std::max(chars, static_cast<int>(std::strlen(text)));
  }
  // PLplot switches to a common "x10^n" factor beyond its default of 5 digits.
  return std::min(chars, 7);
}

// The page's extent in mm and the current character height in mm.
struct PageMetrics {
  double width_mm = 0.0;
  double height_mm = 0.0;
  double char_mm = 0.0;
};

PageMetrics Metrics() {
  PageMetrics metrics;
  PLFLT x0, x1, y0, y1, default_mm, height_mm;
  plgspa(&x0, &x1, &y0, &y1);
  plgchr(&default_mm, &height_mm);
  metrics.width_mm = x1 - x0;
  metrics.height_mm = y1 - y0;
  metrics.char_mm = height_mm;
  return metrics;
}

// Plot units per mm on each axis of the current viewport, to place text beside lines.
Vector2 PlotUnitsPerMm() {
  PLFLT sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1, wx0, wx1, wy0, wy1;
  plgspa(&sx0, &sx1, &sy0, &sy1);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  return {(wx1 - wx0) / ((vx1 - vx0) * (sx1 - sx0)), (wy1 - wy0) / ((vy1 - vy0) * (sy1 - sy0))};
}

// Series in plot units (log10 of y on a log axis).
std::vector<PLFLT> PlotYs(const std::vector<Vector2>& points, bool log) {
  std::vector<PLFLT> ys;
  for (const Vector2& p : points) ys.push_back(log ? std::log10(p.y()) : p.y());
  return ys;
}

std::vector<PLFLT> PlotXs(const std::vector<Vector2>& points) {
  std::vector<PLFLT> xs;
  for (const Vector2& p : points) xs.push_back(p.x());
  return xs;
}

void DrawSeries(const PlotSeries& series, bool log) {
  if (series.points.empty()) return;
  const std::vector<PLFLT> xs = PlotXs(series.points);
  const std::vector<PLFLT> ys = PlotYs(series.points, log);
  const PLINT n = static_cast<PLINT>(xs.size());
  plcol0(SeriesColour(series.colour));
  if (series.line && n >= 2) {
    plwidth(kSeriesWidth);
    pllsty(series.dashed ? kSeriesDashStyle : 1);
    plline(n, xs.data(), ys.data());
    pllsty(1);
  }
  if (series.markers) {
    PLFLT default_mm, height_mm;
    plgchr(&default_mm, &height_mm);
    plschr(0.0, kMarkerScale * height_mm / default_mm);
    plstring(n, xs.data(), ys.data(), kMarker);
    plschr(0.0, height_mm / default_mm);
  }
}

void DrawMarkLines(const LinePanel& panel, const AxisRange& x, const AxisRange& y) {
  plwidth(kMarkWidth);
  pllsty(kMarkDashStyle);
  for (const PlotMark& mark : panel.horizontal_lines) {
    const double v = panel.log_y ? std::log10(mark.value) : mark.value;
    const PLFLT xs[] = {x.min, x.max};
    const PLFLT ys[] = {v, v};
    plcol0(kObstacleEdge);
    plline(2, xs, ys);
  }
  for (const PlotMark& mark : panel.vertical_marks) {
    const PLFLT xs[] = {mark.value, mark.value};
    const PLFLT ys[] = {y.min, y.max};
    plcol0(kMarkGrey);
    plline(2, xs, ys);
  }
  pllsty(1);
}

bool Overlap(const Box2& a, const Box2& b) {
  return a.min.x() < b.max.x() && b.min.x() < a.max.x() && a.min.y() < b.max.y() &&
         b.min.y() < a.max.y();
}

// A reference line's label, placed (plot units) but not yet drawn.
struct MarkLabel {
  Box2 box;
  bool vertical = false;  // written upwards
  std::string text;       // escaped
};

// Where the reference lines' labels go, in the current viewport: horizontal lines' at their right
// end, above the line (below it along the panel's top); vertical marks' written upwards beside
// the line, ending just below the top, so marks close in time (handoffs) keep their labels apart
// where horizontal text would collide: left of the line, else right of it, else left and below
// the labels in the way (those of horizontal lines included). The boxes follow the text's
// estimated length.
std::vector<MarkLabel> PlaceMarkLabels(const LinePanel& panel, const AxisRange& x,
                                       const AxisRange& y, double scale) {
  PLFLT default_mm, height_mm;
  plgchr(&default_mm, &height_mm);
  const Vector2 em = scale * height_mm * PlotUnitsPerMm();  // a label's height, in plot units
  std::vector<MarkLabel> labels;
  for (const PlotMark& mark : panel.horizontal_lines) {
    if (mark.label.empty()) continue;
    const double v = panel.log_y ? std::log10(mark.value) : mark.value;
    const double length = kTextEmPerChar * TextChars(mark.label) * em.x();
    const double bottom = (y.max - v > 2.0 * em.y()) ? v + 0.25 * em.y() : v - 1.65 * em.y();
    labels.push_back(
        {{{x.max - 0.4 * em.x() - length, bottom}, {x.max - 0.1 * em.x(), bottom + 1.4 * em.y()}},
         false,
         EscapeText(mark.label)});
  }
  std::vector<const PlotMark*> marks;
  for (const PlotMark& mark : panel.vertical_marks) {
    if (!mark.label.empty()) marks.push_back(&mark);
  }
  std::sort(marks.begin(), marks.end(),
            [](const PlotMark* a, const PlotMark* b) { return a->value < b->value; });
  std::vector<Box2> placed;  // horizontal lines' labels too, so none is covered
  for (const MarkLabel& label : labels) placed.push_back(label.box);
  for (const PlotMark* mark : marks) {
    const double length = kTextEmPerChar * TextChars(mark->label) * em.y() + 0.3 * em.y();
    const double thickness = 1.4 * em.x();
    const double top = y.max - 0.3 * em.y();
    auto box_at = [&](bool left, double box_top) {
      const double x0 =
          left ? mark->value - 0.15 * em.x() - thickness : mark->value + 0.15 * em.x();
      return Box2{{x0, box_top - length}, {x0 + thickness, box_top}};
    };
    auto is_free = [&](const Box2& box) {
      return std::none_of(placed.begin(), placed.end(),
                          [&](const Box2& other) { return Overlap(box, other); });
    };
    Box2 box = box_at(true, top);
    if (!is_free(box)) box = box_at(false, top);
    if (!is_free(box)) {
      double box_top = top;
      for (const Box2& other : placed) {
        if (Overlap(box_at(true, box_top), other)) box_top = other.min.y() - 0.3 * em.y();
      }
      box = box_at(true, box_top);
    }
    placed.push_back(box);
    labels.push_back({box, true, EscapeText(mark->label)});
  }
  return labels;
}

// On a translucent white box, so they read across grid, lines and data alike; drawn after the
// series to stay on top of them.
void DrawMarkLabels(const std::vector<MarkLabel>& labels, double scale) {
  PLFLT default_mm, height_mm;
  plgchr(&default_mm, &height_mm);
  plschr(0.0, scale * height_mm / default_mm);
  for (const MarkLabel& label : labels) {
    const Box2& box = label.box;
    const PLFLT xs[] = {box.min.x(), box.max.x(), box.max.x(), box.min.x()};
    const PLFLT ys[] = {box.min.y(), box.min.y(), box.max.y(), box.max.y()};
    plcol0(kLabelBox);
    plfill(4, xs, ys);
    plcol0(kObstacleEdge);
    // plptex's reference point is the middle of the text's height; the text ends there.
    if (label.vertical) {
      plptex(box.center().x(), box.max.y(), 0.0, 1.0, 1.0, label.text.c_str());
    } else {
      plptex(box.max.x(), box.center().y(), 1.0, 0.0, 1.0, label.text.c_str());
    }
  }
  plschr(0.0, height_mm / default_mm);
}

// What a legend should not cover, as points in the viewport's [0, 1] x [0, 1]: the series'
// points, samples along their lines every 1 % of the panel (so a long segment through a corner
// counts as much as a dense series would), and the reference lines' labels, sampled twice as
// densely since covering text is worse than covering a line.
std::vector<Vector2> LegendObstructions(const LinePanel& panel, const AxisRange& x,
                                        const AxisRange& y, const std::vector<MarkLabel>& labels) {
  auto to_unit = [&](double px, double py) {
    return Vector2((px - x.min) / (x.max - x.min), (py - y.min) / (y.max - y.min));
  };
  std::vector<Vector2> points;
  for (const PlotSeries& series : panel.series) {
    const std::vector<PLFLT> xs = PlotXs(series.points);
    const std::vector<PLFLT> ys = PlotYs(series.points, panel.log_y);
    for (size_t i = 0; i < xs.size(); ++i) {
      const Vector2 p = to_unit(xs[i], ys[i]);
      points.push_back(p);
      if (!series.line || i + 1 == xs.size()) continue;
      const Vector2 q = to_unit(xs[i + 1], ys[i + 1]);
      const int steps = std::min(200, static_cast<int>((q - p).norm() / 0.01));
      for (int k = 1; k < steps; ++k) points.push_back(p + (q - p) * (double(k) / steps));
    }
  }
  for (const MarkLabel& label : labels) {
    const Vector2 lo = to_unit(label.box.min.x(), label.box.min.y());
    const Vector2 hi = to_unit(label.box.max.x(), label.box.max.y());
    for (double u = lo.x(); u <= hi.x(); u += 0.005) {
      for (double v = lo.y(); v <= hi.y(); v += 0.005) points.push_back({u, v});
    }
  }
  return points;
}

// The inside corner whose legend box covers the fewest obstructions; ties keep the first, the
// upper right.
PLINT LegendCorner(const Vector2& size, const std::vector<Vector2>& obstructions) {
  constexpr PLINT kCorners[] = {
      PL_POSITION_RIGHT | PL_POSITION_TOP, PL_POSITION_LEFT | PL_POSITION_TOP,
      PL_POSITION_RIGHT | PL_POSITION_BOTTOM, PL_POSITION_LEFT | PL_POSITION_BOTTOM};
  PLINT best = kCorners[0];
  size_t best_count = std::numeric_limits<size_t>::max();
  for (PLINT corner : kCorners) {
    const double x0 = (corner & PL_POSITION_RIGHT) ? 1.0 - size.x() : 0.0;
    const double y0 = (corner & PL_POSITION_TOP) ? 1.0 - size.y() : 0.0;
    const Box2 box{{x0, y0}, {x0 + size.x(), y0 + size.y()}};
    const size_t count = std::count_if(obstructions.begin(), obstructions.end(),
                                       [&](const Vector2& p) { return box.Contains(p); });
    if (count < best_count) {
      best_count = count;
      best = corner;
    }
  }
  return best;
}

void DrawLegend(const LinePanel& panel, const AxisRange& x, const AxisRange& y,
                const std::vector<MarkLabel>& labels) {
  std::vector<const PlotSeries*> entries;
  for (const PlotSeries& series : panel.series) {
    if (!series.label.empty()) entries.push_back(&series);
  }
  if (entries.empty()) return;
  const PLINT n = static_cast<PLINT>(entries.size());
  std::vector<PLINT> opts, colours, styles, symbol_numbers;
  std::vector<PLFLT> widths, symbol_scales;
  std::vector<std::string> texts;
  std::vector<const char*> text_ptrs, symbols;
  for (const PlotSeries* series : entries) {
    PLINT opt = PL_LEGEND_NONE;
    if (series->line) opt = PL_LEGEND_LINE;
    if (series->markers) opt = (series->line ? opt : 0) | PL_LEGEND_SYMBOL;
    opts.push_back(opt);
    colours.push_back(SeriesColour(series->colour));
    styles.push_back(series->dashed ? kSeriesDashStyle : 1);
    widths.push_back(kSeriesWidth);
    symbol_numbers.push_back(series->line ? 2 : 1);
    symbol_scales.push_back(0.0);  // set below, once the scale is known
    symbols.push_back(kMarker);
    texts.push_back(EscapeText(series->label));
  }
  for (const std::string& text : texts) text_ptrs.push_back(text.c_str());

  constexpr PLFLT kSampleEms = 2.5;    // length of the line sample, in character heights
  constexpr PLFLT kTextScale = 0.85;   // of the axis text
  constexpr PLFLT kTextOffset = 0.3;   // character widths between sample and text
  constexpr PLFLT kTextSpacing = 1.7;  // character heights per entry
  constexpr PLFLT kInset = 0.02;       // of the viewport, from its corner
  // pllegend's text scale is relative to PLplot's default height, not to the current one.
  PLFLT default_mm, height_mm;
  plgchr(&default_mm, &height_mm);
  const PLFLT text_scale = kTextScale * height_mm / default_mm;
  // Likewise its symbols: the same size as the panel's markers.
  std::fill(symbol_scales.begin(), symbol_scales.end(), kMarkerScale * height_mm / default_mm);
  // pllegend takes the sample's length as a fraction of the viewport's width; a fixed length
  // keeps legends of narrow panels from growing wide.
  PLFLT vx0, vx1, vy0, vy1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  const PLFLT plot_width = kSampleEms * kTextScale * height_mm / ((vx1 - vx0) * Metrics().width_mm);
  const std::vector<PLINT> invisible(n, kInvisible);
  const std::vector<PLINT> black(n, kBlack);
  auto legend = [&](PLINT corner, bool visible, PLFLT* width, PLFLT* height) {
    plwidth(1.0);
    pllegend(width, height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             corner | PL_POSITION_INSIDE | PL_POSITION_VIEWPORT, kInset, kInset, plot_width,
             visible ? kLabelBox : kInvisible, visible ? kObstacleEdge : kInvisible, 1, 0, 0, n,
             opts.data(), kTextOffset, text_scale, kTextSpacing, 0.0,
             (visible ? black : invisible).data(), text_ptrs.data(), nullptr, nullptr, nullptr,
             nullptr, (visible ? colours : invisible).data(), styles.data(), widths.data(),
             (visible ? colours : invisible).data(), symbol_scales.data(), symbol_numbers.data(),
             symbols.data());
  };
  // PLplot measures the text only as it draws, so a first, invisible legend gives the size.
  PLFLT width = 0.0, height = 0.0;
  legend(PL_POSITION_RIGHT | PL_POSITION_TOP, false, &width, &height);
  const Vector2 size(kInset + width, kInset + height);
  legend(LegendCorner(size, LegendObstructions(panel, x, y, labels)), true, &width, &height);
}

// Margins around a panel's axes, in character heights.
struct PanelMargins {
  double left, right, bottom, top;
  double y_label_disp;  // of the y label from the axis
};

PanelMargins MarginsOf(const LinePanel& panel, const AxisRange& y) {
  PanelMargins m;
  // "v" tick labels are horizontal, 0.7 em from the axis; the y label's near edge is 0.7 em
  // inside its displacement and its far edge 0.7 em beyond it (measured on pngcairo output).
  const double ticks = kDigitEmPerChar * YTickChars(y, panel.log_y) + 0.7;
  m.y_label_disp = ticks + 1.3;
  m.left = panel.y_label.empty() ? ticks + 0.5 : m.y_label_disp + 0.9;
  m.right = 2.0;  // half the last x tick label, and a gap to the next column
  m.bottom = panel.x_label.empty() ? 2.6 : 4.4;
  m.top = panel.title.empty() ? 1.2 : 2.6;
  return m;
}

void DrawPanel(const LinePanel& panel, const Box2& cell, double char_scale) {
  const auto [x, y] = PanelRanges(panel);
  const PageMetrics page = Metrics();
  const double em_x = page.char_mm / page.width_mm;
  const double em_y = page.char_mm / page.height_mm;
  const PanelMargins m = MarginsOf(panel, y);
  // Never a viewport of no or negative size, however small the page.
  const double vx0 = cell.min.x() + m.left * em_x;
  const double vx1 = std::max(vx0 + 0.01, cell.max.x() - m.right * em_x);
  const double vy0 = cell.min.y() + m.bottom * em_y;
  const double vy1 = std::max(vy0 + 0.01, cell.max.y() - m.top * em_y);
  plvpor(vx0, vx1, vy0, vy1);
  plwind(x.min, x.max, y.min, y.max);

  plcol0(kGridGrey);
  plwidth(1.0);
  plbox("g", 0.0, 0, panel.log_y ? "gl" : "g", 0.0, 0);
  DrawMarkLines(panel, x, y);
  for (const PlotSeries& series : panel.series) DrawSeries(series, panel.log_y);
  constexpr double kMarkLabelScale = 0.8;  // of the axis text
  const std::vector<MarkLabel> labels = PlaceMarkLabels(panel, x, y, kMarkLabelScale);
  DrawMarkLabels(labels, kMarkLabelScale);

  plcol0(kBlack);
  plwidth(1.2);
  plbox("bcnst", 0.0, 0, panel.log_y ? "bcnstlv" : "bcnstv", 0.0, 0);
  if (!panel.x_label.empty()) plmtex("b", 3.2, 0.5, 0.5, EscapeText(panel.x_label).c_str());
  if (!panel.y_label.empty()) {
    plmtex("l", m.y_label_disp, 0.5, 0.5, EscapeText(panel.y_label).c_str());
  }
  if (!panel.title.empty()) {
    PLFLT default_mm, unit_mm;
    plgchr(&default_mm, &unit_mm);
    // A long title shrinks to its axes' width rather than run into the next panel.
    plschr(0.0, FitScale(panel.title, 1.1 * char_scale, (vx1 - vx0) * page.width_mm, default_mm));
    plmtex("t", 0.9, 0.5, 0.5, EscapeText(panel.title).c_str());
    plschr(0.0, char_scale);
  }
  DrawLegend(panel, x, y, labels);
}

void DrawLineFigure(const LineFigure& figure) {
  const int columns = figure.columns;
  const int count = static_cast<int>(figure.panels.size());
  const int rows = (count - 1) / columns + 1;  // no overflow for any columns >= 1
  // PLplot sizes its text for one plot on the page, in proportion to the page; a figure reads
  // best with text of a fixed size in pixels instead, shrinking somewhat with the panels so a
  // grid of many keeps room for its data: 16 px character height for a panel of 500 x 420 px
  // or more, about 13 px for a third of a 1000 x 800 page.
  constexpr double kCharPx = 16.0;
  const double cell_w_px = static_cast<double>(figure.width_px) / columns;
  const double cell_h_px = static_cast<double>(figure.height_px) / rows;
  const double shrink =
      std::sqrt(std::clamp(std::min(cell_w_px / 500.0, cell_h_px / 420.0), 0.3, 1.0));
  PLFLT default_mm, unit_mm;
  plgchr(&default_mm, &unit_mm);
  const double px_per_mm = figure.height_px / Metrics().height_mm;
  const double char_scale = kCharPx * shrink / (default_mm * px_per_mm);
  plschr(0.0, char_scale);
  const PageMetrics page = Metrics();
  const double em_y = page.char_mm / page.height_mm;

  double top = 1.0;
  if (!figure.title.empty()) {
    constexpr double kTitleScale = 1.3;
    top = 1.0 - 2.4 * kTitleScale * em_y;
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plcol0(kBlack);
    plschr(0.0, FitScale(figure.title, kTitleScale * char_scale, 0.96 * page.width_mm, default_mm));
    plptex(0.5, 0.5 * (1.0 + top), 1.0, 0.0, 0.5, EscapeText(figure.title).c_str());
    plschr(0.0, char_scale);
  }
  for (int k = 0; k < count; ++k) {
    const int row = k / columns;
    const int column = k % columns;
    const double cell_h = top / rows;
    const Box2 cell{{static_cast<double>(column) / columns, top - (row + 1) * cell_h},
                    {static_cast<double>(column + 1) / columns, top - row * cell_h}};
    DrawPanel(figure.panels[k], cell, char_scale);
  }
}

}  // namespace

void WriteHeatmapPng(const HeatmapFigure& figure, const std::string& path) {
  ValidateFigure(figure);
  WritePng(path, "heatmap", [&](const std::string& file) { Render(figure, file); });
}

void WriteMapPng(const MapFigure& figure, const std::string& path) {
  VANTAGE_THROW_UNLESS(
      figure.scene.region.boundary.vertices.size() >= 3,
      "map region boundary has " << figure.scene.region.boundary.vertices.size() << " vertices");
  VANTAGE_THROW_UNLESS(figure.width_px > 0 && figure.width_px <= kMaxPagePx,
                       "map width_px is " << figure.width_px);
  VANTAGE_THROW_UNLESS(figure.height_px > 0 && figure.height_px <= kMaxPagePx,
                       "map height_px is " << figure.height_px);
  WritePng(path, "map", [&](const std::string& file) {
    OwnStream stream;
    StartPage(figure.width_px, figure.height_px, file);
    DrawMap(figure);
  });
}

void WriteLineFigurePng(const LineFigure& figure, const std::string& path) {
  ValidateLineFigure(figure);
  WritePng(path, "line figure", [&](const std::string& file) {
    OwnStream stream;
    StartPage(figure.width_px, figure.height_px, file);
    DrawLineFigure(figure);
  });
}

}  // namespace vantage
