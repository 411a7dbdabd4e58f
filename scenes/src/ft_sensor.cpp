#include "fitbench/scenes/ft_sensor.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <cmath>

#include "bullet_convert.h"
#include "contact_points.h"
#include "fitbench/scenes/force_elements.h"
#include "fitbench/common/input_error.h"

namespace fitbench::scenes {

FtSensor::FtSensor(Arm& arm, const FtSensorConfig& config)
    : arm_(arm), config_(config), rng_(config.seed), X_CmS_(arm.X_CmL(arm.config().sensor_link)),
      bodies_(arm.toolBodies()), v_prev_(bodies_.size(), Vector3::Zero()), w_prev_(bodies_.size(), Vector3::Zero()),
      states_(bodies_.size()) {
  if (!(config.sample_rate_hz > 0.0)) throw InputError("ft_sensor.sample_rate_hz must be > 0");
  if (config.lowpass_cutoff_hz < 0.0) throw InputError("ft_sensor.lowpass_cutoff_hz must be >= 0");
  for (int i = 0; i < 6; ++i)
    if (config.noise_sigma(i) < 0.0 || config.resolution(i) < 0.0)
      throw InputError("ft_sensor.noise_sigma and ft_sensor.resolution must be >= 0");
  reset();
}

void FtSensor::reset() {
  rng_ = Rng(config_.seed);
  first_ = true;
  true_S_.setZero();
  filtered_S_.setZero();
  reading_S_.setZero();
  time_since_sample_s_ = 1e9;  // sample at the first substep
}

void FtSensor::beforeSubstep() {
  if (arm_.sensorSpring()) return;  // the reading is the element's deflection
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Arm::BodyState s = arm_.bodyState(bodies_[b]);
    v_prev_[b] = s.v_WCm_W;
    w_prev_[b] = s.w_WC_W;
  }
}

void FtSensor::afterSubstep(double dt) {
  if (const SpatialSpringElement* spring = arm_.sensorSpring()) {
    // Contacts for the diagnostics, K δ for the reading.
    contact_points_ = 0;
    const Isometry3 X_WS = spring->X_WA();
    Vector3 f = Vector3::Zero(), N = Vector3::Zero();
    for (BodyRef body : bodies_) f += contactWrench(body, dt, X_WS.translation(), N);
    contact_f_W_ = f;
    true_S_ = spring->elasticWrench();
  } else {
    newtonEuler(dt);
  }
  deviceModel(dt);
}

void FtSensor::newtonEuler(double dt) {
  // Newton–Euler of everything on the sensor's tool side (the sensed body, a
  // spindle rotor, a compliantly held part): the wrench through the sensor is what
  // the contacts, gravity and the bodies' accelerations leave; the spindle's motor
  // torque and the grasp's forces are internal.
  std::vector<Arm::BodyState>& states = states_;
  for (std::size_t b = 0; b < bodies_.size(); ++b) states[b] = arm_.bodyState(bodies_[b]);
  const Isometry3 X_WS = states[0].X_WCm * X_CmS_;  // bodies_[0] is the sensed body
  const Vector3 p_S = X_WS.translation();
  const Vector3 g = fromBt(arm_.physics().world().getGravity());
  Vector3 F = Vector3::Zero(), N = Vector3::Zero(), f = Vector3::Zero();
  contact_points_ = 0;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyRef body = bodies_[b];
    const Arm::BodyState& s = states[b];
    const double m = arm_.bodyMass(body);
    const Matrix3 I_W = arm_.bodyInertiaW(body, s.X_WCm.linear());
    const Vector3 a = (s.v_WCm_W - v_prev_[b]) / dt;
    const Vector3 alpha = (s.w_WC_W - w_prev_[b]) / dt;
    const Vector3 p_C = s.X_WCm.translation();
    const Vector3 f_body = contactWrench(body, dt, p_S, N);
    f += f_body;
    F += f_body + m * (g - a);
    N += (p_C - p_S).cross(m * (g - a)) - (I_W * alpha + s.w_WC_W.cross(I_W * s.w_WC_W));
  }
  contact_f_W_ = f;

  // Explicit forces on the tool side: a test's push, a compliant element's on the part.
  for (const BodyForceElement* e : arm_.toolSideForces()) {
    const Vector3& fe = e->force_W();
    if (fe.squaredNorm() == 0.0) continue;
    F += fe;
    N += (e->point_W() - p_S).cross(fe);
  }
  const Matrix3 R_SW = X_WS.linear().transpose();
  true_S_ << R_SW * F, R_SW * N;
}

void FtSensor::deviceModel(double dt) {
  if (first_ || config_.lowpass_cutoff_hz <= 0.0) {
    filtered_S_ = true_S_;
  } else {
    const double alpha_lp = 1.0 - std::exp(-2.0 * M_PI * config_.lowpass_cutoff_hz * dt);
    filtered_S_ += alpha_lp * (true_S_ - filtered_S_);
  }
  first_ = false;
  time_since_sample_s_ += dt;
  if (time_since_sample_s_ + 1e-12 >= 1.0 / config_.sample_rate_hz) {
    time_since_sample_s_ = 0.0;
    for (int i = 0; i < 6; ++i) {
      double y = filtered_S_(i) + config_.bias(i);
      if (config_.noise_sigma(i) > 0.0) y += config_.noise_sigma(i) * rng_.normal();
      if (config_.resolution(i) > 0.0) y = config_.resolution(i) * std::round(y / config_.resolution(i));
      reading_S_(i) = y;
    }
  }
}

Vector3 FtSensor::contactWrench(BodyRef body, double dt, const Vector3& p_S, Vector3& moment_S) {
  // Contact impulses of this substep on the body's collider.
  Vector3 f = Vector3::Zero();
  const btCollisionObject* tool = arm_.collider(body);
  forEachContactOf(arm_.physics().dispatcher(), tool, [&](const btManifoldPoint& pt, bool tool_is_a) {
    Vector3 impulse = fromBt(pt.m_normalWorldOnB * pt.m_appliedImpulse +
                             pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                             pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2);
    if (!tool_is_a) impulse = -impulse;
    const Vector3 p = fromBt(tool_is_a ? pt.m_positionWorldOnA : pt.m_positionWorldOnB);
    if (pt.m_appliedImpulse != 0.0) ++contact_points_;
    f += impulse / dt;
    moment_S += (p - p_S).cross(impulse / dt);
  });
  return f;
}

Vector6 compensateToolGravity(const Vector6& reading_S, const Matrix3& R_BS, const Vector3& g_B, double mass_kg,
                              const Vector3& p_SoCm_S) {
  const Vector3 f_g_S = mass_kg * (R_BS.transpose() * g_B);
  Vector6 out = reading_S;
  out.head<3>() -= f_g_S;
  out.tail<3>() -= p_SoCm_S.cross(f_g_S);
  return out;
}

}  // namespace fitbench::scenes
