// A plugin that says it was built against another ABI: the loader must refuse it
// before calling its registration (which would fail the test if it ran).
#include <cstdlib>

namespace fitbench::controllers {
class ControllerRegistry;
}

extern "C" __attribute__((visibility("default"))) const char* fitbench_plugin_abi() {
  return "abi 0; Eigen 3.3.0 align 32/32; libstdc++ cxx11 1; sizes 1,2,3,4,5";
}
extern "C" __attribute__((visibility("default"))) void fitbench_plugin_register(
    fitbench::controllers::ControllerRegistry&) {
  std::abort();
}
