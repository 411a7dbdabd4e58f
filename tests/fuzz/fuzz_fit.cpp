// ISO 286 fit designations and sizes: "DESIGNATION NOMINAL_MM".
#include "fitbench/meshes/iso286.h"
#include "fitbench/common/input_error.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in = fitbench::fuzz::text(data, size);
  const auto space = in.find(' ');
  const std::string designation = in.substr(0, space);
  const double nominal = space == std::string::npos ? 20.0 : std::strtod(in.c_str() + space + 1, nullptr);
  fitbench::fuzz::expectCleanError<fitbench::InputError>([&] { fitbench::meshes::evaluateFit(designation, nominal); });
  return 0;
}
