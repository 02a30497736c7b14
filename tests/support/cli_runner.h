#pragma once

// A GoogleTest fixture that runs the vantage binary as a user would, in a fresh directory per
// test, and captures its exit code, stdout and stderr. Shared by the CLI tests.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vantage::test {

/// What one run of the binary did.
struct CliResult {
  int exit_code = -1;  ///< the process's exit code; -1 when it did not exit normally
  std::string out;     ///< everything it printed on stdout
  std::string err;     ///< everything it printed on stderr
};

/// A file's whole content ("" when it cannot be read).
inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// A CSV file as its header and rows of named columns (no quoting; a trailing comma is an empty
/// last cell). Empty when the file cannot be read.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

/// The comma-separated cells of one line.
inline std::vector<std::string> SplitCsvLine(const std::string& text) {
  std::vector<std::string> cells;
  std::stringstream s(text);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!text.empty() && text.back() == ',') cells.push_back("");
  return cells;
}

/// Reads a CSV written by vantage.
inline Csv ReadCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  Csv csv;
  if (!std::getline(in, line)) return csv;
  csv.header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < csv.header.size() && i < cells.size(); ++i)
      row[csv.header[i]] = cells[i];
    csv.rows.push_back(row);
  }
  return csv;
}

/// A fresh directory per test (removed afterwards) and Run().
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Parameterised tests name their suite "Prefix/Suite" and their test "Name/N": a '/' would
    // nest folders that TearDown's remove_all would leave behind.
    std::string name = std::string("vantage_cli_") + std::to_string(::getpid()) + "_" +
                       ::testing::UnitTest::GetInstance()->current_test_suite()->name() + "_" +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Runs `vantage <args>` through the shell (args already quoted where needed).
  CliResult Run(const std::string& args) const {
    const std::string command = std::string("'") + VANTAGE_BINARY + "' " + args + " > '" +
                                (dir_ / "out").string() + "' 2> '" + (dir_ / "err").string() + "'";
    return Collect(std::system(command.c_str()));
  }

  /// Run(), ended by SIGTERM (then SIGKILL 5 s later) after `seconds`: exit code 124 then says
  /// the command hung.
  CliResult RunWithin(int seconds, const std::string& args) const {
    const std::string command = "timeout -k 5 " + std::to_string(seconds) + " '" + VANTAGE_BINARY +
                                "' " + args + " > '" + (dir_ / "out").string() + "' 2> '" +
                                (dir_ / "err").string() + "'";
    return Collect(std::system(command.c_str()));
  }

  /// Runs `vantage <args>` and sends it `signal` ("INT", "TERM") once `file` (a CSV it writes
  /// row by row into the staging folder of `out`, OutputFolder) has a few rows, so the command is
  /// well under way with its handlers in place.
  CliResult RunInterrupted(const std::string& args, const std::filesystem::path& out,
                           const std::string& file, const std::string& signal) const {
    const std::string progress = "'" + out.string() + "'/.partial-*/'" + file + "'";
    const std::string command =
        std::string("'") + VANTAGE_BINARY + "' " + args + " > '" + (dir_ / "out").string() +
        "' 2> '" + (dir_ / "err").string() + "' & pid=$!; until [ $(cat " + progress +
        " 2>/dev/null | wc -l) -gt 3 ]; do sleep 0.05; done; kill -" + signal + " $pid; wait $pid";
    return Collect(std::system(command.c_str()));
  }

  std::filesystem::path dir_;

 private:
  CliResult Collect(int status) const {
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(dir_ / "out");
    r.err = Slurp(dir_ / "err");
    return r;
  }
};

}  // namespace vantage::test
