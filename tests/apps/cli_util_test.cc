// Tests of the CLI's helpers (apps/cli_util.h) that no end-to-end run can reach on purpose:
// libapriltag's debugging chatter is kept off the terminal, everything else is not touched.

#include "cli_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace vantage::cli {
namespace {

TEST(LibraryNoise, IsLibapriltagsWarningsOnly) {
  EXPECT_TRUE(IsLibraryNoise("apriltag.c:457:homography_compute2(): WRN: Matrix is singular."));
  EXPECT_TRUE(IsLibraryNoise("/build/common/homography.c:12:f(): WRN: x"));
  EXPECT_FALSE(IsLibraryNoise("vantage: error: scenario.yaml:3: robots: expected a list"));
  EXPECT_FALSE(IsLibraryNoise("vantage: error: a.c:3:f(): WRN: in a message of ours"));
  EXPECT_FALSE(IsLibraryNoise("apriltag.c:457:homography_compute2(): ERR: other"));
  EXPECT_FALSE(IsLibraryNoise("apriltag.c:x:f(): WRN: no line number"));
  EXPECT_TRUE(IsLibraryNoise("libpng error: IEND: out of place"));
  EXPECT_TRUE(IsLibraryNoise("libpng warning: iCCP: known incorrect sRGB profile"));
  EXPECT_FALSE(IsLibraryNoise("vantage footage: frame 3: libpng error: x, skipped"));
  EXPECT_FALSE(IsLibraryNoise(""));
}

// What a process prints on descriptor 2 after FilterLibraryNoise, `print` run in a child.
template <typename Print>
std::string FilteredStderrOf(Print&& print) {
  int pipe_fds[2];
  EXPECT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    FilterLibraryNoise();
    print();
    std::fflush(stderr);
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  std::string out;
  char buffer[256];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof(buffer))) > 0;) out.append(buffer, n);
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return out;
}

TEST(LibraryNoise, IsDroppedFromStderrAndTheRestPassesUnchanged) {
  const std::string out = FilteredStderrOf([] {
    // As libapriltag's debug_print writes it: one fprintf per line.
    std::fprintf(stderr, "%s:%d:%s(): WRN: Matrix is singular.\n", "apriltag.c", 457,
                 "homography_compute2");
    std::fprintf(stderr, "\rprogress [##  ]  50%%");
    std::fflush(stderr);
    std::fprintf(stderr, "\n");
    std::fprintf(stderr, "vantage: error: --limit: must be >= 0, got -5\n");
    std::fprintf(stderr, "%s:%d:%s(): WRN: Matrix is singular.\n", "apriltag.c", 457,
                 "homography_compute2");
    std::fprintf(stderr, "no newline at the end");
  });
  EXPECT_EQ(out,
            "\rprogress [##  ]  50%\nvantage: error: --limit: must be >= 0, got -5\n"
            "no newline at the end");
}

}  // namespace
}  // namespace vantage::cli
