// The mating-pair type: each family says what it is and does, from its own
// definition (ISO 286 fit, ISO 261 thread, connector specification).
#include <gtest/gtest.h>

#include "fitbench/common/input_error.h"
#include "fitbench/meshes/iso286.h"
#include "fitbench/meshes/part.h"
#include "fitbench/scenes/mating_pair.h"

namespace fitbench::scenes {
namespace {

TEST(MatingPair, TheGradedPegIsItsIso286Pair) {
  meshes::PartPairSpec spec;
  spec.fit = "H7/g6";
  spec.nominal_mm = 10;
  const auto pair = makeMatingPair(spec);
  EXPECT_EQ(pair->family(), "peg");
  EXPECT_TRUE(pair->gradedByFit());
  EXPECT_FALSE(pair->driven());
  EXPECT_EQ(pair->fitName(), "H7/g6");
  EXPECT_EQ(pair->nominal_mm(), 10);
  EXPECT_EQ(pair->realizationName(), "mid");
  const MatingParts p = pair->build();
  const meshes::PartPair ref = meshes::makePartPair(spec);
  EXPECT_EQ(p.geometry.radial_clearance_m, ref.radial_clearance_m);
  EXPECT_EQ(p.geometry.hole_geometry.depth_m, spec.hole_depth_m);
  // A solid cylinder: I_axial = m a^2 / 2, I_transverse = m (3 a^2 + L^2) / 12.
  const double m = 0.1, a = p.geometry.peg_geometry.size_m / 2, L = p.geometry.peg_geometry.length_m;
  const Matrix3 I = pair->inertia(p, m);
  EXPECT_NEAR(I(2, 2), m * a * a / 2, 1e-15);
  EXPECT_NEAR(I(0, 0), m * (3 * a * a + L * L) / 12, 1e-15);
  EXPECT_THROW(makeMatingPair(meshes::PartPairSpec{meshes::PairShape::kRound, "Q7/h6"}), InputError);
}

// ISO 261: M6 coarse has a 1 mm pitch; the screw is driven by turns and does
// not slide in while it is seated.
TEST(MatingPair, AScrewIsDrivenAtItsThreadsPitch) {
  const auto pair = makeMatingPair({}, "", "M6");
  EXPECT_EQ(pair->family(), "screw");
  EXPECT_TRUE(pair->driven());
  EXPECT_FALSE(pair->slidesWhenSeated());
  EXPECT_FALSE(pair->gradedByFit());
  EXPECT_DOUBLE_EQ(pair->pitch_m(), 1e-3);
  EXPECT_EQ(pair->fitName(), "M6");
  EXPECT_EQ(pair->nominal_mm(), 6);
  EXPECT_EQ(pair->partName(), "screw");
  EXPECT_EQ(pair->holderName(), "nut");
}

// The RJ45 plug latches and the USB-A plug does not; without its catch the
// RJ45 pair has no latch either.
TEST(MatingPair, ConnectorsCarryTheirLatchAndInsertionForceSpec) {
  const auto rj45 = makeMatingPair({}, "rj45"), usb = makeMatingPair({}, "usb_a"),
             no_catch = makeMatingPair({}, "rj45", "", false);
  EXPECT_EQ(rj45->family(), "connector");
  EXPECT_NE(rj45->makeLatch(0.3), nullptr);
  EXPECT_EQ(usb->makeLatch(0.3), nullptr);
  EXPECT_EQ(no_catch->makeLatch(0.3), nullptr);
  EXPECT_GT(rj45->maxInsertionForce_N(), 0);
  EXPECT_EQ(rj45->nominal_mm(), 0);
  EXPECT_EQ(rj45->realizationName(), "nominal");
  // A box of the plug's bounds: I_xx = m (dy^2 + dz^2) / 12.
  const MatingParts p = rj45->build();
  const Vector3 d = p.part->bounds().sizes();
  EXPECT_NEAR(rj45->inertia(p, 0.02)(0, 0), 0.02 * (d.y() * d.y() + d.z() * d.z()) / 12, 1e-15);
  EXPECT_THROW(makeMatingPair({}, "rj45", "M6"), InputError);
  EXPECT_THROW(makeMatingPair({}, "hdmi"), InputError);
}

}  // namespace
}  // namespace fitbench::scenes
