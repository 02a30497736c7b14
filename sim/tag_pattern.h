#pragma once

/// @file
/// Internal to vantage_sim: AprilTag bitmaps from libapriltag's family codes.

#include <string>

#include <opencv2/core.hpp>

namespace vantage::sim::internal {

/// One tag's cells, as libapriltag's apriltag_to_image draws them: `total_width` x `total_width`
/// cells including the white quiet zone, row 0 at the top and column 0 at the left as seen by a
/// viewer facing the tag (so cell (column, row) covers tag-frame x, y increasing with column and
/// row). The black border spans the central `width_at_border` cells, so a tag of libapriltag
/// size s (across the black border, m) is drawn s * total_width / width_at_border wide.
struct TagPattern {
  cv::Mat cells;            ///< CV_8UC1, 0 (black) or 255 (white)
  int total_width = 0;      ///< cells across the whole pattern
  int width_at_border = 0;  ///< cells across the black border
};

/// The pattern of tag `id` of libapriltag family `family` (e.g. "tag36h11").
/// @throws InputError for an unknown family (the message lists the known ones) or an id outside
/// [0, number of codes).
TagPattern MakeTagPattern(const std::string& family, int id);

}  // namespace vantage::sim::internal
