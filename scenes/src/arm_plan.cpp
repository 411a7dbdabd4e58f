#include "arm_plan.h"
#include "fitbench/common/input_error.h"

#include <Eigen/Eigenvalues>
#include <functional>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace fitbench::scenes::detail {

namespace {

Isometry3 toIso(const urdf::Pose& p) {
  Isometry3 X = Isometry3::Identity();
  double qx, qy, qz, qw;
  p.rotation.getQuaternion(qx, qy, qz, qw);
  X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  X.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return X;
}

MassProps massOf(const urdf::Link& link) {
  MassProps mp;
  if (!link.inertial) return mp;
  const auto& in = *link.inertial;
  const Isometry3 X = toIso(in.origin);
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  mp.m = in.mass;
  mp.c_L = X.translation();
  mp.I_L = X.linear() * I * X.linear().transpose();
  return mp;
}

// Inertia of a point-mass-offset body about a new centre: parallel-axis theorem.
Matrix3 shiftedInertia(const MassProps& p, const Vector3& centre) {
  const Vector3 d = p.c_L - centre;
  Matrix3 I = p.I_L;
  I.noalias() += p.m * (d.dot(d) * Matrix3::Identity() - d * d.transpose());
  return I;
}

}  // namespace

MassProps combine(const MassProps& a, const MassProps& b) {
  MassProps r;
  r.m = a.m + b.m;
  if (r.m <= 0.0) return r;
  r.c_L = (a.m * a.c_L + b.m * b.c_L) / r.m;
  r.I_L = shiftedInertia(a, r.c_L) + shiftedInertia(b, r.c_L);
  return r;
}

Isometry3 principalFrame(const MassProps& mp) {
  Eigen::SelfAdjointEigenSolver<Matrix3> eig(mp.I_L);
  Matrix3 V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) *= -1.0;
  Isometry3 X_L_Cm = Isometry3::Identity();
  X_L_Cm.linear() = V;
  X_L_Cm.translation() = mp.c_L;
  return X_L_Cm;
}

Vector3 principalInertia(const MassProps& mp, const Isometry3& X_L_Cm) {
  const Matrix3 V = X_L_Cm.linear();
  return (V.transpose() * mp.I_L * V).diagonal();
}

Matrix3 inertiaAbout(double m, const Vector3& c_W, const Matrix3& I_W, const Isometry3& X_WE) {
  const Vector3 r = c_W - X_WE.translation();
  const Matrix3 I = I_W + m * (r.dot(r) * Matrix3::Identity() - r * r.transpose());
  return X_WE.linear().transpose() * I * X_WE.linear();
}

