// fitbench's command line with the example controller registered:
//   ./my_fitbench controllers            lists ramped_feed next to the zoo
//   ./my_fitbench run my_suite.yaml      ranks it against the zoo
#include <fitbench/bench/main.h>

#include "my_controller.h"

int main(int argc, char** argv) {
  my::registerControllers(fitbench::controllers::ControllerRegistry::instance());
  return fitbench::cli::runMain(argc, argv);
}
