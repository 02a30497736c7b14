// MCAP files (mcap.dev/spec): `<magic><Header><records...><Footer><magic>`, each record an
// opcode (u8), a length (u64) and its body, every integer little-endian. Messages sit at the top
// level or inside Chunk records; Schema and Channel records, which say what a message's channel
// is, come before the messages that use them. When opened, the file's top-level records are
// walked front to back. If the summary section (after DataEnd) holds every schema and channel and
// a Statistics record with each channel's message count, as rosbag2 writes it, chunks are not
// opened then: their time ranges are in their headers. Otherwise (no summary, an incomplete one,
// a summary CRC mismatch) each chunk is decompressed in turn to learn its channels, counts and time
// range. Messages are then read by loading, in log time order, one unit (a chunk, or a run of
// top-level records) at a time, and only units whose time ranges overlap together; a chunk's CRC
// is checked when it is decompressed.

#include <algorithm>
#include <cstring>
#include <fstream>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rosbag_compression.h"
#include "rosbag_storage.h"
#include "vantage/core/error.h"

namespace vantage::detail {
namespace {

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kStatistics = 0x0b,
  kDataEnd = 0x0f,
};

const char* OpcodeName(std::uint8_t op) {
  static const char* const names[] = {
      "invalid",          "header",     "footer",        "schema",         "channel",
      "message",          "chunk",      "message index", "chunk index",    "attachment",
      "attachment index", "statistics", "metadata",      "metadata index", "summary offset",
      "data end"};
  return op < sizeof names / sizeof names[0] ? names[op] : "unknown";
}

constexpr std::uint64_t kRecordHeaderBytes = 9;    // opcode u8, length u64
constexpr std::uint64_t kMessageHeaderBytes = 22;  // channel u16, sequence u32, 2 times u64
// Top-level records read as one unit: big enough that unchunked files are not read a message at
// a time, small beside kMaxBagBytesHeld.
constexpr std::uint64_t kMaxRunBytes = 64ULL << 20;
// A chunk record is its header and its compressed records, which for incompressible data are a
// little larger than the uncompressed ones.
constexpr std::uint64_t kMaxChunkRecordBytes = 2 * kMaxBagChunkBytes;

// Where a record is, for messages: "<file>: MCAP <op> record at offset N" at the top level,
// "<file>: MCAP chunk at offset C: <op> record at offset N of its records" inside a chunk.
struct Place {
  const std::string* path = nullptr;
  bool in_chunk = false;
  std::uint64_t chunk_offset = 0;
  std::uint64_t offset = 0;
  std::uint8_t op = 0;
};

std::string Describe(const Place& place) {
  std::ostringstream s;
  s << *place.path << ": MCAP ";
  if (place.in_chunk) s << "chunk at offset " << place.chunk_offset << ": ";
  s << OpcodeName(place.op) << " record at offset " << place.offset;
  if (place.in_chunk) s << " of its records";
  return s.str();
}

// Reads a record's body field by field; every read is checked against the bytes left.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::uint64_t size, const Place& place)
      : data_(data), size_(size), place_(place) {}

  std::uint64_t Remaining() const { return size_ - pos_; }
  const std::uint8_t* Here() const { return data_ + pos_; }

  void Skip(std::uint64_t n, const char* field) {
    Need(n, field);
    pos_ += n;
  }
  template <typename T>
  T Int(const char* field) {
    Need(sizeof(T), field);
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      value |= static_cast<std::uint64_t>(data_[pos_ + i]) << (8 * i);
    }
    pos_ += sizeof(T);
    return static_cast<T>(value);
  }
  std::string String(const char* field) {
    const auto length = Int<std::uint32_t>(field);
    Need(length, field);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), length);
    pos_ += length;
    return s;
  }

 private:
  void Need(std::uint64_t n, const char* field) const {
    VANTAGE_THROW_UNLESS(n <= Remaining(), Describe(place_) << ": " << field << " needs " << n
                                                            << " bytes, the record has "
                                                            << Remaining() << " left");
  }

  const std::uint8_t* data_;
  std::uint64_t size_;
  std::uint64_t pos_ = 0;
  const Place& place_;
};

