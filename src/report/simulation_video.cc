#include "vantage/report/simulation_video.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include <opencv2/imgproc.hpp>

#include "vantage/core/error.h"
#include "vantage/core/numbers.h"

namespace vantage::report {
namespace {

// Sub-pixel bits for OpenCV's drawing calls: coordinates are passed times 16.
constexpr int kShift = 4;
constexpr double kSubPixel = 1 << kShift;

constexpr double kWedgeLength = 2.5;  // m, field-of-view wedge
constexpr double kWedgeAlpha = 0.28;  // opacity of the wedge fill

// Colours (BGR).
const cv::Scalar kOutside(255, 255, 255);
const cv::Scalar kFloor(232, 232, 232);
const cv::Scalar kWall(0, 0, 0);
const cv::Scalar kObstacleFill(150, 150, 150);
const cv::Scalar kObstacleEdge(85, 85, 85);
const cv::Scalar kRobotActive(205, 90, 20);
const cv::Scalar kRobotInactive(170, 170, 170);
const cv::Scalar kRobotEdge(40, 40, 40);
const cv::Scalar kRobotPath(190, 100, 30);
const cv::Scalar kBeliefPath(235, 185, 140);  // a lighter blue: where the robot believed it was
const cv::Scalar kTarget(30, 30, 215);
const cv::Scalar kTargetPath(110, 110, 240);
const cv::Scalar kOptimumPath(60, 160, 40);
const cv::Scalar kEstimate(0, 140, 255);
const cv::Scalar kWedge(255, 175, 90);
const cv::Scalar kWedgeEdge(245, 205, 160);
const cv::Scalar kObserve(60, 140, 40);
const cv::Scalar kText(0, 0, 0);
const cv::Scalar kHalo(255, 255, 255);
const cv::Scalar kPanel(40, 40, 40);

// W (m) -> pixel coordinates (pixel centres at integers), as documented at DrawTopDown.
class Mapping {
 public:
  Mapping(const Box2& box, int width_px, int height_px) {
    const double area_w = width_px - 2.0 * kTopDownMarginPx;
    const double area_h = height_px - kTopDownMarginPx - kTopDownTopMarginPx;
    scale_ = std::min(area_w / box.width(), area_h / box.height());
    x0_ = box.min.x();
    y1_ = box.max.y();
    left_ = kTopDownMarginPx + (area_w - scale_ * box.width()) / 2.0;
    top_ = kTopDownTopMarginPx + (area_h - scale_ * box.height()) / 2.0;
  }
  double scale() const { return scale_; }  // px/m
  cv::Point2d Pixel(const Vector2& p) const {
    return {left_ + scale_ * (p.x() - x0_), top_ + scale_ * (y1_ - p.y())};
  }
  // The same point in OpenCV's shifted fixed-point coordinates.
  cv::Point Fixed(const Vector2& p) const { return ToFixed(Pixel(p)); }
  static cv::Point ToFixed(const cv::Point2d& q) {
    return {static_cast<int>(std::lround(q.x * kSubPixel)),
            static_cast<int>(std::lround(q.y * kSubPixel))};
  }

