// Shared by the bench tests: a fresh path in a test's own temporary directory,
// and run options without progress lines.
#pragma once

#include <filesystem>
#include <string>

#include "fitbench/bench/runner.h"

namespace fitbench::testing {

// DIR/NAME under the system's temporary directory, with any old file removed.
inline std::filesystem::path freshTempPath(const std::string& dir, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / dir;
  std::filesystem::create_directories(d);
  std::filesystem::remove(d / name);
  return d / name;
}

inline bench::RunOptions quietRun(int jobs = 2) {
  bench::RunOptions o;
  o.progress = false;
  o.jobs = jobs;
  return o;
}

}  // namespace fitbench::testing
