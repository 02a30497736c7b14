#include "frame_source.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "vantage/core/error.h"
#include "vantage/io/image_pattern.h"
#include "vantage/io/ros_messages.h"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;

// A video whose reads keep failing for this many frames in a row has ended (or is beyond
// repair); isolated failures are reported and skipped.
constexpr int kMaxFailuresInRow = 25;
// Frames an input may hold (docs/limits.md): ten hours at 30 Hz.
constexpr long kMaxFrames = 1'080'000;

constexpr const char* kImageType = "sensor_msgs/msg/Image";
constexpr const char* kCompressedImageType = "sensor_msgs/msg/CompressedImage";
constexpr const char* kCameraInfoType = "sensor_msgs/msg/CameraInfo";

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool IsImageFile(const fs::path& p) {
  static const std::set<std::string> kExtensions = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                    ".tiff", ".pgm", ".ppm",  ".pnm", ".webp"};
  return kExtensions.count(Lower(p.extension().string())) > 0;
}

// A storage file, or its copy compressed by rosbag2's FILE mode (`bag_0.db3.zstd`) or the zstd
// tool (`.zst`).
bool IsBagFile(const fs::path& p) {
  const std::string outer = Lower(p.extension().string());
  if (outer == ".zstd" || outer == ".zst") return IsBagFile(p.stem());
  const std::string ext = Lower(p.extension().string());
  return ext == ".db3" || ext == ".mcap";
}

// Every topic of the bag with its type, for messages.
std::string TopicList(const BagInfo& bag) {
  std::string list;
  for (const BagTopic& t : bag.topics) {
    list += (list.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
  }
  return list.empty() ? "none" : list;
}

// The topic `name` with the trailing image_transport "/compressed" removed.
std::string WithoutTransport(const std::string& name) {
  const std::string suffix = "/compressed";
  if (name.size() > suffix.size() &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return name.substr(0, name.size() - suffix.size());
  }
  return name;
}

}  // namespace

bool IsBagPath(const std::string& input) {
  const fs::path p(input);
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return IsBagFile(p) || p.filename() == "metadata.yaml";
  if (!fs::is_directory(p, ec)) return false;
  if (fs::exists(p / "metadata.yaml", ec)) return true;
  bool bag_files = false;
  for (const auto& entry : fs::directory_iterator(p, ec)) {
    if (!entry.is_regular_file()) continue;
    if (IsImageFile(entry.path())) return false;
    bag_files = bag_files || IsBagFile(entry.path());
  }
  return bag_files;
}

bool IsLivePath(const std::string& input) {
  if (input.find(" ! ") != std::string::npos) return true;
  const std::string device = "/dev/video";
  return input.compare(0, device.size(), device) == 0;
}

bool IsImageType(const std::string& type) {
  return type == kImageType || type == kCompressedImageType;
}

std::string ChooseImageTopic(const BagInfo& bag, const std::string& path,
                             const std::string& wanted) {
  std::vector<std::string> images;
  for (const BagTopic& t : bag.topics) {
    if (IsImageType(t.type)) images.push_back(t.name);
  }
  if (!wanted.empty()) {
    const auto it = std::find_if(bag.topics.begin(), bag.topics.end(),
                                 [&](const BagTopic& t) { return t.name == wanted; });
    VANTAGE_THROW_UNLESS(it != bag.topics.end(), "--image-topic '" << wanted << "': bag '" << path
                                                                   << "' has no such topic (its "
                                                                   << "topics: " << TopicList(bag)
                                                                   << ")");
    VANTAGE_THROW_UNLESS(IsImageType(it->type), "--image-topic '" << wanted << "' of bag '" << path
                                                                  << "' is " << it->type << ", not "
                                                                  << kImageType << " or "
                                                                  << kCompressedImageType);
    return wanted;
  }
  VANTAGE_THROW_UNLESS(!images.empty(), "INPUT '" << path << "' has no image topic (" << kImageType
                                                  << " or " << kCompressedImageType
                                                  << "); its topics: " << TopicList(bag));
  if (images.size() > 1) {
    std::string list;
    for (const std::string& name : images) list += (list.empty() ? "" : ", ") + name;
    VANTAGE_THROW("INPUT '" << path << "' has " << images.size() << " image topics (" << list
                            << "); name one with --image-topic");
  }
  return images.front();
}

