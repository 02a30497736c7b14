// Tests of the ROS 2 bag reader (io/rosbag.h) and the CDR messages (io/ros_messages.h): the real
// bags rosbag2 recorded (tests/data/rosbag2/), bags of both storages written here (sqlite3;
// MCAP unchunked, uncompressed, zstd and lz4) round-tripping every image encoding, compressed
// images and camera infos, the log time order across chunks and files, and the message of every
// kind of bad input.

#include "vantage/io/rosbag.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/input_error.h"
#include "support/rosbag_writer.h"
#include "support/temp_folder.h"

#include "vantage/core/error.h"
#include "vantage/io/ros_messages.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::InputErrorOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const fs::path kRealBags = fs::path(VANTAGE_TEST_DATA_DIR) / "rosbag2";

fs::path TempFolder() { return test::FreshTestFolder("vantage_rosbag_test"); }

void WriteBytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

std::vector<BagMessage> ReadAll(BagReader& reader) {
  std::vector<BagMessage> messages;
  while (auto m = reader.Next()) messages.push_back(std::move(*m));
  return messages;
}

std::vector<BagMessage> ReadAll(const fs::path& path, const std::vector<std::string>& topics = {}) {
  BagReader reader(path.string(), topics);
  return ReadAll(reader);
}

// ---------------------------------------------------------------------------------------------
// The real bags (rosbag2's test resources, tests/data/README.md)

// Both bags are the same recording of the ROS 2 talker demo. The expected values were computed
// once outside vantage: for talker.db3 with python3's sqlite3 module (`SELECT topic_id,
// COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id` and the /topic rows
// ORDER BY timestamp), for talker.mcap with a small python3 parser of the MCAP specification
// (python3-zstandard to decompress its one zstd chunk, zlib.crc32 agreeing with its CRC); both
// gave the same counts, times and strings, and the counts match each bag's metadata.yaml.
const std::int64_t kTopicTimes[] = {1585866235112609068, 1585866235612975047, 1585866236113032123,
                                    1585866236613084249, 1585866237113144533, 1585866237613243815,
                                    1585866238112976087, 1585866238613186119, 1585866239113147889,
                                    1585866239643508139};
constexpr std::int64_t kFirstTime = 1585866235112411371;  // the first /rosout message
constexpr std::int64_t kLastTime = 1585866239643508139;   // the last /topic message

void ExpectTalkerInfo(const BagInfo& info) {
  ASSERT_EQ(info.topics.size(), 3u);
  EXPECT_EQ(info.topics[0].name, "/rosout");
  EXPECT_EQ(info.topics[0].type, "rcl_interfaces/msg/Log");
  EXPECT_EQ(info.topics[0].count, 10);
  EXPECT_EQ(info.topics[1].name, "/parameter_events");
  EXPECT_EQ(info.topics[1].type, "rcl_interfaces/msg/ParameterEvent");
  EXPECT_EQ(info.topics[1].count, 0);
  EXPECT_EQ(info.topics[2].name, "/topic");
  EXPECT_EQ(info.topics[2].type, "std_msgs/msg/String");
  EXPECT_EQ(info.topics[2].count, 10);
  for (const BagTopic& topic : info.topics) EXPECT_EQ(topic.serialization_format, "cdr");
  EXPECT_EQ(info.message_count, 20);
  EXPECT_EQ(info.start_time_ns, kFirstTime);
  EXPECT_EQ(info.end_time_ns, kLastTime);
}

void ExpectTalkerMessages(const fs::path& bag) {
  const std::vector<BagMessage> messages = ReadAll(bag, {"/topic"});
  ASSERT_EQ(messages.size(), 10u);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_EQ(messages[i].topic, "/topic");
    EXPECT_EQ(messages[i].log_time_ns, kTopicTimes[i]) << i;
    EXPECT_EQ(messages[i].data[0], 0) << "CDR_LE";
    EXPECT_EQ(messages[i].data[1], 1) << "CDR_LE";
    EXPECT_EQ(DecodeString(messages[i].data, "talker"), "Hello, world! " + std::to_string(i));
  }
  // All topics: both, interleaved in time order.
  const std::vector<BagMessage> all = ReadAll(bag);
  ASSERT_EQ(all.size(), 20u);
  EXPECT_EQ(all.front().topic, "/rosout");
  EXPECT_EQ(all.front().log_time_ns, kFirstTime);
  EXPECT_EQ(all.back().log_time_ns, kLastTime);
  for (std::size_t i = 1; i < all.size(); ++i) {
    EXPECT_LE(all[i - 1].log_time_ns, all[i].log_time_ns) << i;
  }
  EXPECT_EQ(std::count_if(all.begin(), all.end(),
                          [](const BagMessage& m) { return m.topic == "/rosout"; }),
            10);
}

TEST(RealBag, Sqlite3ListsTopicsAndReadsTheTalkersStrings) {
  const fs::path bag = kRealBags / "talker_sqlite3";
  const BagInfo info = ReadBagInfo(bag.string());
  EXPECT_EQ(info.storage, "sqlite3");
  EXPECT_THAT(info.files, ElementsAre((bag / "talker.db3").string()));
  ExpectTalkerInfo(info);
  ExpectTalkerMessages(bag);
  EXPECT_EQ(ReadAll(bag, {"/topic"}).front().log_time_ns, 1585866235112609068);
  // The file itself and metadata.yaml name the same bag.
  ExpectTalkerInfo(ReadBagInfo((bag / "talker.db3").string()));
  ExpectTalkerInfo(ReadBagInfo((bag / "metadata.yaml").string()));
  ExpectTalkerMessages(bag / "talker.db3");
}

TEST(RealBag, McapListsTopicsAndReadsTheTalkersStrings) {
  const fs::path bag = kRealBags / "talker_mcap";
  const BagInfo info = ReadBagInfo(bag.string());
  EXPECT_EQ(info.storage, "mcap");
  EXPECT_THAT(info.files, ElementsAre((bag / "talker.mcap").string()));
  ExpectTalkerInfo(info);
  ExpectTalkerMessages(bag);
  ExpectTalkerInfo(ReadBagInfo((bag / "talker.mcap").string()));
  ExpectTalkerMessages(bag / "talker.mcap");
}

TEST(RealBag, BothStoragesHoldTheSameMessages) {
  const std::vector<BagMessage> a = ReadAll(kRealBags / "talker_sqlite3");
  const std::vector<BagMessage> b = ReadAll(kRealBags / "talker_mcap");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].topic, b[i].topic) << i;
    EXPECT_EQ(a[i].log_time_ns, b[i].log_time_ns) << i;
    EXPECT_EQ(a[i].data, b[i].data) << i;
  }
}

// SQLite opens the file immutable: nothing is written beside it (no -journal, -wal or -shm),
// so a bag on a read-only medium reads.
TEST(RealBag, Sqlite3ReadsFromAReadOnlyFolderAndWritesNothing) {
  const fs::path folder = TempFolder() / "bag";
  fs::copy(kRealBags / "talker_sqlite3", folder);
  ::chmod((folder / "talker.db3").c_str(), 0444);
  ::chmod((folder / "metadata.yaml").c_str(), 0444);
  ::chmod(folder.c_str(), 0555);
  ExpectTalkerMessages(folder);
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.insert(entry.path().filename().string());
  }
  ::chmod(folder.c_str(), 0755);
  EXPECT_EQ(names, (std::set<std::string>{"metadata.yaml", "talker.db3"}));
}

TEST(RealBag, AFolderWithoutMetadataReadsItsStorageFiles) {
  const fs::path folder = TempFolder();
  fs::copy_file(kRealBags / "talker_mcap" / "talker.mcap", folder / "talker.mcap");
  const BagInfo info = ReadBagInfo(folder.string());
  EXPECT_EQ(info.storage, "mcap");
  ExpectTalkerInfo(info);
}

// ---------------------------------------------------------------------------------------------
// Round trips through bags written here

enum class Storage { kSqlite, kMcapUnchunked, kMcapUncompressed, kMcapZstd, kMcapLz4 };

std::string StorageName(Storage s) {
  switch (s) {
    case Storage::kSqlite:
      return "sqlite3";
    case Storage::kMcapUnchunked:
      return "mcap_unchunked";
    case Storage::kMcapUncompressed:
      return "mcap_uncompressed";
    case Storage::kMcapZstd:
      return "mcap_zstd";
    case Storage::kMcapLz4:
      return "mcap_lz4";
  }
  return "";
}

struct TopicSpec {
  std::string name, type;
};

