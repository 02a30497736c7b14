#include "tag_pattern.h"

#include <cstring>
#include <memory>
#include <sstream>

#include <apriltag/apriltag.h>

#include "vantage/apriltag/families.h"
#include "vantage/core/error.h"

namespace vantage::sim::internal {

TagPattern MakeTagPattern(const std::string& family, int id) {
  const AprilTagFamily* entry = FindAprilTagFamily(family);
  VANTAGE_THROW_UNLESS(entry != nullptr, "tag family \""
                                             << family << "\" is not a libapriltag family; known: "
                                             << AprilTagFamilyList());
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(entry->create(),
                                                                       entry->destroy);
  VANTAGE_THROW_UNLESS(id >= 0 && id < static_cast<int>(fam->ncodes),
                       "tag id " << id << " is outside family " << family << " (ids 0 to "
                                 << fam->ncodes - 1 << ")");

  // apriltag_to_image draws the quiet zone too, so the bitmap needs no margin of our own.
  std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> image(apriltag_to_image(fam.get(), id),
                                                           image_u8_destroy);
  VANTAGE_DEMAND(image != nullptr && image->width == fam->total_width &&
                 image->height == fam->total_width);
  TagPattern pattern;
  pattern.total_width = fam->total_width;
  pattern.width_at_border = fam->width_at_border;
  pattern.cells.create(image->height, image->width, CV_8UC1);
  for (int row = 0; row < image->height; ++row) {
    std::memcpy(pattern.cells.ptr(row), image->buf + row * image->stride, image->width);
  }
  return pattern;
}

}  // namespace vantage::sim::internal
