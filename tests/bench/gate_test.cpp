// The gate's verdicts on rows whose truth is known by construction: identical
// samples are the same, a large drop is different (and worse), a small sample is
// undecided with the episodes it would need, and the baseline file round-trips.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "fitbench/bench/gate.h"
#include "temp_support.h"

namespace fitbench::bench {
namespace {

// n episodes, k of them successes; the graded metrics follow the outcome.
GateSample row(const std::string& id, int k, int n, double depth_shift = 0) {
  GateSample s;
  s.id = id;
  for (int i = 0; i < n; ++i) {
    const bool ok = i < k;
    s.success.push_back(ok ? 1 : 0);
    s.depth_fraction.push_back((ok ? 1.0 : 0.1 + 0.002 * i) + depth_shift);
    s.peak_force_N.push_back(20 + 0.5 * (i % 7));
    s.time_to_half_s.push_back(ok ? 0.5 + 0.01 * i : INFINITY);
    s.outcomes.push_back({"cfg" + std::to_string(i), ok ? "inserted" : "stuck"});
  }
  return s;
}

const GateRow& only(const GateReport& r) {
  EXPECT_EQ(r.rows.size(), 1u);
  return r.rows.front();
}

TEST(Gate, IdenticalRowsAreTheSame) {
  const GateReport r = gate({row("a", 20, 40)}, {row("a", 20, 40)});
  EXPECT_EQ(only(r).verdict, "same") << only(r).detail;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.flips.empty());
}

TEST(Gate, ALargeDropIsDifferentAndWorse) {
  const GateReport r = gate({row("a", 30, 40)}, {row("a", 5, 40)});
  EXPECT_EQ(only(r).verdict, "different");
  EXPECT_NE(only(r).detail.find("worse: success -62 points"), std::string::npos) << only(r).detail;
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.flips.size(), 25u);  // configurations 5..29 went from inserted to stuck
}

TEST(Gate, ABetterGradedMetricIsDifferentAndBetter) {
  const GateReport r = gate({row("a", 0, 30)}, {row("a", 0, 30, 0.3)});  // every episode 0.3 deeper
  EXPECT_EQ(only(r).verdict, "different");
  EXPECT_NE(only(r).detail.find("better: depth fraction"), std::string::npos) << only(r).detail;
}

// Faults replacing stuck episodes leave success alone (0 of 120 both), and the
// gate still calls the row different, and worse: the case of tdpc on the
// baseline-ISA build before its damper was fixed (22 of 120 faults).
TEST(Gate, FaultsInPlaceOfStuckEpisodesAreDifferentAndWorse) {
  GateSample with_faults = row("a", 0, 120);
  for (int i = 0; i < 22; ++i) with_faults.outcomes[i].second = "sim_fault";
  const GateReport r = gate({row("a", 0, 120)}, {with_faults});
  EXPECT_EQ(only(r).verdict, "different") << only(r).detail;
  EXPECT_NE(only(r).detail.find("worse: faults +18 points"), std::string::npos) << only(r).detail;
  EXPECT_EQ(r.exit_code, 3);
  const GateReport back = gate({with_faults}, {row("a", 0, 120)});
  EXPECT_NE(only(back).detail.find("better: faults -18 points"), std::string::npos) << only(back).detail;
  // One fault in 120 against none is no evidence either way.
  GateSample one = row("a", 0, 120);
  one.outcomes[0].second = "sim_fault";
  EXPECT_EQ(only(gate({row("a", 0, 120)}, {one})).verdict, "same");
}

TEST(Gate, TooFewEpisodesAreUndecidedAndSayHowManyWouldDo) {
  const GateReport r = gate({row("a", 8, 16)}, {row("a", 6, 16)});
  EXPECT_EQ(only(r).verdict, "undecided") << only(r).detail;
  EXPECT_GT(only(r).needed_n, 16);
  EXPECT_EQ(r.exit_code, 4);
  // The same rates on enough episodes are the same.
  const GateReport big = gate({row("a", 200, 400)}, {row("a", 190, 400)});
  EXPECT_EQ(only(big).verdict, "same") << only(big).detail;
}

TEST(Gate, BelowMinNAndUnmatchedRowsAreUndecided) {
  GateOptions o;
  o.min_n = 20;
  GateReport r = gate({row("a", 5, 10)}, {row("a", 5, 10)}, o);
  EXPECT_EQ(only(r).verdict, "undecided");
  EXPECT_NE(only(r).detail.find("below --min-n 20"), std::string::npos);
  r = gate({row("a", 20, 40)}, {row("b", 20, 40)});
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].detail, "not in the base run");
  EXPECT_EQ(r.rows[1].detail, "not in the new run");
  EXPECT_EQ(r.exit_code, 4);
}

// A different row decides over an undecided one.
TEST(Gate, DifferentTakesPrecedenceOverUndecided) {
  const GateReport r = gate({row("a", 30, 40), row("b", 8, 16)}, {row("a", 5, 40), row("b", 6, 16)});
  EXPECT_EQ(r.exit_code, 3);
}

TEST(Gate, TheBaselineFileRoundTrips) {
  const std::vector<GateSample> rows = {row("paper | peg_in_hole, H7/h6, 20 mm | dwdob", 3, 12),
                                        row("paper | peg_in_hole, H7/h6, 20 mm | pd_l", 0, 12)};
  const std::string path = testing::freshTempPath("base.json").string();
  std::ofstream(path) << gateBaselineJson(rows);
  const auto back = readGateInput(path);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].id, rows[i].id);
    EXPECT_EQ(back[i].success, rows[i].success);
    EXPECT_EQ(back[i].depth_fraction, rows[i].depth_fraction);
    EXPECT_EQ(back[i].time_to_half_s, rows[i].time_to_half_s);  // never (inf) written as -1 and read back
    EXPECT_EQ(back[i].outcomes, rows[i].outcomes);
  }
  EXPECT_EQ(readGateInput(path, "other").size(), 0u);  // the suite filter
  std::ofstream(testing::freshTempPath("bad.json")) << "{\"rows\": []}";
  EXPECT_THROW(readGateInput((testing::testTempDir() / "bad.json").string()), InputError);
  EXPECT_THROW(readGateInput((testing::testTempDir() / "missing.json").string()), InputError);
}

}  // namespace
}  // namespace fitbench::bench
