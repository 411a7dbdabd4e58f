#include "fitbench/scenes/peg_in_hole.h"

#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <cmath>
#include <stdexcept>

#include "bullet_convert.h"
#include "contact_points.h"
#include "part_assets.h"
#include "fitbench/scenes/ik.h"
#include "fitbench/scenes/force_elements.h"
#include "fitbench/common/input_error.h"
#include "fitbench/common/random.h"

namespace fitbench::scenes {

Isometry3 estimateHolePose(const Isometry3& X_WH, const LocalizationConfig& loc) {
  Rng rng(Rng(loc.seed ^ 0x10CA11CA710ULL).next());  // its own stream of the seed
  const double dx = loc.position_sigma_m * rng.normal(), dy = loc.position_sigma_m * rng.normal();
  const double ax = loc.tilt_sigma_rad * rng.normal(), ay = loc.tilt_sigma_rad * rng.normal();
  Isometry3 X = X_WH;
  X.translation() = X_WH * Vector3(dx, dy, 0);
  X.linear() = X_WH.linear() *
               (Eigen::AngleAxisd(ax, Vector3::UnitX()) * Eigen::AngleAxisd(ay, Vector3::UnitY())).toRotationMatrix();
  return X;
}

namespace {
// A pair's summary without its meshes (those are the shared parts).
meshes::PartPair summaryOf(const meshes::PartPair& p) {
  meshes::PartPair s;
  s.spec = p.spec;
  s.fit = p.fit;
  s.peg_geometry = p.peg_geometry;
  s.hole_geometry = p.hole_geometry;
  s.radial_clearance_m = p.radial_clearance_m;
  return s;
}
}  // namespace

PegInHoleScene::PegInHoleScene(const PegInHoleConfig& config) : config_(config) {
  if (!std::isfinite(config.approach_m) || config.approach_m <= -config.parts.hole_depth_m)
    throw InputError("approach_m must be above the floor of the hole (> -hole_depth_m)");
  if (!(config.peg_density_kg_m3 > 0.0)) throw InputError("peg_density_kg_m3 must be > 0");
  if (config.penetration_every < 1) throw InputError("penetration_every must be >= 1");
  pair_ = makeMatingPair(config.parts, config.connector, config.thread, config.latch);
  if (config.drive.enabled) {
    if (!pair_->driven() || !config.sim.arm.spindle.enabled)
      throw InputError("drive needs parts.thread and an enabled spindle");
    if (!(config.drive.turns > 0) || !std::isfinite(config.drive.rate_rad_s) || config.drive.rate_rad_s == 0 ||
        !(config.drive.torque_limit_Nm > 0))
      throw InputError("drive: turns and torque_limit_Nm must be > 0, rate_rad_s non-zero");
  }
  // Meshes, mass properties and samples: the same for every episode with these
  // parts, so built once per process (part_assets.h).
  assets_ = detail::partAssets(config, *pair_, !config.share_part_assets);
  const MatingParts& built = assets_->built;
  max_insertion_force_N_ = pair_->maxInsertionForce_N();
  latch_ = pair_->makeLatch(config.contact.friction);

  // Part mass properties: volume and centroid from its mesh (error below 1e-6
  // relative), the inertia the pair gives for that mass.
  peg_mass_ = config.peg_density_kg_m3 * assets_->part_volume_m3;
  const Vector3 com_P = assets_->part_centroid_P;
  const Matrix3 I_P = pair_->inertia(built, peg_mass_);
  peg_ = built.part;
  block_ = built.holder;
  parts_ = summaryOf(built.geometry);
  const double L = parts_.peg_geometry.length_m;

  // Grasp: top of the peg at the TCP, peg axis along the tool's z.
  Isometry3 X_TP = Isometry3::Identity();
  X_TP.linear() = Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix();
  X_TP.translation() = Vector3(0, 0, L);
  const auto model_ptr =
      detail::cachedRobotModel(config.sim.arm.urdf_path, config.sim.arm.sensor_link, config.sim.arm.tool_link);
  const controllers::RobotModel& model = *model_ptr;
  auto data = model.createData();
  model.compute(config.q_seed, Vector7::Zero(), *data, controllers::RobotModel::kPoses);
  const Isometry3 X_ST = data->X_BS.inverse() * data->X_BT;
  X_SP_ = X_ST * X_TP;

  SimulationConfig sc = config.sim;
  // A spindle turns the part about the tool's z at the TCP: the screw's axis.
  if (sc.arm.spindle.enabled) sc.arm.spindle.X_SA = X_ST;
  sc.arm.X_SP = X_SP_;
  sc.arm.payload.mass_kg = peg_mass_;
  sc.arm.payload.p_SoPcm_S = X_SP_ * com_P;
  sc.arm.payload.I_Pcm_S = X_SP_.linear() * I_P * X_SP_.linear().transpose();

  // Initial pose: tip above the entry, offset and tilted about the tip.
  Isometry3 X_WP0 = Isometry3::Identity();
  X_WP0.linear() = (Eigen::AngleAxisd(config.misalign_rad.x(), Vector3::UnitX()) *
                    Eigen::AngleAxisd(config.misalign_rad.y(), Vector3::UnitY()))
                       .toRotationMatrix() *
                   config.X_WH.linear() * Eigen::AngleAxisd(config.yaw_rad, Vector3::UnitZ()).toRotationMatrix();
  X_WP0.translation() = config.X_WH * Vector3(config.offset_m.x(), config.offset_m.y(), config.approach_m);
  const Isometry3 X_BT0 = sc.arm.X_WB.inverse() * X_WP0 * X_TP.inverse();
  // The goal as the cell localized it: the part coaxial with the estimated hole,
  // its tip at the entry, turned as it starts.
  const Isometry3 X_WH_est = estimateHolePose(config.X_WH, config.localization);
  Isometry3 X_WP_goal = X_WH_est;
  X_WP_goal.linear() = X_WH_est.linear() * Eigen::AngleAxisd(config.yaw_rad, Vector3::UnitZ()).toRotationMatrix();
  sc.has_hole_estimate = true;
  sc.X_BT_hole_est = sc.arm.X_WB.inverse() * X_WP_goal * X_TP.inverse();
  sc.arm.q0_rad = solveIk(model, X_BT0, config.q_seed);
  for (int j = 0; j < 7; ++j)
    for (int k = 0; k < std::abs(config.q0_ulp(j)); ++k)
      sc.arm.q0_rad(j) = std::nextafter(sc.arm.q0_rad(j), config.q0_ulp(j) > 0 ? HUGE_VAL : -HUGE_VAL);

  sim_ = std::make_unique<Simulation>(sc);
  // The part's frame on the link that carries it: its own body, the spindle rotor
  // (A = T) or the sensor link.
  part_link_ = sim_->arm().partLink();
  X_LP_ = part_link_ == kPartLink ? Isometry3::Identity() : sc.arm.spindle.enabled ? X_TP : X_SP_;
  sim_->arm().attachGradedPart(peg_, X_SP_, config.contact, assets_->part_contact);
  if (latch_) sim_->arm().addElement(std::make_unique<LatchElement>(sim_->arm(), *latch_, config.X_WH, part_link_, X_LP_));
  block_shape_ = std::make_unique<GradedPartShape>(block_, Isometry3::Identity(), config.contact, assets_->holder_contact);
  block_object_ = std::make_unique<btCollisionObject>();
  block_object_->setCollisionShape(block_shape_.get());
  block_object_->setWorldTransform(toBt(config.X_WH));
  sim_->world().world().addCollisionObject(block_object_.get(), kGroupPart, kGroupPart);

  updateState(true);
}

PegInHoleScene::~PegInHoleScene() {
  if (sim_ && block_object_) sim_->world().world().removeCollisionObject(block_object_.get());
}

Isometry3 PegInHoleScene::X_WP() const { return sim_->arm().linkPose(part_link_) * X_LP_; }
Isometry3 PegInHoleScene::X_HP() const { return config_.X_WH.inverse() * X_WP(); }

void PegInHoleScene::contacts(std::vector<ContactSample>& out) const {
  out.clear();
  Arm& arm = sim_->arm();
  const btCollisionObject* part = arm.collider(arm.partBody());
  const double dt = config_.sim.loop.period_s / config_.sim.loop.substeps;
  forEachContactOf(arm.physics().dispatcher(), part, [&](const btManifoldPoint& pt, bool part_is_a) {
    if (!(pt.m_appliedImpulse > 0)) return;
    const Vector3 n = fromBt(pt.m_normalWorldOnB) * (part_is_a ? 1.0 : -1.0);  // onto the part
    out.push_back({fromBt(part_is_a ? pt.m_positionWorldOnA : pt.m_positionWorldOnB), n, pt.m_appliedImpulse / dt});
  });
}

double PegInHoleScene::measurePenetration() const {
  const Isometry3 X_HP_now = X_HP();
  double d_min = 0.0;
  // Each part's probe samples in the other's distance. Only samples that may lie
  // inside the other part are evaluated: not those outside its bounding box (most
  // of the peg is above the block early in an episode), nor those in a group of
  // the tree that cannot reach its material (Part::mayBeInside), which leaves the
  // minimum as it is.
  auto probe = [&d_min](const SampleTree& tree, const Isometry3& X_MS, const meshes::Part& mate) {
    const Eigen::AlignedBox3d mate_box = mate.bounds();
    const Isometry3 X_SM = X_MS.inverse();
    Eigen::AlignedBox3d box_S;  // the mate's box in the samples' frame (a superset)
    for (int c = 0; c < 8; ++c) box_S.extend(X_SM * mate_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    box_S.min().array() -= 1e-9;
    box_S.max().array() += 1e-9;
    tree.forEachIn(
        box_S, [&](const Vector3& centre, double radius) { return mate.mayBeInside(X_MS * centre, radius); },
        [&](int i) {
          const Vector3 p = X_MS * tree.samples()[i];
          if (mate_box.contains(p) && mate.mayBeInside(p, 0)) d_min = std::min(d_min, mate.signedDistance(p));
        });
  };
  probe(*assets_->part_probe, X_HP_now, *block_);
  probe(*assets_->holder_probe, X_HP_now.inverse(), *peg_);
  return -d_min;
}

void PegInHoleScene::updateState(bool measure) {
  const Isometry3 X = X_HP();
  state_.depth_m = -X.translation().z();
  state_.lateral_m = std::hypot(X.translation().x(), X.translation().y());
  state_.tilt_rad = std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0));
  // Twist: the part's x axis projected on the hole's plane, unwrapped.
  const double yaw = std::atan2(X.linear()(1, 0), X.linear()(0, 0));
  if (yaw_started_) state_.twist_rad += std::remainder(yaw - yaw_prev_, 2 * M_PI);
  yaw_prev_ = yaw;
  yaw_started_ = true;
  state_.contacts = sim_->sensor().contactPointCount();
  state_.contact_force_W = sim_->sensor().contactForce_W();
  if (measure) {
    state_.penetration_m = measurePenetration();
    max_penetration_ = std::max(max_penetration_, state_.penetration_m);
  }
}

void LatchElement::update() {
  // The latch's force from the pose at the start of the substep (explicit: its
  // spring is soft). One body-state query gives both the part's pose and velocity.
  const Arm::BodyState b = arm().bodyState(body());
  const Isometry3 X_HP = X_WH_.inverse() * b.X_WCm * arm().X_CmL(part_link_) * X_LP_;
  const Matrix3 R_WH = X_WH_.linear();
  const LatchOutput& l = latch_.update(X_HP, R_WH.transpose() * b.v_WCm_W);
  set(R_WH * l.f_H, X_WH_ * l.p_H);
}

controllers::UpdateStatus PegInHoleScene::cycle(controllers::Controller& controller) {
  const auto status = sim_->cycle(controller);
  if (latch_) {
    state_.latch_deflection_m = latch_->output().deflection_m;
    state_.latched = latch_->output().latched;
  }
  updateState(sim_->cycles() % config_.penetration_every == 0);
  return status;
}

}  // namespace fitbench::scenes
