#include "fitbench/scenes/scene_ranges.h"

#include <stdexcept>

namespace fitbench::scenes {

// sceneRanges(): the scene sections' field tables (scene_fields.cpp).

const Range& sceneRangeOf(const std::string& key) {
  if (const Range* r = findRange(sceneRanges(), key)) return *r;
  throw std::logic_error("no range for scene field '" + key + "'");
}

}  // namespace fitbench::scenes