 private:
  double scale_ = 1.0, x0_ = 0.0, y1_ = 0.0, left_ = 0.0, top_ = 0.0;
};

std::vector<cv::Point> FixedPolygon(const Polygon& polygon, const Mapping& map) {
  std::vector<cv::Point> points;
  points.reserve(polygon.vertices.size());
  for (const Vector2& v : polygon.vertices) points.push_back(map.Fixed(v));
  return points;
}

// A path as fixed-point pixels, dropping points closer than a pixel to the last one kept: long
// runs otherwise cost thousands of sub-pixel segments a frame and change nothing visible.
std::vector<cv::Point> FixedPath(const std::vector<Vector2>& path, const Mapping& map) {
  std::vector<cv::Point> points;
  cv::Point2d last;
  for (size_t i = 0; i < path.size(); ++i) {
    const cv::Point2d q = map.Pixel(path[i]);
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
    const bool is_last = i + 1 == path.size();
    if (!points.empty() && !is_last && std::hypot(q.x - last.x, q.y - last.y) < 1.0) continue;
    points.push_back(Mapping::ToFixed(q));
    last = q;
  }
  return points;
}

// Fills the polygon (fixed-point) with `colour` at opacity `alpha`, blending only inside its
// bounding box so that a wedge costs its own area rather than the whole canvas.
void FillTranslucent(cv::Mat& canvas, const std::vector<cv::Point>& polygon,
                     const cv::Scalar& colour, double alpha) {
  cv::Rect box = cv::boundingRect(polygon);
  box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2,
                 (box.height >> kShift) + 2) &
        cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (box.empty()) return;
  cv::Mat roi = canvas(box);
  cv::Mat layer = roi.clone();
  std::vector<cv::Point> local = polygon;
  const cv::Point offset(box.x << kShift, box.y << kShift);
  for (cv::Point& p : local) p -= offset;
  cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{local}, colour, cv::LINE_AA, kShift);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

// A dashed line between pixel points a and b (6 px on, 4 px off).
void DashedLine(cv::Mat& canvas, const cv::Point2d& a, const cv::Point2d& b,
                const cv::Scalar& colour) {
  const cv::Point2d d = b - a;
  const double length = std::hypot(d.x, d.y);
  if (!(length > 0.0) || !std::isfinite(length)) return;
  const cv::Point2d u = d / length;
  for (double s = 0.0; s < length; s += 10.0) {
    const double e = std::min(s + 6.0, length);
    cv::line(canvas, Mapping::ToFixed(a + u * s), Mapping::ToFixed(a + u * e), colour, 1,
             cv::LINE_AA, kShift);
  }
}

// Text with a white halo, so labels stay readable over paths, wedges and obstacles.
void Label(cv::Mat& canvas, const std::string& text, cv::Point origin, double font_scale) {
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, kHalo, 3, cv::LINE_AA);
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, kText, 1, cv::LINE_AA);
}

cv::Point Rounded(const cv::Point2d& q) {
  return {static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y))};
}

// The W -> pixel mapping of a scene's boundary on a canvas of that size.
Mapping CheckedMapping(const Polygon& boundary, int width_px, int height_px) {
  VANTAGE_THROW_UNLESS(width_px >= 64 && width_px <= 8192 && height_px >= 64 && height_px <= 8192,
                       "top-down view size is " << width_px << " x " << height_px << " px");
  VANTAGE_THROW_UNLESS(boundary.vertices.size() >= 3, "top-down view: the boundary has "
                                                          << boundary.vertices.size()
                                                          << " vertices");
  const Box2 box = BoundingBox(boundary);
  VANTAGE_THROW_UNLESS(
      box.width() > 0.0 && box.height() > 0.0 && std::isfinite(box.width()) &&
          std::isfinite(box.height()),
      "top-down view: the boundary spans " << box.width() << " x " << box.height() << " m");
  return Mapping(box, width_px, height_px);
}

// The floor inside the boundary and the obstacles on it.
void DrawFloor(cv::Mat& canvas, const Region& region, const Mapping& map) {
  const std::vector<cv::Point> outline = FixedPolygon(region.boundary, map);
  cv::fillPoly(canvas, std::vector<std::vector<cv::Point>>{outline}, kFloor, cv::LINE_AA, kShift);
  for (const Obstacle& obstacle : region.obstacles) {
    if (obstacle.polygon.vertices.size() < 3) continue;
    const std::vector<std::vector<cv::Point>> polygon{FixedPolygon(obstacle.polygon, map)};
    cv::fillPoly(canvas, polygon, kObstacleFill, cv::LINE_AA, kShift);
    cv::polylines(canvas, polygon, true, kObstacleEdge, 1, cv::LINE_AA, kShift);
  }
}

// The active robots' field-of-view wedges.
void DrawWedges(cv::Mat& canvas, const std::vector<TopDownRobot>& robots, const Mapping& map) {
  for (const TopDownRobot& robot : robots) {
    if (!robot.active || !(robot.fov > 0.0)) continue;
    const double fov = std::min(robot.fov, 2.0 * M_PI);
    const int steps = std::max(2, static_cast<int>(std::ceil(fov / (4.0 * kRadPerDeg))));
    std::vector<cv::Point> wedge{map.Fixed(robot.position)};
    for (int i = 0; i <= steps; ++i) {
      const double angle = robot.view_direction - fov / 2.0 + fov * i / steps;
      wedge.push_back(map.Fixed(robot.position + kWedgeLength * UnitVector(angle)));
    }
    FillTranslucent(canvas, wedge, kWedge, kWedgeAlpha);
    // A paler edge than the robot paths, so that a wedge's side is not read as a path.
    cv::polylines(canvas, std::vector<std::vector<cv::Point>>{wedge}, true, kWedgeEdge, 1,
                  cv::LINE_AA, kShift);
  }
}