// Writes `messages` (in this order) on `topics` into a bag folder `folder` of `storage`, with its
// metadata.yaml. MCAP bags get chunks of 3 messages, so that chunks overlap in time when the
// messages are out of order.
void WriteBag(const fs::path& folder, Storage storage, const std::vector<TopicSpec>& topics,
              const std::vector<BagMessage>& messages) {
  fs::create_directories(folder);
  std::map<std::string, int> ids;
  if (storage == Storage::kSqlite) {
    test::SqliteBagWriter writer((folder / "bag_0.db3").string());
    for (const auto& t : topics) ids[t.name] = writer.AddTopic(t.name, t.type);
    for (const auto& m : messages) writer.Write(ids.at(m.topic), m.log_time_ns, m.data);
    test::WriteBagMetadata(folder, "sqlite3", {"bag_0.db3"});
    return;
  }
  const std::string compression = storage == Storage::kMcapZstd  ? "zstd"
                                  : storage == Storage::kMcapLz4 ? "lz4"
                                                                 : "";
  test::McapWriter writer((folder / "bag_0.mcap").string(), compression,
                          storage == Storage::kMcapUnchunked ? 0 : 3);
  for (const auto& t : topics) ids[t.name] = writer.AddChannel(t.name, t.type);
  for (const auto& m : messages) {
    writer.Write(static_cast<std::uint16_t>(ids.at(m.topic)), m.log_time_ns, m.data);
  }
  writer.Close();
  test::WriteBagMetadata(folder, "mcap", {"bag_0.mcap"});
}

// An image of `encoding` with random pixels and `pad` bytes of junk after each row, and the
// cv::Mat ImageToMat must make of it.
struct ImageCase {
  RosImage message;
  cv::Mat expected;  // BGR(A) order
};

ImageCase MakeImage(const std::string& encoding, int width, int height, int pad, bool big_endian,
                    cv::RNG& rng) {
  const int type = encoding == "mono8"                          ? CV_8UC1
                   : encoding == "mono16"                       ? CV_16UC1
                   : (encoding == "rgb8" || encoding == "bgr8") ? CV_8UC3
                                                                : CV_8UC4;
  cv::Mat pixels(height, width, type);  // in the message's channel order
  rng.fill(pixels, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
  ImageCase c;
  RosImage& m = c.message;
  m.header.stamp = {1700000000 + width, static_cast<std::uint32_t>(123456789 + height)};
  m.header.frame_id = "camera_optical";
  m.width = static_cast<std::uint32_t>(width);
  m.height = static_cast<std::uint32_t>(height);
  m.encoding = encoding;
  m.is_bigendian = big_endian ? 1 : 0;
  const int row = width * static_cast<int>(pixels.elemSize());
  m.step = static_cast<std::uint32_t>(row + pad);
  m.data.resize(static_cast<std::size_t>(m.step) * height);
  for (auto& b : m.data) b = static_cast<std::uint8_t>(rng.uniform(0, 256));  // padding junk
  for (int y = 0; y < height; ++y) {
    std::uint8_t* dst = m.data.data() + static_cast<std::size_t>(m.step) * y;
    std::memcpy(dst, pixels.ptr(y), static_cast<std::size_t>(row));
    if (big_endian && type == CV_16UC1) {
      for (int x = 0; x < row; x += 2) std::swap(dst[x], dst[x + 1]);
    }
  }
  c.expected = pixels;
  if (encoding == "rgb8") cv::cvtColor(pixels, c.expected, cv::COLOR_RGB2BGR);
  if (encoding == "rgba8") cv::cvtColor(pixels, c.expected, cv::COLOR_RGBA2BGRA);
  return c;
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// A smooth test card (gradients and a disc) that JPEG keeps close to.
cv::Mat TestCard(int width, int height) {
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x * 255 / width),
                                          static_cast<std::uint8_t>(y * 255 / height), 128);
    }
  }
  cv::circle(bgr, {width / 2, height / 2}, height / 4, cv::Scalar(30, 200, 240), cv::FILLED);
  return bgr;
}

std::vector<std::uint8_t> EncodeCompressed(std::uint32_t nanosec, const std::string& format,
                                           const std::vector<std::uint8_t>& data) {
  RosCompressedImage image;
  image.header.stamp = {1700000001, nanosec};
  image.header.frame_id = "cam";
  image.format = format;
  image.data = data;
  return test::EncodeCompressedImage(image);
}

RosCameraInfo MakeCameraInfo(int i) {
  RosCameraInfo info;
  info.header.stamp = {1700000100 + i, 5u};
  info.header.frame_id = "camera_optical";
  info.width = 640;
  info.height = 480;
  info.distortion_model = "plumb_bob";
  info.d = {-0.25 + 0.01 * i, 0.08, 0.001, -0.0005, 0.0};
  info.k = {600.5 + i, 0, 319.25, 0, 601.75, 239.5, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {590, 0, 320, 0, 0, 591, 240, 0, 0, 0, 1, 0};
  return info;
}

// The CDR of an image case: big-endian CDR for the cases whose mono16 pixels are big-endian too.
std::vector<std::uint8_t> EncodeImageForTest(const ImageCase& c, bool big_endian) {
  return test::EncodeImage(c.message, !big_endian);
}

std::int64_t StampOf(const RosHeader& h) { return TimeNanoseconds(h.stamp); }

// Every image of `cases` decodes to its fields and pixels exactly, in colour and in grey.
void ExpectImagesDecode(const fs::path& bag, const std::vector<ImageCase>& cases) {
  std::map<std::int64_t, const ImageCase*> by_stamp;
  for (const auto& c : cases) by_stamp[StampOf(c.message.header)] = &c;
  const std::vector<BagMessage> messages = ReadAll(bag, {"/camera/image_raw"});
  ASSERT_EQ(messages.size(), cases.size());
  for (const BagMessage& m : messages) {
    const RosImage image = DecodeImage(m.data, "image");
    ASSERT_EQ(by_stamp.count(StampOf(image.header)), 1u);
    const ImageCase& c = *by_stamp.at(StampOf(image.header));
    const std::string what = c.message.encoding + (c.message.is_bigendian ? " big-endian" : "");
    EXPECT_EQ(image.header.stamp.sec, c.message.header.stamp.sec) << what;
    EXPECT_EQ(image.header.stamp.nanosec, c.message.header.stamp.nanosec) << what;
    EXPECT_EQ(image.header.frame_id, "camera_optical") << what;
    EXPECT_EQ(image.width, c.message.width) << what;
    EXPECT_EQ(image.height, c.message.height) << what;
    EXPECT_EQ(image.encoding, c.message.encoding) << what;
    EXPECT_EQ(image.is_bigendian, c.message.is_bigendian) << what;
    EXPECT_EQ(image.step, c.message.step) << what;
    EXPECT_EQ(image.data, c.message.data) << what;
    EXPECT_TRUE(SameMat(ImageToMat(image, "image"), c.expected)) << what;
    // Grey as `vantage footage` makes it from a file: 16 bits / 257, colour by OpenCV's weights.
    cv::Mat grey = c.expected;
    if (grey.depth() == CV_16U) c.expected.convertTo(grey, CV_8U, 1.0 / 257.0);
    if (grey.channels() == 3) cv::cvtColor(c.expected, grey, cv::COLOR_BGR2GRAY);
    if (grey.channels() == 4) cv::cvtColor(c.expected, grey, cv::COLOR_BGRA2GRAY);
    EXPECT_TRUE(SameMat(ImageToGrey(image, "image"), grey)) << what;
  }
}

// PNG round-trips exactly. JPEG (quality 95) on the test card: the grey image, which vision
// reads, within a mean of 1 and a maximum of 12 levels (0.32 and 6 measured, libjpeg-turbo of
// Debian 12); the colour image within a mean of 3 per channel (1.7 measured; the disc's edge loses
// up to 129 in one channel to the 4:2:0 chroma subsampling, so no maximum is held).
void ExpectCompressedDecode(const fs::path& bag, const cv::Mat& card) {
  const std::vector<BagMessage> messages = ReadAll(bag, {"/camera/image_raw/compressed"});
  ASSERT_EQ(messages.size(), 2u);
  for (const BagMessage& m : messages) {
    const RosCompressedImage image = DecodeCompressedImage(m.data, "compressed");
    EXPECT_EQ(image.header.stamp.sec, 1700000001);
    EXPECT_EQ(image.header.frame_id, "cam");
    const cv::Mat colour = CompressedImageToMat(image, "compressed");
    const cv::Mat grey = CompressedImageToGrey(image, "compressed");
    ASSERT_EQ(colour.type(), CV_8UC3);
    ASSERT_EQ(grey.type(), CV_8UC1);
    cv::Mat card_grey;
    cv::cvtColor(card, card_grey, cv::COLOR_BGR2GRAY);
    if (image.format == "png") {
      EXPECT_EQ(image.header.stamp.nanosec, 2u);
      EXPECT_TRUE(SameMat(colour, card));
      EXPECT_TRUE(SameMat(grey, card_grey));
    } else {
      EXPECT_EQ(image.format, "jpeg");
      EXPECT_EQ(image.header.stamp.nanosec, 1u);
      ASSERT_EQ(colour.size(), card.size());
      cv::Mat diff;
      cv::absdiff(colour, card, diff);
      cv::Mat grey_diff;
      cv::absdiff(grey, card_grey, grey_diff);
      EXPECT_LE(cv::mean(diff.reshape(1))[0], 3.0);
      EXPECT_LE(cv::mean(grey_diff)[0], 1.0);
      EXPECT_LE(cv::norm(grey, card_grey, cv::NORM_INF), 12.0);
    }
  }
}

void ExpectCameraInfosDecode(const fs::path& bag) {
  const std::vector<BagMessage> messages = ReadAll(bag, {"/camera/camera_info"});
  ASSERT_EQ(messages.size(), 3u);
  for (const BagMessage& m : messages) {
    const RosCameraInfo info = DecodeCameraInfo(m.data, "camera_info");
    const int i = info.header.stamp.sec - 1700000100;
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 3);
    const RosCameraInfo want = MakeCameraInfo(i);
    EXPECT_EQ(info.header.stamp.nanosec, 5u);
    EXPECT_EQ(info.header.frame_id, want.header.frame_id);
    EXPECT_EQ(info.width, 640u);
    EXPECT_EQ(info.height, 480u);
    EXPECT_EQ(info.distortion_model, "plumb_bob");
    EXPECT_EQ(info.d, want.d);
    EXPECT_EQ(info.k, want.k);
    EXPECT_EQ(info.r, want.r);
    EXPECT_EQ(info.p, want.p);
    EXPECT_EQ(info.binning_x, 0u);
    EXPECT_FALSE(info.roi.do_rectify);
    const CameraModel camera = CameraModelFromCameraInfo(info, "camera_info");
    EXPECT_EQ(camera.intrinsics.width, 640);
    EXPECT_EQ(camera.intrinsics.height, 480);
    EXPECT_EQ(camera.intrinsics.fx, 600.5 + i);
    EXPECT_EQ(camera.intrinsics.fy, 601.75);
    EXPECT_EQ(camera.intrinsics.cx, 319.25);
    EXPECT_EQ(camera.intrinsics.cy, 239.5);
    EXPECT_EQ(camera.distortion, want.d);
  }
}

