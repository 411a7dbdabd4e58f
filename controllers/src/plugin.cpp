#include "fitbench/controllers/plugin.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "builtin.h"

namespace fitbench::controllers {

namespace fs = std::filesystem;

namespace {

std::vector<LoadedPlugin>& plugins() {
  static std::vector<LoadedPlugin> p;
  return p;
}

}  // namespace

const std::vector<LoadedPlugin>& loadedPlugins() { return plugins(); }

const LoadedPlugin& loadPlugin(const std::string& path) {
  const std::string what = "plugin '" + path + "'";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(what + ": no such file");
  const std::string abs = fs::canonical(path, ec).string();
  for (const auto& p : plugins())
    if (p.path == abs) return p;
  void* handle = dlopen(abs.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    throw InputError(what + ": cannot load: " + (e ? e : "unknown error") +
                     " (a plugin links fitbench::plugin and is loaded by the fitbench executable, which provides "
                     "the controllers' symbols)");
  }
  using AbiFn = const char* (*)();
  using RegisterFn = void (*)(ControllerRegistry&);
  auto abi = reinterpret_cast<AbiFn>(dlsym(handle, "fitbench_plugin_abi"));
  auto reg_fn = reinterpret_cast<RegisterFn>(dlsym(handle, "fitbench_plugin_register"));
  if (!abi || !reg_fn) {
    dlclose(handle);
    throw InputError(what + ": not a fitbench plugin (no FITBENCH_PLUGIN(...) declaration, plugin.h)");
  }
  const std::string theirs = abi(), ours = plugin_detail::abiTag();
  if (theirs != ours) {
    dlclose(handle);
    throw InputError(what + ": built against another fitbench ABI (plugin: " + theirs + "; this fitbench: " + ours +
                     "); rebuild it against the installed package");
  }
  ControllerRegistry& registry = ControllerRegistry::instance();
  LoadedPlugin loaded{abs, "plugin:" + fs::path(abs).stem().string() + ":" + builtin::fileHash(abs), {}};
  const std::vector<std::string> before = registry.names();
  registry.addition_identity_ = loaded.identity;
  try {
    reg_fn(registry);
  } catch (const std::exception& e) {
    registry.addition_identity_.clear();
    throw InputError(what + ": its registration failed: " + e.what());
  }
  registry.addition_identity_.clear();
  for (const auto& n : registry.names())
    if (std::find(before.begin(), before.end(), n) == before.end()) loaded.controllers.push_back(n);
  if (loaded.controllers.empty()) throw InputError(what + ": registered no controller");
  // The handle stays open: the registry holds the plugin's code until exit.
  plugins().push_back(std::move(loaded));
  return plugins().back();
}

void loadPluginsFromEnvironment() {
  const char* env = std::getenv("FITBENCH_PLUGIN_PATH");
  if (!env) return;
  const std::string list = env;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(':', start), list.size());
    const std::string item = list.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(item, ec)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(item, ec))
        if (e.path().extension() == ".so") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) loadPlugin(f);
    } else {
      try {
        loadPlugin(item);
      } catch (const InputError& e) {
        throw InputError(std::string("FITBENCH_PLUGIN_PATH: ") + e.what());
      }
    }
  }
}

}  // namespace fitbench::controllers
