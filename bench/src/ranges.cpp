#include "fitbench/bench/ranges.h"

#include <stdexcept>

#include "fitbench/scenes/scene_ranges.h"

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
      {"samples", 1, 100000, false, "", "seeds seed, seed + 1, ...", true},
      {"replicas", 1, 100000, false, "", "perturbed replicas of each configuration", true},
      {"perturbation.tilt_rad", 0, 0.05, false, "rad", "σ of the start tilt per axis"},
      {"perturbation.offset_m", 0, 0.005, false, "m", "σ of the tip offset per axis"},
      {"perturbation.sensor_noise_N", 0, 100, false, "N", "σ of the F/T noise per force axis"},
      {"perturbation.sensor_noise_Nm", 0, 10, false, "N m", "σ of the F/T noise per torque axis"},
      {"rules.estop_force_N", 0, 10000, true, "N", "e-stop: |F| beyond this (the paper: 90)"},
      {"rules.estop_torque_Nm", 0, 1000, true, "N m", "e-stop: |T| beyond this (the paper: 5)"},
      {"rules.estop_filter_hz", 0, 100000, false, "Hz", "e-stop reads through this low-pass (0: raw)"},
      {"rules.inserted_tolerance_m", 0, 0.01, false, "m", "inserted within this of the target depth"},
      {"rules.stuck_window_s", 0, 60, true, "s", "stuck: depth range over this window ..."},
      {"rules.stuck_progress_m", 0, 0.01, false, "m", "... below this"},
      {"seed", 0, 18446744073709551615.0, false, "", "the full 64 bits, read exactly", true, "18446744073709551615"},
  };
  return ranges;
}

const Range& rangeOf(const std::string& field) {
  if (const Range* r = findRange(episodeRanges(), field)) return *r;
  throw std::logic_error("no range for field '" + field + "'");
}

void checkRange(const std::string& field, double value, double hi_override) {
  fitbench::checkRange(rangeOf(field), value, hi_override);
}

std::string rangesMarkdown() {
  return "Episode options (suite entries and `fitbench episode`):\n\n" + rangeTableMarkdown(episodeRanges()) +
         "\nScene fields (scene files and `--set` overrides; a list is checked per component):\n\n" +
         rangeTableMarkdown(scenes::sceneRanges());
}

}  // namespace fitbench::bench