// Sizes of the marks (px): in metres as a person or a robot would be, clamped so that they stay
// visible on a small canvas and do not swamp a large one.
struct MarkSizes {
  double dot = 0.0;    // a target's dot radius
  double arrow = 0.0;  // a facing arrow's length
  double half = 0.0;   // half a robot square's side
};

MarkSizes MarkSizesAt(double scale) {
  return {std::clamp(0.12 * scale, 3.0, 9.0), std::clamp(0.55 * scale, 14.0, 40.0),
          std::clamp(0.18 * scale, 4.0, 12.0)};
}

// The paths: robots' with a hollow square where the robot started, targets' and the optimum's.
void DrawPaths(cv::Mat& canvas, const TopDownScene& scene, const Mapping& map,
               const MarkSizes& size) {
  for (const TopDownPath& path : scene.paths) {
    const std::vector<std::vector<cv::Point>> line{FixedPath(path.points, map)};
    if (line[0].size() < 2) continue;
    const cv::Scalar colour = path.kind == TopDownPath::Kind::kRobot    ? kRobotPath
                              : path.kind == TopDownPath::Kind::kTarget ? kTargetPath
                              : path.kind == TopDownPath::Kind::kBelief ? kBeliefPath
                                                                        : kOptimumPath;
    cv::polylines(canvas, line, false, colour, 1, cv::LINE_AA, kShift);
    if (path.kind != TopDownPath::Kind::kRobot) continue;
    // A hollow square where the robot started, as in the paper's Figs. 4 and 6.
    const cv::Point corner = Mapping::ToFixed(cv::Point2d(0.6 * size.half, 0.6 * size.half));
    cv::rectangle(canvas, line[0].front() - corner, line[0].front() + corner, kRobotPath, 1,
                  cv::LINE_AA, kShift);
  }
}

// The localization landmarks: a beacon's triangle, a wall tag's bar with a tick toward the room.
void DrawLandmarks(cv::Mat& canvas, const std::vector<TopDownLandmark>& landmarks,
                   const Mapping& map, const MarkSizes& size) {
  for (const TopDownLandmark& l : landmarks) {
    const cv::Point2d c = map.Pixel(l.position);
    if (l.kind == TopDownLandmark::Kind::kRangeBeacon) {
      const double h = 0.8 * size.half;
      const std::vector<cv::Point> triangle{Mapping::ToFixed(c + cv::Point2d(-h, 0.8 * h)),
                                            Mapping::ToFixed(c + cv::Point2d(h, 0.8 * h)),
                                            Mapping::ToFixed(c + cv::Point2d(0.0, -0.9 * h))};
      cv::fillPoly(canvas, std::vector<std::vector<cv::Point>>{triangle}, kWall, cv::LINE_AA,
                   kShift);
      continue;
    }
    // Image y points down: the normal (cos, sin) in W is (cos, -sin) in pixels.
    const cv::Point2d n(std::cos(l.facing), -std::sin(l.facing)), along(-n.y, n.x);
    cv::line(canvas, Mapping::ToFixed(c - size.half * along),
             Mapping::ToFixed(c + size.half * along), kWall, 3, cv::LINE_AA, kShift);
    cv::line(canvas, Mapping::ToFixed(c), Mapping::ToFixed(c + size.half * n), kWall, 1,
             cv::LINE_AA, kShift);
  }
}

// A dashed line from each active robot to each target it observes.
void DrawObservationLines(cv::Mat& canvas, const TopDownScene& scene, const Mapping& map) {
  for (const TopDownRobot& robot : scene.robots) {
    if (!robot.active) continue;
    for (int id : robot.target_ids) {
      for (const TopDownTarget& target : scene.targets) {
        if (target.id != id) continue;
        DashedLine(canvas, map.Pixel(robot.position), map.Pixel(target.pose.position()), kObserve);
      }
    }
  }
}

