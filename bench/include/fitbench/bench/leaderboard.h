// Aggregates of stored episodes: the Wilson score interval, leaderboard rows per
// scene, fit and controller with their tie groups, and the Markdown leaderboard
// (docs/suites.md, "Leaderboard"; the nightly comparison is gate.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "fitbench/bench/results_db.h"
#include "fitbench/bench/stats.h"

namespace fitbench::bench {

struct Interval {
  double lo = 0, hi = 0;
};
// 95 % (z = 1.96) Wilson score interval of k successes in n trials; [0, 1] for n = 0.
Interval wilson(long k, long n, double z = 1.959963984540054);

struct BoardRow {
  std::string scene, fit, controller;  // controller: the variant's name, with any configuration difference
  bool harness_floor = false;          // the null law (null_feed): what the start contributes
  // Tie groups (compact letters): rows of one table that share a letter do not
  // differ in success by Boschloo's exact test, Holm-corrected over the table's
  // pairs at kLeaderboardAlpha.
  std::string group;
  // With replicas of a start: the interval is a bootstrap stratified by start
  // (else Wilson), and flip_probability the mean over starts of the share of
  // replicas whose outcome differs from the start's majority (NaN: no replicas).
  bool bootstrap_ci = false;
  double flip_probability = 0;
  double diameter_mm = 0;
  long n = 0, successes = 0;
  double success_rate = 0;
  Interval ci;
  double median_peak_force_N = 0, worst_peak_force_N = 0;
  double median_peak_torque_Nm = 0, worst_peak_torque_Nm = 0;
  double median_peak_axial_N = 0, worst_peak_axial_N = 0;  // along the hole's axis
  double spec_max_insertion_force_N = 0;  // a connector's specified maximum (0: none)
  double median_time_to_insert_s = 0;   // over successful episodes; NaN if none
  // Graded: the depth fraction's quartiles, the time to 50 % of the target depth
  // (median over the episodes that reached it, and how many did).
  double depth_fraction_q25 = 0, depth_fraction_q50 = 0, depth_fraction_q75 = 0;
  double median_time_to_half_depth_s = 0;
  long reached_half_depth = 0;
  double latency_p99_us = 0;            // median of the episodes' p99 (the controller's own time)
  double latency_max_us = 0;            // worst cycle of all
  long over_budget = 0, preempted = 0;
  std::string outcomes;                 // e.g. "estop(F) 3, stuck 1" (outcomeLabel)
};

// The graded comparison of two neighbouring rows: the probability that an
// episode of the upper row beats one of the lower (Mann–Whitney U / (n_a n_b)),
// with a bootstrap interval, per metric: deeper, sooner at 50 % depth (never:
// last), lower peak |F|.
struct AdjacentComparison {
  std::string scene, fit, upper, lower;
  double diameter_mm = 0;
  double deeper = 0.5, sooner = 0.5, gentler = 0.5;
  Interval deeper_ci, sooner_ci, gentler_ci;
};
inline constexpr double kLeaderboardAlpha = 0.05;
std::vector<AdjacentComparison> adjacentComparisons(const std::vector<StoredEpisode>& rows);
std::string adjacentMarkdown(const std::vector<AdjacentComparison>& c);

// Rows per scene, fit, size and variant (controller[/label][ [overrides]]); a
// variant whose episodes differ in any other part of their configuration (a
// resolved parameter, the time limit, the seating, the rules, the scene file's
// hash; not the start: tilt, offset, seed, realization) is split, each part
// named by what differs ("tdpc [inner=pd_l]"). Ordered by scene, fit, size, then
// success rate (desc) and median peak |F|.
std::vector<BoardRow> leaderboard(const std::vector<StoredEpisode>& rows);
// The same rows with their episodes (pointers into `rows`).
struct BoardGroup {
  BoardRow row;
  std::vector<const StoredEpisode*> episodes;
  std::string variant;                           // the row's variant, before its configuration difference
  std::map<std::string, std::string> differing;  // the fields that split it from its variant's other rows
};
std::vector<BoardGroup> leaderboardGroups(const std::vector<StoredEpisode>& rows);
std::string leaderboardMarkdown(const std::vector<BoardRow>& rows);
// Success against the realized clearance (the Monte Carlo tolerance leaderboard):
// per scene and size, the realized diametral clearance (2 × radial_clearance_m;
// negative: interference) of all its episodes split into `bins` equal-width
// bins from the smallest to the largest; per controller variant and bin, the
// successes, episodes and the Wilson interval.
struct ClearanceCell {
  double lo_um = 0, hi_um = 0;  // [lo, hi), the last bin closed
  long n = 0, successes = 0;
  Interval ci;
};
struct ClearanceRow {
  std::string scene, controller;
  double diameter_mm = 0;
  std::vector<ClearanceCell> cells;
};
std::vector<ClearanceRow> clearanceBoard(const std::vector<StoredEpisode>& rows, int bins);  // bins >= 1
std::string clearanceMarkdown(const std::vector<ClearanceRow>& rows);

// An episode's outcome as leaderboards count it: an e-stop by its cause,
// estop(F) (|F| over its limit), estop(T) (|T|) or estop(F+T), read from its
// reason and its rules; every other outcome as stored.
std::string outcomeLabel(const StoredEpisode& e);

// Success of every variant against one swept key (`fitbench leaderboard --by
// KEY`): per scene (and fit and size unless KEY is one of them) a table with a
// row per variant (named by what else differs) and a column per value of KEY,
// each cell k/n, the rate and its Wilson interval. KEY is any field an
// episode's configuration holds: a start field (misalign_rad, offset_m, seed,
// realization), fit, diameter_mm, a controller parameter (NAME or params.NAME),
// a scene-key override (its dotted key), time_limit_s, rules.*, perturbation.*.
// Throws InputError naming the keys there are when no episode has KEY.
std::string pivotMarkdown(const std::vector<StoredEpisode>& rows, const std::string& key);

// Per controller, over its episodes: median p50, median and worst p99 and p99.9,
// worst single update, and cycles over each episode's budget (summed).
std::string latencyMarkdown(const std::vector<StoredEpisode>& rows);


}  // namespace fitbench::bench