// Calls f(op, body, length, place) for each record of `size` bytes at `data` (a chunk's records
// or a run of top-level ones); `place` says where the first one is.
template <typename F>
void ForEachRecord(const std::uint8_t* data, std::uint64_t size, Place place, F&& f) {
  const std::uint64_t base = place.offset;
  std::uint64_t pos = 0;
  while (pos < size) {
    place.offset = base + pos;
    place.op = data[pos];
    VANTAGE_THROW_UNLESS(size - pos >= kRecordHeaderBytes, Describe(place)
                                                               << ": its header is cut off after "
                                                               << size - pos << " bytes");
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(data[pos + 1 + i]) << (8 * i);
    const std::uint64_t left = size - pos - kRecordHeaderBytes;
    VANTAGE_THROW_UNLESS(length <= left, Describe(place) << ": length " << length << ", only "
                                                         << left << " bytes follow");
    f(place.op, data + pos + kRecordHeaderBytes, length, place);
    pos += kRecordHeaderBytes + length;
  }
}

// A time field (ns), which BagMessage holds signed.
std::int64_t Time(Cursor& c, const Place& place, const char* field) {
  const auto t = c.Int<std::uint64_t>(field);
  VANTAGE_THROW_UNLESS(t <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()),
                       Describe(place) << ": " << field << " " << t << " ns is beyond 2^63");
  return static_cast<std::int64_t>(t);
}

// A Message record's fields; `data` points into the record.
struct MessageRecord {
  std::uint16_t channel = 0;
  std::int64_t log_time = 0;
  const std::uint8_t* data = nullptr;
  std::uint64_t size = 0;
};

MessageRecord ParseMessage(const std::uint8_t* body, std::uint64_t length, const Place& place) {
  Cursor c(body, length, place);
  MessageRecord m;
  m.channel = c.Int<std::uint16_t>("channel_id");
  c.Skip(4, "sequence");
  m.log_time = Time(c, place, "log_time");
  c.Skip(8, "publish_time");
  m.data = c.Here();
  m.size = c.Remaining();
  VANTAGE_THROW_UNLESS(m.size <= kMaxBagMessageBytes,
                       Describe(place) << ": the message is " << m.size << " bytes, more than "
                                       << kMaxBagMessageBytes << " (docs/limits.md)");
  return m;
}

// A Chunk record's header; its records follow at `records` (`records_size` bytes).
struct ChunkHeader {
  std::int64_t start = 0;  // message_start_time and message_end_time (ns)
  std::int64_t end = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  const std::uint8_t* records = nullptr;
  std::uint64_t records_size = 0;
};

// Parses the header from the first `available` bytes of a chunk record's `length`-byte body;
// `records` is set only when the whole body is there.
ChunkHeader ParseChunkHeader(const std::uint8_t* body, std::uint64_t available,
                             std::uint64_t length, const Place& place) {
  Cursor c(body, available, place);
  ChunkHeader h;
  h.start = Time(c, place, "message_start_time");
  h.end = Time(c, place, "message_end_time");
  h.uncompressed_size = c.Int<std::uint64_t>("uncompressed_size");
  h.uncompressed_crc = c.Int<std::uint32_t>("uncompressed_crc");
  h.compression = c.String("compression");
  h.records_size = c.Int<std::uint64_t>("records length");
  const std::uint64_t left = length - (available - c.Remaining());
  VANTAGE_THROW_UNLESS(h.records_size <= left, Describe(place)
                                                   << ": records length " << h.records_size
                                                   << ", only " << left << " bytes follow");
  if (available == length) h.records = c.Here();
  VANTAGE_THROW_UNLESS(h.uncompressed_size <= kMaxBagChunkBytes,
                       Describe(place)
                           << ": uncompressed_size " << h.uncompressed_size << " bytes, more than "
                           << kMaxBagChunkBytes << " (docs/limits.md)");
  VANTAGE_THROW_UNLESS(!h.compression.empty() || h.records_size == h.uncompressed_size,
                       Describe(place) << ": uncompressed records length " << h.records_size
                                       << ", uncompressed_size " << h.uncompressed_size);
  return h;
}

