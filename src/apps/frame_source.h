#pragma once

/// @file
/// The frames `vantage footage` reads, one at a time: a video (OpenCV/FFmpeg), a printf pattern
/// of images, a folder of images in name order, the image topic of a ROS 2 bag (io/rosbag.h), or
/// a live source: a V4L2 camera (/dev/videoN) or a GStreamer pipeline ending in appsink
/// (OpenCV's CAP_GSTREAMER). Frames are numbered from 0 in input order.
///
/// A live source is read by a thread of its own as fast as it delivers; Next() returns the
/// newest frame, and the frames that arrived while the caller was busy are dropped and counted,
/// so the latency stays within one frame plus one frame's processing however slow that is.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vantage/core/camera.h"
#include "vantage/io/rosbag.h"

namespace vantage::cli {

/// Whether `input` is a ROS 2 bag: a `.db3` or `.mcap` file, a bag's metadata.yaml, or a folder
/// holding a metadata.yaml or `.db3`/`.mcap` files and no images.
bool IsBagPath(const std::string& input);

/// Whether `input` is a live source: a V4L2 device (/dev/video0, ...) or a GStreamer pipeline
/// (elements joined by " ! ", the last an appsink).
bool IsLivePath(const std::string& input);

/// Whether a ROS message type is one `vantage footage` reads frames from:
/// sensor_msgs/msg/Image or sensor_msgs/msg/CompressedImage.
bool IsImageType(const std::string& type);

/// The image topic of a bag: `wanted` when given (it must be an image topic of the bag), else
/// the bag's only image topic.
/// @throws InputError naming the bag and its topics (with their types) when `wanted` is not an
/// image topic of it, or, with `wanted` empty, when the bag has no image topic or several.
std::string ChooseImageTopic(const BagInfo& bag, const std::string& path,
                             const std::string& wanted);

/// The CameraInfo topic that image_transport publishes beside `image_topic`:
/// "/cam/image_raw" and "/cam/image_raw/compressed" have "/cam/camera_info".
std::string CameraInfoTopicBeside(const std::string& image_topic);

/// Whether `image_topic` carries rectified images by ROS's naming (image_proc's image_rect,
/// image_rect_color, and their compressed topics).
bool IsRectifiedTopic(const std::string& image_topic);

/// The camera of the first sensor_msgs/msg/CameraInfo message on `topic` of the bag at `path`
/// (CameraModelFromCameraInfo; `rectified`: the projection matrix, no distortion).
/// @throws InputError naming the bag and the topic when it has no such topic or message, or as
/// CameraModelFromCameraInfo.
CameraModel CameraFromBag(const std::string& path, const std::string& topic, bool rectified);

/// One frame read, or why it could not be.
struct SourceFrame {
  cv::Mat image;      ///< as decoded (grey, BGR or BGRA; 8 or 16 bits); empty when `error` is set
  std::string error;  ///< why this frame cannot be used; empty when it can
  /// The frame's time (s) when the input records one: a bag's header stamp (its log time when
  /// the stamp is zero), a live frame's arrival (the system clock), in seconds since the epoch.
  /// Empty for videos and images.
  std::optional<double> stamp_s;
};

/// Frames one at a time (see the file comment). Not copyable.
class FrameSource {
 public:
  /// Opens `input`; for a bag, its `image_topic` (see ChooseImageTopic).
  /// @throws InputError naming INPUT when it does not exist, is one image, a folder without
  /// images, a pattern without a first file, a file OpenCV cannot open as a video, or as
  /// ReadBagInfo and ChooseImageTopic for a bag.
  FrameSource(const std::string& input, const std::string& image_topic);
  ~FrameSource();
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  /// The next frame, or nothing at the end. A frame that is missing or cannot be decoded comes
  /// with `error` set.
  /// @throws InputError when a bag turns out to be corrupt (BagReader::Next): the frames before
  /// it were returned.
  std::optional<SourceFrame> Next();

  long expected() const;  ///< frames the input holds, -1 when unknown
  double fps() const;     ///< its frame rate (Hz), 0 when unknown
  bool is_bag() const;    ///< whether the input is a ROS 2 bag
  bool is_live() const;   ///< whether the input is a live source
  /// Live frames that arrived while the caller was processing an earlier one and were replaced
  /// by a newer one before it asked (0 for recorded inputs, which drop nothing).
  long dropped() const;
  /// The bag's image topic; empty for other inputs.
  const std::string& image_topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::cli
