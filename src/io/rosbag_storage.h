#pragma once

// One storage file of a ROS 2 bag, as rosbag.cc merges them. Internal to io.

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vantage/io/rosbag.h"

namespace vantage::detail {

// A storage file opened and scanned: its topics and time range are known, its messages are read
// with Next() after Select().
class BagFileReader {
 public:
  virtual ~BagFileReader() = default;

  // Every topic of the file (counts of this file), in the storage's order.
  virtual const std::vector<BagTopic>& Topics() const = 0;
  // The log time range of all its messages (ns); nullopt when it has none.
  virtual std::optional<std::int64_t> StartTime() const = 0;
  virtual std::optional<std::int64_t> EndTime() const = 0;

  // Chooses the topics Next() returns (by name; names the file does not have are ignored),
  // replacing an earlier choice. Called before the first Next().
  virtual void Select(const std::set<std::string>& topics) = 0;
  // The next selected message in log time order (stable), or nullopt after the last; a file
  // damaged past its first messages (Damage()) throws it after the messages before the damage.
  virtual std::optional<BagMessage> Next() = 0;
  // Why the file could not be read to its end (a truncated or corrupt record), or empty. The
  // counts, times and messages are those before the damage.
  virtual const std::string& Damage() const { return no_damage_; }

 private:
  std::string no_damage_;
};

// Opens a rosbag2 sqlite3 file read-only and immutable.
// @throws InputError naming the path: not an SQLite database, no rosbag2 tables, a bad row.
std::unique_ptr<BagFileReader> OpenSqliteBag(const std::string& path);

// Opens an MCAP file and scans it front to back (decompressing each chunk once, one at a time).
// @throws InputError naming the path and the record's offset.
std::unique_ptr<BagFileReader> OpenMcapBag(const std::string& path);

// The first bytes of the storages' files.
constexpr char kSqliteMagic[] = "SQLite format 3";  // and a NUL: 16 bytes
constexpr unsigned char kMcapMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

}  // namespace vantage::detail