class RoundTrip : public ::testing::TestWithParam<Storage> {};

const std::vector<TopicSpec> kTopics = {
    {"/camera/image_raw", "sensor_msgs/msg/Image"},
    {"/camera/image_raw/compressed", "sensor_msgs/msg/CompressedImage"},
    {"/camera/camera_info", "sensor_msgs/msg/CameraInfo"},
    {"/chatter", "std_msgs/msg/String"},
    {"/quiet", "std_msgs/msg/String"}};  // no messages

TEST_P(RoundTrip, EveryMessageComesBackInTimeOrderAndDecodesExactly) {
  cv::RNG rng(20240601);
  std::mt19937 shuffle(7);
  const std::vector<std::string> encodings = {"mono8", "mono16", "rgb8", "bgr8", "rgba8", "bgra8"};
  std::vector<ImageCase> images;
  std::vector<BagMessage> written;
  std::int64_t t = 1700000000000000000;
  for (const auto& encoding : encodings) {
    for (const bool big : {false, true}) {
      images.push_back(
          MakeImage(encoding, 17 + 2 * static_cast<int>(images.size()), 11, 3, big, rng));
      written.push_back({"/camera/image_raw", t += 1000, EncodeImageForTest(images.back(), big)});
    }
  }
  const cv::Mat card = TestCard(96, 64);
  std::vector<std::uint8_t> jpeg, png;
  cv::imencode(".jpg", card, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  cv::imencode(".png", card, png);
  written.push_back({"/camera/image_raw/compressed", t += 1000, EncodeCompressed(1, "jpeg", jpeg)});
  written.push_back({"/camera/image_raw/compressed", t += 1000, EncodeCompressed(2, "png", png)});
  for (int i = 0; i < 3; ++i) {
    written.push_back(
        {"/camera/camera_info", t += 1000, test::EncodeCameraInfo(MakeCameraInfo(i))});
  }
  for (int i = 0; i < 5; ++i) {
    written.push_back({"/chatter", t += 1000, test::EncodeString("msg " + std::to_string(i))});
  }
  // Out of order, with two pairs of equal times: the reader must sort, stably.
  std::shuffle(written.begin(), written.end(), shuffle);
  written[4].log_time_ns = written[3].log_time_ns;
  written[12].log_time_ns = written[7].log_time_ns;
  std::vector<BagMessage> expected = written;
  std::stable_sort(expected.begin(), expected.end(), [](const BagMessage& a, const BagMessage& b) {
    return a.log_time_ns < b.log_time_ns;
  });

  const fs::path bag = TempFolder() / StorageName(GetParam());
  WriteBag(bag, GetParam(), kTopics, written);
  const BagInfo info = ReadBagInfo(bag.string());
  EXPECT_EQ(info.storage, GetParam() == Storage::kSqlite ? "sqlite3" : "mcap");
  ASSERT_EQ(info.topics.size(), kTopics.size());
  const long counts[] = {12, 2, 3, 5, 0};
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    EXPECT_EQ(info.topics[i].name, kTopics[i].name);
    EXPECT_EQ(info.topics[i].type, kTopics[i].type);
    EXPECT_EQ(info.topics[i].serialization_format, "cdr");
    EXPECT_EQ(info.topics[i].count, counts[i]) << kTopics[i].name;
  }
  EXPECT_EQ(info.message_count, 22);
  EXPECT_EQ(info.start_time_ns, expected.front().log_time_ns);
  EXPECT_EQ(info.end_time_ns, expected.back().log_time_ns);

  const std::vector<BagMessage> read = ReadAll(bag);
  ASSERT_EQ(read.size(), expected.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].topic, expected[i].topic) << i;
    EXPECT_EQ(read[i].log_time_ns, expected[i].log_time_ns) << i;
    EXPECT_EQ(read[i].data, expected[i].data) << i;
  }
  ExpectImagesDecode(bag, images);
  ExpectCompressedDecode(bag, card);
  ExpectCameraInfosDecode(bag);
}

INSTANTIATE_TEST_SUITE_P(Storages, RoundTrip,
                         ::testing::Values(Storage::kSqlite, Storage::kMcapUnchunked,
                                           Storage::kMcapUncompressed, Storage::kMcapZstd,
                                           Storage::kMcapLz4),
                         [](const auto& info) { return StorageName(info.param); });

// ---------------------------------------------------------------------------------------------
// Order across files, topic selection

TEST(BagReader, ASplitBagMergesItsFilesInTimeOrder) {
  const fs::path bag = TempFolder();
  {
    test::SqliteBagWriter a((bag / "bag_0.db3").string());
    test::SqliteBagWriter b((bag / "bag_1.db3").string());
    const int ta = a.AddTopic("/chatter", "std_msgs/msg/String");
    const int tb = b.AddTopic("/chatter", "std_msgs/msg/String");
    b.AddTopic("/other", "std_msgs/msg/String");
    for (int i : {0, 2, 4, 5}) a.Write(ta, 100 + i, test::EncodeString("a" + std::to_string(i)));
    for (int i : {1, 3, 5, 6}) b.Write(tb, 100 + i, test::EncodeString("b" + std::to_string(i)));
  }
  test::WriteBagMetadata(bag, "sqlite3", {"bag_0.db3", "bag_1.db3"});
  const BagInfo info = ReadBagInfo(bag.string());
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].name, "/chatter");
  EXPECT_EQ(info.topics[0].count, 8);
  EXPECT_EQ(info.topics[1].name, "/other");
  EXPECT_EQ(info.topics[1].count, 0);
  EXPECT_EQ(info.start_time_ns, 100);
  EXPECT_EQ(info.end_time_ns, 106);
  std::vector<std::string> texts;
  for (const BagMessage& m : ReadAll(bag)) texts.push_back(DecodeString(m.data, "chatter"));
  // Equal times (105) keep the order of the files.
  EXPECT_THAT(texts, ElementsAre("a0", "b1", "a2", "b3", "a4", "a5", "b5", "b6"));
}

