// Robot descriptions: the input as URDF text for the controllers' robot model.
#include "fitbench/controllers/robot_model.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml = fitbench::fuzz::text(data, size);
  fitbench::fuzz::expectCleanError<std::exception>([&] { fitbench::controllers::RobotModel::fromUrdfString(xml); });
  return 0;
}
