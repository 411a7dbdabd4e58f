// The 1 kHz loop: sense -> controller update -> torque command, with a configurable
// number of physics substeps per control cycle and a transport delay of whole
// cycles (the drive's bus delay, compliance.h). The wall time of every controller
// update is measured with a monotonic clock.
#pragma once

#include <memory>
#include <vector>

#include "fitbench/controllers/controller.h"
#include "fitbench/controllers/robot_model.h"
#include "fitbench/scenes/arm.h"
#include "fitbench/scenes/ft_sensor.h"
#include "fitbench/scenes/physics_world.h"

namespace fitbench::scenes {

// Joint encoders: positions quantised to counts_per_rev (0: exact).
struct EncoderConfig {
  double counts_per_rev = 524288.0;  // 19-bit absolute encoders
};
double quantizeAngle(double q_rad, double counts_per_rev);

struct LoopConfig {
  double period_s = 1e-3;        // control period: 1 kHz
  int substeps = 2;              // physics steps per control cycle
  bool actuation_delay = false;  // true: the torque computed in cycle k acts in cycle k+1
  // With the drive on (arm.compliance.drive), its delay_cycles instead: the torque
  // of cycle k acts in cycle k + delay_cycles.
  int delayCycles(const DriveConfig& drive) const { return drive.enabled ? drive.delay_cycles : actuation_delay ? 1 : 0; }
};

struct SimulationConfig {
  ArmConfig arm;
  FtSensorConfig ft;
  EncoderConfig encoders;
  LoopConfig loop;
  SolverSettings solver;
  bool compensate_tool_gravity = true;
  bool payload_known = true;                 // the controller model includes the payload
  controllers::ModelError model_error;       // the controller model's deliberate error
};

class Simulation {
 public:
  explicit Simulation(const SimulationConfig& config);
  ~Simulation();

  PhysicsWorld& world() { return *world_; }
  Arm& arm() { return *arm_; }
  const Arm& arm() const { return *arm_; }
  FtSensor& sensor() { return *sensor_; }
  const SimulationConfig& config() const { return config_; }
  std::shared_ptr<const controllers::RobotModel> controllerModel() const { return model_; }

  // What the controller sees now: encoder positions and the compensated wrench.
  controllers::ControllerInput sense();
  // Resets the controller with the current input (call once before cycles).
  void start(controllers::Controller& controller);
  // One control cycle. A non-OK status from the controller is returned and no
  // torque from that cycle is applied (the previous command is held).
  controllers::UpdateStatus cycle(controllers::Controller& controller);
  // One physics substep with the current command (used by cycle()).
  void substep();
  // Open-loop drive for tests and scripted drivers: the command until changed.
  void setTorqueCommand(const Vector7& tau_Nm);

  double time_s() const { return t_s_; }
  long cycles() const { return cycles_; }
  const std::vector<float>& updateLatencies_us() const { return latencies_us_; }
  const Vector7& lastCommand() const { return tau_now_; }

 private:
  SimulationConfig config_;
  std::unique_ptr<PhysicsWorld> world_;
  std::unique_ptr<Arm> arm_;
  std::unique_ptr<FtSensor> sensor_;
  std::shared_ptr<const controllers::RobotModel> model_;
  std::unique_ptr<controllers::RobotModelData> sense_data_;
  Vector7 tau_now_ = Vector7::Zero();
  std::vector<Vector7> sent_;  // the last delay + 1 commands, a ring (no allocation per cycle)
  std::size_t sent_head_ = 0;
  double t_s_ = 0.0;
  long cycles_ = 0;
  std::vector<float> latencies_us_;
};

}  // namespace fitbench::scenes
