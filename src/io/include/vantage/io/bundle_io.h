#pragma once

/// @file
/// Tag bundle files (YAML, docs/bundles.md) into the model's `TagBundle`s.

#include <string>
#include <vector>

#include "vantage/model/tag_bundle.h"

namespace vantage {

/// Parses bundle YAML (docs/bundles.md); `source` names the text in messages.
/// @throws InputError listing every problem as source:line: key: what (unknown keys, missing or
/// out-of-range values, a tag id used twice in a family, a tag normal that is vertical).
std::vector<TagBundle> ParseTagBundles(const std::string& yaml_text, const std::string& source);

/// ParseTagBundles of a file. @throws InputError when it cannot be read, or as ParseTagBundles.
std::vector<TagBundle> LoadTagBundles(const std::string& path);

}  // namespace vantage
