#pragma once

/// @file
/// libapriltag's tag families by name: one table for every module that links libapriltag (the
/// simulator's tag textures, the vision module's detector, their tests). Header-only: the core
/// library does not link libapriltag, so include this only from code that does.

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

#include <cstring>
#include <string>

namespace vantage {

/// A libapriltag family: its name and its constructor and destructor.
struct AprilTagFamily {
  const char* name;                     ///< libapriltag's name, e.g. "tag36h11"
  apriltag_family_t* (*create)();       ///< makes the family (free with destroy)
  void (*destroy)(apriltag_family_t*);  ///< frees what create made
};

/// Every family Debian's libapriltag 3.3 ships; tag36h11 (the project's default) first.
inline constexpr AprilTagFamily kAprilTagFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
};

/// The family called `name`, or nullptr.
inline const AprilTagFamily* FindAprilTagFamily(const std::string& name) {
  for (const AprilTagFamily& family : kAprilTagFamilies) {
    if (name == family.name) return &family;
  }
  return nullptr;
}

/// The names, comma-separated, for messages.
inline std::string AprilTagFamilyList() {
  std::string list;
  for (const AprilTagFamily& family : kAprilTagFamilies) {
    list += (list.empty() ? "" : ", ") + std::string(family.name);
  }
  return list;
}

}  // namespace vantage
