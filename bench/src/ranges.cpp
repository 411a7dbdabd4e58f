#include "fitbench/bench/ranges.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <stdexcept>

namespace fitbench::bench {

const std::vector<Range>& episodeRanges() {
  static const std::vector<Range> ranges = {
      {"time_limit_s", 0, kDefaultMaxDuration_s, true, "s", "up to max_duration_s"},
      {"settle_s", 0, kDefaultMaxDuration_s, false, "s", "up to max_duration_s; 0: no seating"},
      {"max_duration_s", 1, 86400, false, "s", "raises the bound of the durations above (default 600 s)"},
      {"settle_push_N", 0, 200, false, "N", "a magnitude along the hole's axis, below the e-stop's scale"},
      {"misalign_rad", -0.35, 0.35, false, "rad", "each component: the tip must start at the entry (20 degrees)"},
      {"offset_m", -0.05, 0.05, false, "m", "each component: within the block's face"},
      {"diameter_mm", 0, 500, true, "mm", "ISO 286 covers up to 500 mm"},
      {"budget_us", 0, 1e6, true, "us", "the controller-update budget"},
      {"samples", 1, 100000, false, "", "integer"},
      {"seed", 0, 18446744073709551615.0, false, "", "integer, the full 64 bits"},
  };
  return ranges;
}

const Range& rangeOf(const std::string& field) {
  for (const auto& r : episodeRanges())
    if (field == r.field) return r;
  throw std::logic_error("no range for field '" + field + "'");
}

namespace {
std::string text(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}
std::string interval(const Range& r, double hi) {
  // 2^64 − 1 has no exact double: the seed's bound is written out.
  const std::string h = std::string(r.field) == "seed" ? "18446744073709551615" : text(hi);
  return std::string(r.lo_open ? "(" : "[") + text(r.lo) + ", " + h + "]" + (*r.unit ? " " : "") + r.unit;
}
}  // namespace

void checkRange(const std::string& field, double value, double hi_override) {
  const Range& r = rangeOf(field);
  const double hi = hi_override > 0 ? hi_override : r.hi;
  const bool ok = std::isfinite(value) && (r.lo_open ? value > r.lo : value >= r.lo) && value <= hi;
  if (!ok)
    throw std::invalid_argument(field + ": " + text(value) + (*r.unit ? " " : "") + r.unit +
                                " is outside the accepted range " + interval(r, hi) + " (" + r.why + ")");
}

bool parseSeed(const std::string& t, std::uint64_t& seed) {
  if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0') return false;
  seed = v;
  return true;
}

std::string rangesMarkdown() {
  std::string md = "| field | accepted range | note |\n|---|---|---|\n";
  for (const auto& r : episodeRanges()) md += std::string("| `") + r.field + "` | " + interval(r, r.hi) + " | " + r.why + " |\n";
  return md;
}

}  // namespace fitbench::bench
