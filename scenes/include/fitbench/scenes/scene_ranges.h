// The accepted range of every numeric scene field (scene files and `--set`
// overrides), in one table keyed by the dotted key: the scene reader checks each
// field against it (a list per component) and `fitbench ranges` prints it.
#pragma once

#include <string>
#include <vector>

#include "fitbench/common/ranges.h"

namespace fitbench::scenes {

const std::vector<Range>& sceneRanges();
// The range of a dotted scene key; throws std::logic_error for a key without one
// (every numeric field the reader reads must have a row).
const Range& sceneRangeOf(const std::string& key);

}  // namespace fitbench::scenes