// Each target: the estimate's ring and arrow, then the true dot, arrow and label.
void DrawTargets(cv::Mat& canvas, const std::vector<TopDownTarget>& targets, const Mapping& map,
                 const MarkSizes& size) {
  for (const TopDownTarget& target : targets) {
    if (target.estimate) {
      const cv::Point2d e = map.Pixel(target.estimate->position());
      const cv::Point2d tip = e + size.arrow * cv::Point2d(std::cos(target.estimate->theta),
                                                           -std::sin(target.estimate->theta));
      cv::arrowedLine(canvas, Mapping::ToFixed(e), Mapping::ToFixed(tip), kEstimate, 2, cv::LINE_AA,
                      kShift, 0.3);
      cv::circle(canvas, Mapping::ToFixed(e), static_cast<int>((size.dot + 2.0) * kSubPixel),
                 kEstimate, 2, cv::LINE_AA, kShift);
    }
    const cv::Point2d c = map.Pixel(target.pose.position());
    const cv::Point2d tip =
        c + size.arrow * cv::Point2d(std::cos(target.pose.theta), -std::sin(target.pose.theta));
    cv::arrowedLine(canvas, Mapping::ToFixed(c), Mapping::ToFixed(tip), kTarget, 2, cv::LINE_AA,
                    kShift, 0.3);
    cv::circle(canvas, Mapping::ToFixed(c), static_cast<int>(size.dot * kSubPixel), kTarget,
               cv::FILLED, cv::LINE_AA, kShift);
    Label(canvas, "T" + std::to_string(target.id),
          Rounded(c + cv::Point2d(size.dot + 3.0, size.dot + 12.0)), 0.45);
  }
}

// Each robot: its square (blue when active, grey when not), its view tick and its label.
void DrawRobots(cv::Mat& canvas, const std::vector<TopDownRobot>& robots, const Mapping& map,
                const MarkSizes& size) {
  for (const TopDownRobot& robot : robots) {
    const cv::Point2d c = map.Pixel(robot.position);
    const cv::Point2d h(size.half, size.half);
    cv::rectangle(canvas, Mapping::ToFixed(c - h), Mapping::ToFixed(c + h),
                  robot.active ? kRobotActive : kRobotInactive, cv::FILLED, cv::LINE_AA, kShift);
    cv::rectangle(canvas, Mapping::ToFixed(c - h), Mapping::ToFixed(c + h), kRobotEdge, 1,
                  cv::LINE_AA, kShift);
    // A tick along the view direction, so a released robot's camera aim still shows.
    const cv::Point2d aim(std::cos(robot.view_direction), -std::sin(robot.view_direction));
    cv::line(canvas, Mapping::ToFixed(c), Mapping::ToFixed(c + aim * (size.half * 1.8)), kRobotEdge,
             1, cv::LINE_AA, kShift);
    Label(canvas, "R" + std::to_string(robot.id),
          Rounded(c + cv::Point2d(size.half + 3.0, -size.half - 3.0)), 0.45);
  }
}

