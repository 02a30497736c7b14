#include "vantage/vision/corner_refine.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace vantage::vision {
namespace {

// Samples along a profile: at least this many per half-window, spaced at most this far (px).
// Large tags keep their corners (mean error 0.003 px clean, 0.025 with noise) at 0.5 px steps for
// 0.6x the cost of 0.25 px (bench/vision_bench.cc); on 40 px tags 5 samples per half-window
// doubled the tracked facing error near head-on (eval-facing, 3 m, 5 degrees), 9 did not.
constexpr double kSamplesPerHalf = 9.0;
constexpr double kMaxProfileStep = 0.5;
constexpr double kEdgeMargin = 0.15;  // fraction of an edge left out at each corner
constexpr int kRecentre = 3;          // centroid re-centring passes per profile
constexpr int kMinPoints = 5;         // edge points needed for a line

// Bilinear interpolation with pixel centres at integer coordinates; nothing outside the image.
std::optional<double> Sample(const cv::Mat& grey, double u, double v) {
  const double fu = std::floor(u), fv = std::floor(v);
  const int x = static_cast<int>(fu), y = static_cast<int>(fv);
  if (x < 0 || y < 0 || x + 1 >= grey.cols || y + 1 >= grey.rows) return std::nullopt;
  const double a = u - fu, b = v - fv;
  const uint8_t* r0 = grey.ptr<uint8_t>(y);
  const uint8_t* r1 = grey.ptr<uint8_t>(y + 1);
  return (1 - b) * ((1 - a) * r0[x] + a * r0[x + 1]) + b * ((1 - a) * r1[x] + a * r1[x + 1]);
}

// The edge's offset along `n` from `p` (px): the centroid of the positive (dark-to-bright along
// n) gradient over [-half, half], re-centred on itself so the window holds the whole edge.
std::optional<double> EdgeOffset(const cv::Mat& grey, const Eigen::Vector2d& p,
                                 const Eigen::Vector2d& n, double half, double min_contrast) {
  double centre = 0.0;
  const double step = std::min(kMaxProfileStep, half / kSamplesPerHalf);
  const int steps = static_cast<int>(std::floor(2.0 * half / step));
  std::vector<double> profile(steps + 1);
  for (int pass = 0; pass < kRecentre; ++pass) {
    for (int k = 0; k <= steps; ++k) {
      const double s = centre - half + k * step;
      const auto value = Sample(grey, p.x() + s * n.x(), p.y() + s * n.y());
      if (!value) return std::nullopt;
      profile[k] = *value;
    }
    double weight = 0.0, moment = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double g = std::max(0.0, profile[k + 1] - profile[k]);
      weight += g;
      moment += g * (centre - half + (k + 0.5) * step);
    }
    if (weight < min_contrast) return std::nullopt;
    const double next = moment / weight;
    if (std::abs(next) > half) return std::nullopt;  // wandered off to another edge
    const bool settled = std::abs(next - centre) < 0.01;
    centre = next;
    if (settled) break;
  }
  return centre;
}

struct Line {
  Eigen::Vector2d point;      // a point on it (px)
  Eigen::Vector2d direction;  // unit
};

// Total least squares, then again without points beyond 3 robust sigmas.
std::optional<Line> FitLine(std::vector<Eigen::Vector2d> points) {
  for (int pass = 0; pass < 2; ++pass) {
    if (static_cast<int>(points.size()) < kMinPoints) return std::nullopt;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : points) mean += q;
    mean /= points.size();
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& q : points) scatter += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
    const Eigen::Vector2d direction = eigen.eigenvectors().col(1);
    const Eigen::Vector2d normal(-direction.y(), direction.x());
    if (pass == 1) return Line{mean, direction};
    std::vector<double> residuals;
    for (const auto& q : points) residuals.push_back(std::abs((q - mean).dot(normal)));
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(0.05, 3.0 * 1.4826 * sorted[sorted.size() / 2]);
    std::vector<Eigen::Vector2d> kept;
    for (size_t i = 0; i < points.size(); ++i) {
      if (residuals[i] <= limit) kept.push_back(points[i]);
    }
    points = kept;
  }
  return std::nullopt;
}

// Evidence of whether the edge on `line` between `a` and `b` (its central part) is aliased: a
// staircase of whole pixels (a point-sampled render, a thresholded or oversharpened image). On
// each scanline, of the two pixels whose centres bracket the fitted edge, a pixel that integrates
// light over its area (or optics that blur) is partly covered by each side unless the edge lies
// on their common boundary: the grey of the more mixed one is off both sides' (their outer
// neighbours') by the edge's distance from that boundary (0-0.5 of the contrast, 0.25 on average
// over random positions). A point sample is on one side, off only by the noise.
struct GradedCount {
  int counted = 0;      // scanlines with contrast
  double graded = 0.0;  // the sum over them of that grey's distance from both sides (0-0.5)
};