// Equal log times keep the order of the file, also when the later chunk starts earlier and the
// reader has to hold both.
TEST(BagReader, EqualTimesKeepTheFileOrderAcrossOverlappingChunks) {
  const std::vector<std::pair<std::string, std::int64_t>> written = {
      {"a50", 50}, {"a60", 60}, {"a70", 70}, {"b10", 10}, {"b50", 50}, {"b80", 80}};
  for (const Storage storage : {Storage::kSqlite, Storage::kMcapZstd}) {
    std::vector<BagMessage> messages;
    for (const auto& [text, time] : written) {
      messages.push_back({"/chatter", time, test::EncodeString(text)});
    }
    const fs::path bag = TempFolder() / StorageName(storage);
    WriteBag(bag, storage, {{"/chatter", "std_msgs/msg/String"}}, messages);
    std::vector<std::string> texts;
    for (const BagMessage& m : ReadAll(bag)) texts.push_back(DecodeString(m.data, "chatter"));
    EXPECT_THAT(texts, ElementsAre("b10", "a50", "b50", "a60", "a70", "b80"))
        << StorageName(storage);
  }
}

TEST(BagReader, ReadsOnlyTheChosenTopics) {
  const std::vector<BagMessage> rosout = ReadAll(kRealBags / "talker_mcap", {"/rosout"});
  ASSERT_EQ(rosout.size(), 10u);
  EXPECT_EQ(rosout.front().log_time_ns, kFirstTime);
  for (const BagMessage& m : rosout) EXPECT_EQ(m.topic, "/rosout");
  EXPECT_TRUE(ReadAll(kRealBags / "talker_sqlite3", {"/parameter_events"}).empty());
  // The reader is movable; Info() lists every topic, chosen or not.
  BagReader reader((kRealBags / "talker_sqlite3").string(), {"/topic"});
  BagReader moved = std::move(reader);
  EXPECT_EQ(moved.Info().topics.size(), 3u);
  EXPECT_EQ(ReadAll(moved).size(), 10u);
  EXPECT_FALSE(moved.Next().has_value());
}

// Topics chosen after opening, from what the bag holds: the bag is opened (an MCAP scanned)
// once.
TEST(BagReader, TopicsAreChosenAfterOpening) {
  for (const char* bag : {"talker_sqlite3", "talker_mcap"}) {
    BagReader reader((kRealBags / bag).string());
    EXPECT_EQ(reader.Info().message_count, 20);
    reader.Select({"/rosout"});
    reader.Select({"/topic"});  // replaces the first choice
    const std::vector<BagMessage> messages = ReadAll(reader);
    ASSERT_EQ(messages.size(), 10u) << bag;
    for (const BagMessage& m : messages) EXPECT_EQ(m.topic, "/topic");
    EXPECT_EQ(InputErrorOf([&] { reader.Select({}); }),
              "bag topics are chosen before the first message is read");
  }
}

TEST(BagReader, AMissingTopicIsNamedWithTheTopicsTheBagHas) {
  const std::string bag = (kRealBags / "talker_mcap").string();
  EXPECT_EQ(InputErrorOf([&] {
              BagReader(bag, {"/topic", "/camera"});
            }),
            "bag '" + bag +
                "' has no topic '/camera' (its topics: /rosout, /parameter_events, "
                "/topic)");
}

// ---------------------------------------------------------------------------------------------
// Bad bags

struct SmallMcap {
  fs::path path;
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> chunks;  // offsets of the chunk records
};

// /chatter with six strings, chunks of three.
SmallMcap WriteSmallMcap(const fs::path& path, const std::string& compression,
                         test::McapSummary summary = test::McapSummary::kPartial) {
  test::McapWriter writer(path.string(), compression, 3, summary);
  const std::uint16_t channel = writer.AddChannel("/chatter", "std_msgs/msg/String");
  for (int i = 0; i < 6; ++i)
    writer.Write(channel, 1000 + i, test::EncodeString("s" + std::to_string(i)));
  SmallMcap mcap{path, writer.Close(), {}};
  mcap.chunks = writer.chunk_offsets();
  return mcap;
}

// Opens the bag and reads every message: where any problem must surface.
void ReadWhole(const fs::path& path) { (void)ReadAll(path); }

std::uint64_t U64At(const std::vector<std::uint8_t>& b, std::uint64_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}

// Opening an MCAP file from its summary.

// Two topics at interleaved times in zstd chunks of four, with the summary rosbag2 writes or one
// that makes the reader scan every chunk: the same topics, counts, times and messages.
TEST(McapFromSummary, OpensWithoutTheChunksAndReadsWhatTheScanReads) {
  const fs::path folder = TempFolder();
  std::vector<BagInfo> infos;
  std::vector<std::vector<BagMessage>> reads;
  for (const test::McapSummary summary :
       {test::McapSummary::kPartial, test::McapSummary::kComplete}) {
    const fs::path path = folder / (summary == test::McapSummary::kComplete ? "c.mcap" : "p.mcap");
    test::McapWriter writer(path.string(), "zstd", 4, summary);
    const std::uint16_t a = writer.AddChannel("/a", "std_msgs/msg/String");
    const std::uint16_t b = writer.AddChannel("/b", "std_msgs/msg/String");
    for (int i = 0; i < 11; ++i) {
      writer.Write(i % 3 == 0 ? b : a, 5000 + 7 * i - (i % 2) * 3,
                   test::EncodeString("m" + std::to_string(i)));
    }
    writer.Close();
    infos.push_back(ReadBagInfo(path.string()));
    reads.push_back(ReadAll(path));
  }
  for (const BagInfo& info : infos) {
    ASSERT_EQ(info.topics.size(), 2u);
    EXPECT_EQ(info.topics[0].name, "/a");
    EXPECT_EQ(info.topics[0].count, 7);
    EXPECT_EQ(info.topics[1].name, "/b");
    EXPECT_EQ(info.topics[1].count, 4);
    EXPECT_EQ(info.message_count, 11);
    EXPECT_EQ(info.start_time_ns, 5000);
    EXPECT_EQ(info.end_time_ns, 5070);
    EXPECT_EQ(info.damage, "");
  }
  ASSERT_EQ(reads[0].size(), 11u);
  ASSERT_EQ(reads[1].size(), 11u);
  for (std::size_t i = 0; i < reads[0].size(); ++i) {
    EXPECT_EQ(reads[1][i].topic, reads[0][i].topic) << i;
    EXPECT_EQ(reads[1][i].log_time_ns, reads[0][i].log_time_ns) << i;
    EXPECT_EQ(reads[1][i].data, reads[0][i].data) << i;
    if (i > 0) {
      EXPECT_LE(reads[1][i - 1].log_time_ns, reads[1][i].log_time_ns) << i;
    }
  }
}

// From the summary, a damaged chunk is found when it is read, after the messages before it; a
// summary whose CRC fails is not used, and the scan finds the damage when the file is opened.
TEST(McapFromSummary, ADamagedChunkIsFoundWhenReadAndABadSummaryIsNotUsed) {
  const fs::path folder = TempFolder();
  SmallMcap mcap = WriteSmallMcap(folder / "d.mcap", "", test::McapSummary::kComplete);
  const std::uint64_t at = mcap.chunks[1];
  mcap.bytes[at + 9 + U64At(mcap.bytes, at + 1) - 1] ^= 0x40;
  WriteBytes(mcap.path, mcap.bytes);
  const std::string where =
      mcap.path.string() + ": MCAP chunk record at offset " + std::to_string(at) + ": ";
  {
    const BagInfo info = ReadBagInfo(mcap.path.string());
    EXPECT_EQ(info.damage, "");
    ASSERT_EQ(info.topics.size(), 1u);
    EXPECT_EQ(info.topics[0].count, 6);  // the summary's count
    BagReader reader(mcap.path.string());
    for (int i = 0; i < 3; ++i) {
      const std::optional<BagMessage> m = reader.Next();
      ASSERT_TRUE(m.has_value());
      EXPECT_EQ(DecodeString(m->data, "m"), "s" + std::to_string(i));
    }
    EXPECT_THAT(InputErrorOf([&] { reader.Next(); }), HasSubstr(where + "uncompressed_crc is "));
  }
  // One bit of the Statistics record (its message_count) flipped: the summary CRC fails.
  const std::uint64_t footer = mcap.bytes.size() - 8 - 29;
  const std::uint64_t statistics = footer - 9 - 46 - 10;
  ASSERT_EQ(mcap.bytes[statistics], 0x0b);
  mcap.bytes[statistics + 9] ^= 0x01;
  WriteBytes(mcap.path, mcap.bytes);
  const BagInfo info = ReadBagInfo(mcap.path.string());
  EXPECT_THAT(info.damage, HasSubstr(where + "uncompressed_crc is "));
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].count, 3);  // the chunk before the damage
}

