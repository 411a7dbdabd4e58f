// Accepted ranges of numeric inputs, as tables: one per kind of input (episode
// options in bench/ranges.h, scene fields in scenes/scene_ranges.h). Validators
// check against the table and `fitbench ranges` prints it, so the documented
// range is the enforced one.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include "fitbench/common/input_error.h"
#include "fitbench/common/text.h"

namespace fitbench {


struct Range {
  const char* field;
  double lo, hi;
  bool lo_open;       // (lo, hi] instead of [lo, hi]
  const char* unit;
  const char* why;
  bool integer = false;         // whole numbers only
  const char* hi_text = nullptr;  // the upper bound written out, where a double cannot hold it (2^64 − 1)
};

// A value outside its range: "FIELD: VALUE UNIT is outside the accepted range [LO, HI] UNIT (WHY)".
class RangeError : public InputError {
 public:
  using InputError::InputError;
};

// The largest integer a double holds exactly: integer fields read as doubles stay below it.
inline constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53


// "[lo, hi] unit" or "(lo, hi] unit".
inline std::string rangeInterval(const Range& r, double hi) {
  return std::string(r.lo_open ? "(" : "[") + numberText(r.lo, 10) + ", " +
         (r.hi_text && hi == r.hi ? std::string(r.hi_text) : numberText(hi, 10)) + "]" + (*r.unit ? " " : "") +
         r.unit;
}

// The row of `field` in `table`, or nullptr.
inline const Range* findRange(const std::vector<Range>& table, const std::string& field) {
  for (const auto& r : table)
    if (field == r.field) return &r;
  return nullptr;
}

inline bool inRange(const Range& r, double value, double hi) {
  return std::isfinite(value) && (r.lo_open ? value > r.lo : value >= r.lo) && value <= hi &&
         (!r.integer || value == std::floor(value));
}

// Throws RangeError naming `name` (default: the range's field), the value and the
// range; `hi_override` > 0 replaces the upper bound.
inline void checkRange(const Range& r, double value, double hi_override = 0, const std::string& name = "") {
  const double hi = hi_override > 0 ? hi_override : r.hi;
  if (inRange(r, value, hi)) return;
  throw RangeError((name.empty() ? std::string(r.field) : name) + ": " + numberText(value, 10) +
                   (*r.unit ? " " : "") + r.unit + " is outside the accepted range " + rangeInterval(r, hi) +
                   (r.integer ? ", an integer" : "") + (*r.why ? std::string(" (") + r.why + ")" : ""));
}

// A seed as text: decimal digits only, 0 to 2^64 − 1, read exactly (a double
// would round beyond 2^53). False for anything else.
inline bool parseSeed(const std::string& t, std::uint64_t& seed) {
  if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0') return false;
  seed = v;
  return true;
}

// The table as Markdown: | field | accepted range | note |.
inline std::string rangeTableMarkdown(const std::vector<Range>& table) {
  std::string md = "| field | accepted range | note |\n|---|---|---|\n";
  for (const auto& r : table)
    md += std::string("| `") + r.field + "` | " + rangeInterval(r, r.hi) + " | " + (r.integer ? "integer; " : "") +
          r.why + " |\n";
  return md;
}

}  // namespace fitbench
