// A ROS 2 bag: which files, in which storage (metadata.yaml, or the file itself), and their
// messages merged into one log time order.

#include "vantage/io/rosbag.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include "read_file.h"
#include "rosbag_compression.h"
#include "rosbag_storage.h"
#include "vantage/core/error.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

// The first bytes of a file, for messages: "6E 6F 74 20" and what they read as.
std::string FirstBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  char head[16] = {};
  file.read(head, sizeof head);
  const auto n = static_cast<std::size_t>(file.gcount());
  if (n == 0) return "it is empty";
  std::ostringstream s;
  s << "it starts with";
  for (std::size_t i = 0; i < n; ++i) {
    char hex[4];
    std::snprintf(hex, sizeof hex, " %02X", static_cast<unsigned char>(head[i]));
    s << hex;
  }
  return s.str();
}

// The storage a file's first bytes tell: "sqlite3", "mcap", or "" for neither.
std::string StorageOfContent(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  char head[16] = {};
  file.read(head, sizeof head);
  const auto n = static_cast<std::size_t>(file.gcount());
  if (n >= sizeof detail::kSqliteMagic &&
      std::memcmp(head, detail::kSqliteMagic, sizeof detail::kSqliteMagic) == 0) {
    return "sqlite3";
  }
  if (n >= 8 && std::memcmp(head, detail::kMcapMagic, 8) == 0) return "mcap";
  return "";
}

// A storage file that rosbag2's FILE compression mode wrote, `bag_0.db3.zstd` (or the zstd
// tool's `bag_0.db3.zst`).
bool IsCompressedName(const fs::path& path) {
  return path.extension() == ".zstd" || path.extension() == ".zst";
}

std::string StorageOfExtension(fs::path path) {
  if (IsCompressedName(path)) path = path.stem();
  if (path.extension() == ".db3") return "sqlite3";
  if (path.extension() == ".mcap") return "mcap";
  return "";
}

bool StartsWithZstd(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  char head[4] = {};
  file.read(head, sizeof head);
  return file.gcount() == 4 && std::memcmp(head, detail::kZstdMagic, 4) == 0;
}

// Checks that `path` is a readable file in `expected` storage (any known one when empty), which
// `why` gave; returns the storage.
std::string CheckStorage(const std::string& path, const std::string& expected,
                         const std::string& why) {
  std::error_code ec;
  VANTAGE_THROW_UNLESS(fs::is_regular_file(path, ec),
                       "bag file '" << path << "' does not exist or is not a file");
  VANTAGE_THROW_UNLESS(std::ifstream(path, std::ios::binary).good(),
                       "bag file '" << path << "' cannot be read");
  if (IsCompressedName(path)) {
    // Its storage is known once it is decompressed (BagReader checks it then).
    VANTAGE_THROW_UNLESS(StartsWithZstd(path),
                         path << ": not zstd data (a .zstd file of rosbag2's FILE compression); "
                              << FirstBytes(path));
    const std::string named = StorageOfExtension(path);
    VANTAGE_THROW_UNLESS(!expected.empty() || !named.empty(),
                         path << ": a zstd file of unknown storage (.db3.zstd or .mcap.zstd)");
    return expected.empty() ? named : expected;
  }
  const std::string actual = StorageOfContent(path);
  if (expected.empty()) {
    VANTAGE_THROW_UNLESS(!actual.empty(), path << ": unknown storage: neither an SQLite database "
                                               << "(sqlite3) nor an MCAP file; "
                                               << FirstBytes(path));
    return actual;
  }
  const char* const what = expected == "sqlite3" ? "an SQLite database" : "an MCAP file";
  VANTAGE_THROW_UNLESS(actual == expected, path << ": not " << what << " (" << why << " says "
                                                << expected << "); " << FirstBytes(path));
  return actual;
}

struct BagFiles {
  std::string storage;
  std::vector<std::string> files;
  bool message_compressed = false;  // every payload a zstd stream (compression_mode MESSAGE)
};

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string YamlWhere(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1);
}

