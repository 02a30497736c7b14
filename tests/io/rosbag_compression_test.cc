// rosbag2's own compression (`ros2 bag record --compression-mode file|message
// --compression-format zstd`): a bag compressed either way reads as the same bag uncompressed.

#include <unistd.h>
#include <zstd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/input_error.h"
#include "support/rosbag_writer.h"
#include "support/temp_folder.h"
#include "vantage/io/rosbag.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::InputErrorOf;

const fs::path kRealBags = fs::path(VANTAGE_TEST_DATA_DIR) / "rosbag2";

fs::path TempFolder() { return test::FreshTestFolder("vantage_rosbag_compression_test"); }

std::vector<std::uint8_t> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// zstd as rosbag2's compressor writes it (ZSTD_compress: one frame with its content size), or
// as a streaming writer may (no content size).
std::vector<std::uint8_t> Zstd(const std::vector<std::uint8_t>& data, bool content_size = true) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(data.size()));
  ZSTD_CCtx* context = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(context, ZSTD_c_compressionLevel, 1);
  ZSTD_CCtx_setParameter(context, ZSTD_c_contentSizeFlag, content_size ? 1 : 0);
  const std::size_t n = ZSTD_compress2(context, out.data(), out.size(), data.data(), data.size());
  ZSTD_freeCCtx(context);
  if (ZSTD_isError(n)) throw std::runtime_error(ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<BagMessage> ReadAll(const fs::path& path) {
  BagReader reader(path.string());
  std::vector<BagMessage> messages;
  while (auto m = reader.Next()) messages.push_back(std::move(*m));
  return messages;
}

void ExpectSameMessages(const std::vector<BagMessage>& a, const std::vector<BagMessage>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].topic, b[i].topic) << i;
    EXPECT_EQ(a[i].log_time_ns, b[i].log_time_ns) << i;
    EXPECT_EQ(a[i].data, b[i].data) << i;
  }
}

// Seeded messages on two topics: payloads from a few bytes to 300 kB, compressible and not.
std::vector<BagMessage> SomeMessages() {
  std::mt19937 rng(13);
  std::vector<BagMessage> messages;
  for (int i = 0; i < 12; ++i) {
    BagMessage m;
    m.topic = i % 3 == 0 ? "/camera/camera_info" : "/camera/image_raw";
    m.log_time_ns = 1700000000000000000LL + 33333333LL * i;
    const std::size_t size = i == 5 ? 300000 : 5 + 997 * i;
    m.data.resize(size);
    for (std::size_t k = 0; k < size; ++k) {
      m.data[k] = static_cast<std::uint8_t>(i % 2 == 0 ? k / 64 : rng());
    }
    messages.push_back(std::move(m));
  }
  return messages;
}

enum class Storage { kSqlite, kMcap };

// A bag folder of `storage` holding `messages`, each payload passed through `payload`.
template <typename Payload>
std::string WriteStorageFile(const fs::path& folder, Storage storage,
                             const std::vector<BagMessage>& messages, Payload payload) {
  fs::create_directories(folder);
  const std::string name = storage == Storage::kSqlite ? "bag_0.db3" : "bag_0.mcap";
  if (storage == Storage::kSqlite) {
    test::SqliteBagWriter writer((folder / name).string());
    const int info = writer.AddTopic("/camera/camera_info", "sensor_msgs/msg/CameraInfo");
    const int image = writer.AddTopic("/camera/image_raw", "sensor_msgs/msg/Image");
    for (const auto& m : messages) {
      writer.Write(m.topic == "/camera/image_raw" ? image : info, m.log_time_ns, payload(m.data));
    }
  } else {
    test::McapWriter writer((folder / name).string(), "zstd", 4);
    const std::uint16_t info =
        writer.AddChannel("/camera/camera_info", "sensor_msgs/msg/CameraInfo");
    const std::uint16_t image = writer.AddChannel("/camera/image_raw", "sensor_msgs/msg/Image");
    for (const auto& m : messages) {
      writer.Write(m.topic == "/camera/image_raw" ? image : info, m.log_time_ns, payload(m.data));
    }
    writer.Close();
  }
  return name;
}

const char* StorageName(Storage s) { return s == Storage::kSqlite ? "sqlite3" : "mcap"; }

// The temporary copies of FILE-compressed bags go to TMPDIR: a folder of the test's own, to see
// them removed.
class TempDir {
 public:
  explicit TempDir(const fs::path& folder) : folder_(folder) {
    const char* old = std::getenv("TMPDIR");
    had_ = old != nullptr;
    if (had_) old_ = old;
    fs::create_directories(folder);
    setenv("TMPDIR", folder.c_str(), 1);
  }
  ~TempDir() {
    if (had_) {
      setenv("TMPDIR", old_.c_str(), 1);
    } else {
      unsetenv("TMPDIR");
    }
  }
  bool Empty() const { return fs::is_empty(folder_); }

 private:
  fs::path folder_;
  bool had_ = false;
  std::string old_;
};

