// One episode: a scene, a controller, a time limit; a result with an outcome class
// and the metrics of the README. An episode is a pure function of its options
// (deterministic for a fixed seed); a NaN or a blow-up is an outcome, not a crash.
#pragma once

#include <string>
#include <vector>

#include "fitbench/controllers/params.h"
#include "fitbench/scenes/scene_file.h"

namespace fitbench::bench {

struct EpisodeOptions {
  std::string scene = "peg_in_hole";   // name in scenes/ or a path
  std::string fit;                     // overrides (empty / negative: the scene's)
  double diameter_mm = -1;
  std::string controller = "dwdob";
  controllers::Params params;
  std::uint64_t seed = 0;              // part realization (when sampled) and sensor noise
  bool has_misalign = false;
  Eigen::Vector2d misalign_rad = Eigen::Vector2d::Zero();
  bool has_offset = false;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  double time_limit_s = 10.0;
  std::string trace_csv;               // per-cycle trace on request
  // Outcome thresholds (README: definitions).
  double estop_force_N = 90.0, estop_torque_Nm = 5.0;   // paper's e-stop
  double inserted_tolerance_m = 0.1e-3;                 // depth >= target − this
  double stuck_window_s = 1.0, stuck_progress_m = 10e-6;
};

struct EpisodeResult {
  std::string outcome;  // inserted | stuck | estop | timeout | sim_fault
  bool success = false;
  double depth_m = 0, max_depth_m = 0, target_depth_m = 0, time_to_insert_s = -1;
  double peak_force_N = 0, peak_torque_Nm = 0, max_penetration_m = 0;
  double sim_time_s = 0, wall_time_s = 0, rtf = 0;
  double latency_p50_us = 0, latency_p99_us = 0, latency_max_us = 0;
  long over_budget = 0;
  double radial_clearance_m = 0;
  std::string toJson() const;
};

// Throws SceneError / ConfigError / std::invalid_argument for bad options (before
// anything runs); returns a result otherwise.
EpisodeResult runEpisode(const EpisodeOptions& options);

}  // namespace fitbench::bench
