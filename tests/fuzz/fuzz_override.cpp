// `--set DOTTED.KEY=VALUE` overrides, applied to the shipped peg-in-hole scene.
#include "fitbench/scenes/scene_file.h"
#include "fitbench/common/input_error.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in = fitbench::fuzz::text(data, size);
  static const std::string scene = fitbench::scenes::scenePath("peg_in_hole");
  fitbench::fuzz::expectCleanError<fitbench::InputError>([&] {
    const auto o = fitbench::scenes::parseSceneOverride(in);
    fitbench::scenes::loadPegInHoleScene(scene, {o});
  });
  return 0;
}