// The merge in log time order rests on each chunk's stated range; a chunk whose header
// understates it is named rather than read out of order.
TEST(McapFromSummary, AChunkWhoseTimeRangeIsWrongIsNamed) {
  const fs::path folder = TempFolder();
  SmallMcap mcap = WriteSmallMcap(folder / "t.mcap", "", test::McapSummary::kComplete);
  const std::uint64_t at = mcap.chunks[1];
  mcap.bytes[at + 9] = 0x00;  // message_start_time 1003 (0x3eb) becomes 1024 (0x400)
  mcap.bytes[at + 10] = 0x04;
  WriteBytes(mcap.path, mcap.bytes);
  EXPECT_EQ(InputErrorOf([&] { ReadWhole(mcap.path); }),
            mcap.path.string() + ": MCAP chunk record at offset " + std::to_string(at) +
                ": message_start_time 1024 and message_end_time 1005 do not hold its messages' "
                "log times 1003 to 1005");
}

TEST(BadBag, EveryTruncationOfAnMcapFileIsAnInputError) {
  const fs::path folder = TempFolder();
  for (const std::string compression : {"", "zstd", "lz4"}) {
    const SmallMcap mcap = WriteSmallMcap(folder / "whole.mcap", compression);
    const fs::path cut = folder / "cut.mcap";
    for (std::size_t n = 0; n < mcap.bytes.size(); ++n) {
      WriteBytes(cut, std::vector<std::uint8_t>(mcap.bytes.begin(),
                                                mcap.bytes.begin() + static_cast<long>(n)));
      EXPECT_THROW(ReadWhole(cut), InputError) << compression << " cut at " << n;
    }
  }
  // Cut inside the second chunk: the record's length is more than the file holds.
  const SmallMcap mcap = WriteSmallMcap(folder / "whole.mcap", "zstd");
  const std::uint64_t at = mcap.chunks[1];
  const std::uint64_t length = U64At(mcap.bytes, at + 1);
  const fs::path cut = folder / "cut.mcap";
  WriteBytes(cut, std::vector<std::uint8_t>(mcap.bytes.begin(),
                                            mcap.bytes.begin() + static_cast<long>(at + 20)));
  EXPECT_EQ(InputErrorOf([&] { ReadWhole(cut); }),
            cut.string() + ": MCAP chunk record at offset " + std::to_string(at) + ": length " +
                std::to_string(length) + ", only 11 bytes follow (truncated)");
  // Cut after the data: no footer.
  WriteBytes(cut, std::vector<std::uint8_t>(mcap.bytes.begin(), mcap.bytes.end() - 8 - 29));
  EXPECT_THAT(InputErrorOf([&] { ReadWhole(cut); }), HasSubstr("before its footer (truncated"));
}

// A recorder that died or a copy cut short: the messages before the damage still read, and
// the damage is reported after them.
TEST(BadBag, AnMcapFileCutShortGivesTheMessagesBeforeTheDamage) {
  const fs::path folder = TempFolder();
  const SmallMcap mcap = WriteSmallMcap(folder / "whole.mcap", "zstd");
  const fs::path cut = folder / "cut.mcap";
  const std::uint64_t at = mcap.chunks[1];
  WriteBytes(cut, std::vector<std::uint8_t>(mcap.bytes.begin(),
                                            mcap.bytes.begin() + static_cast<long>(at + 20)));
  const BagInfo info = ReadBagInfo(cut.string());
  EXPECT_THAT(info.damage, HasSubstr(": MCAP chunk record at offset " + std::to_string(at)));
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].count, 3);  // the first chunk's
  BagReader reader(cut.string());
  for (int i = 0; i < 3; ++i) {
    const std::optional<BagMessage> m = reader.Next();
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(DecodeString(m->data, "m"), "s" + std::to_string(i));
  }
  EXPECT_EQ(InputErrorOf([&] { reader.Next(); }), info.damage);
  // Cut before any message: no bag at all.
  WriteBytes(cut,
             std::vector<std::uint8_t>(mcap.bytes.begin(),
                                       mcap.bytes.begin() + static_cast<long>(mcap.chunks[0] + 4)));
  EXPECT_THAT(InputErrorOf([&] { ReadBagInfo(cut.string()); }),
              HasSubstr("before its footer (truncated"));
}

// Each damage is found whether the file is opened by scanning its chunks or from its summary.
const test::McapSummary kSummaries[] = {test::McapSummary::kPartial, test::McapSummary::kComplete};

TEST(BadBag, AnMcapChunkWhoseRecordsFailTheirCrcIsNamed) {
  const fs::path folder = TempFolder();
  for (const test::McapSummary summary : kSummaries) {
    SmallMcap mcap = WriteSmallMcap(folder / "crc.mcap", "", summary);
    // The last byte of the second chunk's records: the payload of its last message.
    const std::uint64_t at = mcap.chunks[1];
    const std::uint64_t end = at + 9 + U64At(mcap.bytes, at + 1);
    mcap.bytes[end - 1] ^= 0x40;
    WriteBytes(mcap.path, mcap.bytes);
    const std::string message = InputErrorOf([&] { ReadWhole(mcap.path); });
    EXPECT_THAT(message, HasSubstr(mcap.path.string() + ": MCAP chunk record at offset " +
                                   std::to_string(at) + ": uncompressed_crc is "));
    EXPECT_THAT(message, HasSubstr(", the records' CRC-32 is "));
  }
}

TEST(BadBag, ACorruptCompressedChunkIsNamed) {
  const fs::path folder = TempFolder();
  for (const test::McapSummary summary : kSummaries)
    for (const std::string compression : {"zstd", "lz4"}) {
      SmallMcap mcap = WriteSmallMcap(folder / (compression + ".mcap"), compression, summary);
      const std::uint64_t at = mcap.chunks[0];
      const std::uint64_t end = at + 9 + U64At(mcap.bytes, at + 1);
      // Every byte of the compressed stream in turn: a decoder error or the CRC, never a crash.
      for (std::uint64_t i = at + 9 + 28 + 4 + compression.size() + 8; i < end; ++i) {
        std::vector<std::uint8_t> bad = mcap.bytes;
        bad[i] ^= 0x55;
        WriteBytes(mcap.path, bad);
        EXPECT_THAT(InputErrorOf([&] { ReadWhole(mcap.path); }),
                    HasSubstr("MCAP chunk record at offset " + std::to_string(at) + ": "))
            << compression << " byte " << i;
      }
    }
}

TEST(BadBag, AnUnknownChunkCompressionIsNamed) {
  const fs::path folder = TempFolder();
  for (const test::McapSummary summary : kSummaries) {
    const SmallMcap mcap = WriteSmallMcap(folder / "brotli.mcap", "brotli", summary);
    EXPECT_EQ(InputErrorOf([&] { ReadWhole(mcap.path); }),
              mcap.path.string() + ": MCAP chunk record at offset " +
                  std::to_string(mcap.chunks[0]) +
                  ": compression 'brotli' is not supported (\"\" for none, zstd or lz4)");
  }
}