// A chunk's records, decompressed and checked against their CRC (when the writer stored one).
std::vector<std::uint8_t> ChunkRecords(const std::uint8_t* body, std::uint64_t length,
                                       const Place& place) {
  const ChunkHeader h = ParseChunkHeader(body, length, length, place);
  std::vector<std::uint8_t> records =
      h.compression.empty() ? std::vector<std::uint8_t>(h.records, h.records + h.records_size)
                            : Decompress(h.compression, h.records, h.records_size,
                                         h.uncompressed_size, Describe(place));
  if (h.uncompressed_crc != 0) {
    const std::uint32_t crc = Crc32(records.data(), records.size());
    VANTAGE_THROW_UNLESS(crc == h.uncompressed_crc,
                         Describe(place) << ": uncompressed_crc is " << h.uncompressed_crc
                                         << ", the records' CRC-32 is " << crc);
  }
  return records;
}

struct Channel {
  std::string topic;
  std::string encoding;
  std::uint16_t schema = 0;
};

// A byte range of the file read as one: a Chunk record, or a run of top-level Schema, Channel and
// Message records. Its time range is that of its messages.
struct Unit {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  bool chunk = false;
  std::int64_t start = std::numeric_limits<std::int64_t>::max();
  std::int64_t end = std::numeric_limits<std::int64_t>::min();
};

// A unit in memory: its records and its selected messages in log time order (stable).
struct LoadedUnit {
  struct Entry {
    std::int64_t log_time;
    std::uint16_t channel;
    std::uint64_t offset;  // of the payload in `bytes`
    std::uint64_t size;
  };
  std::size_t unit = 0;  // index in file order, which breaks ties
  std::vector<std::uint8_t> bytes;
  std::vector<Entry> entries;
  std::size_t next = 0;
};

class McapBag final : public BagFileReader {
 public:
  explicit McapBag(const std::string& path);

  const std::vector<BagTopic>& Topics() const override { return topics_; }
  std::optional<std::int64_t> StartTime() const override { return start_; }
  std::optional<std::int64_t> EndTime() const override { return end_; }
  void Select(const std::set<std::string>& topics) override;
  std::optional<BagMessage> Next() override;
  const std::string& Damage() const override { return damage_; }

 private:
  std::vector<std::uint8_t> ReadAt(std::uint64_t offset, std::uint64_t size, const Place& place);
  bool ReadSummary();
  bool ReadSummaryRecords(const std::vector<std::uint8_t>& bytes, std::uint64_t size,
                          std::uint64_t offset);
  void Scan();
  std::uint64_t ScanRecord(std::uint64_t pos, std::uint8_t op, std::uint64_t length,
                           const Place& place);
  void ScanChunk(std::uint64_t pos, std::uint64_t length, const Place& place);
  void Define(std::uint8_t op, const std::uint8_t* body, std::uint64_t length, const Place& place);
  void Count(Unit& unit, const MessageRecord& m, const Place& place);
  void CloseRun();
  std::vector<std::uint8_t> UnitBytes(std::size_t unit);
  void Load(std::size_t unit);
  void CollectMessages(LoadedUnit& loaded, const Place& first);
  void MakeTopics();