std::string CameraInfoTopicBeside(const std::string& image_topic) {
  const std::string base = WithoutTransport(image_topic);
  const auto slash = base.rfind('/');
  return (slash == std::string::npos ? std::string() : base.substr(0, slash)) + "/camera_info";
}

bool IsRectifiedTopic(const std::string& image_topic) {
  const std::string base = WithoutTransport(image_topic);
  const auto slash = base.rfind('/');
  const std::string last = slash == std::string::npos ? base : base.substr(slash + 1);
  return last.rfind("image_rect", 0) == 0;
}

CameraModel CameraFromBag(const std::string& path, const std::string& topic, bool rectified) {
  BagReader reader(path);  // opened once: an MCAP file is scanned when opened
  const BagInfo& info = reader.Info();
  const auto it = std::find_if(info.topics.begin(), info.topics.end(),
                               [&](const BagTopic& t) { return t.name == topic; });
  VANTAGE_THROW_UNLESS(
      it != info.topics.end(),
      "bag '" << path << "' has no camera info topic " << topic
              << " (pass --camera or --camera-info-topic; its topics: " << TopicList(info) << ")");
  VANTAGE_THROW_UNLESS(it->type == kCameraInfoType, "bag '" << path << "': topic " << topic
                                                            << " is " << it->type << ", not "
                                                            << kCameraInfoType);
  reader.Select({topic});
  const std::optional<BagMessage> message = reader.Next();
  VANTAGE_THROW_UNLESS(message.has_value(), "bag '" << path << "': topic " << topic
                                                    << " has no message (pass --camera)");
  const std::string source = path + ": " + topic;
  return CameraModelFromCameraInfo(DecodeCameraInfo(message->data, source), source, rectified);
}

namespace {

// A live capture read on a thread of its own into a one-frame slot: the newest frame waits for
// the caller, an older one not yet taken is dropped (and counted).
class LiveCapture {
 public:
  explicit LiveCapture(const std::string& input) : input_(input) {
    const bool pipeline = input.find(" ! ") != std::string::npos;
    capture_.open(input, pipeline ? cv::CAP_GSTREAMER : cv::CAP_V4L2);
    VANTAGE_THROW_UNLESS(capture_.isOpened(),
                         "INPUT '" << input << "' cannot be opened as "
                                   << (pipeline ? "a GStreamer pipeline (it must end in appsink)"
                                                : "a V4L2 camera"));
    fps_ = capture_.get(cv::CAP_PROP_FPS);
    thread_ = std::thread([this] { Grab(); });
  }
  ~LiveCapture() {
    stop_ = true;
    thread_.join();
  }
  LiveCapture(const LiveCapture&) = delete;
  LiveCapture& operator=(const LiveCapture&) = delete;

  // The newest frame, waiting for one; nothing once the source has ended and every frame was
  // taken.
  std::optional<SourceFrame> Next() {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [this] { return slot_.has_value() || ended_; });
    if (!slot_) return std::nullopt;
    std::optional<SourceFrame> frame = std::move(slot_);
    slot_.reset();
    return frame;
  }

  long dropped() const { return dropped_; }
  double fps() const { return fps_ > 0.0 ? fps_ : 0.0; }

 private:
  // Reads until the source ends (kMaxFailuresInRow failed reads: a pipeline's end of stream, an
  // unplugged camera) or the reader is destroyed.
  void Grab() {
    int failures = 0;
    while (!stop_ && failures < kMaxFailuresInRow) {
      SourceFrame frame;
      bool read = false;
      try {
        read = capture_.read(frame.image);
      } catch (const cv::Exception&) {
        read = false;
      }
      if (!read || frame.image.empty()) {
        ++failures;
        continue;
      }
      failures = 0;
      frame.stamp_s =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
              .count();
      std::lock_guard<std::mutex> lock(mutex_);
      if (slot_) ++dropped_;
      slot_ = std::move(frame);
      ready_.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ended_ = true;
    ready_.notify_one();
  }

  std::string input_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<SourceFrame> slot_;  // guarded by mutex_
  bool ended_ = false;               // guarded by mutex_
  std::atomic<long> dropped_{0};
};

}  // namespace