TEST(BadBag, AnAbsurdChunkSizeIsRefusedBeforeAnythingIsAllocated) {
  const fs::path folder = TempFolder();
  SmallMcap mcap = WriteSmallMcap(folder / "huge.mcap", "zstd");
  const std::uint64_t at = mcap.chunks[0];
  for (int i = 0; i < 8; ++i) mcap.bytes[at + 9 + 16 + i] = i == 5 ? 0x01 : 0;  // 2^40
  WriteBytes(mcap.path, mcap.bytes);
  EXPECT_EQ(InputErrorOf([&] { ReadWhole(mcap.path); }),
            mcap.path.string() + ": MCAP chunk record at offset " + std::to_string(at) +
                ": uncompressed_size 1099511627776 bytes, more than 536870912 (docs/limits.md)");
  // A size within the limit but wrong: the output grows only as far as the data goes.
  for (const std::string compression : {"zstd", "lz4"}) {
    for (const std::uint64_t claim : {100ULL << 20, 7ULL}) {
      mcap = WriteSmallMcap(folder / "wrong.mcap", compression);
      const std::uint64_t real = U64At(mcap.bytes, at + 9 + 16);
      for (int i = 0; i < 8; ++i)
        mcap.bytes[at + 9 + 16 + i] = static_cast<std::uint8_t>(claim >> (8 * i));
      WriteBytes(mcap.path, mcap.bytes);
      const std::string where =
          mcap.path.string() + ": MCAP chunk record at offset " + std::to_string(at) + ": ";
      EXPECT_EQ(InputErrorOf([&] { ReadWhole(mcap.path); }),
                claim > real
                    ? where + compression + " data decompresses to " + std::to_string(real) +
                          " bytes, uncompressed_size is " + std::to_string(claim)
                    : where + compression + " data decompresses to more than " +
                          "uncompressed_size 7 bytes");
    }
  }
  // A record length beyond the file.
  mcap = WriteSmallMcap(folder / "huge.mcap", "");
  for (int i = 0; i < 8; ++i) mcap.bytes[at + 1 + i] = 0xff;
  WriteBytes(mcap.path, mcap.bytes);
  EXPECT_THAT(InputErrorOf([&] { ReadWhole(mcap.path); }),
              HasSubstr(": MCAP chunk record at offset " + std::to_string(at) +
                        ": length 18446744073709551615, only "));
}

TEST(BadBag, BadMagicIsNamed) {
  const fs::path folder = TempFolder();
  SmallMcap mcap = WriteSmallMcap(folder / "magic.mcap", "");
  mcap.bytes[1] = 'X';
  WriteBytes(mcap.path, mcap.bytes);
  EXPECT_EQ(InputErrorOf([&] { ReadWhole(mcap.path); }),
            mcap.path.string() +
                ": not an MCAP file (its extension says mcap); it starts with "
                "89 58 43 41 50 30 0D 0A 01 1F 00 00 00 00 00 00");
  mcap = WriteSmallMcap(folder / "magic.mcap", "");
  mcap.bytes[mcap.bytes.size() - 2] = '\n';
  WriteBytes(mcap.path, mcap.bytes);
  EXPECT_EQ(InputErrorOf([&] { ReadWhole(mcap.path); }),
            mcap.path.string() + ": does not end with MCAP's magic bytes");
}

TEST(BadBag, AMessageOfAnUndefinedChannelIsNamed) {
  const fs::path path = TempFolder() / "channel.mcap";
  test::McapWriter writer(path.string(), "", 0);
  writer.AddChannel("/chatter", "std_msgs/msg/String");
  writer.Write(9, 1000, test::EncodeString("lost"));
  writer.Close();
  EXPECT_THAT(InputErrorOf([&] { ReadWhole(path); }),
              HasSubstr(path.string() + ": MCAP message record at offset "));
  EXPECT_THAT(InputErrorOf([&] { ReadWhole(path); }),
              HasSubstr(": the message names channel 9, which no channel record before it "
                        "defines"));
}

TEST(BadBag, ADb3FileThatIsNotSqliteIsNamed) {
  const fs::path folder = TempFolder();
  std::ofstream(folder / "fake.db3") << "not a database at all";
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo((folder / "fake.db3").string()); }),
            (folder / "fake.db3").string() +
                ": not an SQLite database (its extension says "
                "sqlite3); it starts with 6E 6F 74 20 61 20 64 61 74 61 62 61 73 65 20 61");
  std::ofstream(folder / "empty.db3");
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo((folder / "empty.db3").string()); }),
            (folder / "empty.db3").string() +
                ": not an SQLite database (its extension says "
                "sqlite3); it is empty");
  // An SQLite database without rosbag2's tables.
  const fs::path other = folder / "other.db3";
  {
    sqlite3* db = nullptr;
    sqlite3_open(other.c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE things(id INTEGER)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(other.string()); }),
            other.string() + ": not a rosbag2 sqlite3 file (topics): no such table: topics");
  // metadata.yaml says sqlite3, the file is MCAP.
  const fs::path bag = folder / "bag";
  fs::create_directories(bag);
  fs::copy_file(kRealBags / "talker_mcap" / "talker.mcap", bag / "talker.db3");
  test::WriteBagMetadata(bag, "sqlite3", {"talker.db3"});
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(bag.string()); }),
            (bag / "talker.db3").string() +
                ": not an SQLite database (metadata.yaml's "
                "storage_identifier says sqlite3); it starts with 89 4D 43 41 50 30 0D 0A 01 1C 00 "
                "00 00 00 00 00");
}

TEST(BadBag, UnknownStoragesAndMissingFilesAreNamed) {
  const fs::path folder = TempFolder();
  test::WriteBagMetadata(folder, "rosbag_v2", {"a.bag"});
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(folder.string()); }),
            (folder / "metadata.yaml").string() +
                ": storage_identifier: unknown storage 'rosbag_v2' (sqlite3 or mcap)");
  test::WriteBagMetadata(folder, "mcap", {"missing.mcap"});
  EXPECT_EQ(
      InputErrorOf([&] { ReadBagInfo(folder.string()); }),
      "bag file '" + (folder / "missing.mcap").string() + "' does not exist or is not a file");
  std::ofstream(folder / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  relative_file_paths: "
         "[a.db3.lz4]\n  compression_format: lz4\n  compression_mode: FILE\n";
  EXPECT_EQ(
      InputErrorOf([&] { ReadBagInfo(folder.string()); }),
      (folder / "metadata.yaml").string() + ": compression_format: 'lz4' is not supported (zstd)");
  std::ofstream(folder / "data.bag") << "#ROSBAG V2.0\n";
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo((folder / "data.bag").string()); }),
            (folder / "data.bag").string() +
                ": unknown storage: neither an SQLite database (sqlite3) nor an MCAP file; it "
                "starts with 23 52 4F 53 42 41 47 20 56 32 2E 30 0A");
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo((folder / "nothing").string()); }),
            "bag '" + (folder / "nothing").string() + "' does not exist");
  const fs::path empty = folder / "empty";
  fs::create_directories(empty);
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(empty.string()); }),
            "bag folder '" + empty.string() + "' holds no metadata.yaml and no .db3 or .mcap file");
}

// ---------------------------------------------------------------------------------------------
// CDR and the messages

TEST(Cdr, BigAndLittleEndianDecodeAlike) {
  RosCameraInfo info = MakeCameraInfo(2);
  info.distortion_model = "rational_polynomial";
  info.d = {0.1, -0.2, 0.001, 0.002, 0.01, 0.3, -0.1, 0.02};
  info.binning_x = 1;
  info.roi = {0, 0, 480, 640, true};
  for (const bool little : {true, false}) {
    const RosCameraInfo back = DecodeCameraInfo(test::EncodeCameraInfo(info, little), "info");
    EXPECT_EQ(back.header.stamp.sec, info.header.stamp.sec);
    EXPECT_EQ(back.distortion_model, "rational_polynomial");
    EXPECT_EQ(back.d, info.d);
    EXPECT_EQ(back.k, info.k);
    EXPECT_EQ(back.p, info.p);
    EXPECT_EQ(back.binning_x, 1u);
    EXPECT_EQ(back.roi.height, 480u);
    EXPECT_EQ(back.roi.width, 640u);
    EXPECT_TRUE(back.roi.do_rectify);
    EXPECT_EQ(CameraModelFromCameraInfo(back, "info").distortion, info.d);
    EXPECT_EQ(DecodeString(test::EncodeString("grüße", little), "s"), "grüße");
    EXPECT_EQ(DecodeHeader(test::EncodeCameraInfo(info, little), "h").frame_id, "camera_optical");
  }
  // 00 00 00 00: big-endian; a uint32 of 1 is 00 00 00 01.
  EXPECT_EQ(DecodeString({0, 0, 0, 0, 0, 0, 0, 3, 'h', 'i', 0}, "s"), "hi");
  // An empty string as some writers send it: a count of 0.
  EXPECT_EQ(DecodeString({0, 1, 0, 0, 0, 0, 0, 0}, "s"), "");
}

