// Tests of batch files (io/batch_io.h): runs and their defaults, seeds expanded, and every kind of
// bad key or value reported as an InputError with the file and line.

#include "vantage/io/batch_io.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"

namespace vantage {
namespace {

using test::InputErrorOf;
using ::testing::HasSubstr;

TEST(BatchIo, ReadsRunsAndExpandsSeeds) {
  const std::vector<BatchRun> runs = ParseBatch(
      "runs:\n"
      "  - {scenario: a.yaml, policy: balanced, seeds: [3, 4], duration: 2.5}\n"
      "  - {scenario: /abs/b.yaml, oracle: true, preposition: true, full_frames: true}\n",
      "/tmp/set/batch.yaml");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].scenario, "/tmp/set/a.yaml");
  EXPECT_EQ(runs[0].policy, Policy::kBalanced);
  EXPECT_EQ(runs[0].seed, 3);
  EXPECT_EQ(runs[1].seed, 4);
  EXPECT_DOUBLE_EQ(runs[1].duration, 2.5);
  EXPECT_EQ(runs[2].scenario, "/abs/b.yaml");
  EXPECT_EQ(runs[2].policy, Policy::kPaper);
  EXPECT_TRUE(runs[2].oracle);
  EXPECT_TRUE(runs[2].preposition);
  EXPECT_TRUE(runs[2].full_frames);
  EXPECT_FALSE(runs[0].full_frames);
  EXPECT_LT(runs[2].seed, 0);
  EXPECT_LT(runs[2].duration, 0.0);
}

TEST(BatchIo, BadKeysAreInputErrorsWithTheLine) {
  // A list used as a key once escaped as a yaml-cpp conversion error (found by fuzz/batch_fuzz).
  EXPECT_THAT(InputErrorOf([] { ParseBatch("runs:\n  - {[a, b]: 1, scenario: x}\n", "b.yaml"); }),
              HasSubstr("b.yaml:2: runs[0]: expected a plain key"));
  EXPECT_THAT(InputErrorOf([] { ParseBatch("runs:\n  - {? {a: 1}: 2}\n", "b.yaml"); }),
              HasSubstr("expected a plain key"));
  EXPECT_THAT(
      InputErrorOf([] { ParseBatch("runs:\n  - scenario: x\n    scenario: y\n", "b.yaml"); }),
      HasSubstr("b.yaml:3: runs[0].scenario: duplicate key"));
  EXPECT_THAT(InputErrorOf([] { ParseBatch("runs:\n  - {scenario: x, speed: 2}\n", "b.yaml"); }),
              HasSubstr("b.yaml:2: runs[0].speed: unknown key"));
}

TEST(BatchIo, BadValuesAreInputErrorsWithTheRun) {
  const auto error = [](const std::string& run) {
    return InputErrorOf([&] { ParseBatch("runs:\n  - " + run + "\n", "b.yaml"); });
  };
  EXPECT_THAT(error("{scenario: [x]}"), HasSubstr("b.yaml:2: runs[0]"));
  EXPECT_THAT(error("{scenario: x, policy: fastest}"), HasSubstr("fastest"));
  EXPECT_THAT(error("{scenario: x, duration: -1}"), HasSubstr("duration is -1 s"));
  EXPECT_THAT(error("{scenario: x, seed: 1.5}"), HasSubstr("runs[0]"));
  EXPECT_THAT(error("{scenario: x, seeds: [1, -2]}"), HasSubstr("-2 is negative"));
  EXPECT_THAT(error("{scenario: x, seeds: {a: 1}}"), HasSubstr("runs[0]"));
  EXPECT_THAT(error("{scenario: x, oracle: maybe}"), HasSubstr("runs[0]"));
  EXPECT_THAT(error("{policy: paper}"), HasSubstr("runs[0].scenario: missing"));
  EXPECT_THAT(InputErrorOf([] { ParseBatch("runs: []\n", "b.yaml"); }),
              HasSubstr("non-empty list 'runs'"));
  EXPECT_THAT(InputErrorOf([] { ParseBatch("runs: [\n", "b.yaml"); }),
              HasSubstr("YAML syntax error"));
}

}  // namespace
}  // namespace vantage