  std::string path_;
  std::ifstream file_;
  std::uint64_t size_ = 0;
  std::map<std::uint16_t, std::string> schemas_;  // id -> name (the ROS type)
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, long> counts_;
  std::vector<BagTopic> topics_;
  std::optional<std::int64_t> start_, end_;
  std::vector<Unit> units_;         // in file order
  std::optional<Unit> run_;         // the run of top-level records being scanned
  std::vector<std::size_t> order_;  // units_ by start time, then file order
  std::size_t next_unit_ = 0;       // in order_
  std::set<std::uint16_t> selected_;
  std::vector<LoadedUnit> loaded_;
  std::uint64_t held_ = 0;  // bytes of loaded_
  std::string damage_;      // why the scan stopped before the footer; empty when it did not
  // The summary holds every schema, channel and count: chunks are opened only when read.
  bool from_summary_ = false;
  std::optional<std::int64_t> summary_start_, summary_end_;  // its Statistics' time range
  // The next unit's bytes, read and decompressed on a thread of their own beside the caller's
  // work on this unit's messages (decoding images, detecting). One at a time, so the file has
  // one reader; last, so that it is waited for before the file closes.
  std::future<std::vector<std::uint8_t>> ahead_;
  std::size_t ahead_unit_ = 0;
};

McapBag::McapBag(const std::string& path) : path_(path) {
  file_.open(path, std::ios::binary);
  VANTAGE_THROW_UNLESS(file_.good(), path_ << ": cannot be opened");
  file_.seekg(0, std::ios::end);
  size_ = static_cast<std::uint64_t>(file_.tellg());
  try {
    from_summary_ = ReadSummary();
  } catch (const InputError&) {
    from_summary_ = false;  // an unreadable summary: the scan finds what is wrong, if anything
  }
  if (!from_summary_) {
    schemas_.clear();
    channels_.clear();
    counts_.clear();
  }
  try {
    Scan();
  } catch (const InputError& e) {
    // A recorder that died, a copy cut short or a corrupt chunk: the messages before the damage
    // are still good, and a reader gets them before the error. With none, the file is no bag.
    CloseRun();
    if (units_.empty()) throw;
    damage_ = e.what();
  }
  if (from_summary_ && damage_.empty()) {
    start_ = summary_start_;
    end_ = summary_end_;
  }
  MakeTopics();
  order_.resize(units_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(),
                   [&](std::size_t a, std::size_t b) { return units_[a].start < units_[b].start; });
}

std::vector<std::uint8_t> McapBag::ReadAt(std::uint64_t offset, std::uint64_t size,
                                          const Place& place) {
  // Callers checked offset + size against the file's size: nothing is allocated for a length
  // the file does not hold.
  std::vector<std::uint8_t> bytes(size);
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(offset));
  file_.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  VANTAGE_THROW_UNLESS(file_.good() && static_cast<std::uint64_t>(file_.gcount()) == size,
                       Describe(place)
                           << ": cannot read " << size << " bytes there (was the file changed?)");
  return bytes;
}

// Reads the summary section the footer points to. Returns whether it lists every schema and
// channel (its Statistics' counts) and each channel's message count summing to the file's, which
// is what opening without the chunks needs; the schemas, channels and counts are then set.
bool McapBag::ReadSummary() {
  constexpr std::uint64_t kFooterBytes = kRecordHeaderBytes + 20;
  if (size_ < 8 + kFooterBytes + 8) return false;
  const std::uint64_t footer = size_ - 8 - kFooterBytes;
  Place place{&path_, false, 0, footer, kFooter};
  const std::vector<std::uint8_t> tail = ReadAt(footer, kFooterBytes, place);
  Cursor c(tail.data(), kFooterBytes, place);
  if (c.Int<std::uint8_t>("opcode") != kFooter || c.Int<std::uint64_t>("length") != 20) {
    return false;
  }
  const auto start = c.Int<std::uint64_t>("summary_start");
  const auto offsets = c.Int<std::uint64_t>("summary_offset_start");
  const auto crc = c.Int<std::uint32_t>("summary_crc");
  const std::uint64_t end = offsets != 0 ? offsets : footer;
  if (start < 8 || start >= end || end > footer || footer - start > kMaxBagChunkBytes) {
    return false;
  }
  // The CRC covers the summary through the footer's summary_offset_start field.
  std::vector<std::uint8_t> bytes = ReadAt(start, footer - start, place);
  bytes.insert(bytes.end(), tail.begin(), tail.begin() + kRecordHeaderBytes + 16);
  if (crc != 0 && Crc32(bytes.data(), bytes.size()) != crc) return false;
  return ReadSummaryRecords(bytes, end - start, start);
}