TEST(CompressedBag, FileModeReadsAsTheBagUncompressedAndLeavesNoCopy) {
  const fs::path folder = TempFolder();
  const std::vector<BagMessage> messages = SomeMessages();
  TempDir tmp(folder / "tmp");
  for (Storage storage : {Storage::kSqlite, Storage::kMcap}) {
    const fs::path bag = folder / StorageName(storage);
    const std::string name =
        WriteStorageFile(bag, storage, messages, [](const auto& data) { return data; });
    WriteBytes(bag / (name + ".zstd"), Zstd(ReadBytes(bag / name)));
    fs::remove(bag / name);
    test::WriteBagMetadata(bag, StorageName(storage), {name + ".zstd"}, "zstd", "file");
    {
      BagReader reader(bag.string());
      EXPECT_EQ(reader.Info().compression_mode, "FILE");
      EXPECT_EQ(reader.Info().storage, StorageName(storage));
      EXPECT_EQ(reader.Info().message_count, 12);
      EXPECT_FALSE(tmp.Empty());  // the decompressed copy, while the bag is open
    }
    EXPECT_TRUE(tmp.Empty()) << StorageName(storage);
    ExpectSameMessages(ReadAll(bag), messages);
    // Without metadata.yaml, the folder's .zstd file and the file itself read alike.
    fs::remove(bag / "metadata.yaml");
    ExpectSameMessages(ReadAll(bag), messages);
    ExpectSameMessages(ReadAll(bag / (name + ".zstd")), messages);
    EXPECT_TRUE(tmp.Empty());
  }
}

TEST(CompressedBag, TheRealTalkerBagCompressedByFileReadsTheSame) {
  const fs::path folder = TempFolder();
  const fs::path bag = folder / "talker";
  fs::create_directories(bag);
  WriteBytes(bag / "talker.db3.zstd", Zstd(ReadBytes(kRealBags / "talker_sqlite3" / "talker.db3")));
  test::WriteBagMetadata(bag, "sqlite3", {"talker.db3.zstd"}, "zstd", "FILE");
  ExpectSameMessages(ReadAll(bag), ReadAll(kRealBags / "talker_sqlite3"));
}

TEST(CompressedBag, MessageModeDecompressesEveryPayload) {
  const fs::path folder = TempFolder();
  const std::vector<BagMessage> messages = SomeMessages();
  for (Storage storage : {Storage::kSqlite, Storage::kMcap}) {
    for (bool content_size : {true, false}) {
      const fs::path bag =
          folder / (std::string(StorageName(storage)) + std::to_string(content_size));
      const std::string name = WriteStorageFile(
          bag, storage, messages, [&](const auto& data) { return Zstd(data, content_size); });
      test::WriteBagMetadata(bag, StorageName(storage), {name}, "zstd", "MESSAGE");
      EXPECT_EQ(ReadBagInfo(bag.string()).compression_mode, "MESSAGE");
      ExpectSameMessages(ReadAll(bag), messages);
    }
  }
}

TEST(CompressedBag, DamageIsNamed) {
  const fs::path folder = TempFolder();
  const std::vector<BagMessage> messages = SomeMessages();
  TempDir tmp(folder / "tmp");
  // FILE: the compressed file cut short, or not zstd at all.
  const fs::path cut = folder / "cut";
  const std::string name =
      WriteStorageFile(cut, Storage::kSqlite, messages, [](const auto& data) { return data; });
  std::vector<std::uint8_t> z = Zstd(ReadBytes(cut / name));
  z.resize(z.size() / 2);
  WriteBytes(cut / (name + ".zstd"), z);
  test::WriteBagMetadata(cut, "sqlite3", {name + ".zstd"}, "zstd", "FILE");
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(cut.string()); }),
            (cut / (name + ".zstd")).string() + ": zstd data ends inside a frame (truncated, " +
                std::to_string(z.size()) + " bytes)");
  EXPECT_TRUE(tmp.Empty());
  WriteBytes(cut / (name + ".zstd"), ReadBytes(cut / name));
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(cut.string()); }),
            (cut / (name + ".zstd")).string() +
                ": not zstd data (a .zstd file of rosbag2's FILE compression); it starts with 53 "
                "51 4C 69 74 65 20 66 6F 72 6D 61 74 20 33 00");
  // A zstd file that holds something else.
  WriteBytes(cut / (name + ".zstd"), Zstd(std::vector<std::uint8_t>(100, 7)));
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(cut.string()); }),
            (cut / (name + ".zstd")).string() + ": decompressed, not an SQLite database (sqlite3)");
  EXPECT_TRUE(tmp.Empty());
  // MESSAGE: the messages before a payload that is not zstd are returned, then it is named.
  const fs::path plain = folder / "plain";
  int n = 0;
  WriteStorageFile(plain, Storage::kSqlite, messages,
                   [&](const auto& data) { return n++ == 4 ? data : Zstd(data); });
  test::WriteBagMetadata(plain, "sqlite3", {"bag_0.db3"}, "zstd", "message");
  BagReader reader(plain.string());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(reader.Next()->data, messages[i].data) << i;
  EXPECT_EQ(InputErrorOf([&] { reader.Next(); }),
            (plain / "bag_0.db3").string() + ": message on /camera/image_raw at log time " +
                std::to_string(messages[4].log_time_ns) +
                " ns: not zstd data (the bag's compression_mode is MESSAGE)");
  // A corrupt payload.
  const fs::path corrupt = folder / "corrupt";
  WriteStorageFile(corrupt, Storage::kSqlite, messages, [](const auto& data) {
    std::vector<std::uint8_t> z = Zstd(data);
    z.resize(z.size() - 3);
    return z;
  });
  test::WriteBagMetadata(corrupt, "sqlite3", {"bag_0.db3"}, "zstd", "MESSAGE");
  EXPECT_THROW(ReadAll(corrupt), InputError);
  // Modes and formats rosbag2 does not write.
  test::WriteBagMetadata(corrupt, "sqlite3", {"bag_0.db3"}, "zstd", "CHUNK");
  EXPECT_EQ(InputErrorOf([&] { ReadBagInfo(corrupt.string()); }),
            (corrupt / "metadata.yaml").string() +
                ": compression_mode: 'CHUNK' is not NONE, FILE or MESSAGE");
}

}  // namespace
}  // namespace vantage
