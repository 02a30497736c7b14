// The sqlite3 storage of rosbag2 (rosbag2_storage_default_plugins, sqlite_storage): one table of
// topics and one of messages, whose `timestamp` is the log time (ns) and `data` the serialized
// payload.

#include <sqlite3.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rosbag_storage.h"
#include "vantage/core/error.h"

namespace vantage::detail {
namespace {

struct CloseDatabase {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct FinalizeStatement {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using Database = std::unique_ptr<sqlite3, CloseDatabase>;
using Statement = std::unique_ptr<sqlite3_stmt, FinalizeStatement>;

// An SQLite URI for `path` with immutable=1: SQLite then takes no lock and writes no journal,
// so a bag on a read-only medium opens, and nothing appears beside the file. "file://" with an
// empty authority and the absolute path, every byte outside RFC 3986's unreserved set escaped.
std::string ImmutableUri(const std::string& path) {
  const std::string absolute = std::filesystem::absolute(path).string();
  std::string uri = "file://";
  for (const char ch : absolute) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += ch;
    } else {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      uri += escaped;
    }
  }
  return uri + "?mode=ro&immutable=1";
}

std::string Text(sqlite3_stmt* statement, int column) {
  const unsigned char* text = sqlite3_column_text(statement, column);
  return text ? reinterpret_cast<const char*>(text) : "";
}

class SqliteBag final : public BagFileReader {
 public:
  explicit SqliteBag(const std::string& path) : path_(path) {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(ImmutableUri(path).c_str(), &db,
                                   SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
    db_.reset(db);  // sqlite3_open_v2 gives a handle (to close) even when it fails
    VANTAGE_THROW_UNLESS(rc == SQLITE_OK, path_ << ": cannot open as an SQLite database: "
                                                << (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
    ReadTopics();
    ReadCountsAndTimes();
  }

  const std::vector<BagTopic>& Topics() const override { return topics_; }
  std::optional<std::int64_t> StartTime() const override { return start_; }
  std::optional<std::int64_t> EndTime() const override { return end_; }

  void Select(const std::set<std::string>& topics) override {
    std::ostringstream sql;
    sql << "SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (";
    bool first = true;
    for (const auto& [id, name] : names_) {
      if (!topics.count(name)) continue;
      sql << (first ? "" : ",") << id;  // ids are the database's own integers
      first = false;
    }
    // Equal timestamps keep the order the recorder inserted them in.
    sql << ") ORDER BY timestamp, id";
    query_ = Prepare(sql.str(), "reading messages");
  }

  std::optional<BagMessage> Next() override {
    if (!query_) return std::nullopt;
    const int rc = sqlite3_step(query_.get());
    if (rc == SQLITE_DONE) {
      query_.reset();
      return std::nullopt;
    }
    VANTAGE_THROW_UNLESS(rc == SQLITE_ROW, path_ << ": reading message " << row_ << ": "
                                                 << sqlite3_errmsg(db_.get()));
    sqlite3_stmt* s = query_.get();
    const std::int64_t topic_id = sqlite3_column_int64(s, 0);
    VANTAGE_THROW_UNLESS(sqlite3_column_type(s, 1) == SQLITE_INTEGER,
                         path_ << ": message " << row_ << " (topic " << names_.at(topic_id)
                               << "): timestamp is '" << Text(s, 1) << "', not an integer");
    BagMessage message;
    message.topic = names_.at(topic_id);
    message.log_time_ns = sqlite3_column_int64(s, 1);
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 2));
    const int bytes = sqlite3_column_bytes(s, 2);
    VANTAGE_THROW_UNLESS(static_cast<std::uint64_t>(bytes) <= kMaxBagMessageBytes,
                         path_ << ": message " << row_ << " (topic " << message.topic << ") is "
                               << bytes << " bytes, more than " << kMaxBagMessageBytes
                               << " (docs/limits.md)");
    if (blob && bytes > 0) message.data.assign(blob, blob + bytes);
    ++row_;
    return message;
  }

 private:
  Statement Prepare(const std::string& sql, const char* what) const {
    sqlite3_stmt* statement = nullptr;
    const int rc = sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &statement, nullptr);
    Statement owned(statement);
    VANTAGE_THROW_UNLESS(rc == SQLITE_OK, path_ << ": not a rosbag2 sqlite3 file (" << what
                                                << "): " << sqlite3_errmsg(db_.get()));
    return owned;
  }

  // Steps `statement` to its next row; false when done. @throws on an SQLite error.
  bool Step(sqlite3_stmt* statement, const char* what) const {
    const int rc = sqlite3_step(statement);
    if (rc == SQLITE_DONE) return false;
    VANTAGE_THROW_UNLESS(rc == SQLITE_ROW,
                         path_ << ": " << what << ": " << sqlite3_errmsg(db_.get()));
    return true;
  }

  void ReadTopics() {
    const Statement s =
        Prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id", "topics");
    while (Step(s.get(), "reading topics")) {
      BagTopic topic;
      const std::int64_t id = sqlite3_column_int64(s.get(), 0);
      topic.name = Text(s.get(), 1);
      topic.type = Text(s.get(), 2);
      topic.serialization_format = Text(s.get(), 3);
      index_[id] = topics_.size();
      names_[id] = topic.name;
      topics_.push_back(topic);
    }
  }

  void ReadCountsAndTimes() {
    const Statement counts =
        Prepare("SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id", "messages");
    while (Step(counts.get(), "counting messages")) {
      const std::int64_t id = sqlite3_column_int64(counts.get(), 0);
      const auto it = index_.find(id);
      VANTAGE_THROW_UNLESS(it != index_.end(), path_ << ": messages name topic id " << id
                                                     << ", which the topics table does not have");
      topics_[it->second].count = static_cast<long>(sqlite3_column_int64(counts.get(), 1));
    }
    const Statement times =
        Prepare("SELECT MIN(timestamp), MAX(timestamp) FROM messages", "messages");
    if (Step(times.get(), "reading the time range") &&
        sqlite3_column_type(times.get(), 0) != SQLITE_NULL) {
      start_ = sqlite3_column_int64(times.get(), 0);
      end_ = sqlite3_column_int64(times.get(), 1);
    }
  }

  std::string path_;
  Database db_;
  std::vector<BagTopic> topics_;
  std::map<std::int64_t, std::size_t> index_;  // topic id -> topics_ index
  std::map<std::int64_t, std::string> names_;  // topic id -> name
  std::optional<std::int64_t> start_, end_;
  Statement query_;
  long row_ = 0;  // messages returned so far, to name a bad one
};

}  // namespace

std::unique_ptr<BagFileReader> OpenSqliteBag(const std::string& path) {
  return std::make_unique<SqliteBag>(path);
}

}  // namespace vantage::detail