bool McapBag::ReadSummaryRecords(const std::vector<std::uint8_t>& bytes, std::uint64_t size,
                                 std::uint64_t offset) {
  std::optional<std::uint64_t> messages;
  std::uint64_t schemas = 0, channels = 0, counted = 0;
  ForEachRecord(bytes.data(), size, Place{&path_, false, 0, offset, 0},
                [&](std::uint8_t op, const std::uint8_t* b, std::uint64_t n, const Place& at) {
                  if (op == kSchema || op == kChannel) Define(op, b, n, at);
                  if (op != kStatistics) return;
                  Cursor c(b, n, at);
                  messages = c.Int<std::uint64_t>("message_count");
                  schemas = c.Int<std::uint16_t>("schema_count");
                  channels = c.Int<std::uint32_t>("channel_count");
                  c.Skip(12, "attachment_count, metadata_count and chunk_count");
                  summary_start_ = Time(c, at, "message_start_time");
                  summary_end_ = Time(c, at, "message_end_time");
                  const auto map_bytes = c.Int<std::uint32_t>("channel_message_counts");
                  Cursor map(c.Here(), std::min<std::uint64_t>(map_bytes, c.Remaining()), at);
                  c.Skip(map_bytes, "channel_message_counts");
                  while (map.Remaining() > 0) {
                    const auto id = map.Int<std::uint16_t>("channel_message_counts");
                    const auto count = map.Int<std::uint64_t>("channel_message_counts");
                    counts_[id] += static_cast<long>(std::min<std::uint64_t>(count, 1ULL << 62));
                    counted += count;
                  }
                });
  bool known = messages && schemas == schemas_.size() && channels == channels_.size() &&
               counted == *messages;
  for (const auto& entry : counts_) known = known && channels_.count(entry.first) > 0;
  if (!known || *messages == 0) summary_start_ = summary_end_ = std::nullopt;
  return known;
}

void McapBag::Scan() {
  Place place{&path_};
  VANTAGE_THROW_UNLESS(size_ >= 8, path_ << ": " << size_ << " bytes, too short for an MCAP file");
  const std::vector<std::uint8_t> magic = ReadAt(0, 8, place);
  VANTAGE_THROW_UNLESS(std::memcmp(magic.data(), kMcapMagic, 8) == 0,
                       path_ << ": does not start with MCAP's magic bytes 89 4D 43 41 50 30 0D 0A");
  std::uint64_t pos = 8;
  std::uint64_t length = 0;
  for (;;) {
    place.offset = pos;
    place.op = 0;
    VANTAGE_THROW_UNLESS(size_ - pos >= kRecordHeaderBytes,
                         path_ << ": MCAP file ends at byte " << size_ << " before its footer"
                               << " (truncated; the last record ends at offset " << pos << ")");
    const std::vector<std::uint8_t> header = ReadAt(pos, kRecordHeaderBytes, place);
    place.op = header[0];
    length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(header[1 + i]) << (8 * i);
    const std::uint64_t left = size_ - pos - kRecordHeaderBytes;
    VANTAGE_THROW_UNLESS(length <= left, Describe(place) << ": length " << length << ", only "
                                                         << left << " bytes follow (truncated)");
    VANTAGE_THROW_UNLESS(pos != 8 || place.op == kHeader,
                         Describe(place) << ": the first record must be a header");
    if (place.op == kFooter) break;
    pos = ScanRecord(pos, place.op, length, place);
  }
  CloseRun();
  const std::uint64_t end = pos + kRecordHeaderBytes + length;
  VANTAGE_THROW_UNLESS(end + 8 == size_, Describe(place)
                                             << ": the file should end 8 bytes after it, at "
                                             << end + 8 << ", not at " << size_);
  const std::vector<std::uint8_t> trailer = ReadAt(end, 8, place);
  VANTAGE_THROW_UNLESS(std::memcmp(trailer.data(), kMcapMagic, 8) == 0,
                       path_ << ": does not end with MCAP's magic bytes");
}

