// Shared by the libFuzzer targets (tools/fuzz.sh): the input as text, and the
// one rule every target checks — bad input ends in the documented error type
// with a message (InputError for fitbench's own parsers), never in a crash, a
// hang or another exception type. Anything else aborts (an escaping exception
// terminates) and libFuzzer reports it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace fitbench::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The input in a file of its own (parsers that read paths), in a directory that
// also holds the shipped robot (scene files name it relative to themselves).
inline std::string file(const std::string& contents, const char* suffix) {
  static const std::string dir = [] {
    const std::string d = "/tmp/fitbench_fuzz_" + std::to_string(getpid());
    std::filesystem::create_directories(d);
    std::error_code ec;
    std::filesystem::create_directory_symlink(std::string(FITBENCH_DATA_DIR) + "/scenes/robots", d + "/robots", ec);
    return d;
  }();
  const std::string path = dir + "/input" + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(contents.data(), 1, contents.size(), f);
  std::fclose(f);
  return path;
}

template <class Error, class F>
void expectCleanError(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) std::abort();  // an error must say what is wrong
  }
}

}  // namespace fitbench::fuzz