// The time at the top right, the title at the top left cut to the room left beside it.
void DrawHeading(cv::Mat& canvas, const std::string& full_title, std::optional<double> time) {
  const int width_px = canvas.cols;
  char time_text[48] = "";
  if (time) std::snprintf(time_text, sizeof(time_text), "t = %.2f s", *time);
  int baseline = 0;
  const double font = 0.55;
  const cv::Size time_size =
      cv::getTextSize(time_text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
  const int text_y = 20;
  cv::putText(canvas, time_text, cv::Point(width_px - kTopDownMarginPx - time_size.width, text_y),
              cv::FONT_HERSHEY_SIMPLEX, font, kText, 1, cv::LINE_AA);
  std::string title = full_title;
  const int room = width_px - 2 * kTopDownMarginPx - time_size.width - 20;
  while (!title.empty() &&
         cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width > room) {
    title.resize(title.size() > 4 ? title.size() - 4 : 0);
    if (!title.empty()) title += "...";
  }
  if (!title.empty()) {
    cv::putText(canvas, title, cv::Point(kTopDownMarginPx, text_y), cv::FONT_HERSHEY_SIMPLEX, font,
                kText, 1, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat DrawTopDown(const TopDownScene& scene, int width_px, int height_px) {
  const Mapping map = CheckedMapping(scene.region.boundary, width_px, height_px);
  cv::Mat canvas(height_px, width_px, CV_8UC3, kOutside);
  DrawFloor(canvas, scene.region, map);
  // Wedges under everything else, so they tint the floor but never hide a robot or a target.
  DrawWedges(canvas, scene.robots, map);
  const std::vector<std::vector<cv::Point>> walls{FixedPolygon(scene.region.boundary, map)};
  cv::polylines(canvas, walls, true, kWall, 2, cv::LINE_AA, kShift);
  const MarkSizes size = MarkSizesAt(map.scale());
  DrawLandmarks(canvas, scene.landmarks, map, size);
  DrawPaths(canvas, scene, map, size);
  DrawObservationLines(canvas, scene, map);
  DrawTargets(canvas, scene.targets, map, size);
  DrawRobots(canvas, scene.robots, map, size);
  DrawHeading(canvas, scene.title, scene.time);
  return canvas;
}

cv::Mat ComposeVideoFrame(const cv::Mat& topdown,
                          const std::vector<std::pair<std::string, cv::Mat>>& cameras,
                          int height_px) {
  VANTAGE_THROW_UNLESS(height_px >= 16 && height_px <= 8192,
                       "video frame height is " << height_px << " px");
  VANTAGE_THROW_UNLESS(
      !topdown.empty() && topdown.type() == CV_8UC3,
      "video frame: the top-down image is empty or not BGR (type " << topdown.type() << ")");
  for (const auto& [caption, image] : cameras) {
    VANTAGE_THROW_UNLESS(image.empty() || image.type() == CV_8UC1 || image.type() == CV_8UC3 ||
                             image.type() == CV_8UC4,
                         "video frame: camera image '" << caption << "' has type " << image.type());
  }

  const int topdown_w = std::max(
      1,
      static_cast<int>(std::lround(topdown.cols * static_cast<double>(height_px) / topdown.rows)));
  const int panel_w = static_cast<int>(std::lround(height_px * 4.0 / 3.0));
  const int total_w = (topdown_w + panel_w + 1) / 2 * 2;
  cv::Mat frame(height_px, total_w, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat left = frame(cv::Rect(0, 0, topdown_w, height_px));
  if (topdown.rows == height_px) {
    topdown.copyTo(left);
  } else {
    cv::resize(topdown, left, left.size(), 0, 0,
               topdown.rows > height_px ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  cv::Mat panel = frame(cv::Rect(topdown_w, 0, panel_w, height_px));
  panel.setTo(kPanel);

  const int n = static_cast<int>(cameras.size());
  if (n == 0) {
    const std::string text = "no active camera";
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.7, 1, &baseline);
    cv::putText(panel, text, cv::Point((panel_w - size.width) / 2, (height_px + size.height) / 2),
                cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
    return frame;
  }

  // The grid whose smallest image scale is largest; an empty image counts as 4:3.
  auto image_size = [](const cv::Mat& m) {
    return m.empty() ? cv::Size(640, 480) : cv::Size(m.cols, m.rows);
  };
  int best_cols = 1;
  double best_scale = -1.0;
  for (int cols = 1; cols <= n; ++cols) {
    const int rows = (n + cols - 1) / cols;
    const double cell_w = static_cast<double>(panel_w / cols), cell_h = height_px / rows;
    double scale = INFINITY;
    for (const auto& camera : cameras) {
      const cv::Size size = image_size(camera.second);
      scale = std::min(scale, std::min(cell_w / size.width, cell_h / size.height));
    }
    if (scale > best_scale) {
      best_scale = scale;
      best_cols = cols;
    }
  }
  const int cols = best_cols, rows = (n + cols - 1) / cols;
  const int cell_w = panel_w / cols, cell_h = height_px / rows;
  const double font = cell_h >= 200 ? 0.5 : 0.38;
  cv::Mat scaled;
  for (int i = 0; i < n; ++i) {
    const auto& [caption, image] = cameras[i];
    const cv::Rect cell((i % cols) * cell_w + 1, (i / cols) * cell_h + 1, cell_w - 2, cell_h - 2);
    const cv::Size size = image_size(image);
    const double scale = std::min(static_cast<double>(cell.width) / size.width,
                                  static_cast<double>(cell.height) / size.height);
    const int w = std::max(1, static_cast<int>(scale * size.width));
    const int h = std::max(1, static_cast<int>(scale * size.height));
    const cv::Rect place(cell.x + (cell.width - w) / 2, cell.y + (cell.height - h) / 2, w, h);
    cv::Mat target = panel(place);
    if (image.empty()) {
      target.setTo(cv::Scalar(0, 0, 0));
    } else {
      const int interpolation = scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR;
      if (image.type() == CV_8UC3) {
        cv::resize(image, target, target.size(), 0, 0, interpolation);
      } else {
        // Resize before converting: the grey image is a third of the pixels to scale.
        cv::resize(image, scaled, target.size(), 0, 0, interpolation);
        cv::cvtColor(scaled, target,
                     image.type() == CV_8UC1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
      }
    }
    if (!caption.empty()) {
      int baseline = 0;
      const cv::Size text = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
      const cv::Rect band = cv::Rect(place.x, place.y, std::min(text.width + 8, place.width),
                                     std::min(text.height + baseline + 6, place.height));
      panel(band).setTo(cv::Scalar(0, 0, 0));
      cv::putText(panel, caption, cv::Point(place.x + 4, place.y + 3 + text.height),
                  cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
  return frame;
}

VideoSink::VideoSink(std::string path, double fps) : path_(std::move(path)), fps_(fps) {
  VANTAGE_THROW_UNLESS(!path_.empty(), "video path is empty");
  VANTAGE_THROW_UNLESS(std::isfinite(fps) && fps > 0.0 && fps <= 240.0,
                       "video '" << path_ << "': fps is " << fps);
  // Hidden, in the same folder (so the rename stays on one file system), with the process id
  // (so two runs aiming at one path do not share it), keeping the extension that tells FFmpeg
  // the container.
  const std::filesystem::path p(path_);
  const std::string extension = p.has_extension() ? p.extension().string() : ".mp4";
  temp_path_ = (p.parent_path() /
                ("." + p.stem().string() + ".partial-" + std::to_string(::getpid()) + extension))
                   .string();
}

VideoSink::~VideoSink() { Discard(); }

VideoSink::VideoSink(VideoSink&& other) noexcept
    : path_(std::move(other.path_)),
      temp_path_(std::move(other.temp_path_)),
      fps_(other.fps_),
      writer_(std::move(other.writer_)),
      size_(other.size_),
      frames_(other.frames_),
      finished_(other.finished_) {
  other.finished_ = true;  // a moved-from sink writes nothing and removes nothing
}

VideoSink& VideoSink::operator=(VideoSink&& other) noexcept {
  if (this != &other) {
    Discard();
    path_ = std::move(other.path_);
    temp_path_ = std::move(other.temp_path_);
    fps_ = other.fps_;
    writer_ = std::move(other.writer_);
    size_ = other.size_;
    frames_ = other.frames_;
    finished_ = other.finished_;
    other.finished_ = true;
  }
  return *this;
}

void VideoSink::Write(const cv::Mat& frame_bgr) {
  VANTAGE_DEMAND(!finished_);
  VANTAGE_THROW_UNLESS(
      !frame_bgr.empty() && (frame_bgr.type() == CV_8UC3 || frame_bgr.type() == CV_8UC1),
      "video '" << path_ << "': frame is empty or not 8-bit BGR/grey (type " << frame_bgr.type()
                << ")");
  if (!writer_) {
    // Codecs want even sizes; an odd first frame sets the next even size up.
    size_ = cv::Size((frame_bgr.cols + 1) / 2 * 2, (frame_bgr.rows + 1) / 2 * 2);
    writer_ = std::make_unique<cv::VideoWriter>(
        temp_path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_, size_, true);
    const bool opened = writer_->isOpened();
    if (!opened) Discard();
    VANTAGE_THROW_UNLESS(opened, "video '" << path_ << "' cannot be written (FFmpeg MPEG-4 at "
                                           << size_.width << " x " << size_.height << " px)");
  }
  cv::Mat bgr = frame_bgr;
  if (bgr.type() == CV_8UC1) cv::cvtColor(frame_bgr, bgr, cv::COLOR_GRAY2BGR);
  if (bgr.size() != size_) {
    const cv::Size gap = size_ - bgr.size();
    cv::Mat fitted;
    if (gap.width >= 0 && gap.height >= 0 && gap.width <= 1 && gap.height <= 1) {
      // Only the rounding to even: pad a row or column instead of blurring by resampling.
      cv::copyMakeBorder(bgr, fitted, 0, gap.height, 0, gap.width, cv::BORDER_REPLICATE);
    } else {
      cv::resize(bgr, fitted, size_, 0, 0, cv::INTER_AREA);
    }
    bgr = fitted;
  }
  writer_->write(bgr);
  ++frames_;
}

void VideoSink::Finish() {
  if (finished_) return;
  finished_ = true;
  if (!writer_) return;
  writer_->release();
  writer_.reset();
  std::error_code error;
  std::filesystem::rename(temp_path_, path_, error);
  const bool moved = !error;
  if (!moved) std::filesystem::remove(temp_path_, error);
  VANTAGE_THROW_UNLESS(moved, "video: cannot move the video into '" << path_ << "'");
}

void VideoSink::Discard() noexcept {
  if (!writer_) return;
  try {
    writer_->release();
  } catch (...) {
    // Discarding runs in destructors and on error paths: nothing useful to do with a failure.
  }
  writer_.reset();
  std::error_code error;
  std::filesystem::remove(temp_path_, error);
}

}  // namespace vantage::report