// Scans the top-level record at `pos`; returns where the next one starts.
std::uint64_t McapBag::ScanRecord(std::uint64_t pos, std::uint8_t op, std::uint64_t length,
                                  const Place& place) {
  const std::uint64_t next = pos + kRecordHeaderBytes + length;
  const bool in_run = op == kSchema || op == kChannel || op == kMessage;
  if (!in_run || (run_ && next - run_->offset > kMaxRunBytes)) CloseRun();
  if (op == kChunk) {
    ScanChunk(pos, length, place);
  } else if (op == kSchema || op == kChannel) {
    VANTAGE_THROW_UNLESS(length <= kMaxBagChunkBytes, Describe(place)
                                                          << ": length " << length << ", more than "
                                                          << kMaxBagChunkBytes);
    const std::vector<std::uint8_t> body = ReadAt(pos + kRecordHeaderBytes, length, place);
    Define(op, body.data(), length, place);
  } else if (op == kMessage) {
    const std::uint64_t head = std::min(length, kMessageHeaderBytes);
    const std::vector<std::uint8_t> body = ReadAt(pos + kRecordHeaderBytes, head, place);
    // The payload is not read now: its length is what ParseMessage checks.
    MessageRecord m = ParseMessage(body.data(), head, place);
    m.size = length - head;
    VANTAGE_THROW_UNLESS(m.size <= kMaxBagMessageBytes,
                         Describe(place) << ": the message is " << m.size << " bytes, more than "
                                         << kMaxBagMessageBytes << " (docs/limits.md)");
    if (!run_) run_ = Unit{pos, 0, false};
    Count(*run_, m, place);
  }
  // Header, DataEnd, indexes, attachments, metadata, statistics, summary offsets and opcodes this
  // reader does not know carry nothing it needs (the spec lets readers skip unknown records).
  if (run_) run_->length = next - run_->offset;
  return next;
}

void McapBag::CloseRun() {
  if (run_ && run_->start <= run_->end) units_.push_back(*run_);
  run_.reset();
}

void McapBag::ScanChunk(std::uint64_t pos, std::uint64_t length, const Place& place) {
  VANTAGE_THROW_UNLESS(length <= kMaxChunkRecordBytes, Describe(place) << ": length " << length
                                                                       << ", more than "
                                                                       << kMaxChunkRecordBytes);
  if (from_summary_) {
    // The header is all the scan needs; the records are checked when the chunk is read.
    const std::uint64_t available = std::min<std::uint64_t>(length, 4096);
    const std::vector<std::uint8_t> head = ReadAt(pos + kRecordHeaderBytes, available, place);
    const ChunkHeader h = ParseChunkHeader(head.data(), available, length, place);
    const bool known = h.compression.empty() || h.compression == "zstd" || h.compression == "lz4";
    VANTAGE_THROW_UNLESS(known, Describe(place)
                                    << ": compression '" << h.compression
                                    << "' is not supported (\"\" for none, zstd or lz4)");
    if (h.uncompressed_size > 0)
      units_.push_back(Unit{pos, kRecordHeaderBytes + length, true, h.start, h.end});
    return;
  }
  const std::vector<std::uint8_t> body = ReadAt(pos + kRecordHeaderBytes, length, place);
  const std::vector<std::uint8_t> records = ChunkRecords(body.data(), length, place);
  Unit unit{pos, kRecordHeaderBytes + length, true};
  Place inner{&path_, true, pos, 0, 0};
  ForEachRecord(records.data(), records.size(), inner,
                [&](std::uint8_t op, const std::uint8_t* b, std::uint64_t n, const Place& at) {
                  if (op == kSchema || op == kChannel) Define(op, b, n, at);
                  if (op == kMessage) Count(unit, ParseMessage(b, n, at), at);
                });
  if (unit.start <= unit.end) units_.push_back(unit);
}

