#include "tag_pattern.h"

#include <cstring>
#include <memory>
#include <sstream>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include "vantage/src/error.h"

namespace vantage::sim::internal {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

// Every family Debian's libapriltag 3.3 ships.
constexpr FamilyEntry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

std::string KnownFamilies() {
  std::ostringstream out;
  for (const FamilyEntry& entry : kFamilies) out << (&entry == kFamilies ? "" : ", ") << entry.name;
  return out.str();
}

}  // namespace

TagPattern MakeTagPattern(const std::string& family, int id) {
  const FamilyEntry* entry = nullptr;
  for (const FamilyEntry& candidate : kFamilies) {
    if (family == candidate.name) entry = &candidate;
  }
  VANTAGE_THROW_UNLESS(
      entry != nullptr,
      "tag family \"" << family << "\" is not a libapriltag family; known: " << KnownFamilies());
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
