// Outcome classification on synthetic traces: each class, its thresholds, and the
// precedence sim_fault > estop > inserted > stuck.
#include <gtest/gtest.h>

#include <cmath>

#include "fitbench/bench/outcome.h"

namespace fitbench::bench {
namespace {

constexpr double kT = 1e-3, kTarget = 0.025;

CycleSample sample(long k, double depth, double fz = 20.0, double tx = 0.0) {
  CycleSample s;
  s.t_s = (k + 1) * kT;
  s.depth_m = depth;
  s.F_ext << 0, 0, fz, tx, 0, 0;
  return s;
}

// Runs a trace depth(k), force(k) until the classifier ends it or n cycles pass.
template <class Depth>
std::pair<Outcome, long> classify(long n, Depth depth, double fz = 20.0, OutcomeRules rules = {}) {
  OutcomeClassifier c(rules, kTarget, kT);
  for (long k = 0; k < n; ++k)
    if (c.step(sample(k, depth(k), fz)) != Outcome::kRunning) return {c.outcome(), k};
  return {Outcome::kTimeout, n};
}

TEST(Outcome, SteadyProgressToTheTargetIsInserted) {
  // 10 mm/s from the entry: reaches target − 0.1 mm after 2.49 s.
  const auto [o, k] = classify(5000, [](long k) { return 10e-3 * (k + 1) * kT; });
  EXPECT_EQ(o, Outcome::kInserted);
  EXPECT_NEAR((k + 1) * kT, (kTarget - 0.1e-3) / 10e-3, 2 * kT);
}

TEST(Outcome, DepthBesideTheHoleIsNotInserted) {
  // A part that slid off the fixture reaches the target depth 5 mm from the axis.
  OutcomeClassifier c({}, kTarget, kT);
  CycleSample s = sample(0, kTarget);
  s.lateral_m = 5e-3;
  EXPECT_EQ(c.step(s), Outcome::kRunning);
  s.lateral_m = 0.5e-3;
  EXPECT_EQ(c.step(s), Outcome::kInserted);
}

TEST(Outcome, NoProgressForTheWindowIsStuck) {
  // Advances 2 mm, then creeps at 5 µm/s (under 10 µm per second): stuck one
  // window after the creep starts.
  const auto [o, k] = classify(5000, [](long k) { return k < 200 ? 1e-5 * k : 2e-3 + 5e-6 * (k - 200) * kT; });
  EXPECT_EQ(o, Outcome::kStuck);
  EXPECT_NEAR(k, 200 + 1000, 2);
  // Creeping at 20 µm/s is progress: it times out instead.
  const auto slow = classify(3000, [](long k) { return 2e-5 * k * kT; });
  EXPECT_EQ(slow.first, Outcome::kTimeout);
}

TEST(Outcome, PaperEstopThresholds) {
  OutcomeClassifier c({}, kTarget, kT);
  EXPECT_EQ(c.step(sample(0, 0.0, 90.0)), Outcome::kRunning);   // |F| = 90 N is allowed
  EXPECT_EQ(c.step(sample(1, 0.0, 90.01)), Outcome::kEstop);
  OutcomeClassifier t({}, kTarget, kT);
  EXPECT_EQ(t.step(sample(0, 0.0, 0.0, 5.0)), Outcome::kRunning);
  EXPECT_EQ(t.step(sample(1, 0.0, 0.0, -5.01)), Outcome::kEstop);  // the norm, any sign
  // The norm of all three components counts: 60 N on each axis is 104 N.
  OutcomeClassifier n({}, kTarget, kT);
  CycleSample s = sample(0, 0.0);
  s.F_ext.head<3>().setConstant(60.0);
  EXPECT_EQ(n.step(s), Outcome::kEstop);
  EXPECT_NE(n.reason().find("103.9"), std::string::npos) << n.reason();
}

// Through the sensor's filter (estop_filter_hz) the e-stop reads a first-order
// low-pass of the wrench: a 1 ms spike of 150 N from 20 N, which the raw reading
// trips on, reads 20 + 130 (1 − e^(−2π f_c · 1 ms)): 80.6 N at 100 Hz and 55 N at
// 50 Hz, neither an e-stop; a sustained 100 N trips once its filtered value passes
// 90 N, in the 7th cycle at 50 Hz (ln(80/10) / (2π 50 Hz) = 6.6 ms).
TEST(Outcome, TheEstopCanReadThroughTheSensorsFilter) {
  auto run = [](double cutoff_hz, double spike_N, int spike_cycles) {
    OutcomeRules r;
    r.estop_filter_hz = cutoff_hz;
    OutcomeClassifier c(r, kTarget, kT);
    for (long k = 0; k < 100; ++k) {
      const bool spike = k >= 10 && k < 10 + spike_cycles;
      if (c.step(sample(k, 0.0, spike ? spike_N : 20.0)) == Outcome::kEstop) return k;
    }
    return -1L;
  };
  EXPECT_EQ(run(0, 150, 1), 10);   // raw: the spike itself
  EXPECT_EQ(run(100, 150, 1), -1);  // 80.6 N
  EXPECT_EQ(run(50, 150, 1), -1);   // 55 N
  const long k = run(50, 100, 100);  // sustained: trips after the filter's rise
  EXPECT_GE(k, 10 + 6);
  EXPECT_LE(k, 10 + 7);
}

TEST(Outcome, NanOrBlowUpIsSimFaultAndTakesPrecedence) {
  OutcomeClassifier a({}, kTarget, kT);
  CycleSample s = sample(0, kTarget, 500.0);  // would be estop and inserted, but ...
  s.F_ext(4) = NAN;
  EXPECT_EQ(a.step(s), Outcome::kSimFault);
  EXPECT_NE(a.reason().find("the sensed wrench is not finite"), std::string::npos) << a.reason();
  OutcomeClassifier b({}, kTarget, kT);
  s = sample(0, 0.001);
  s.max_joint_speed_rad_s = 80.0;
  EXPECT_EQ(b.step(s), Outcome::kSimFault);
  EXPECT_NE(b.reason().find("joint speed 80 rad/s beyond 50 rad/s"), std::string::npos) << b.reason();
  OutcomeClassifier c({}, kTarget, kT);
  s = sample(0, 0.001);
  s.penetration_m = 2e-3;
  EXPECT_EQ(c.step(s), Outcome::kSimFault);
  EXPECT_NE(c.reason().find("penetration 2 mm beyond 1 mm"), std::string::npos) << c.reason();
  OutcomeClassifier d({}, kTarget, kT);
  s = sample(0, 0.001);
  s.controller_ok = false;
  EXPECT_EQ(d.step(s), Outcome::kSimFault);
  EXPECT_NE(d.reason().find("the controller reported a failure"), std::string::npos) << d.reason();
  // An estop in the cycle the target is reached is an estop.
  OutcomeClassifier e({}, kTarget, kT);
  EXPECT_EQ(e.step(sample(0, kTarget, 100.0)), Outcome::kEstop);
}

TEST(Outcome, TheOutcomeIsFinal) {
  OutcomeClassifier c({}, kTarget, kT);
  EXPECT_EQ(c.step(sample(0, 0.0, 100.0)), Outcome::kEstop);
  EXPECT_EQ(c.step(sample(1, kTarget, 0.0)), Outcome::kEstop);
  EXPECT_STREQ(outcomeName(c.outcome()), "estop");
}

// A latching connector at its mating depth is inserted only once it has latched.
TEST(Outcome, ALatchingConnectorMustLatch) {
  OutcomeClassifier c({}, kTarget, kT);
  CycleSample s = sample(0, kTarget, 20.0);
  s.latch_required = true;
  EXPECT_EQ(c.step(s), Outcome::kRunning);
  s.latched = true;
  EXPECT_EQ(c.step(s), Outcome::kInserted);
}

// Screw driving: a depth at the nut's height is not success; the target turns
// since engagement are; cross-threading ends it first and says why; an estop
// still takes precedence.
TEST(Outcome, ScrewDrivingIsDrivenTurnsOrCrossThreaded) {
  auto screw = [](double turns_engaged, bool cross, double fz = 5.0) {
    CycleSample s = sample(0, kTarget, fz);
    s.turns_engaged = turns_engaged;
    s.cross_threaded = cross;
    s.cross_thread_reason = "axis tilt [rad] 0.05 (bound 0.0349) at 0.30 turns";
    return s;
  };
  OutcomeClassifier a({}, kTarget, kT, 3.0);
  EXPECT_EQ(a.step(screw(2.9, false)), Outcome::kRunning) << "the nut's depth is not the target";
  EXPECT_EQ(a.step(screw(3.0, false)), Outcome::kDriven);
  EXPECT_STREQ(outcomeName(a.outcome()), "driven");
  OutcomeClassifier b({}, kTarget, kT, 3.0);
  EXPECT_EQ(b.step(screw(3.5, true)), Outcome::kCrossThreaded);
  EXPECT_NE(b.reason().find("axis tilt"), std::string::npos) << b.reason();
  EXPECT_STREQ(outcomeName(b.outcome()), "cross_threaded");
  OutcomeClassifier c({}, kTarget, kT, 3.0);
  EXPECT_EQ(c.step(screw(3.5, true, 100.0)), Outcome::kEstop);
}

}  // namespace
}  // namespace fitbench::bench
