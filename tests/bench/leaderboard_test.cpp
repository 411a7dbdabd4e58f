// Aggregates: the Wilson interval against published values, leaderboard rows, and
// the regression comparator of nightly runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fitbench/bench/leaderboard.h"
#include "bench_support.h"
#include "temp_support.h"

namespace fitbench::bench {
namespace {

TEST(Wilson, MatchesPublishedIntervals) {
  // Newcombe, "Two-sided confidence intervals for the single proportion",
  // Stat. Med. 17 (1998), table I, method 3 (score, no continuity correction).
  auto check = [](long k, long n, double lo, double hi) {
    const Interval i = wilson(k, n);
    EXPECT_NEAR(i.lo, lo, 5e-5) << k << "/" << n;
    EXPECT_NEAR(i.hi, hi, 5e-5) << k << "/" << n;
  };
  check(81, 263, 0.2553, 0.3662);
  check(15, 148, 0.0624, 0.1605);
  check(0, 20, 0.0, 0.1611);
  check(1, 29, 0.0061, 0.1718);
  EXPECT_EQ(wilson(0, 0).hi, 1.0);
}

StoredEpisode episode(const std::string& ctrl, bool ok, double f, double t, double tti, double p99) {
  StoredEpisode e = testing::storedEpisode(ctrl, ok);
  e.metrics = {{"peak_force_N", f}, {"peak_torque_Nm", t}, {"time_to_insert_s", tti}, {"latency_p99_us", p99}};
  return e;
}

// Clearance bins: equal width from the smallest to the largest realized clearance
// of the table; counts, rates and intervals per variant and bin.
TEST(ClearanceBoard, BinsTheRealizedClearanceAndCountsSuccesses) {
  std::vector<StoredEpisode> rows;
  auto add = [&](const std::string& ctrl, double diametral_um, bool ok) {
    StoredEpisode e = episode(ctrl, ok, 10, 0.1, ok ? 1.0 : -1, 2);
    e.metrics["radial_clearance_m"] = diametral_um * 0.5e-6;
    rows.push_back(e);
  };
  // Clearances -20 ... +40 µm: with 3 bins, [-20, 0), [0, 20), [20, 40].
  for (double c : {-20.0, -10.0, 5.0, 15.0, 25.0, 40.0}) add("a", c, c > 10);
  for (double c : {-15.0, 30.0}) add("b", c, true);
  const auto board = clearanceBoard(rows, 3);
  ASSERT_EQ(board.size(), 2u);
  const auto& a = board[0];
  EXPECT_EQ(a.controller, "a");
  ASSERT_EQ(a.cells.size(), 3u);
  EXPECT_NEAR(a.cells[0].lo_um, -20, 1e-9);
  EXPECT_NEAR(a.cells[1].lo_um, 0, 1e-9);
  EXPECT_NEAR(a.cells[2].hi_um, 40, 1e-9);
  EXPECT_EQ(a.cells[0].n, 2);
  EXPECT_EQ(a.cells[0].successes, 0);
  EXPECT_EQ(a.cells[1].n, 2);
  EXPECT_EQ(a.cells[1].successes, 1);
  EXPECT_EQ(a.cells[2].n, 2);  // the largest clearance falls in the last, closed bin
  EXPECT_EQ(a.cells[2].successes, 2);
  EXPECT_NEAR(a.cells[1].ci.lo, wilson(1, 2).lo, 1e-15);
  EXPECT_EQ(board[1].cells[0].n, 1);
  EXPECT_EQ(board[1].cells[1].n, 0);
  EXPECT_EQ(board[1].cells[2].successes, 1);
  const std::string md = clearanceMarkdown(board);
  EXPECT_NE(md.find("| a | 0/2: 0%"), std::string::npos) << md;
  EXPECT_NE(md.find(" — |"), std::string::npos) << md;
  EXPECT_THROW(clearanceBoard(rows, 0), std::invalid_argument);
}

TEST(Leaderboard, AggregatesPerController) {
  std::vector<StoredEpisode> rows = {episode("a", true, 10, 1, 2.0, 5), episode("a", true, 30, 2, 4.0, 7),
                                     episode("a", false, 95, 6, -1, 9), episode("b", false, 50, 3, -1, 4)};
  const auto board = leaderboard(rows);
  ASSERT_EQ(board.size(), 2u);
  const BoardRow& a = board[0];
  EXPECT_EQ(a.controller, "a");  // higher success first
  EXPECT_EQ(a.n, 3);
  EXPECT_EQ(a.successes, 2);
  EXPECT_DOUBLE_EQ(a.median_peak_force_N, 30);
  EXPECT_DOUBLE_EQ(a.worst_peak_force_N, 95);
  EXPECT_DOUBLE_EQ(a.median_time_to_insert_s, 3.0);  // successful episodes only
  EXPECT_DOUBLE_EQ(a.latency_p99_us, 7);
  EXPECT_EQ(a.outcomes, "estop 1, inserted 2");
  EXPECT_TRUE(std::isnan(board[1].median_time_to_insert_s));
  const std::string md = leaderboardMarkdown(board);
  EXPECT_NE(md.find("### peg_in_hole, H7/h6, 20 mm"), std::string::npos);
  EXPECT_NE(md.find("| a | a | 3 | 67% [21–94%] |"), std::string::npos) << md;  // group a: 2/3 vs 0/1 do not differ
}

// A labelled variant (per-task params) is its own row, named controller/label.
TEST(Leaderboard, LabelledVariantsAreSeparateRows) {
  std::vector<StoredEpisode> rows = {episode("dwdob", false, 50, 5, -1, 2), episode("dwdob", true, 10, 1, 4.6, 2)};
  rows[1].label = "lateral_hold";
  const auto board = leaderboard(rows);
  ASSERT_EQ(board.size(), 2u);
  EXPECT_EQ(board[0].controller, "dwdob/lateral_hold");
  EXPECT_EQ(board[0].successes, 1);
  EXPECT_EQ(board[1].controller, "dwdob");
  EXPECT_EQ(board[1].successes, 0);
}

// An e-stop counts by its cause, read from its reason against its own rules.
TEST(Leaderboard, EstopsCountByTheirCause) {
  auto estop = [](const std::string& reason, const std::string& rules) {
    StoredEpisode e = episode("pd_h", false, 95, 1, -1, 2);
    e.reason = reason;
    e.config_json = rules;
    return e;
  };
  EXPECT_EQ(outcomeLabel(estop("t=0.120 s: |F| = 95.1 N, |T| = 1.20 N m", "")), "estop(F)");
  EXPECT_EQ(outcomeLabel(estop("t=0.120 s: |F| = 40.0 N, |T| = 5.31 N m", "")), "estop(T)");
  EXPECT_EQ(outcomeLabel(estop("t=0.120 s: |F| = 95.0 N, |T| = 5.31 N m through a 100 Hz filter", "")), "estop(F+T)");
  // Under its own limits (a suite's rules), not the paper's.
  EXPECT_EQ(outcomeLabel(estop("t=0.1 s: |F| = 60.0 N, |T| = 1.00 N m", R"({"rules": {"estop_force_N": 50}})")),
            "estop(F)");
  EXPECT_EQ(outcomeLabel(estop("no numbers", "")), "estop");
  // Printed at its limit (5.004 N m reads 5.00): the one nearer its limit.
  EXPECT_EQ(outcomeLabel(estop("t=2.658 s: |F| = 49.2 N, |T| = 5.00 N m", "")), "estop(T)");
  StoredEpisode ok = episode("pd_h", true, 10, 1, 1, 2);
  EXPECT_EQ(outcomeLabel(ok), "inserted");
  const auto board = leaderboard({estop("t=0.1 s: |F| = 95.1 N, |T| = 1.20 N m", ""),
                                  estop("t=0.1 s: |F| = 40.0 N, |T| = 5.31 N m", ""), ok});
  ASSERT_EQ(board.size(), 1u);
  EXPECT_EQ(board[0].outcomes, "estop(F) 1, estop(T) 1, inserted 1");
}

// The pivot on a swept key: a column per value, a row per variant, each cell the
// successes over the episodes with that value; an absent key lists those there are.
TEST(Leaderboard, PivotsAnySweptKey) {
  std::vector<StoredEpisode> rows;
  auto add = [&](const std::string& ctrl, const std::string& damping, double tilt, bool ok) {
    StoredEpisode e = episode(ctrl, ok, 10, 1, ok ? 1 : -1, 2);
    char t[16];
    std::snprintf(t, sizeof t, "%g", tilt);
    e.config_json = R"({"misalign_rad": [)" + std::string(t) + R"(, 0], "time_limit_s": 3, )"
                    R"("resolved_params": {"damping": ")" + damping + R"(", "kp": "0.1"}})";
    rows.push_back(e);
  };
  for (double tilt : {0.01, 0.02, 0.03}) {
    add("pd_damping", "50,50,0", tilt, tilt < 0.025);
    add("pd_damping", "200,200,0", tilt, true);
    add("pd_l", "0", tilt, false);
  }
  const std::string by_damping = pivotMarkdown(rows, "damping");
  EXPECT_NE(by_damping.find("| controller | damping = 0 | damping = 200,200,0 | damping = 50,50,0 |"), std::string::npos)
      << by_damping;
  EXPECT_NE(by_damping.find("| pd_damping | — | 3/3, 100% [44–100%] | 2/3, 67% [21–94%] |"), std::string::npos)
      << by_damping;
  const std::string by_params = pivotMarkdown(rows, "params.damping");  // the same column, by its other name
  EXPECT_NE(by_params.find("| params.damping = 200,200,0 |"), std::string::npos) << by_params;
  EXPECT_NE(by_params.find("| pd_damping | — | 3/3, 100% [44–100%] | 2/3, 67% [21–94%] |"), std::string::npos)
      << by_params;
  // By the start: the rows keep their configuration difference, named.
  const std::string by_tilt = pivotMarkdown(rows, "misalign_rad");
  EXPECT_NE(by_tilt.find("| pd_damping {damping=200,200,0} | 1/1, 100%"), std::string::npos) << by_tilt;
  EXPECT_NE(by_tilt.find("misalign_rad = [0.03, 0]"), std::string::npos) << by_tilt;
  try {
    pivotMarkdown(rows, "dampnig");
    ADD_FAILURE() << "an absent key passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("damping"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("misalign_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fitbench::bench
