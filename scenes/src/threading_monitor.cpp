#include "fitbench/scenes/threading_monitor.h"
#include "fitbench/common/input_error.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace fitbench::scenes {

ThreadingMonitor::ThreadingMonitor(double pitch_m, double twist_sign, ThreadingLimits limits)
    : pitch_(pitch_m), sign_(twist_sign), limits_(limits) {
  if (!(pitch_m > 0)) throw InputError("ThreadingMonitor: pitch must be > 0");
  if (twist_sign != 1.0 && twist_sign != -1.0) throw InputError("ThreadingMonitor: twist_sign must be +1 or -1");
  if (!(limits.tolerance > 0) || !(limits.max_tilt_rad > 0) || !(limits.max_start_turns > 0) || limits.jam_cycles < 1)
    throw InputError("ThreadingMonitor: limits must be > 0");
  reset(0, 0);
}

void ThreadingMonitor::reset(double depth_m, double twist_rad) {
  depth0_ = depth_ = depth_m;
  twist0_ = twist_ = twist_rad;
  max_tilt_ = 0;
  ring_.fill(depth_m);
  sixteenths_ = 1;  // the start is the 0th sixteenth
  engaged_ = cross_threaded_ = jammed_ = false;
  stalled_cycles_ = 0;
  engage_turns_ = NAN;
  engage_depth_ = 0;
  reason_.clear();
}

void ThreadingMonitor::flag(const char* rule, double value, double bound) {
  if (cross_threaded_) return;  // the first rule that fired is the reason
  cross_threaded_ = true;
  char b[160];
  std::snprintf(b, sizeof b, "%s %.4g (bound %.4g) at %.2f turns", rule, value, bound, turns());
  reason_ = b;
}

void ThreadingMonitor::update(double depth_m, double twist_rad, double tilt_rad) {
  depth_ = depth_m;
  twist_ = twist_rad;
  max_tilt_ = std::max(max_tilt_, tilt_rad);
  if (tilt_rad > limits_.max_tilt_rad) flag("axis tilt [rad]", tilt_rad, limits_.max_tilt_rad);
  // Record the depth at each new sixteenth of a turn in the driving sense, then
  // judge the trailing full turn.
  const double n = turns();
  while (n * kPerTurn >= static_cast<double>(sixteenths_)) {
    ring_[sixteenths_ % (kPerTurn + 1)] = depth_m;
    ++sixteenths_;
    const double a = trailingAdvancePerTurn_m();
    if (!std::isfinite(a)) continue;
    const bool on_pitch = std::abs(a - pitch_) <= limits_.tolerance * pitch_;
    if (!engaged_ && on_pitch) {
      engaged_ = true;
      engage_turns_ = n;
      engage_depth_ = depth_m;
    } else if (engaged_ && !on_pitch) {
      flag("advance over the last turn [m]", a, pitch_);
    }
  }
  if (!engaged_ && n > limits_.max_start_turns) flag("no engagement within [turns]", n, limits_.max_start_turns);
}

void ThreadingMonitor::updateDrive(double rate_cmd, double rate, double torque, double torque_limit) {
  const bool stalled = rate_cmd != 0.0 && std::abs(torque) >= 0.99 * torque_limit &&
                       std::abs(rate) < 0.1 * std::abs(rate_cmd);
  stalled_cycles_ = stalled ? stalled_cycles_ + 1 : 0;
  if (stalled_cycles_ >= limits_.jam_cycles) {
    jammed_ = true;
    if (!engaged_) flag("jammed before engagement, drive torque [N m]", std::abs(torque), torque_limit);
  }
}

double ThreadingMonitor::turns() const { return sign_ * (twist_ - twist0_) / (2 * M_PI); }

double ThreadingMonitor::turnsEngaged() const { return engaged_ ? turns() - engage_turns_ : 0.0; }

double ThreadingMonitor::advancePerTurn_m() const {
  const double t = turnsEngaged();
  return engaged_ && t > 0 ? (depth_ - engage_depth_) / t : NAN;
}

double ThreadingMonitor::trailingAdvancePerTurn_m() const {
  if (sixteenths_ <= kPerTurn) return NAN;
  const long last = sixteenths_ - 1;
  return ring_[last % (kPerTurn + 1)] - ring_[(last - kPerTurn) % (kPerTurn + 1)];
}

}  // namespace fitbench::scenes
