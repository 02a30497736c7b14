#include "vantage/src/plot.h"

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

#include "vantage/src/error.h"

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
  kColour0Count = 11,
};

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
void CreateEmptyFile(const std::string& temp_path, const std::string& path) {
  std::FILE* file = std::fopen(temp_path.c_str(), "wb");
  const int error = errno;
  VANTAGE_THROW_UNLESS(file != nullptr, "cannot write heatmap PNG '"
                                            << path << "' (temporary '" << temp_path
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
  const PLINT r[kColour0Count] = {255, 0, 230, 170, 60, 255, 30, 70, 150, 20, 245};
  const PLINT g[kColour0Count] = {255, 0, 40, 170, 60, 255, 90, 140, 150, 150, 243};
  const PLINT b[kColour0Count] = {255, 0, 40, 170, 60, 255, 200, 230, 150, 60, 235};
  const PLFLT alpha[kColour0Count] = {1.0, 1.0, 1.0, 1.0, 1.0, 0.8, 1.0, 0.35, 1.0, 1.0, 1.0};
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
  VANTAGE_THROW_UNLESS(HasPngCairo(),
                       "PLplot has no pngcairo device; install "
                       "plplot-driver-cairo to write "
                           << what << " PNGs");
  // Held until the rename: the temporary's name is per process, not per call.
  std::lock_guard<std::mutex> lock(PlplotMutex());
  TempFile temp(path + ".tmp" + std::to_string(::getpid()));
  CreateEmptyFile(temp.path(), path);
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

void DrawFovWedge(const MapRobot& robot, double range) {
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

void DrawMapPaths(const std::vector<MapPath>& paths) {
  for (const MapPath& path : paths) {
    const PLINT colour = path.kind == MapPath::Kind::kTarget  ? kTargetRed
                         : path.kind == MapPath::Kind::kRobot ? kRobotBlue
                                                              : kOptimumGreen;
    if (path.points.size() >= 2) DrawPolyline(path.points, colour, 1.5);
  }
}

void DrawMap(const MapFigure& figure) {
  Box2 window = BoundingBox(figure.region.boundary);
  const double margin = 0.04 * std::max(window.width(), window.height());
  window.min -= Vector2::Constant(margin);
  window.max += Vector2::Constant(margin);
  const double extent = std::max(window.width(), window.height());
  plvpas(0.13, 0.95, 0.1, 0.9, window.height() / window.width());
  plwind(window.min.x(), window.max.x(), window.min.y(), window.max.y());
  FillPolygon(figure.region.boundary.vertices, kFloor, kFloor, 0.0);
  // Wedges first, so obstacles (which block the view) and paths stay legible on top of them.
  const double range = figure.fov_range > 0.0 ? figure.fov_range : 0.15 * extent;
  for (const MapRobot& robot : figure.robots) {
    if (robot.active && robot.fov > 0.0) DrawFovWedge(robot, range);
  }
  DrawRegion(figure.region);
  DrawMapPaths(figure.paths);
  const double half = 0.012 * extent;
  for (const MapRobot& robot : figure.robots) {
    const Vector2 d(half, half);
    const Vector2 p = robot.position;
    FillPolygon({p - d, p + Vector2(half, -half), p + d, p + Vector2(-half, half)},
                robot.active ? kRobotBlue : kReleasedGrey, kBlack, 1.2);
    DrawLabel(p + Vector2(0.0, -3.2 * half), "R" + std::to_string(robot.id), kBlack);
  }
  for (const MapTarget& target : figure.targets) {
    DrawArrow(target.pose.position(), target.pose.theta, kArrowFraction * extent, kTargetRed);
    FillPolygon(Circle(target.pose.position(), kTargetDotFraction * extent), kTargetRed, kBlack,
                1.5);
    DrawLabel(target.pose.position() + Vector2(0.0, -3.2 * half), "T" + std::to_string(target.id),
              kTargetRed);
  }
  DrawAxes(figure.title.empty() ? "Top-down map" : EscapeText(figure.title));
}

}  // namespace

void WriteHeatmapPng(const HeatmapFigure& figure, const std::string& path) {
  ValidateFigure(figure);
  WritePng(path, "heatmap", [&](const std::string& file) { Render(figure, file); });
}

void WriteMapPng(const MapFigure& figure, const std::string& path) {
  VANTAGE_THROW_UNLESS(
      figure.region.boundary.vertices.size() >= 3,
      "map region boundary has " << figure.region.boundary.vertices.size() << " vertices");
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

}  // namespace vantage
