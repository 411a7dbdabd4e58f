#include <algorithm>

#include "builtin.h"
#include "fitbench/common/text.h"

namespace fitbench::controllers {

ControllerRegistry::ControllerRegistry() {
  add(builtin::gravityCompensationInfo());
  add(builtin::jointPdHoldInfo());
  for (const auto& law : builtin::taskLawInfos()) add(taskSpaceControllerInfo(law));
  add(builtin::passivityControlInfo());
  add(builtin::scriptedInfo());
}

namespace builtin {

std::vector<TaskLawInfo> taskLawInfos() {
  std::vector<TaskLawInfo> laws = zeroWrenchLaws();
  for (auto* make : {&impedanceLaw, &admittanceLaw, &hybridLaw, &spiralSearchLaw}) laws.push_back(make());
  return laws;
}

}  // namespace builtin

ControllerRegistry& ControllerRegistry::instance() {
  static ControllerRegistry registry;
  return registry;
}

void ControllerRegistry::add(ControllerInfo info) {
  if (find(info.name)) throw ConfigError("controller '" + info.name + "' is already registered");
  if (!info.create) throw ConfigError("controller '" + info.name + "' has no factory");
  infos_.push_back(std::move(info));
}

const ControllerInfo* ControllerRegistry::find(const std::string& name) const {
  auto it = std::find_if(infos_.begin(), infos_.end(), [&](const ControllerInfo& i) { return i.name == name; });
  return it == infos_.end() ? nullptr : &*it;
}

std::vector<std::string> ControllerRegistry::names() const {
  std::vector<std::string> n;
  for (const auto& i : infos_) n.push_back(i.name);
  return n;
}

std::unique_ptr<Controller> ControllerRegistry::create(const std::string& name, const Params& params,
                                                       std::shared_ptr<const RobotModel> model,
                                                       double period_s) const {
  const ControllerInfo* info = find(name);
  if (!info) {
    throw ConfigError("unknown controller '" + name + "' (registered: " + joinComma(names()) + ")");
  }
  if (!model) throw ConfigError("controller '" + name + "': no robot model given");
  return info->create(params, std::move(model), period_s);
}

}  // namespace fitbench::controllers