// Payloads encoded outside vantage (tests/data/cdr/make_seeds.py, python3's struct), both
// encapsulations.
TEST(Cdr, DecodesPayloadsOfAnotherEncoder) {
  const fs::path cdr = fs::path(VANTAGE_TEST_DATA_DIR) / "cdr";
  auto read = [&](const char* name) {
    std::ifstream in(cdr / name, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                     std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(DecodeString(read("string_le.cdr"), "s"), "Hello, world! 0");
  const RosImage mono = DecodeImage(read("image_mono8_le.cdr"), "mono8");
  EXPECT_EQ(mono.header.stamp.sec, 1700000000);
  EXPECT_EQ(mono.header.stamp.nanosec, 5u);
  EXPECT_EQ(mono.header.frame_id, "camera");
  const cv::Mat grey = ImageToGrey(mono, "mono8");
  ASSERT_EQ(grey.size(), cv::Size(4, 3));
  EXPECT_EQ(grey.at<std::uint8_t>(2, 3), 11);
  const cv::Mat rgb = ImageToMat(DecodeImage(read("image_rgb8_be.cdr"), "rgb8"), "rgb8");
  ASSERT_EQ(rgb.size(), cv::Size(2, 2));
  EXPECT_EQ(rgb.at<cv::Vec3b>(1, 1), cv::Vec3b(11, 10, 9));  // bytes 9 10 11 as R G B
  const cv::Mat mono16 = ImageToMat(DecodeImage(read("image_mono16_le.cdr"), "16"), "16");
  EXPECT_EQ(mono16.at<std::uint16_t>(0, 1), 2 + 3 * 256);  // bytes 2 3, little-endian
  for (const char* name : {"camera_info_le.cdr", "camera_info_be.cdr"}) {
    const RosCameraInfo info = DecodeCameraInfo(read(name), name);
    EXPECT_EQ(info.header.stamp.nanosec, 6u) << name;
    EXPECT_EQ(info.distortion_model, "plumb_bob") << name;
    EXPECT_EQ(info.d, (std::vector<double>{-0.25, 0.08, 0.001, -0.0005, 0.0})) << name;
    EXPECT_EQ(info.k[2], 319.5) << name;
    EXPECT_EQ(info.p[6], 239.5) << name;
    const CameraModel camera = CameraModelFromCameraInfo(info, name);
    EXPECT_EQ(camera.intrinsics.fx, 600.0) << name;
    EXPECT_EQ(camera.intrinsics.cy, 239.5) << name;
  }
  const RosCompressedImage jpeg = DecodeCompressedImage(read("compressed_image_le.cdr"), "c");
  EXPECT_EQ(jpeg.format, "jpeg");
  EXPECT_EQ(jpeg.data, (std::vector<std::uint8_t>{0xff, 0xd8, 0xff, 0xe0}));
  for (const char* name : {"odometry_le.cdr", "odometry_be.cdr"}) {
    const auto odometry = DecodeFramePoses(read(name), "nav_msgs/msg/Odometry", name);
    ASSERT_EQ(odometry.size(), 1u) << name;
    EXPECT_EQ(odometry[0].header.stamp.nanosec, 8u) << name;
    EXPECT_EQ(odometry[0].header.frame_id, "odom") << name;
    EXPECT_EQ(odometry[0].child_frame_id, "base_link") << name;
    EXPECT_EQ(odometry[0].X_PB.translation(), Eigen::Vector3d(1.5, -2.0, 0.1)) << name;
    const Eigen::Matrix3d R_yaw =
        Eigen::AngleAxisd(2.0 * std::atan2(0.6, 0.8), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((odometry[0].X_PB.linear() - R_yaw).norm(), 1e-12) << name;
  }
  const auto tf = DecodeFramePoses(read("tf_message_le.cdr"), "tf2_msgs/msg/TFMessage", "tf");
  ASSERT_EQ(tf.size(), 2u);
  EXPECT_EQ(tf[1].header.frame_id, "base_link");
  EXPECT_EQ(tf[1].child_frame_id, "camera_optical_frame");
  EXPECT_EQ(tf[1].X_PB.translation(), Eigen::Vector3d(0.2, 0.0, 0.3));
  // ROS's optical frame in base_link (x forward, z up): z_C along x_B, x_C along -y_B.
  EXPECT_LT((tf[1].X_PB.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((tf[1].X_PB.linear().col(0) + Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Cdr, TimesAreExact) {
  const RosTime t{1585866235, 112609068};
  EXPECT_EQ(TimeNanoseconds(t), 1585866235112609068);
  EXPECT_DOUBLE_EQ(TimeSeconds(t), 1585866235.112609068);
  EXPECT_EQ(TimeNanoseconds({-2, 500000000}), -1500000000);
}

TEST(Cdr, ShortOrAbsurdPayloadsAreNamed) {
  EXPECT_EQ(InputErrorOf([] {
              DecodeString({0, 1}, "bag /chatter message 3");
            }),
            "bag /chatter message 3: CDR message of 2 bytes, shorter than its 4-byte "
            "encapsulation header");
  EXPECT_EQ(InputErrorOf([] {
              DecodeString({0, 3, 0, 0, 0, 0, 0, 0}, "m");
            }),
            "m: CDR encapsulation 0 3 is not CDR_LE (0 1) or CDR_BE (0 0)");
  EXPECT_EQ(InputErrorOf([] {
              DecodeString({0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 'x'}, "m");
            }),
            "m: CDR message of 9 bytes: data declares 4294967295 elements of 1 bytes at offset "
            "8, only 1 bytes left");
  cv::RNG rng(3);
  const ImageCase c = MakeImage("mono8", 8, 4, 0, false, rng);
  std::vector<std::uint8_t> cdr = test::EncodeImage(c.message);
  cdr.resize(cdr.size() - 5);
  EXPECT_EQ(InputErrorOf([&] { DecodeImage(cdr, "image 7"); }),
            "image 7: CDR message of " + std::to_string(cdr.size()) +
                " bytes: data declares 32 elements of 1 bytes at offset " +
                std::to_string(cdr.size() - 27) + ", only 27 bytes left");
  cdr.resize(10);
  EXPECT_EQ(InputErrorOf([&] { DecodeImage(cdr, "image 7"); }),
            "image 7: CDR message of 10 bytes ends inside header.stamp.nanosec (4 bytes needed "
            "at offset 8, 2 left)");
  // Every prefix of a CameraInfo: an InputError, never a crash.
  const std::vector<std::uint8_t> info = test::EncodeCameraInfo(MakeCameraInfo(0));
  for (std::size_t n = 0; n < info.size(); ++n) {
    EXPECT_THROW(DecodeCameraInfo({info.begin(), info.begin() + static_cast<long>(n)}, "i"),
                 InputError)
        << n;
  }
}

TEST(RosImage, GreyIsWhatFootageMakesOfAFile) {
  RosImage image;
  image.width = 2;
  image.height = 1;
  image.encoding = "mono16";
  image.step = 4;
  image.data = {0xff, 0xff, 0x64 + 0x01, 0x64};  // 65535 and 100 * 257 + 1 (little-endian)
  cv::Mat grey = ImageToGrey(image, "image");
  EXPECT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(grey.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(grey.at<std::uint8_t>(0, 1), 100);
  image.is_bigendian = 1;
  image.data = {0xff, 0xff, 0x64, 0x64 + 0x01};
  EXPECT_EQ(ImageToGrey(image, "image").at<std::uint8_t>(0, 1), 100);
  image = RosImage{};
  image.width = 1;
  image.height = 1;
  image.encoding = "rgb8";
  image.step = 3;
  image.data = {255, 0, 0};  // pure red: 0.299 * 255
  EXPECT_EQ(ImageToGrey(image, "image").at<std::uint8_t>(0, 0), 76);
  EXPECT_EQ(ImageToMat(image, "image").at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
}

TEST(RosImage, BadImagesAreNamed) {
  RosImage image;
  image.width = 4;
  image.height = 2;
  image.encoding = "yuv422";
  image.step = 8;
  image.data.resize(16);
  EXPECT_EQ(InputErrorOf([&] { ImageToMat(image, "cam 3"); }),
            "cam 3: image encoding 'yuv422' is not supported (mono8, mono16, rgb8, bgr8, rgba8, "
            "bgra8)");
  image.encoding = "rgb8";
  EXPECT_EQ(InputErrorOf([&] { ImageToMat(image, "cam 3"); }),
            "cam 3: image step 8 bytes is shorter than a row of 4 rgb8 pixels (12 bytes)");
  image.step = 12;
  EXPECT_EQ(InputErrorOf([&] { ImageToMat(image, "cam 3"); }),
            "cam 3: image data is 16 bytes, step 12 x height 2 is 24");
  image.width = 20000;
  EXPECT_EQ(InputErrorOf([&] { ImageToGrey(image, "cam 3"); }),
            "cam 3: image is 20000x2, each side must be 1 to 16384 px (docs/limits.md)");
  image.width = 10000;
  image.height = 10000;
  EXPECT_EQ(InputErrorOf([&] { ImageToGrey(image, "cam 3"); }),
            "cam 3: image is 10000x10000, more than 40000000 pixels (docs/limits.md)");
  image.height = 0;
  EXPECT_EQ(InputErrorOf([&] { ImageToGrey(image, "cam 3"); }),
            "cam 3: image is 10000x0, each side must be 1 to 16384 px (docs/limits.md)");

  RosCompressedImage compressed;
  compressed.format = "tiff";
  compressed.data = {1, 2, 3};
  EXPECT_EQ(InputErrorOf([&] { CompressedImageToGrey(compressed, "c"); }),
            "c: compressed image format 'tiff' is not supported (jpeg or png)");
  compressed.format = "16UC1; compressedDepth png";
  EXPECT_EQ(InputErrorOf([&] { CompressedImageToGrey(compressed, "c"); }),
            "c: compressed image format '16UC1; compressedDepth png' is not supported (jpeg or "
            "png)");
  compressed.format = "bgr8; jpeg compressed bgr8";
  EXPECT_EQ(InputErrorOf([&] { CompressedImageToGrey(compressed, "c"); }),
            "c: the bgr8; jpeg compressed bgr8 data (3 bytes) does not decode");
}

// Fisheye cameras and rectified topics, as image_proc and camera_calibration publish them.
TEST(RosCameraInfo, FisheyeAndRectifiedCameras) {
  RosCameraInfo info = MakeCameraInfo(0);
  info.distortion_model = "equidistant";
  info.d = {0.1, 0.01, 0.002, -0.001};
  const CameraModel fisheye = CameraModelFromCameraInfo(info, "ci");
  EXPECT_EQ(fisheye.distortion_model, DistortionModel::kEquidistant);
  EXPECT_EQ(fisheye.distortion, info.d);
  info.p = {410.0, 0.0, 322.5, 0.0, 0.0, 411.0, 238.5, 0.0, 0.0, 0.0, 1.0, 0.0};
  const CameraModel rectified = CameraModelFromCameraInfo(info, "ci", /*rectified=*/true);
  EXPECT_EQ(rectified.distortion_model, DistortionModel::kRadialTangential);
  EXPECT_TRUE(rectified.distortion.empty());
  EXPECT_EQ(rectified.intrinsics.fx, 410.0);
  EXPECT_EQ(rectified.intrinsics.cx, 322.5);
  EXPECT_EQ(rectified.intrinsics.fy, 411.0);
  EXPECT_EQ(rectified.intrinsics.cy, 238.5);
  info.d = {0.1};
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo d has 1 values, equidistant has 4 (k1 k2 k3 k4)");
  info = MakeCameraInfo(0);
  info.p = {};
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci", true); }),
            "ci: CameraInfo p has fx 0, fy 0; rectified images need the projection matrix P");
}

// A camera driver that cuts a region of interest and bins it publishes the full sensor's K:
// the camera of the published pixels must put a point where those pixels see it.
TEST(RosCameraInfo, RegionOfInterestAndBinningGiveThePublishedPixelsCamera) {
  RosCameraInfo info = MakeCameraInfo(0);
  info.roi = {96, 64, 320, 400, false};  // x_offset, y_offset, height, width
  info.binning_x = 2;
  info.binning_y = 4;
  const CameraModel sensor = CameraModelFromCameraInfo(MakeCameraInfo(0), "ci");
  const CameraModel window = CameraModelFromCameraInfo(info, "ci");
  EXPECT_EQ(window.intrinsics.width, 200);
  EXPECT_EQ(window.intrinsics.height, 80);
  EXPECT_DOUBLE_EQ(window.intrinsics.fx, 600.5 / 2);
  EXPECT_DOUBLE_EQ(window.intrinsics.fy, 601.75 / 4);
  EXPECT_DOUBLE_EQ(window.intrinsics.cx, (319.25 - 96 - 0.5) / 2);
  EXPECT_DOUBLE_EQ(window.intrinsics.cy, (239.5 - 64 - 1.5) / 4);
  EXPECT_EQ(window.distortion, sensor.distortion);
  // Images of the sensor's own column and row numbers, cut and binned as a driver does (the mean
  // of each block): read at the window camera's projection of a point, they give the sensor
  // pixel where the sensor's camera projects it. Both are linear, so bilinear reads are exact.
  cv::Mat column(480, 640, CV_64F), row(480, 640, CV_64F);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      column.at<double>(v, u) = u;
      row.at<double>(v, u) = v;
    }
  }
  cv::Mat binned_column, binned_row;
  const cv::Rect region(96, 64, 400, 320);
  cv::resize(column(region), binned_column, cv::Size(200, 80), 0, 0, cv::INTER_AREA);
  cv::resize(row(region), binned_row, cv::Size(200, 80), 0, 0, cv::INTER_AREA);
  const auto read = [](const cv::Mat& image, const Eigen::Vector2d& u) {
    const int u0 = static_cast<int>(std::floor(u.x())), v0 = static_cast<int>(std::floor(u.y()));
    const double a = u.x() - u0, b = u.y() - v0;
    return (1 - a) * (1 - b) * image.at<double>(v0, u0) +
           a * (1 - b) * image.at<double>(v0, u0 + 1) + (1 - a) * b * image.at<double>(v0 + 1, u0) +
           a * b * image.at<double>(v0 + 1, u0 + 1);
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-0.25, 0.25), y(-0.08, 0.08);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d p_C(x(rng), y(rng), 1.0);
    const Eigen::Vector2d u_sensor = Project(sensor, p_C);
    const Eigen::Vector2d u_window = Project(window, p_C);
    ASSERT_TRUE(u_window.x() >= 0 && u_window.x() < 199 && u_window.y() >= 0 && u_window.y() < 79)
        << trial << ": " << u_window.transpose();
    EXPECT_NEAR(read(binned_column, u_window), u_sensor.x(), 1e-6) << trial;
    EXPECT_NEAR(read(binned_row, u_window), u_sensor.y(), 1e-6) << trial;
  }
  // Rectified images: P is binned and offset alike.
  const CameraModel rectified = CameraModelFromCameraInfo(info, "ci", true);
  EXPECT_DOUBLE_EQ(rectified.intrinsics.fx, 590.0 / 2);
  EXPECT_DOUBLE_EQ(rectified.intrinsics.cx, (320.0 - 96 - 0.5) / 2);
  EXPECT_DOUBLE_EQ(rectified.intrinsics.cy, (240.0 - 64 - 1.5) / 4);
}

TEST(RosCameraInfo, ModelsVantageCannotUseAreNamed) {
  RosCameraInfo info = MakeCameraInfo(0);
  info.distortion_model = "kannala_brandt";
  info.d = {0.1, 0.01, 0.0, 0.0};
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo distortion_model 'kannala_brandt' is not supported (plumb_bob, "
            "rational_polynomial or equidistant)");
  info = MakeCameraInfo(0);
  info.d = {0.1, 0.2, 0.3};
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo d has 3 values, plumb_bob has 5 (k1 k2 p1 p2 k3) or 4");
  info = MakeCameraInfo(0);
  info.binning_x = 65;
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo binning 65 x 0 is more than 64");
  info = MakeCameraInfo(0);
  info.roi = {600, 20, 100, 200, false};
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo roi 200x100 at (600, 20) is not inside the 640x480 image");
  info = MakeCameraInfo(0);
  info.roi = {10, 20, 0, 0, false};
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo roi 0x0 at (10, 20) is not inside the 640x480 image");
  info = MakeCameraInfo(0);
  info.roi = {0, 0, 3, 3, false};
  info.binning_y = 4;
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo binning 0 x 4 leaves no pixel of the 3x3 region");
  info = MakeCameraInfo(0);
  info.k[1] = 0.5;
  EXPECT_EQ(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
            "ci: CameraInfo k[1] (skew) is 0.5, vantage's cameras have none");
  // An uncalibrated camera publishes zeros.
  info = RosCameraInfo{};
  info.width = 640;
  info.height = 480;
  info.k[8] = 1;
  EXPECT_THAT(InputErrorOf([&] { CameraModelFromCameraInfo(info, "ci"); }),
              HasSubstr("ci: CameraInfo"));
  // No model and no coefficients: no distortion.
  info = MakeCameraInfo(0);
  info.distortion_model = "";
  info.d.clear();
  EXPECT_TRUE(CameraModelFromCameraInfo(info, "ci").distortion.empty());
}

}  // namespace
}  // namespace vantage