ArmPlan planArm(const ArmConfig& config) {
  const std::string& path = config.urdf_path;
  const ComplianceConfig& comp = config.compliance;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) throw std::runtime_error(path + ": cannot read or parse URDF");
  auto root = model->getRoot();
  if (!root) throw std::runtime_error(path + ": URDF has no root link");

  // Bodies of two trees: 0 the arm, 1 the sensor's tool side when the sensor is
  // compliant (its first body is the floating base). The part is a third body of
  // its own with a compliant grasp (built below from the payload).
  const bool split_sensor = comp.sensor.enabled;
  const bool own_part = comp.grasp.enabled;
  if (own_part && !(config.payload.mass_kg > 0.0))
    throw InputError("compliance.grasp: needs a grasped part (a payload with mass > 0)");
  using Entry = ArmPlan::Entry;
  using Build = ArmPlan::Build;
  ArmPlan plan;
  auto& trees = plan.trees;
  auto& build = plan.build;
  std::function<void(Entry)> addBody;
  build[root->name] = {0, -1, Isometry3::Identity()};  // base: COM frame = link frame
  const bool payload_on_sensor = config.payload.mass_kg > 0.0 && !config.spindle.enabled && !own_part;
  const bool payload_on_rotor = config.payload.mass_kg > 0.0 && config.spindle.enabled && !own_part;

  std::function<void(const urdf::LinkConstSharedPtr&)> visit = [&](const urdf::LinkConstSharedPtr& parent) {
    const Build parent_info = build.at(parent->name);
    for (const auto& child : parent->child_links) {
      const auto& joint = child->parent_joint;
      const Isometry3 X_pL_J = toIso(joint->parent_to_joint_origin_transform);
      MassProps mp = massOf(*child);
      if (child->name == config.sensor_link && payload_on_sensor) {
        MassProps pl{config.payload.mass_kg, config.payload.p_SoPcm_S, config.payload.I_Pcm_S};
        mp = combine(mp, pl);
      }
      const Isometry3 X_pCm_J = parent_info.X_CmL * X_pL_J;
      if (joint->type == urdf::Joint::FIXED && mp.m <= 0.0) {
        if (!child->child_links.empty())
          throw std::runtime_error(path + ": massless link '" + child->name + "' has children; give it a mass");
        build[child->name] = {parent_info.tree, parent_info.index, X_pCm_J};  // a frame on the parent body
        continue;
      }
      if (joint->type != urdf::Joint::FIXED && joint->type != urdf::Joint::REVOLUTE &&
          joint->type != urdf::Joint::CONTINUOUS)
        throw std::runtime_error(path + ": joint '" + joint->name + "' has an unsupported type");
      if (mp.m <= 0.0) throw std::runtime_error(path + ": link '" + child->name + "' needs a positive mass");
      Entry e{child->name, joint->name, parent_info.tree, joint->type == urdf::Joint::FIXED,
              Vector3(joint->axis.x, joint->axis.y, joint->axis.z).normalized(), parent_info.index, X_pCm_J, mp};
      if (joint->limits) {
        e.has_limits = true;
        e.revolute = joint->type == urdf::Joint::REVOLUTE;
        e.effort = joint->limits->effort;
        e.lower = joint->limits->lower;
        e.upper = joint->limits->upper;
      }
      if (child->name == config.sensor_link && split_sensor) {
        if (joint->type != urdf::Joint::FIXED)
          throw std::runtime_error(path + ": the sensor link '" + child->name + "' must be fixed to its parent");
        if (parent_info.index < 0) throw std::runtime_error(path + ": the sensor link must not be on the base");
        plan.X_flangeCm_S = X_pCm_J;  // S on the flange-side body at zero deflection
        plan.flange_index = parent_info.index;
        e.tree = 1;
        e.parent = -1;
      }
      addBody(std::move(e));
      visit(child);
    }
  };
  // Principal axes of the inertia become the body's COM frame.
  addBody = [&](Entry e) {
    const Isometry3 X_L_Cm = principalFrame(e.mp);
    auto& tree = trees[e.tree];
    // Tree 1's first body is its base (index -1), the rest are links 0, 1, ...
    const int index = e.tree == 1 ? static_cast<int>(tree.size()) - 1 : static_cast<int>(tree.size());
    build[e.name] = {e.tree, index, X_L_Cm.inverse()};
    tree.push_back(std::move(e));
  };
  visit(root);
  if (!build.count(config.sensor_link) || !build.count(config.tool_link))
    throw std::runtime_error(path + ": sensor link '" + config.sensor_link + "' or tool link '" + config.tool_link +
                             "' not found");
  const Build sensor_build = build.at(config.sensor_link);
  if (sensor_build.tree == 0 && sensor_build.index < 0)
    throw std::runtime_error(path + ": the sensor link must not be the base");
  if (config.spindle.enabled) {
    // The spindle rotor: a cylinder below the axis frame A (bit and chuck), with
    // the payload, on a revolute joint about A's z.
    const SpindleConfig& sp = config.spindle;
    if (!(sp.rotor_mass_kg > 0.0) || !(sp.rotor_radius_m > 0.0) || !(sp.rotor_length_m > 0.0))
      throw InputError("spindle: rotor_mass_kg, rotor_radius_m and rotor_length_m must be > 0");
    if (build.count(kSpindleLink))
      throw std::runtime_error(path + ": a link is named '" + kSpindleLink + "', the spindle's name");
    const double m = sp.rotor_mass_kg, r = sp.rotor_radius_m, l = sp.rotor_length_m;
    if (!(sp.reflected_inertia_kg_m2 >= 0.0))
      throw InputError("spindle: reflected_inertia_kg_m2 must be >= 0");
    MassProps rotor{m, Vector3(0, 0, -l / 2),
                    Vector3(m * (3 * r * r + l * l) / 12, m * (3 * r * r + l * l) / 12,
                            m * r * r / 2 + sp.reflected_inertia_kg_m2)
                        .asDiagonal()};
    if (payload_on_rotor) {  // payload given in S: into A
      const Isometry3 X_AS = sp.X_SA.inverse();
      rotor = combine(rotor, {config.payload.mass_kg, X_AS * config.payload.p_SoPcm_S,
                              X_AS.linear() * config.payload.I_Pcm_S * X_AS.linear().transpose()});
    }
    addBody({kSpindleLink, "spindle_joint", sensor_build.tree, false, Vector3::UnitZ(), sensor_build.index,
             sensor_build.X_CmL * sp.X_SA, rotor});
  }
  if (build.count(kPartLink)) throw std::runtime_error(path + ": a link is named '" + kPartLink + "', the part's name");

  return plan;
}

}  // namespace fitbench::scenes::detail
