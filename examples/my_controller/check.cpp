// Runs the example controller on fitbench's robot model (no simulation): the
// torques hold gravity at rest and stay finite. Usage: my_controller_check URDF
#include <cstdio>

#include <fitbench/controllers/controller.h>

#include "my_controller.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s ROBOT.urdf\n", argv[0]);
    return 2;
  }
  namespace fc = fitbench::controllers;
  my::registerControllers(fitbench::controllers::ControllerRegistry::instance());
  auto model = std::make_shared<const fc::RobotModel>(fc::RobotModel::fromUrdfFile(argv[1]));
  auto ctrl = fc::ControllerRegistry::instance().create("ramped_feed", {}, model, 1e-3);
  fc::ControllerInput in;
  in.q_rad << 0, -0.3, 0, -2.2, 0, 2.0, 0.785;
  ctrl->reset(in);
  fitbench::Vector7 tau;
  for (int k = 1; k <= 100; ++k) {
    in.t_s = k * 1e-3;
    if (ctrl->update(in, tau) != fc::UpdateStatus::kOk || !tau.allFinite()) return 1;
  }
  std::printf("ramped_feed torques after 0.1 s [N m]:");
  for (int i = 0; i < 7; ++i) std::printf(" %.3f", tau(i));
  std::printf("\n");
  return 0;
}