std::string ScalarAt(const YAML::Node& map, const char* key, const std::string& source) {
  const YAML::Node node = map[key];
  if (!node) return "";
  VANTAGE_THROW_UNLESS(node.IsScalar(), YamlWhere(source, node)
                                            << ": " << key << ": not a single value");
  return node.Scalar();
}

// A storage file that metadata.yaml names: relative to the bag folder, or (as some rosbag2
// releases wrote it) to the folder above it, with the bag folder's name in front.
std::string BagFilePath(const fs::path& folder, const std::string& name) {
  std::error_code ec;
  const fs::path inside = folder / name;
  if (fs::exists(inside, ec)) return inside.string();
  const fs::path beside = folder.parent_path() / name;
  if (fs::exists(beside, ec)) return beside.string();
  return inside.string();  // CheckStorage names it
}

BagFiles ReadMetadata(const fs::path& folder) {
  const std::string path = (folder / "metadata.yaml").string();
  const std::string text = detail::ReadInputFile(path, "bag metadata");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    VANTAGE_THROW(path << ":" << e.mark.line + 1 << ": " << e.msg);
  }
  const YAML::Node info = root.IsMap() ? root["rosbag2_bagfile_information"] : YAML::Node();
  VANTAGE_THROW_UNLESS(info && info.IsMap(),
                       path << ": no rosbag2_bagfile_information mapping (not a rosbag2 bag)");
  BagFiles bag;
  bag.storage = ScalarAt(info, "storage_identifier", path);
  VANTAGE_THROW_UNLESS(
      bag.storage == "sqlite3" || bag.storage == "mcap",
      path << ": storage_identifier: unknown storage '" << bag.storage << "' (sqlite3 or mcap)");
  // rosbag2 writes NONE, FILE or MESSAGE (and reads them in any case); zstd is the one format
  // it ships.
  const std::string mode = Upper(ScalarAt(info, "compression_mode", path));
  const std::string format = ScalarAt(info, "compression_format", path);
  VANTAGE_THROW_UNLESS(mode.empty() || mode == "NONE" || mode == "FILE" || mode == "MESSAGE",
                       path << ": compression_mode: '" << ScalarAt(info, "compression_mode", path)
                            << "' is not NONE, FILE or MESSAGE");
  VANTAGE_THROW_UNLESS(mode.empty() || mode == "NONE" || format == "zstd",
                       path << ": compression_format: '" << format << "' is not supported (zstd)");
  bag.message_compressed = mode == "MESSAGE";
  const YAML::Node files = info["relative_file_paths"];
  VANTAGE_THROW_UNLESS(files && files.IsSequence() && files.size() > 0,
                       path << ": relative_file_paths: missing or empty");
  for (const YAML::Node& file : files) {
    VANTAGE_THROW_UNLESS(file.IsScalar(), YamlWhere(path, file)
                                              << ": relative_file_paths: not a file name");
    bag.files.push_back(BagFilePath(folder, file.Scalar()));
    CheckStorage(bag.files.back(), bag.storage, "metadata.yaml's storage_identifier");
  }
  return bag;
}

// A folder without metadata.yaml: its .db3 or .mcap files, by name.
BagFiles ListFolder(const fs::path& folder) {
  BagFiles bag;
  std::vector<fs::path> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && !StorageOfExtension(entry.path()).empty()) {
      found.push_back(entry.path());
    }
  }
  std::sort(found.begin(), found.end());
  VANTAGE_THROW_UNLESS(!found.empty(), "bag folder '" << folder.string()
                                                      << "' holds no metadata.yaml and no .db3 "
                                                      << "or .mcap file");
  for (const fs::path& file : found) {
    const std::string storage = StorageOfExtension(file);
    VANTAGE_THROW_UNLESS(bag.storage.empty() || storage == bag.storage,
                         "bag folder '" << folder.string() << "' mixes storages: "
                                        << bag.files.front() << " and " << file.string());
    bag.storage = storage;
    bag.files.push_back(file.string());
    CheckStorage(file.string(), storage, "its extension");
  }
  return bag;
}

