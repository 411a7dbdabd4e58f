// The arm's plan (internal to scenes/): its bodies read from the URDF once, in
// the trees the Arm builds (0: the arm; 1: the sensor's tool side when the sensor
// is compliant), each with its mass properties, joint and limits, before any
// Bullet object exists (Arm::buildMultibodies makes them).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "fitbench/scenes/arm.h"

namespace fitbench::scenes::detail {

struct MassProps {
  double m = 0.0;
  Vector3 c_L = Vector3::Zero();   // centre of mass in the link frame
  Matrix3 I_L = Matrix3::Zero();   // about the centre of mass, link-frame axes
};
// Two rigidly joined bodies as one.
MassProps combine(const MassProps& a, const MassProps& b);
// The COM frame on principal axes (right-handed) of a body's mass properties.
Isometry3 principalFrame(const MassProps& mp);
Vector3 principalInertia(const MassProps& mp, const Isometry3& X_L_Cm);
// Inertia about a point p in frame E's axes, of bodies given in world.
Matrix3 inertiaAbout(double m, const Vector3& c_W, const Matrix3& I_W, const Isometry3& X_WE);

struct ArmPlan {
  struct Entry {
    std::string name, joint_name;
    int tree = 0;
    bool fixed = false;
    Vector3 axis_L = Vector3::UnitZ();  // revolute axis in the link frame
    int parent = -1;                    // index of the parent body in its tree (-1: base)
    Isometry3 X_pCm_J;                  // joint frame in the parent's COM frame
    MassProps mp;
    // The URDF joint's limits, if it has them (effort; position for a revolute joint).
    bool has_limits = false, revolute = false;
    double effort = 0, lower = 0, upper = 0;
  };
  struct Build {
    int tree = 0, index = -1;  // index in the tree (-1: the fixed base of the arm)
    Isometry3 X_CmL;
  };
  std::array<std::vector<Entry>, 2> trees;
  std::map<std::string, Build> build;
  int flange_index = -1;                              // the flange-side body (compliant sensor)
  Isometry3 X_flangeCm_S = Isometry3::Identity();     // S on it at zero deflection
};

// Parses config.urdf_path; throws std::runtime_error naming the file and what is wrong.
ArmPlan planArm(const ArmConfig& config);

}  // namespace fitbench::scenes::detail
