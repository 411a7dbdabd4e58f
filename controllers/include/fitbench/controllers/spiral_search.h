// Spiral search, the industrial hole-search strategy (e.g. S. R. Chhatpar and
// M. S. Branicky, "Search strategies for peg-in-hole assemblies with position
// uncertainty", IROS 2001; the spiral pattern of commercial insertion skills):
// a force-regulated feed along the insertion axis (the impedance law's feed and
// damping, impedance.h) while the lateral set-point runs an Archimedean spiral
// in the entry plane (task x, y),
//   r = a θ,  a = pitch / 2π,  at constant path speed v: θ̇ = v / (a √(1 + θ²)),
// until the tool has sunk `drop_m` below its pose at reset (the peg found the
// hole); then the set-point stays where the tool is and the feed inserts. Past
// `max_radius_m` the spiral starts again from the centre.
// Defaults (assumed, no source): pitch 0.5 mm, 5 mm/s, 3 mm radius, 0.5 mm drop.
#pragma once

#include "fitbench/controllers/impedance.h"

namespace fitbench::controllers {

struct SpiralSearchConfig {
  ImpedanceConfig impedance;
  double pitch_m = 0.5e-3;       // radial growth per turn
  double speed_m_s = 5e-3;       // along the path
  double max_radius_m = 3e-3;
  double drop_m = 0.5e-3;        // sinking that ends the search
};

class SpiralSearchLaw final : public TaskSpaceLaw {
 public:
  explicit SpiralSearchLaw(const SpiralSearchConfig& config);  // throws ConfigError
  void reset(const TaskState& first) override;
  const Vector6& step(const TaskState& s) noexcept override;
  const Vector6& sourceWrench() const override { return impedance_.sourceWrench(); }

  bool searching() const { return searching_; }
  double angle_rad() const { return theta_; }
  const Vector6& setPointOffset() const { return offset_; }  // x_d − x_reset in K

  bool aimsAtHole() const override { return cfg_.impedance.target == Aim::kHole; }

 private:
  SpiralSearchConfig cfg_;
  ImpedanceLaw impedance_;
  bool searching_ = true;
  double theta_ = 0.0;
  Vector6 offset_ = Vector6::Zero();
};

// The law's parameters (rows and reader over `c`), for a law that extends it.
const ParamRows<SpiralSearchConfig>& spiralSearchParamRows();
SpiralSearchConfig spiralSearchConfigFrom(const Params& p, SpiralSearchConfig c);

}  // namespace fitbench::controllers