BagFiles FindBag(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  VANTAGE_THROW_UNLESS(fs::exists(status), "bag '" << path << "' does not exist");
  fs::path folder = path;
  if (!fs::is_directory(status) && folder.filename() == "metadata.yaml") {
    folder = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  }
  if (fs::is_directory(folder, ec)) {
    if (fs::exists(folder / "metadata.yaml", ec)) return ReadMetadata(folder);
    return ListFolder(folder);
  }
  BagFiles bag;
  const std::string by_extension = StorageOfExtension(path);
  bag.storage = CheckStorage(path, by_extension, "its extension");
  bag.files.push_back(path);
  return bag;
}

// A storage file of rosbag2's FILE compression decompressed beside the system's temporary files
// (TMPDIR), removed with the reader.
class TempCopy {
 public:
  explicit TempCopy(const std::string& compressed) {
    static std::atomic<int> counter{0};
    const fs::path name = fs::path(compressed).filename().stem();  // bag_0.db3
    path_ = (fs::temp_directory_path() / ("vantage-bag-" + std::to_string(getpid()) + "-" +
                                          std::to_string(counter++) + "-" + name.string()))
                .string();
    try {
      detail::DecompressZstdFile(compressed, path_);
    } catch (...) {
      Remove();
      throw;
    }
  }
  ~TempCopy() { Remove(); }
  TempCopy(const TempCopy&) = delete;
  TempCopy& operator=(const TempCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  void Remove() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  std::string path_;
};

// A storage file whose payloads rosbag2's MESSAGE compression stored as zstd streams.
class DecompressedMessages : public detail::BagFileReader {
 public:
  DecompressedMessages(std::unique_ptr<detail::BagFileReader> file, std::string path)
      : file_(std::move(file)), path_(std::move(path)) {}
  const std::vector<BagTopic>& Topics() const override { return file_->Topics(); }
  std::optional<std::int64_t> StartTime() const override { return file_->StartTime(); }
  std::optional<std::int64_t> EndTime() const override { return file_->EndTime(); }
  void Select(const std::set<std::string>& topics) override { file_->Select(topics); }
  const std::string& Damage() const override { return file_->Damage(); }
  std::optional<BagMessage> Next() override {
    std::optional<BagMessage> message = file_->Next();
    if (message) {
      std::ostringstream where;
      where << path_ << ": message on " << message->topic << " at log time " << message->log_time_ns
            << " ns";
      message->data = detail::DecompressZstdMessage(message->data.data(), message->data.size(),
                                                    kMaxBagMessageBytes, where.str());
    }
    return message;
  }

 private:
  std::unique_ptr<detail::BagFileReader> file_;
  std::string path_;
};

std::unique_ptr<detail::BagFileReader> OpenStorage(const std::string& storage,
                                                   const std::string& path) {
  return storage == "sqlite3" ? detail::OpenSqliteBag(path) : detail::OpenMcapBag(path);
}

}  // namespace

struct BagReader::Impl {
  BagInfo info;
  std::vector<std::unique_ptr<TempCopy>> copies;  // before `files`: outlives their readers
  std::vector<std::unique_ptr<detail::BagFileReader>> files;
  std::vector<std::optional<BagMessage>> heads;  // the next message of each active file
  std::vector<std::size_t> order;                // files with messages, by start time
  std::size_t next_file = 0;                     // in order
  // A file's damage met while reading ahead: thrown at the next call, so every message before
  // it is returned first.
  std::string pending;
  std::string path;      // as opened, for messages
  bool started = false;  // Next() was called

  void Open(const std::string& path);
  void Refill(std::size_t file);
  void Select(const std::string& path, const std::vector<std::string>& topics);
  std::optional<BagMessage> Next();
};

