// Shared by the bench tests: run options without progress lines.
#pragma once

#include "fitbench/bench/runner.h"

namespace fitbench::testing {

inline bench::RunOptions quietRun(int jobs = 2) {
  bench::RunOptions o;
  o.progress = false;
  o.jobs = jobs;
  return o;
}

}  // namespace fitbench::testing