GradedCount CountGraded(const cv::Mat& grey, const Line& line, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b, double min_contrast) {
  GradedCount count;
  const Eigen::Vector2d d = b - a;
  const bool vertical = std::abs(d.y()) > std::abs(d.x());  // scan rows, else columns
  const double along = vertical ? line.direction.y() : line.direction.x();
  if (std::abs(along) < 1e-9) return count;
  const double start = vertical ? a.y() : a.x(), span = vertical ? d.y() : d.x();
  const double s0 = start + kEdgeMargin * span, s1 = start + (1.0 - kEdgeMargin) * span;
  for (int s = static_cast<int>(std::ceil(std::min(s0, s1)));
       s <= static_cast<int>(std::floor(std::max(s0, s1))); ++s) {
    const double t = (s - (vertical ? line.point.y() : line.point.x())) / along;
    const Eigen::Vector2d crossing = line.point + t * line.direction;
    const double r = vertical ? crossing.x() : crossing.y();
    const int c = static_cast<int>(std::floor(r));
    double values[4];
    bool inside = true;
    for (int i = 0; i < 4 && inside; ++i) {
      const int x = vertical ? c - 1 + i : s, y = vertical ? s : c - 1 + i;
      inside = x >= 0 && y >= 0 && x < grey.cols && y < grey.rows;
      if (inside) values[i] = grey.at<uint8_t>(y, x);
    }
    if (!inside) continue;
    const double lo = std::min(values[0], values[3]);
    const double contrast = std::abs(values[3] - values[0]);
    if (contrast < min_contrast) continue;
    ++count.counted;
    double off_sides = 0.0;
    for (int i = 1; i <= 2; ++i) {
      const double level = (values[i] - lo) / contrast;
      off_sides = std::max(off_sides, std::min(level, 1.0 - level));
    }
    count.graded += off_sides;
  }
  return count;
}

std::optional<Eigen::Vector2d> Intersect(const Line& a, const Line& b) {
  // a.point + s a.direction = b.point + t b.direction
  Eigen::Matrix2d m;
  m.col(0) = a.direction;
  m.col(1) = -b.direction;
  if (std::abs(m.determinant()) < 1e-6) return std::nullopt;
  const Eigen::Vector2d st = m.inverse() * (b.point - a.point);
  return a.point + st(0) * a.direction;
}

}  // namespace

std::optional<std::array<Eigen::Vector2d, 4>> RefineTagCorners(
    const cv::Mat& grey, const std::array<Eigen::Vector2d, 4>& corners_px,
    const CornerRefineConfig& config) {
  if (grey.empty() || grey.type() != CV_8UC1 || config.border_cells < 3) return std::nullopt;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int i = 0; i < 4; ++i) {
    centre += 0.25 * corners_px[i];
  }
  std::array<Line, 4> lines;
  GradedCount graded;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = corners_px[i], b = corners_px[(i + 1) % 4];
    const double length = (b - a).norm();
    const Eigen::Vector2d along = (b - a) / length;
    Eigen::Vector2d n(-along.y(), along.x());
    if (n.dot(0.5 * (a + b) - centre) < 0.0) n = -n;  // outward: dark border to bright surround
    // Profiles run across the edge, so what bounds them is the cell size across it: the tag's
    // extent along n (the opposite edge's distance) over its cells. A tag seen obliquely has
    // narrow cells across its long edges and full-size ones across the others.
    const Eigen::Vector2d opposite = 0.5 * (corners_px[(i + 2) % 4] + corners_px[(i + 3) % 4]);
    const double cell = std::abs((0.5 * (a + b) - opposite).dot(n)) / config.border_cells;
    if (!(cell >= config.min_cell_px)) return std::nullopt;
    const double half = std::min(0.45 * cell, 3.0);
    const int samples =
        std::clamp(static_cast<int>(length * (1.0 - 2.0 * kEdgeMargin)), kMinPoints, 60);
    std::vector<Eigen::Vector2d> points;
    for (int k = 0; k < samples; ++k) {
      const double t = kEdgeMargin + (1.0 - 2.0 * kEdgeMargin) * (k + 0.5) / samples;
      const Eigen::Vector2d p = a + t * (b - a);
      if (const auto offset = EdgeOffset(grey, p, n, half, config.min_contrast)) {
        points.push_back(p + *offset * n);
      }
    }
    const auto line = FitLine(points);
    if (!line) return std::nullopt;
    const GradedCount edge = CountGraded(grey, *line, a, b, config.min_contrast);
    graded.counted += edge.counted;
    graded.graded += edge.graded;
    lines[i] = *line;
  }
  // An aliased edge's points follow its staircase, not the edge; over the few steps of a small
  // tag's edge they do not average out, and the fitted corners were worse than libapriltag's
  // (ViSP point-sampled renders: up to 0.77 vs 0.39 px at 3 m). The evidence is averaged over
  // the four edges: one edge along a pixel boundary looks the same either way (a level camera
  // at a tag's height puts both horizontal edges there), the others tell.
  if (config.min_edge_grey > 0.0 &&
      (graded.counted < 3 ||
       graded.graded < config.min_edge_grey * static_cast<double>(graded.counted))) {
    return std::nullopt;
  }
  std::array<Eigen::Vector2d, 4> refined;
  for (int i = 0; i < 4; ++i) {
    // Corner i joins edge i - 1 (into it) and edge i (out of it).
    const auto corner = Intersect(lines[(i + 3) % 4], lines[i]);
    if (!corner || (*corner - corners_px[i]).norm() > config.max_shift_px) return std::nullopt;
    refined[i] = *corner;
  }
  return refined;
}

}  // namespace vantage::vision
