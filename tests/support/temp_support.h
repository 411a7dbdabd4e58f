// A temporary directory that belongs to the running test alone. CTest runs each
// test in its own process, two at a time: a directory shared by tests races
// (one test rewrites a file while another reads it).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fitbench::testing {

// TMP/fitbench_tests/SUITE.TEST, created if missing.
inline std::filesystem::path testTempDir() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string leaf = t ? std::string(t->test_suite_name()) + "." + t->name() : "outside_a_test";
  for (char& c : leaf)
    if (c == '/' || c == ' ' || c == '"') c = '_';
  const std::filesystem::path d = std::filesystem::temp_directory_path() / "fitbench_tests" / leaf;
  std::filesystem::create_directories(d);
  return d;
}

// NAME in the test's own temporary directory, with any old file or directory removed.
inline std::filesystem::path freshTempPath(const std::string& name) {
  const std::filesystem::path p = testTempDir() / name;
  std::filesystem::remove_all(p);
  return p;
}

}  // namespace fitbench::testing