// Registers a Schema or Channel record (the first of an id counts: the spec makes repeats equal).
void McapBag::Define(std::uint8_t op, const std::uint8_t* body, std::uint64_t length,
                     const Place& place) {
  Cursor c(body, length, place);
  const auto id = c.Int<std::uint16_t>("id");
  if (op == kSchema) {
    const std::string name = c.String("name");
    VANTAGE_THROW_UNLESS(id != 0, Describe(place) << ": schema id 0 is reserved (no schema)");
    schemas_.emplace(id, name);
    return;
  }
  Channel channel;
  channel.schema = c.Int<std::uint16_t>("schema_id");
  channel.topic = c.String("topic");
  channel.encoding = c.String("message_encoding");
  VANTAGE_THROW_UNLESS(channel.schema == 0 || schemas_.count(channel.schema),
                       Describe(place)
                           << ": channel " << id << " (" << channel.topic << ") names schema "
                           << channel.schema << ", which no schema record before it defines");
  channels_.emplace(id, channel);
}

void McapBag::Count(Unit& unit, const MessageRecord& m, const Place& place) {
  VANTAGE_THROW_UNLESS(channels_.count(m.channel),
                       Describe(place) << ": the message names channel " << m.channel
                                       << ", which no channel record before it defines");
  if (!from_summary_) ++counts_[m.channel];
  unit.start = std::min(unit.start, m.log_time);
  unit.end = std::max(unit.end, m.log_time);
  start_ = std::min(start_.value_or(m.log_time), m.log_time);
  end_ = std::max(end_.value_or(m.log_time), m.log_time);
}

// One topic per name, in channel id order (two channels of one topic are merged).
void McapBag::MakeTopics() {
  std::map<std::string, std::size_t> index;
  for (const auto& [id, channel] : channels_) {
    const auto schema = schemas_.find(channel.schema);
    const std::string type = schema == schemas_.end() ? "" : schema->second;
    const auto counted = counts_.find(id);
    const long count = counted == counts_.end() ? 0 : counted->second;
    const auto [it, added] = index.emplace(channel.topic, topics_.size());
    if (added) {
      topics_.push_back(BagTopic{channel.topic, type, channel.encoding, count});
      continue;
    }
    BagTopic& topic = topics_[it->second];
    VANTAGE_THROW_UNLESS(topic.type == type && topic.serialization_format == channel.encoding,
                         path_ << ": topic " << channel.topic << " has two channels of types '"
                               << topic.type << "' (" << topic.serialization_format << ") and '"
                               << type << "' (" << channel.encoding << ")");
    topic.count += count;
  }
}

void McapBag::Select(const std::set<std::string>& topics) {
  selected_.clear();
  for (const auto& [id, channel] : channels_) {
    if (topics.count(channel.topic)) selected_.insert(id);
  }
}

// A chunk's records, decompressed and checked, or a run's records as they are in the file.
std::vector<std::uint8_t> McapBag::UnitBytes(std::size_t index) {
  const Unit& unit = units_[index];
  const Place place{&path_, false, 0, unit.offset, unit.chunk ? kChunk : kMessage};
  // The scan checked that the unit lies inside the file.
  if (!unit.chunk) return ReadAt(unit.offset, unit.length, place);
  const std::uint64_t length = unit.length - kRecordHeaderBytes;
  const std::vector<std::uint8_t> body = ReadAt(unit.offset + kRecordHeaderBytes, length, place);
  return ChunkRecords(body.data(), length, place);
}

