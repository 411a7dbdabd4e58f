// The fitbench executable: the command line with the built-in controllers.
#include "fitbench/bench/main.h"

FITBENCH_MAIN()
