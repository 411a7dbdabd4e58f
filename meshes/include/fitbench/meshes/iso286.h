// ISO 286 limits and fits: standard tolerance grades, fundamental deviations of
// holes and shafts, limit deviations, and the clearance of a fit.
//
// Sizes are nominal sizes in mm (1 < D <= 500; a size on a range boundary belongs to
// the lower range: "over 18 up to and including 30"); deviations are in µm, as the
// standard tabulates them. Sources: ISO 286-1:2010, table 1 (standard tolerance
// grades IT1–IT16), tables 2 and 3 (fundamental deviations of shafts and holes,
// including the Δ values of table 3); ISO 286-2:2010 for the limit deviations
// used in the tests.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "fitbench/common/input_error.h"

namespace fitbench::meshes {

class FitError : public InputError {
 public:
  using InputError::InputError;
};

// Standard tolerance IT<grade> in µm for nominal size D (mm). Grades 1..16.
double standardTolerance_um(int grade, double nominal_mm);

struct Deviations {
  double lower_um = 0.0;  // ei (shaft) or EI (hole)
  double upper_um = 0.0;  // es (shaft) or ES (hole)
};

// One tolerance class, e.g. "H7" (hole, upper-case) or "g6" (shaft, lower-case).
struct ToleranceClass {
  std::string letters;  // "H", "js", "ZC", ...
  int grade = 0;
  bool is_hole = false;
  static ToleranceClass parse(const std::string& text);  // throws FitError
  std::string str() const { return letters + std::to_string(grade); }
};

Deviations limitDeviations(const ToleranceClass& tc, double nominal_mm);  // throws FitError

enum class FitKind { kClearance, kTransition, kInterference };
const char* toString(FitKind kind);

struct Fit {
  std::string designation;  // as given, e.g. "H7/h6"
  double nominal_mm = 0.0;
  ToleranceClass hole, shaft;
  Deviations hole_um, shaft_um;
  double min_clearance_um = 0.0;  // hole lower - shaft upper (negative: interference)
  double max_clearance_um = 0.0;  // hole upper - shaft lower
  FitKind kind = FitKind::kClearance;
};

// Parses "HOLE/shaft" (e.g. "H7/h6", "G7/h6") and evaluates it at nominal_mm.
Fit evaluateFit(const std::string& designation, double nominal_mm);  // throws FitError

}  // namespace fitbench::meshes
