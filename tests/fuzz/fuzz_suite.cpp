// Suite files: the input as a whole suite YAML file (loaded and validated,
// nothing run).
#include "fitbench/bench/suite.h"
#include "fitbench/common/input_error.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fitbench::fuzz::file(fitbench::fuzz::text(data, size), ".yaml");
  fitbench::fuzz::expectCleanError<fitbench::InputError>([&] { fitbench::bench::loadSuite(path); });
  return 0;
}
