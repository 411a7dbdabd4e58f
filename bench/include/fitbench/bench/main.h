// fitbench's command-line entry point, for programs of one's own: register the
// controllers (ControllerRegistry::instance().add, controllers/controller.h),
// then hand over to the CLI, so that `./my_fitbench run my_suite.yaml` runs them
// next to the zoo (docs/controllers.md, "Adding a controller"):
//
//   int main(int argc, char** argv) {
//     my::registerControllers(fitbench::controllers::ControllerRegistry::instance());
//     return fitbench::cli::runMain(argc, argv);
//   }
//
// or, with registration by static initializers, FITBENCH_MAIN() alone (the idiom
// of BENCHMARK_MAIN).
#pragma once

#include "fitbench/scenes/scene_file.h"

namespace fitbench::cli {

// The `fitbench` command line: argv as the fitbench executable takes it.
int main(int argc, char** argv);

// main() with the installed package's data directory as the hint: the CMake
// package (find_package(fitbench)) defines FITBENCH_PACKAGE_DATA_DIR for its
// consumers, so their programs find scenes and suites under its prefix.
inline int runMain(int argc, char** argv) {
#ifdef FITBENCH_PACKAGE_DATA_DIR
  scenes::setDataDirectoryHint(FITBENCH_PACKAGE_DATA_DIR);
#endif
  return main(argc, argv);
}

}  // namespace fitbench::cli

#define FITBENCH_MAIN() \
  int main(int argc, char** argv) { return ::fitbench::cli::runMain(argc, argv); }
