// ISO 286 limits and fits against the limit deviations published in
// ISO 286-2:2010 (tables of limit deviations for holes and shafts).
#include <gtest/gtest.h>

#include <cmath>

#include "fitbench/meshes/iso286.h"

namespace fitbench::meshes {
namespace {

struct Case {
  const char* cls;
  double size_mm;
  double lower_um, upper_um;
};

class PublishedDeviations : public ::testing::TestWithParam<Case> {};

TEST_P(PublishedDeviations, MatchIso286_2) {
  const Case c = GetParam();
  const Deviations d = limitDeviations(ToleranceClass::parse(c.cls), c.size_mm);
  EXPECT_DOUBLE_EQ(d.lower_um, c.lower_um) << c.cls << " at " << c.size_mm << " mm";
  EXPECT_DOUBLE_EQ(d.upper_um, c.upper_um) << c.cls << " at " << c.size_mm << " mm";
}

INSTANTIATE_TEST_SUITE_P(
    Shafts, PublishedDeviations,
    ::testing::Values(Case{"h6", 20, -13, 0}, Case{"g6", 20, -20, -7}, Case{"k6", 20, 2, 15}, Case{"p6", 20, 22, 35},
                      Case{"s6", 20, 35, 48}, Case{"f7", 20, -41, -20}, Case{"c11", 20, -240, -110},
                      Case{"js6", 20, -6.5, 6.5}, Case{"n6", 20, 15, 28}, Case{"m6", 20, 8, 21},
                      Case{"r6", 20, 28, 41}, Case{"u6", 20, 41, 54}, Case{"e8", 20, -73, -40},
                      Case{"d9", 20, -117, -65}, Case{"j6", 20, -4, 9},
                      // range boundaries: 18 belongs to 10-18, 30 to 18-30
                      Case{"k6", 18, 1, 12}, Case{"k6", 18.5, 2, 15}, Case{"g6", 30, -20, -7},
                      Case{"g6", 31, -25, -9}, Case{"s6", 50, 43, 59}, Case{"s6", 60, 53, 72},
                      Case{"r6", 70, 43, 62}, Case{"c11", 100, -390, -170}, Case{"h6", 400, -36, 0},
                      Case{"h6", 450, -40, 0}, Case{"h6", 1, -6, 0}));

INSTANTIATE_TEST_SUITE_P(
    Holes, PublishedDeviations,
    ::testing::Values(Case{"H7", 20, 0, 21}, Case{"H8", 20, 0, 33}, Case{"H11", 20, 0, 130}, Case{"G7", 20, 7, 28},
                      Case{"F8", 20, 20, 53}, Case{"JS7", 20, -10, 10}, Case{"K7", 20, -15, 6},
                      Case{"M7", 20, -21, 0}, Case{"N7", 20, -28, -7}, Case{"P7", 20, -35, -14},
                      Case{"S7", 20, -48, -27}, Case{"U7", 20, -54, -33}, Case{"J7", 20, -9, 12},
                      // the delta rule applies over 3 mm only
                      Case{"N7", 3, -14, -4}, Case{"N7", 4, -16, -4}, Case{"H7", 3, 0, 10}, Case{"H7", 3.5, 0, 12},
                      Case{"H7", 18, 0, 18}, Case{"H7", 18.01, 0, 21}, Case{"H7", 30, 0, 21},
                      Case{"H7", 30.001, 0, 25}, Case{"H7", 400, 0, 57}, Case{"H7", 450, 0, 63},
                      Case{"N9", 20, -52, 0}, Case{"M8", 20, -29, 4}));

TEST(Iso286, StandardToleranceGrades) {
  EXPECT_EQ(standardTolerance_um(1, 20), 1.5);
  EXPECT_EQ(standardTolerance_um(6, 20), 13);
  EXPECT_EQ(standardTolerance_um(7, 20), 21);
  EXPECT_EQ(standardTolerance_um(11, 20), 130);
  EXPECT_EQ(standardTolerance_um(16, 500), 4000);
  EXPECT_EQ(standardTolerance_um(7, 10), 15);
  EXPECT_EQ(standardTolerance_um(7, 10.5), 18);
  // Grades grow geometrically by ~1.6 per step from IT6 on (ISO 286-1, 5.2).
  for (double D : {2.0, 20.0, 200.0})
    for (int g = 6; g < 16; ++g) {
      const double r = standardTolerance_um(g + 1, D) / standardTolerance_um(g, D);
      EXPECT_GT(r, 1.35);
      EXPECT_LT(r, 1.8);
    }
}

struct FitCase {
  const char* designation;
  double min_um, max_um;
  FitKind kind;
};

class Fits : public ::testing::TestWithParam<FitCase> {};

TEST_P(Fits, ClearanceAndKindAt20mm) {
  const FitCase c = GetParam();
  const Fit f = evaluateFit(c.designation, 20);
  EXPECT_DOUBLE_EQ(f.min_clearance_um, c.min_um);
  EXPECT_DOUBLE_EQ(f.max_clearance_um, c.max_um);
  EXPECT_EQ(f.kind, c.kind);
}

INSTANTIATE_TEST_SUITE_P(
    Iso286, Fits,
    ::testing::Values(FitCase{"H7/h6", 0, 34, FitKind::kClearance}, FitCase{"H7/g6", 7, 41, FitKind::kClearance},
                      FitCase{"H7/k6", -15, 19, FitKind::kTransition},
                      FitCase{"H7/p6", -35, -1, FitKind::kInterference},
                      FitCase{"H7/s6", -48, -14, FitKind::kInterference},
                      FitCase{"H8/f7", 20, 74, FitKind::kClearance}, FitCase{"H11/c11", 110, 370, FitKind::kClearance},
                      FitCase{"G7/h6", 7, 41, FitKind::kClearance}));

TEST(Iso286, BadInputIsRejectedWithAMessage) {
  for (const char* bad : {"W7/h6", "H7/l6", "H7h6", "H7/", "/h6", "h7/H6", "H7/h6/g6", "H/h6", "H7/q6", "Hh7/h6", "H17/h6"}) {
    try {
      evaluateFit(bad, 20);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const FitError& e) {
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
  EXPECT_THROW(evaluateFit("H7/h6", 0.5), FitError);
  EXPECT_THROW(evaluateFit("H7/h6", 501), FitError);
  EXPECT_THROW(evaluateFit("H7/h6", std::nan("")), FitError);
  EXPECT_THROW(evaluateFit("H7/t6", 20), FitError);  // t starts over 24 mm
  EXPECT_NO_THROW(evaluateFit("H7/t6", 25));
  EXPECT_THROW(evaluateFit("H7/j9", 20), FitError);
}

}  // namespace
}  // namespace fitbench::meshes