struct FrameSource::Impl {
  enum class Kind { kVideo, kFiles, kBag, kLive };

  std::string input;
  Kind kind = Kind::kFiles;
  io::ImagePattern pattern;
  std::vector<std::string> files;
  cv::VideoCapture video;
  std::optional<BagReader> bag;
  std::unique_ptr<LiveCapture> live;
  std::string topic;
  bool compressed = false;
  size_t index = 0;
  long expected = -1;
  double fps = 0.0;
  int failures = 0;

  std::string Format(long i) const { return io::FormatImagePattern(pattern, i); }

  void OpenFolder();
  void OpenPattern();
  void OpenVideo();
  void OpenBag(const std::string& image_topic);
  std::optional<SourceFrame> NextFile();
  std::optional<SourceFrame> NextVideo();
  std::optional<SourceFrame> NextBag();
};

void FrameSource::Impl::OpenFolder() {
  for (const auto& entry : fs::directory_iterator(input)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  VANTAGE_THROW_UNLESS(!files.empty(), "INPUT '" << input << "' is a folder with no images");
  kind = Kind::kFiles;
}

// Frames from index 0 (or 1, if 0 is missing) until kMaxFailuresInRow in a row are missing, so
// a gap of a few lost frames is reported, not taken for the end.
void FrameSource::Impl::OpenPattern() {
  pattern = io::ParseImagePattern(input, "INPUT");
  int first = -1;
  for (int i = 0; i < 2 && first < 0; ++i) {
    if (fs::exists(Format(i))) first = i;
  }
  VANTAGE_THROW_UNLESS(first >= 0,
                       "INPUT '" << input << "': no file for index 0 or 1 (" << Format(0) << ")");
  int missing = 0;
  for (long i = first; missing < kMaxFailuresInRow; ++i) {
    VANTAGE_THROW_UNLESS(i < kMaxFrames,
                         "INPUT '" << input << "' has more than " << kMaxFrames << " frames");
    const std::string path = Format(i);
    if (fs::exists(path)) {
      for (; missing > 0; --missing) files.push_back("");  // gaps become missing frames
      files.push_back(path);
    } else {
      ++missing;
    }
  }
  kind = Kind::kFiles;
}

void FrameSource::Impl::OpenVideo() {
  VANTAGE_THROW_UNLESS(fs::is_regular_file(input), "INPUT '" << input << "' does not exist");
  VANTAGE_THROW_UNLESS(!IsImageFile(input), "INPUT '" << input
                                                      << "' is one image; pass a video, a folder "
                                                         "or a pattern such as img_%04d.png");
  video.open(input, cv::CAP_FFMPEG);
  VANTAGE_THROW_UNLESS(video.isOpened(), "INPUT '" << input << "' cannot be opened as a video");
  kind = Kind::kVideo;
  const double count = video.get(cv::CAP_PROP_FRAME_COUNT);
  expected = count > 0 ? static_cast<long>(count) : -1;
  fps = video.get(cv::CAP_PROP_FPS);
}

void FrameSource::Impl::OpenBag(const std::string& image_topic) {
  bag.emplace(input);  // opened once: an MCAP file is scanned when opened
  const BagInfo& info = bag->Info();
  topic = ChooseImageTopic(info, input, image_topic);
  bag->Select({topic});
  kind = Kind::kBag;
  for (const BagTopic& t : info.topics) {
    if (t.name != topic) continue;
    compressed = t.type == kCompressedImageType;
    expected = t.count;
    VANTAGE_THROW_UNLESS(expected <= kMaxFrames, "INPUT '" << input << "': topic " << topic
                                                           << " has " << expected
                                                           << " frames, more than " << kMaxFrames);
  }
  // The recorded rate over the whole bag; the frames' own times come from their stamps.
  const double span = 1e-9 * static_cast<double>(info.end_time_ns - info.start_time_ns);
  if (expected > 1 && span > 0.0) fps = (expected - 1) / span;
}

std::optional<SourceFrame> FrameSource::Impl::NextFile() {
  if (index >= files.size()) return std::nullopt;
  const std::string path = files[index++];
  SourceFrame frame;
  if (path.empty()) {
    frame.error = "missing file for this index of '" + input + "'";
    return frame;
  }
  try {  // OpenCV throws for a header it refuses (e.g. more than 2^30 pixels)
    frame.image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    frame.image.release();
  }
  if (frame.image.empty()) frame.error = "cannot decode '" + path + "'";
  return frame;
}

std::optional<SourceFrame> FrameSource::Impl::NextVideo() {
  for (;;) {
    SourceFrame frame;
    bool read = false;
    try {
      read = video.read(frame.image);
    } catch (const cv::Exception&) {
      read = false;
    }
    if (read && !frame.image.empty()) {
      failures = 0;
      ++index;
      return frame;
    }
    ++failures;
    const bool past_end = expected >= 0 && static_cast<long>(index) >= expected;
    if (past_end || failures >= kMaxFailuresInRow) return std::nullopt;
    ++index;
    frame.image.release();
    frame.error = "cannot decode frame of '" + input + "'";
    return frame;
  }
}

// A message that does not decode (an unknown encoding, a truncated payload) is one bad frame;
// a corrupt file (BagReader::Next throws) ends the input.
std::optional<SourceFrame> FrameSource::Impl::NextBag() {
  const std::optional<BagMessage> message = bag->Next();
  if (!message) return std::nullopt;
  const std::string source = topic + " message " + std::to_string(index++);
  SourceFrame frame;
  try {
    RosTime stamp;
    if (compressed) {
      const RosCompressedImage image = DecodeCompressedImage(message->data, source);
      stamp = image.header.stamp;
      frame.image = CompressedImageToMat(image, source);
    } else {
      const RosImage image = DecodeImage(message->data, source);
      stamp = image.header.stamp;
      frame.image = ImageToMat(image, source);
    }
    const std::int64_t ns = TimeNanoseconds(stamp);
    frame.stamp_s = 1e-9 * static_cast<double>(ns != 0 ? ns : message->log_time_ns);
  } catch (const InputError& e) {
    frame.image.release();
    frame.error = e.what();
  }
  return frame;
}

FrameSource::FrameSource(const std::string& input, const std::string& image_topic)
    : impl_(std::make_unique<Impl>()) {
  impl_->input = input;
  if (IsLivePath(input)) {
    impl_->live = std::make_unique<LiveCapture>(input);
    impl_->kind = Impl::Kind::kLive;
    impl_->fps = impl_->live->fps();
  } else if (IsBagPath(input)) {
    impl_->OpenBag(image_topic);
  } else if (fs::is_directory(input)) {
    impl_->OpenFolder();
  } else if (io::IsImagePattern(input)) {
    impl_->OpenPattern();
  } else {
    impl_->OpenVideo();
  }
  VANTAGE_THROW_UNLESS(
      image_topic.empty() || impl_->kind == Impl::Kind::kBag,
      "--image-topic '" << image_topic << "': INPUT '" << input << "' is not a ROS 2 bag");
  if (impl_->kind == Impl::Kind::kFiles) impl_->expected = static_cast<long>(impl_->files.size());
}

FrameSource::~FrameSource() = default;

std::optional<SourceFrame> FrameSource::Next() {
  switch (impl_->kind) {
    case Impl::Kind::kFiles:
      return impl_->NextFile();
    case Impl::Kind::kVideo:
      return impl_->NextVideo();
    case Impl::Kind::kBag:
      return impl_->NextBag();
    case Impl::Kind::kLive:
      return impl_->live->Next();
  }
  return std::nullopt;
}

long FrameSource::expected() const { return impl_->expected; }
double FrameSource::fps() const { return impl_->fps; }
bool FrameSource::is_bag() const { return impl_->kind == Impl::Kind::kBag; }
bool FrameSource::is_live() const { return impl_->kind == Impl::Kind::kLive; }
long FrameSource::dropped() const { return impl_->live ? impl_->live->dropped() : 0; }
const std::string& FrameSource::image_topic() const { return impl_->topic; }

}  // namespace vantage::cli
