// Factories of the built-in controllers (registered by registry.cpp).
#pragma once

#include "fitbench/controllers/controller.h"

namespace fitbench::controllers::builtin {

ControllerInfo gravityCompensationInfo();
ControllerInfo jointPdHoldInfo();
std::vector<ControllerInfo> zeroWrenchInfos();  // pd_l, pd_h, cwdob, dwdob

// Shared validation helpers for factories.
Vector7 vector7(const Params& p, const std::string& key, const Vector7& fallback, bool non_negative);

}  // namespace fitbench::controllers::builtin
