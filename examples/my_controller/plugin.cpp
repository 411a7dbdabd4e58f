// The example controller as a plugin of the installed fitbench:
//   fitbench --plugin build/libmy_plugin.so run my_suite.yaml
#include <fitbench/controllers/plugin.h>

#include "my_controller.h"

FITBENCH_PLUGIN(my::registerControllers)
