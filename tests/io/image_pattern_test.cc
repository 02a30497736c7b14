// Tests of image sequence patterns (io/image_pattern.h): the one integer conversion, %% and every
// other conversion rejected by name.

#include "vantage/io/image_pattern.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"

namespace vantage::io {
namespace {

using ::testing::HasSubstr;

TEST(ImagePattern, FormatsTheOneIndex) {
  EXPECT_EQ(FormatImagePattern(ParseImagePattern("img_%04d.png", "INPUT"), 7), "img_0007.png");
  EXPECT_EQ(FormatImagePattern(ParseImagePattern("f%d", "INPUT"), 12345), "f12345");
  EXPECT_EQ(FormatImagePattern(ParseImagePattern("a%3d.b", "INPUT"), 5), "a  5.b");
  EXPECT_EQ(FormatImagePattern(ParseImagePattern("100%%/%02d%%.png", "INPUT"), 123),
            "100%/123%.png");
}

TEST(ImagePattern, TellsPatternsFromNames) {
  EXPECT_TRUE(IsImagePattern("img_%04d.png"));
  EXPECT_TRUE(IsImagePattern("img_%s.png"));
  EXPECT_TRUE(IsImagePattern("img_%"));
  EXPECT_FALSE(IsImagePattern("good%%.png"));
  EXPECT_FALSE(IsImagePattern("plain.png"));
}

TEST(ImagePattern, RejectsEveryOtherConversionByName) {
  const struct {
    const char* pattern;
    const char* message;
  } cases[] = {
      {"frames/%s%s.png", "INPUT 'frames/%s%s.png': '%s' is not a frame index"},
      {"img_%n%04d.png", "'%n' is not a frame index"},
      {"img_%x.png", "'%x' is not a frame index"},
      {"img_%5.2f.png", "'%5.2f' is not a frame index"},
      {"img_%010d.png", "'%010d' is not a frame index"},
      {"img_%0d.png", "'%0d' is not a frame index"},
      {"img_%ld.png", "'%ld' is not a frame index"},
      {"img_%", "'%' is not a frame index"},
      {"img_%d_%d.png", "has more than one frame index"},
  };
  for (const auto& c : cases) {
    EXPECT_THAT(test::InputErrorOf([&] { ParseImagePattern(c.pattern, "INPUT"); }),
                HasSubstr(c.message))
        << c.pattern;
  }
}

}  // namespace
}  // namespace vantage::io
