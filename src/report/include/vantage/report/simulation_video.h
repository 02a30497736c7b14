#pragma once

/// @file
/// The video of `vantage simulate`: a top-down view of the world frame W drawn with
/// OpenCV for every video frame, composed beside the active cameras' images, and written as an
/// MP4 that appears at its path only when complete.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "vantage/core/geometry.h"
#include "vantage/report/top_down.h"

namespace vantage::report {

/// Pixels kept clear around the region in DrawTopDown: at the left, right and bottom edges.
inline constexpr int kTopDownMarginPx = 12;
/// Pixels kept clear above the region in DrawTopDown, for the title and time line.
inline constexpr int kTopDownTopMarginPx = 30;

/// Draws the scene top-down with OpenCV (not PLplot: this runs for every video frame).
/// Floor light grey inside the boundary, white outside; boundary walls black; obstacles filled
/// grey; robot paths thin blue with a hollow square at the start; target paths thin red; the
/// optimum's path thin green; each target a red dot with an arrow along
/// its true facing and, with an estimate, a hollow orange ring and arrow at the estimate; each
/// robot a blue square (grey when not active) labelled "R<id>", an active one with a translucent
/// field-of-view wedge 2.5 m long and a dashed line to each target it observes; the title top
/// left, "t = <time> s" top right when the scene has a time. Anti-aliased, with sub-pixel
/// coordinates.
///
/// Mapping W -> pixels: equal scale on both axes, the boundary's bounding box fitted into the
/// canvas less kTopDownMarginPx at the left, right and bottom and kTopDownTopMarginPx at the
/// top, centred in that area; W's +y is up on the screen. So with the box [x0, x1] x [y0, y1],
/// s = min((width_px - 2 m) / (x1 - x0), (height_px - m - t) / (y1 - y0)) px/m and a point
/// (x, y) lands at column m + ((width_px - 2 m) - s (x1 - x0)) / 2 + s (x - x0) and row
/// t + ((height_px - m - t) - s (y1 - y0)) / 2 + s (y1 - y), pixel centres at integers.
/// @return a `height_px` x `width_px` CV_8UC3 (BGR) image.
/// @throws InputError when the boundary has fewer than 3 vertices or no area, or the size is not
/// in [64, 8192] px.
cv::Mat DrawTopDown(const TopDownScene& scene, int width_px, int height_px);

/// One video frame: `topdown` (scaled to `height_px` tall, aspect kept) on the left and, on the
/// right, a panel height_px * 4 / 3 wide with the camera images in a grid, each scaled to fit its
/// cell (aspect kept) and captioned with its string (e.g. "R3 -> T1 T2"). The panel's width does
/// not depend on the number of cameras, so the frame size stays fixed as cameras come and go.
/// With no camera image the panel says "no active camera". Camera images may be CV_8UC1 (grey),
/// CV_8UC3 (BGR) or CV_8UC4 (BGRA), any size; an empty image draws as a blank cell.
/// @return a CV_8UC3 image `height_px` tall whose width is even (codecs need even sizes; a
/// black column pads an odd width). Pass an even `height_px` for a video.
/// @throws InputError when `topdown` is not a non-empty CV_8UC3 image, a camera image has
/// another type, or `height_px` is not in [16, 8192].
cv::Mat ComposeVideoFrame(const cv::Mat& topdown,
                          const std::vector<std::pair<std::string, cv::Mat>>& cameras,
                          int height_px);

/// An MP4 (MPEG-4 part 2, FFmpeg) written through a hidden temporary file in the same folder,
/// ".<stem>.partial-<pid><ext>", renamed onto `path` by Finish(), so an interrupted run never
/// leaves a truncated video at `path`. The first frame fixes the frame size; later frames of
/// another size are resized to it. Movable, not copyable. Destroying it without Finish()
/// removes the temporary and leaves `path` as it was.
class VideoSink {
 public:
  /// A sink for `path` (its folder must exist) at `fps` frames per second. Opens nothing yet.
  /// @throws InputError naming the path when `path` is empty or `fps` is not in (0, 240].
  VideoSink(std::string path, double fps);
  ~VideoSink();

  VideoSink(VideoSink&& other) noexcept;
  VideoSink& operator=(VideoSink&& other) noexcept;
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  /// Appends a frame (CV_8UC3 BGR; CV_8UC1 grey is converted). The first call opens the writer.
  /// @throws InputError naming the path when the frame is empty or of another type, or the
  /// writer cannot be opened (missing folder, no FFmpeg); InvariantError after Finish().
  void Write(const cv::Mat& frame_bgr);

  /// Closes the video and renames it onto `path`. A no-op when nothing was written (no file is
  /// made) and on a second call.
  /// @throws InputError naming the path when the rename fails (the temporary is removed).
  void Finish();

  /// The destination path.
  const std::string& path() const { return path_; }
  /// Frames written so far.
  long frames() const { return frames_; }

 private:
  void Discard() noexcept;  // closes the writer and removes the temporary, if any

  std::string path_;
  std::string temp_path_;
  double fps_ = 0.0;
  std::unique_ptr<cv::VideoWriter> writer_;  // null until the first Write and after Finish
  cv::Size size_;
  long frames_ = 0;
  bool finished_ = false;
};

}  // namespace vantage::report
