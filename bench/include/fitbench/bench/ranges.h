// The accepted range of every numeric episode option, in one table: suites, the
// CLI and resolveEpisode check against it, and `fitbench ranges` prints it (the
// docs/reliability.md's table is that output). A value outside throws RangeError naming the
// field, the value and the range.
#pragma once

#include <string>
#include <vector>

#include "fitbench/common/ranges.h"

namespace fitbench::bench {

// Durations are bounded by max_duration_s (default below), which a suite or the
// CLI may raise up to its own bound.
inline constexpr double kDefaultMaxDuration_s = 600.0;

const std::vector<Range>& episodeRanges();
const Range& rangeOf(const std::string& field);  // throws std::logic_error for an unknown field
// Checks `value` against the field's range; `hi_override` > 0 replaces the upper
// bound (the durations' max_duration_s).
void checkRange(const std::string& field, double value, double hi_override = 0);
// Both tables, episode options and scene fields, as `fitbench ranges` prints them.
std::string rangesMarkdown();

using fitbench::parseSeed;  // common/ranges.h

}  // namespace fitbench::bench
