// The accepted range of every numeric episode option, in one table: suites, the
// CLI and resolveEpisode check against it, and `fitbench ranges` prints it (the
// README's table is that output). A value outside throws std::invalid_argument
// naming the field, the value and the range.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fitbench::bench {

struct Range {
  const char* field;
  double lo, hi;
  bool lo_open;       // (lo, hi] instead of [lo, hi]
  const char* unit;
  const char* why;
};

// Durations are bounded by max_duration_s (default below), which a suite or the
// CLI may raise up to its own bound.
inline constexpr double kDefaultMaxDuration_s = 600.0;

const std::vector<Range>& episodeRanges();
const Range& rangeOf(const std::string& field);  // throws std::logic_error for an unknown field
// Checks `value` against the field's range; `hi_override` > 0 replaces the upper
// bound (the durations' max_duration_s).
void checkRange(const std::string& field, double value, double hi_override = 0);
std::string rangesMarkdown();

// A seed as text: decimal digits only, 0 to 2^64 − 1, read exactly (a double
// would round beyond 2^53). False for anything else.
bool parseSeed(const std::string& text, std::uint64_t& seed);

}  // namespace fitbench::bench