void McapBag::Load(std::size_t index) {
  const Unit& unit = units_[index];
  LoadedUnit loaded;
  loaded.unit = index;
  bool read = false;
  if (ahead_.valid()) {
    std::future<std::vector<std::uint8_t>> ahead = std::move(ahead_);
    read = ahead_unit_ == index;  // always, as Next() loads in order_
    if (read) loaded.bytes = ahead.get();
  }
  if (!read) loaded.bytes = UnitBytes(index);
  if (next_unit_ < order_.size()) {
    ahead_unit_ = order_[next_unit_];
    ahead_ = std::async(std::launch::async, [this, u = ahead_unit_] { return UnitBytes(u); });
  }
  const Place place = unit.chunk ? Place{&path_, true, unit.offset, 0, 0}
                                 : Place{&path_, false, 0, unit.offset, kMessage};
  VANTAGE_THROW_UNLESS(held_ + loaded.bytes.size() <= kMaxBagBytesHeld,
                       Describe(place)
                           << ": chunks overlapping in log time need more than " << kMaxBagBytesHeld
                           << " bytes held at once (docs/limits.md)");
  CollectMessages(loaded, place);
  if (loaded.entries.empty()) return;
  // Messages are merged in time order on the strength of each unit's range: a chunk whose header
  // understates it would put them out of order.
  const bool inside =
      loaded.entries.front().log_time >= unit.start && loaded.entries.back().log_time <= unit.end;
  VANTAGE_THROW_UNLESS(
      inside, Describe(Place{&path_, false, 0, unit.offset, kChunk})
                  << ": message_start_time " << unit.start << " and message_end_time " << unit.end
                  << " do not hold its messages' log times " << loaded.entries.front().log_time
                  << " to " << loaded.entries.back().log_time);
  held_ += loaded.bytes.size();
  loaded_.push_back(std::move(loaded));
}

void McapBag::CollectMessages(LoadedUnit& loaded, const Place& first) {
  const std::uint8_t* base = loaded.bytes.data();
  ForEachRecord(base, loaded.bytes.size(), first,
                [&](std::uint8_t op, const std::uint8_t* b, std::uint64_t n, const Place& at) {
                  if (op != kMessage) return;
                  const MessageRecord m = ParseMessage(b, n, at);
                  VANTAGE_THROW_UNLESS(channels_.count(m.channel),
                                       Describe(at) << ": the message names channel " << m.channel
                                                    << ", unknown (was the file changed?)");
                  if (!selected_.count(m.channel)) return;
                  loaded.entries.push_back(LoadedUnit::Entry{
                      m.log_time, m.channel, static_cast<std::uint64_t>(m.data - base), m.size});
                });
  std::stable_sort(loaded.entries.begin(), loaded.entries.end(),
                   [](const LoadedUnit::Entry& a, const LoadedUnit::Entry& b) {
                     return a.log_time < b.log_time;
                   });
}

std::optional<BagMessage> McapBag::Next() {
  for (;;) {
    // The earliest head of the loaded units; ties go to the unit first in the file.
    LoadedUnit* best = nullptr;
    for (LoadedUnit& u : loaded_) {
      const auto& head = u.entries[u.next];
      if (!best || head.log_time < best->entries[best->next].log_time ||
          (head.log_time == best->entries[best->next].log_time && u.unit < best->unit)) {
        best = &u;
      }
    }
    // A unit not loaded yet may hold an earlier (or equal) message: load it first.
    if (next_unit_ < order_.size() &&
        (!best || units_[order_[next_unit_]].start <= best->entries[best->next].log_time)) {
      Load(order_[next_unit_++]);
      continue;
    }
    if (!best) {
      VANTAGE_THROW_UNLESS(damage_.empty(), damage_);
      return std::nullopt;
    }
    const LoadedUnit::Entry& e = best->entries[best->next++];
    BagMessage message;
    message.topic = channels_.at(e.channel).topic;
    message.log_time_ns = e.log_time;
    message.data.assign(best->bytes.begin() + static_cast<std::ptrdiff_t>(e.offset),
                        best->bytes.begin() + static_cast<std::ptrdiff_t>(e.offset + e.size));
    if (best->next == best->entries.size()) {
      held_ -= best->bytes.size();
      loaded_.erase(loaded_.begin() + (best - loaded_.data()));
    }
    return message;
  }
}

}  // namespace

std::unique_ptr<BagFileReader> OpenMcapBag(const std::string& path) {
  return std::make_unique<McapBag>(path);
}

}  // namespace vantage::detail
