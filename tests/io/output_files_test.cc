// Tests of output files (io/output_files.h): a staged output folder never shows a mix of two
// runs, keeps what an interrupted run wrote, and leaves an earlier run alone when nothing was
// written; whole files and CSV rows survive an interruption.

#include "vantage/io/output_files.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::InputErrorOf;
using ::testing::HasSubstr;

class OutputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vantage_output_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void Write(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
  }
  static std::string Read(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  // The names in `dir`, sorted, hidden ones included.
  static std::string Listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : " ") + n;
    return out;
  }

  fs::path dir_;
};

TEST_F(OutputFilesTest, AFolderHoldsOneRunOnly) {
  const fs::path out = dir_ / "run";
  Write(out / "summary.json", "old");
  Write(out / "topdown.png", "old figure this run does not make");
  Write(out / "run_0/timeline.csv", "old");
  Write(out / "notes.txt", "the user's own");
  {
    OutputFolder folder(out.string(), "--out", {"summary.json", "topdown.png", "run_0"});
    Write(folder.Path("summary.json"), "new");
    Write(folder.Path("run_0") + "/events.csv", "new");
    // Until published, the folder shows the earlier run whole.
    EXPECT_EQ(Read(out / "summary.json"), "old");
    EXPECT_TRUE(fs::exists(out / "run_0/timeline.csv"));
    EXPECT_THAT(folder.Path("summary.json"), HasSubstr("/.partial-"));
    folder.Publish();
    EXPECT_EQ(Listing(out), "notes.txt run_0 summary.json");
    EXPECT_EQ(Read(out / "summary.json"), "new");
    EXPECT_EQ(Listing(out / "run_0"), "events.csv");
    folder.Publish();  // once only
  }
  EXPECT_EQ(Listing(out), "notes.txt run_0 summary.json");
}

TEST_F(OutputFilesTest, DestructionPublishesWhatWasWritten) {
  const fs::path out = dir_ / "run";
  Write(out / "timeline.csv", "old");
  Write(out / "summary.json", "old");
  {
    OutputFolder folder(out.string(), "--out", {"timeline.csv", "summary.json"});
    CsvWriter csv(folder.Path("timeline.csv"), "time_s,x");
    csv.Row("0,1");
  }  // as when an error ends the run
  EXPECT_EQ(Listing(out), "timeline.csv");
  EXPECT_EQ(Read(out / "timeline.csv"), "time_s,x\n0,1\n");
}

TEST_F(OutputFilesTest, ARunThatWroteNothingLeavesTheEarlierOne) {
  const fs::path out = dir_ / "run";
  Write(out / "summary.json", "old");
  { OutputFolder folder(out.string(), "--out", {"summary.json"}); }
  EXPECT_EQ(Listing(out), "summary.json");
  EXPECT_EQ(Read(out / "summary.json"), "old");
}

TEST_F(OutputFilesTest, FoldersThatCannotBeMadeNameTheFlag) {
  Write(dir_ / "file", "x");
  EXPECT_THAT(InputErrorOf([&] { OutputFolder((dir_ / "file").string(), "--out", {}); }),
              HasSubstr("--out '" + (dir_ / "file").string() + "' is not a folder"));
  EXPECT_THAT(InputErrorOf([&] { OutputFolder("", "--out", {}); }), HasSubstr("--out is empty"));
}

TEST_F(OutputFilesTest, WholeFilesAndRowsLeaveNoTemporaryFile) {
  fs::create_directories(dir_);
  WriteFileAtomically((dir_ / "a.json").string(), "{}\n");
  {
    CsvWriter csv((dir_ / "b.csv").string(), "h");
    csv.Row("1");
    EXPECT_EQ(Read(dir_ / "b.csv"), "h\n1\n");  // flushed row by row
  }
  EXPECT_EQ(Listing(dir_), "a.json b.csv");
  EXPECT_THAT(InputErrorOf([&] { WriteFileAtomically((dir_ / "no/such/c.json").string(), ""); }),
              HasSubstr("cannot write '" + (dir_ / "no/such/c.json").string() + "'"));
}

}  // namespace
}  // namespace vantage
