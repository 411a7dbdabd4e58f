// Scene files: the input as a whole scene YAML file.
#include "fitbench/scenes/scene_file.h"
#include "fitbench/common/input_error.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fitbench::fuzz::file(fitbench::fuzz::text(data, size), ".yaml");
  fitbench::fuzz::expectCleanError<fitbench::InputError>([&] { fitbench::scenes::loadPegInHoleScene(path); });
  return 0;
}
