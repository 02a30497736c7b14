#pragma once

// Writers of ROS 2 bags for the bag reader's tests: CDR payloads of the message types vantage
// reads, rosbag2's sqlite3 storage (its tables as rosbag2 creates them) and MCAP files as the
// specification (mcap.dev/spec) lays them out, chunks uncompressed, zstd or lz4 (frame format).
// Test-only: vantage reads bags, it never writes them.

#include <lz4frame.h>
#include <sqlite3.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/io/ros_messages.h"

namespace vantage::test {

// CDR (XCDR1) encoding, alignment counted from the byte after the 4-byte encapsulation header.
class CdrWriter {
 public:
  explicit CdrWriter(bool little_endian = true) : little_(little_endian) {
    bytes_ = {0, static_cast<std::uint8_t>(little_ ? 1 : 0), 0, 0};
  }
  void U8(std::uint8_t v) { bytes_.push_back(v); }
  void U32(std::uint32_t v) { Put(v); }
  void I32(std::int32_t v) { Put(v); }
  void F64(double v) { Put(v); }
  void String(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  void Bytes(const std::vector<std::uint8_t>& b) {
    U32(static_cast<std::uint32_t>(b.size()));
    bytes_.insert(bytes_.end(), b.begin(), b.end());
  }
  void Doubles(const double* v, std::size_t n, bool with_count) {
    if (with_count) U32(static_cast<std::uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) F64(v[i]);
  }
  void Header(const RosHeader& h) {
    I32(h.stamp.sec);
    U32(h.stamp.nanosec);
    String(h.frame_id);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  template <typename T>
  void Put(T v) {
    while ((bytes_.size() - 4) % sizeof(T) != 0) bytes_.push_back(0);
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the tests run on little-endian hosts (x86-64, arm64)
    if (!little_) std::reverse(b, b + sizeof(T));
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
  }
  bool little_;
  std::vector<std::uint8_t> bytes_;
};

inline std::vector<std::uint8_t> EncodeString(const std::string& s, bool little = true) {
  CdrWriter w(little);
  w.String(s);
  return w.bytes();
}

inline std::vector<std::uint8_t> EncodeImage(const RosImage& m, bool little = true) {
  CdrWriter w(little);
  w.Header(m.header);
  w.U32(m.height);
  w.U32(m.width);
  w.String(m.encoding);
  w.U8(m.is_bigendian);
  w.U32(m.step);
  w.Bytes(m.data);
  return w.bytes();
}

inline std::vector<std::uint8_t> EncodeCompressedImage(const RosCompressedImage& m,
                                                       bool little = true) {
  CdrWriter w(little);
  w.Header(m.header);
  w.String(m.format);
  w.Bytes(m.data);
  return w.bytes();
}

inline std::vector<std::uint8_t> EncodeCameraInfo(const RosCameraInfo& m, bool little = true) {
  CdrWriter w(little);
  w.Header(m.header);
  w.U32(m.height);
  w.U32(m.width);
  w.String(m.distortion_model);
  w.Doubles(m.d.data(), m.d.size(), true);
  w.Doubles(m.k.data(), 9, false);
  w.Doubles(m.r.data(), 9, false);
  w.Doubles(m.p.data(), 12, false);
  w.U32(m.binning_x);
  w.U32(m.binning_y);
  w.U32(m.roi.x_offset);
  w.U32(m.roi.y_offset);
  w.U32(m.roi.height);
  w.U32(m.roi.width);
  w.U8(m.roi.do_rectify ? 1 : 0);
  return w.bytes();
}

// geometry_msgs Pose (Point, Quaternion) and Transform (Vector3, Quaternion) share one layout:
// three doubles, then x y z w. `q` is written as given, so tests can write bad quaternions.
inline void WritePose(CdrWriter& w, const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw) {
  for (int i = 0; i < 3; ++i) w.F64(p[i]);
  for (int i = 0; i < 4; ++i) w.F64(q_xyzw[i]);
}

inline Eigen::Vector4d QuaternionXyzw(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {q.x(), q.y(), q.z(), q.w()};
}

// A TransformStamped's fields, without an encapsulation of its own (a TFMessage element).
inline void WriteTransformStamped(CdrWriter& w, const RosFramePose& m) {
  w.Header(m.header);
  w.String(m.child_frame_id);
  WritePose(w, m.X_PB.translation(), QuaternionXyzw(m.X_PB));
}

// nav_msgs/msg/Odometry: header, child_frame_id, PoseWithCovariance (Pose, double[36]),
// TwistWithCovariance (two Vector3s, double[36]); the covariances and twist are filled with
// numbers that a decoder must skip.
inline std::vector<std::uint8_t> EncodeOdometry(const RosFramePose& m, bool little = true,
                                                const Eigen::Vector4d* q_xyzw = nullptr) {
  CdrWriter w(little);
  w.Header(m.header);
  w.String(m.child_frame_id);
  WritePose(w, m.X_PB.translation(), q_xyzw ? *q_xyzw : QuaternionXyzw(m.X_PB));
  double covariance[36];
  for (int i = 0; i < 36; ++i) covariance[i] = 0.01 * i;
  w.Doubles(covariance, 36, false);
  for (int i = 0; i < 6; ++i) w.F64(7.0 + i);  // twist: linear, angular
  w.Doubles(covariance, 36, false);
  return w.bytes();
}

// geometry_msgs/msg/PoseStamped (with_covariance: PoseWithCovarianceStamped); child_frame_id is
// not written.
inline std::vector<std::uint8_t> EncodePoseStamped(const RosFramePose& m, bool with_covariance,
                                                   bool little = true) {
  CdrWriter w(little);
  w.Header(m.header);
  WritePose(w, m.X_PB.translation(), QuaternionXyzw(m.X_PB));
  if (with_covariance) {
    double covariance[36] = {};
    w.Doubles(covariance, 36, false);
  }
  return w.bytes();
}

// geometry_msgs/msg/TransformStamped.
inline std::vector<std::uint8_t> EncodeTransformStamped(const RosFramePose& m, bool little = true) {
  CdrWriter w(little);
  WriteTransformStamped(w, m);
  return w.bytes();
}

// tf2_msgs/msg/TFMessage: sequence<TransformStamped>.
inline std::vector<std::uint8_t> EncodeTFMessage(const std::vector<RosFramePose>& transforms,
                                                 bool little = true) {
  CdrWriter w(little);
  w.U32(static_cast<std::uint32_t>(transforms.size()));
  for (const RosFramePose& m : transforms) WriteTransformStamped(w, m);
  return w.bytes();
}

// rosbag2's sqlite3 storage: the tables of rosbag2_storage_sqlite3 (Humble and later).
class SqliteBagWriter {
 public:
  explicit SqliteBagWriter(const std::string& path) {
    std::filesystem::remove(path);
    Check(sqlite3_open(path.c_str(), &db_), "open");
    Exec(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
        " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,"
        " type_description_hash TEXT NOT NULL DEFAULT '');"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
        " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
        "INSERT INTO schema VALUES (3, 'humble');");
  }
  ~SqliteBagWriter() { sqlite3_close(db_); }
  SqliteBagWriter(const SqliteBagWriter&) = delete;
  SqliteBagWriter& operator=(const SqliteBagWriter&) = delete;

  // Adds a topic; returns its id.
  int AddTopic(const std::string& name, const std::string& type) {
    sqlite3_stmt* s = Prepare(
        "INSERT INTO topics(name, type, serialization_format, "
        "offered_qos_profiles) VALUES (?, ?, 'cdr', '')");
    sqlite3_bind_text(s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, type.c_str(), -1, SQLITE_TRANSIENT);
    Done(s);
    return static_cast<int>(sqlite3_last_insert_rowid(db_));
  }
  void Write(int topic_id, std::int64_t time_ns, const std::vector<std::uint8_t>& data) {
    sqlite3_stmt* s = Prepare("INSERT INTO messages(topic_id, timestamp, data) VALUES (?, ?, ?)");
    sqlite3_bind_int(s, 1, topic_id);
    sqlite3_bind_int64(s, 2, time_ns);
    sqlite3_bind_blob(s, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    Done(s);
  }

 private:
  void Check(int rc, const char* what) {
    if (rc != SQLITE_OK) throw std::runtime_error(std::string("sqlite writer: ") + what);
  }
  void Exec(const char* sql) { Check(sqlite3_exec(db_, sql, nullptr, nullptr, nullptr), sql); }
  sqlite3_stmt* Prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    Check(sqlite3_prepare_v2(db_, sql, -1, &s, nullptr), sql);
    return s;
  }
  void Done(sqlite3_stmt* s) {
    const int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw std::runtime_error("sqlite writer: step");
  }
  sqlite3* db_ = nullptr;
};

// What an MCAP file's summary section holds.
enum class McapSummary {
  // A Statistics record without per-channel counts: a reader must scan the chunks.
  kPartial,
  // As rosbag2 writes it: copies of every Schema and Channel, Statistics with each channel's
  // message count and the time range, and the summary CRC.
  kComplete,
};

// MCAP: magic, Header, Schema and Channel records, messages in chunks of `chunk_messages` (0:
// at the top level, unchunked), a MessageIndex after each chunk, DataEnd, the summary, Footer,
// magic. `compression` is written as the chunks' compression and, when "zstd" or "lz4", applied;
// any other name is written with the records left as they are.
class McapWriter {
 public:
  McapWriter(const std::string& path, std::string compression, std::size_t chunk_messages,
             McapSummary summary = McapSummary::kPartial)
      : path_(path),
        compression_(std::move(compression)),
        chunk_messages_(chunk_messages),
        summary_(summary) {
    Raw(out_, kMagic, 8);
    std::vector<std::uint8_t> header;
    Str(header, "ros2");
    Str(header, "vantage test writer");
    Record(out_, 0x01, header);
  }

  // Adds a topic (a schema and a channel, at the top level); returns its channel id.
  std::uint16_t AddChannel(const std::string& topic, const std::string& type) {
    const auto id = static_cast<std::uint16_t>(++channels_);
    std::vector<std::uint8_t> schema;
    Int<std::uint16_t>(schema, id);
    Str(schema, type);
    Str(schema, "ros2msg");
    Int<std::uint32_t>(schema, 0);
    Record(out_, 0x03, schema);
    Record(definitions_, 0x03, schema);
    std::vector<std::uint8_t> channel;
    Int<std::uint16_t>(channel, id);
    Int<std::uint16_t>(channel, id);
    Str(channel, topic);
    Str(channel, "cdr");
    Int<std::uint32_t>(channel, 0);  // no metadata
    Record(out_, 0x04, channel);
    Record(channel_definitions_, 0x04, channel);
    return id;
  }

  void Write(std::uint16_t channel, std::int64_t log_time, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> m;
    Int<std::uint16_t>(m, channel);
    Int<std::uint32_t>(m, sequence_++);
    Int<std::uint64_t>(m, static_cast<std::uint64_t>(log_time));
    Int<std::uint64_t>(m, static_cast<std::uint64_t>(log_time));
    m.insert(m.end(), data.begin(), data.end());
    ++counts_[channel];
    if (sequence_ == 1) start_ = end_ = log_time;
    start_ = std::min(start_, log_time);
    end_ = std::max(end_, log_time);
    if (chunk_messages_ == 0) {
      Record(out_, 0x05, m);
      return;
    }
    if (chunk_count_ == 0) chunk_start_ = chunk_end_ = log_time;
    chunk_start_ = std::min(chunk_start_, log_time);
    chunk_end_ = std::max(chunk_end_, log_time);
    index_[channel].push_back({static_cast<std::uint64_t>(log_time), chunk_.size()});
    Record(chunk_, 0x05, m);
    if (++chunk_count_ == chunk_messages_) Flush();
  }

  // Ends the file and writes it; returns its bytes.
  std::vector<std::uint8_t> Close() {
    Flush();
    std::vector<std::uint8_t> data_end;
    Int<std::uint32_t>(data_end, 0);
    Record(out_, 0x0f, data_end);
    const std::uint64_t summary_start = out_.size();
    const bool complete = summary_ == McapSummary::kComplete;
    if (complete) {
      out_.insert(out_.end(), definitions_.begin(), definitions_.end());
      out_.insert(out_.end(), channel_definitions_.begin(), channel_definitions_.end());
    }
    std::vector<std::uint8_t> statistics;
    Int<std::uint64_t>(statistics, sequence_);
    Int<std::uint16_t>(statistics, static_cast<std::uint16_t>(channels_));
    Int<std::uint32_t>(statistics, static_cast<std::uint32_t>(channels_));
    Int<std::uint32_t>(statistics, 0);  // attachments
    Int<std::uint32_t>(statistics, 0);  // metadata
    Int<std::uint32_t>(statistics, static_cast<std::uint32_t>(chunk_offsets_.size()));
    Int<std::uint64_t>(statistics, complete ? static_cast<std::uint64_t>(start_) : 0);
    Int<std::uint64_t>(statistics, complete ? static_cast<std::uint64_t>(end_) : 0);
    Int<std::uint32_t>(statistics, complete ? static_cast<std::uint32_t>(counts_.size() * 10) : 0);
    for (const auto& [channel, count] : counts_) {
      if (!complete) break;
      Int<std::uint16_t>(statistics, channel);
      Int<std::uint64_t>(statistics, count);
    }
    Record(out_, 0x0b, statistics);
    std::vector<std::uint8_t> footer;
    Int<std::uint64_t>(footer, summary_start);
    Int<std::uint64_t>(footer, 0);
    out_.push_back(0x02);
    Int<std::uint64_t>(out_, 20);
    out_.insert(out_.end(), footer.begin(), footer.end());
    // The CRC of the summary through the footer's summary_offset_start.
    const std::uint32_t crc =
        complete ? static_cast<std::uint32_t>(crc32(0, out_.data() + summary_start,
                                                    static_cast<uInt>(out_.size() - summary_start)))
                 : 0;
    Int<std::uint32_t>(out_, crc);
    Raw(out_, kMagic, 8);
    std::ofstream(path_, std::ios::binary)
        .write(reinterpret_cast<const char*>(out_.data()),
               static_cast<std::streamsize>(out_.size()));
    return out_;
  }

  // Offsets of the chunk records written so far (for corrupting them in tests).
  const std::vector<std::uint64_t>& chunk_offsets() const { return chunk_offsets_; }

  static constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

 private:
  template <typename T>
  static void Int(std::vector<std::uint8_t>& b, T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  static void Raw(std::vector<std::uint8_t>& b, const std::uint8_t* p, std::size_t n) {
    b.insert(b.end(), p, p + n);
  }
  static void Str(std::vector<std::uint8_t>& b, const std::string& s) {
    Int<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  static void Record(std::vector<std::uint8_t>& b, std::uint8_t op,
                     const std::vector<std::uint8_t>& body) {
    b.push_back(op);
    Int<std::uint64_t>(b, body.size());
    b.insert(b.end(), body.begin(), body.end());
  }

  std::vector<std::uint8_t> Compress(const std::vector<std::uint8_t>& raw) const {
    std::vector<std::uint8_t> out;
    if (compression_ == "zstd") {
      out.resize(ZSTD_compressBound(raw.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), 3);
      if (ZSTD_isError(n)) throw std::runtime_error("zstd");
      out.resize(n);
    } else if (compression_ == "lz4") {
      out.resize(LZ4F_compressFrameBound(raw.size(), nullptr));
      const std::size_t n =
          LZ4F_compressFrame(out.data(), out.size(), raw.data(), raw.size(), nullptr);
      if (LZ4F_isError(n)) throw std::runtime_error("lz4");
      out.resize(n);
    } else {
      out = raw;
    }
    return out;
  }

  void Flush() {
    if (chunk_count_ == 0) return;
    const std::vector<std::uint8_t> records = Compress(chunk_);
    std::vector<std::uint8_t> body;
    Int<std::uint64_t>(body, static_cast<std::uint64_t>(chunk_start_));
    Int<std::uint64_t>(body, static_cast<std::uint64_t>(chunk_end_));
    Int<std::uint64_t>(body, chunk_.size());
    Int<std::uint32_t>(body, static_cast<std::uint32_t>(
                                 crc32(0, chunk_.data(), static_cast<uInt>(chunk_.size()))));
    Str(body, compression_);
    Int<std::uint64_t>(body, records.size());
    body.insert(body.end(), records.begin(), records.end());
    chunk_offsets_.push_back(out_.size());
    Record(out_, 0x06, body);
    for (const auto& [channel, entries] : index_) {
      std::vector<std::uint8_t> index;
      Int<std::uint16_t>(index, channel);
      Int<std::uint32_t>(index, static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [time, offset] : entries) {
        Int<std::uint64_t>(index, time);
        Int<std::uint64_t>(index, offset);
      }
      Record(out_, 0x07, index);
    }
    chunk_.clear();
    index_.clear();
    chunk_count_ = 0;
  }

  std::string path_;
  std::string compression_;
  std::size_t chunk_messages_;
  McapSummary summary_;
  std::vector<std::uint8_t> out_, chunk_;
  std::vector<std::uint8_t> definitions_, channel_definitions_;  // Schema and Channel records
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::int64_t start_ = 0, end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index_;
  std::vector<std::uint64_t> chunk_offsets_;
  std::size_t chunk_count_ = 0;
  std::int64_t chunk_start_ = 0, chunk_end_ = 0;
  std::uint32_t sequence_ = 0;
  int channels_ = 0;
};

// A bag folder's metadata.yaml naming `storage`, `files` and rosbag2's compression (the parts
// the reader uses).
inline void WriteBagMetadata(const std::filesystem::path& folder, const std::string& storage,
                             const std::vector<std::string>& files,
                             const std::string& compression_format = "",
                             const std::string& compression_mode = "") {
  std::ofstream out(folder / "metadata.yaml");
  out << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: " << storage
      << "\n  relative_file_paths:\n";
  for (const auto& f : files) out << "    - " << f << "\n";
  out << "  compression_format: \"" << compression_format << "\"\n  compression_mode: \""
      << compression_mode << "\"\n";
}

}  // namespace vantage::test
