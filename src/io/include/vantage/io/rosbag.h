#pragma once

/// @file
/// ROS 2 bags as rosbag2 records them, read message by message (docs/rosbag.md): a bag folder
/// (metadata.yaml and its storage files) or one storage file, in either storage rosbag2 writes:
///
/// - sqlite3 (`.db3`): the tables `topics(id, name, type, serialization_format, ...)` and
///   `messages(id, topic_id, timestamp, data)`, opened read-only and immutable, so that a bag on
///   a read-only medium reads and nothing is ever written beside it;
/// - MCAP (`.mcap`, the published specification, mcap.dev/spec): chunks uncompressed, zstd or
///   lz4 (frame format) compressed, their CRC checked when the writer stored one. The file is
///   read front to back and needs no summary section (a bag whose recorder died has none);
///
/// and with rosbag2's own zstd compression (`ros2 bag record --compression-mode file|message`)
/// of either storage, as metadata.yaml tells it.
///
/// Messages come in log time order (the time the recorder received them, ns since the epoch),
/// stable: messages of equal time keep their order in the files. Memory stays bounded by the
/// largest message and, for MCAP, the chunks whose time ranges overlap (one chunk at a time in a
/// bag written in time order), never by the bag's size. Payloads are returned as stored (CDR for
/// ROS 2, see ros_messages.h for the message types vantage decodes).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vantage {

/// Largest decompressed MCAP chunk (bytes, 512 MiB): MCAP writers default to chunks of a few
/// MiB at most; the reader holds a whole chunk while it yields its messages.
constexpr std::uint64_t kMaxBagChunkBytes = 512ULL << 20;
/// Most decompressed bytes the MCAP reader holds at once (1 GiB): chunks whose log time ranges
/// overlap must all be held to merge their messages in time order.
constexpr std::uint64_t kMaxBagBytesHeld = 1ULL << 30;
/// Largest single message (bytes, 1 GiB): one uncompressed 16384 x 16384 RGBA image is 1 GiB.
constexpr std::uint64_t kMaxBagMessageBytes = 1ULL << 30;

/// One topic of a bag.
struct BagTopic {
  std::string name;                  ///< the topic, e.g. "/camera/image_raw"
  std::string type;                  ///< its ROS message type, e.g. "sensor_msgs/msg/Image"
  std::string serialization_format;  ///< how payloads are encoded: "cdr" for ROS 2
  long count = 0;                    ///< messages on this topic in the whole bag
};

/// What a bag holds.
struct BagInfo {
  std::string storage;  ///< "sqlite3" or "mcap"
  /// rosbag2's compression of the bag: "NONE", "FILE" (each storage file a zstd stream,
  /// `bag_0.db3.zstd`, decompressed to a temporary file while the bag is open) or "MESSAGE"
  /// (each payload a zstd stream, returned decompressed).
  std::string compression_mode = "NONE";
  std::vector<std::string> files;  ///< the storage files, in the order the bag lists them
  /// Every topic, also those without messages: sqlite3 in the order of their ids, MCAP in the
  /// order of their channel ids; topics of several files merged by name (counts summed).
  std::vector<BagTopic> topics;
  long message_count = 0;  ///< messages on all topics
  std::int64_t start_time_ns =
      0;                         ///< log time of the first message (ns since the epoch), 0 if none
  std::int64_t end_time_ns = 0;  ///< log time of the last message (ns since the epoch), 0 if none
  /// Why a storage file could not be read to its end (an MCAP file cut short or with a corrupt
  /// chunk, named with the record's offset), or empty. Counts and times are then those of the
  /// messages before the damage, which BagReader returns before it throws this.
  std::string damage;
};

/// One message of a bag.
struct BagMessage {
  std::string topic;               ///< the topic it was recorded on
  std::int64_t log_time_ns = 0;    ///< when the recorder received it (ns since the epoch)
  std::vector<std::uint8_t> data;  ///< the payload as serialized (BagTopic::serialization_format)
};

/// Lists what the bag at `path` holds: a bag folder (with metadata.yaml naming its storage and
/// files, or else every `.db3` or `.mcap` file in it, by name, or their `.zstd` copies), or one
/// `.db3` or `.mcap` file
/// (the storage is told by the file's first bytes; the extension only names what was expected).
/// An MCAP file is read whole, one chunk at a time, to count its messages.
/// @throws InputError naming the file (and for MCAP the record's offset) and the value: a path
/// that does not exist, an unknown storage, a file that is not what the bag says it is, a bad
/// metadata.yaml (a compression other than rosbag2's zstd among them), or a corrupt or truncated
/// storage file (or zstd stream of a FILE-compressed one).
BagInfo ReadBagInfo(const std::string& path);

/// Reads the messages of a bag one at a time, in log time order (see the file comment).
/// Move-only; a moved-from reader may only be destroyed or assigned to.
class BagReader {
 public:
  /// Opens the bag at `path` (as ReadBagInfo) for the messages of `topics` (all topics when
  /// empty).
  /// @throws InputError as ReadBagInfo, or naming a topic of `topics` that the bag does not have
  /// (and the topics it has).
  explicit BagReader(const std::string& path, const std::vector<std::string>& topics = {});
  ~BagReader();
  BagReader(BagReader&&) noexcept;
  BagReader& operator=(BagReader&&) noexcept;

  /// What the bag holds (every topic, not only the selected ones).
  const BagInfo& Info() const;

  /// Replaces the topics Next() returns (every topic when empty), so a caller can choose them
  /// from Info() without opening (and, for MCAP, scanning) the bag twice. Only before the first
  /// Next().
  /// @throws InputError naming a topic the bag does not have (and the topics it has), or when
  /// messages were read already.
  void Select(const std::vector<std::string>& topics);

  /// The next message of the selected topics, or nullopt after the last.
  /// @throws InputError naming the file and the record (MCAP offset, sqlite3 row) when the file
  /// turns out to be corrupt: a CRC mismatch, a failed decompression (of a chunk, or of a payload
  /// of a MESSAGE-compressed bag), a message of an unknown
  /// channel, a message larger than kMaxBagMessageBytes, a file changed since it was opened.
  std::optional<BagMessage> Next();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