void BagReader::Impl::Open(const std::string& path) {
  const BagFiles bag = FindBag(path);
  info.storage = bag.storage;
  info.files = bag.files;
  std::map<std::string, std::size_t> index;  // topic name -> info.topics
  info.compression_mode = bag.message_compressed ? "MESSAGE" : "NONE";
  for (const std::string& file : bag.files) {
    std::string stored = file;
    if (IsCompressedName(file)) {
      info.compression_mode = "FILE";
      copies.push_back(std::make_unique<TempCopy>(file));
      stored = copies.back()->path();
      VANTAGE_THROW_UNLESS(
          StorageOfContent(stored) == bag.storage,
          file << ": decompressed, not "
               << (bag.storage == "sqlite3" ? "an SQLite database" : "an MCAP file") << " ("
               << bag.storage << ")");
    }
    files.push_back(OpenStorage(bag.storage, stored));
    if (bag.message_compressed) {
      files.back() = std::make_unique<DecompressedMessages>(std::move(files.back()), file);
    }
    const detail::BagFileReader& reader = *files.back();
    if (info.damage.empty()) info.damage = reader.Damage();
    for (const BagTopic& topic : reader.Topics()) {
      const auto [it, added] = index.emplace(topic.name, info.topics.size());
      if (added) {
        info.topics.push_back(topic);
      } else {
        BagTopic& known = info.topics[it->second];
        VANTAGE_THROW_UNLESS(known.type == topic.type,
                             file << ": topic " << topic.name << " has type '" << topic.type
                                  << "', an earlier file of the bag '" << known.type << "'");
        known.count += topic.count;
      }
      info.message_count += topic.count;
    }
    if (reader.StartTime()) {
      const bool first = order.empty();
      info.start_time_ns =
          first ? *reader.StartTime() : std::min(info.start_time_ns, *reader.StartTime());
      info.end_time_ns = first ? *reader.EndTime() : std::max(info.end_time_ns, *reader.EndTime());
      order.push_back(files.size() - 1);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return *files[a]->StartTime() < *files[b]->StartTime();
  });
  heads.resize(files.size());
}

void BagReader::Impl::Select(const std::string& path, const std::vector<std::string>& topics) {
  std::set<std::string> chosen(topics.begin(), topics.end());
  std::set<std::string> known;
  for (const BagTopic& topic : info.topics) known.insert(topic.name);
  for (const std::string& topic : chosen) {
    if (known.count(topic)) continue;
    std::ostringstream names;
    for (const BagTopic& t : info.topics) names << (names.tellp() > 0 ? ", " : "") << t.name;
    VANTAGE_THROW("bag '" << path << "' has no topic '" << topic << "' (its topics: "
                          << (info.topics.empty() ? "none" : names.str()) << ")");
  }
  if (chosen.empty()) chosen = known;
  for (const auto& file : files) file->Select(chosen);
}

// The files' messages merged, as the MCAP reader merges its chunks: a file is read from only
// once the earliest message so far is not before its start, so split bags (one file after the
// other in time) are read one file at a time.
void BagReader::Impl::Refill(std::size_t file) {
  try {
    heads[file] = files[file]->Next();
  } catch (const InputError& e) {
    heads[file].reset();
    if (pending.empty()) pending = e.what();
  }
}

std::optional<BagMessage> BagReader::Impl::Next() {
  VANTAGE_THROW_UNLESS(pending.empty(), pending);
  for (;;) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < heads.size(); ++i) {
      if (heads[i] && (!best || heads[i]->log_time_ns < heads[*best]->log_time_ns)) best = i;
    }
    if (next_file < order.size()) {
      const std::size_t file = order[next_file];
      if (!best || *files[file]->StartTime() <= heads[*best]->log_time_ns) {
        heads[file] = files[file]->Next();  // a first message: its damage is thrown at once
        ++next_file;
        continue;
      }
    }
    if (!best) return std::nullopt;
    std::optional<BagMessage> message = std::move(heads[*best]);
    Refill(*best);
    return message;
  }
}

BagReader::BagReader(const std::string& path, const std::vector<std::string>& topics)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->Open(path);
  impl_->Select(path, topics);
}

BagReader::~BagReader() = default;
BagReader::BagReader(BagReader&&) noexcept = default;
BagReader& BagReader::operator=(BagReader&&) noexcept = default;

const BagInfo& BagReader::Info() const { return impl_->info; }

void BagReader::Select(const std::vector<std::string>& topics) {
  VANTAGE_THROW_UNLESS(!impl_->started, "bag topics are chosen before the first message is read");
  impl_->Select(impl_->path, topics);
}

std::optional<BagMessage> BagReader::Next() {
  impl_->started = true;
  return impl_->Next();
}

BagInfo ReadBagInfo(const std::string& path) { return BagReader(path).Info(); }

}  // namespace vantage
