// The one reader of fitbench's YAML inputs, scene files and suites alike: it
// loads a file (syntax errors at FILE:LINE, duplicated keys refused), checks keys
// against the known ones, and reads typed fields, numbers against a range table
// (common/ranges.h). Every error reads "FILE:LINE: FIELD: what" (or names the
// `--set` override the node came from) and is thrown as the caller's error type,
// which derives from InputError. Needs yaml-cpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "fitbench/common/ranges.h"

namespace fitbench::scenes {

struct SceneOverride;

class YamlReader {
 public:
  // Throws the caller's error type with the message (a SceneError, a SuiteError).
  using Raise = void (*)(const std::string& message);

  // `table`: the ranges of the fields read by key (number(map, prefix, key, ...));
  // `overrides`: the `--set` overrides applied to the tree, named by errors about
  // the nodes they made.
  YamlReader(std::string file, Raise raise, const std::vector<Range>* table = nullptr,
             const std::vector<SceneOverride>* overrides = nullptr);

  // The file's tree: an error for a missing file, a syntax error (at its line),
  // a duplicated key at any depth. An empty file is an empty mapping.
  YAML::Node load() const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& what) const;
  [[noreturn]] void fail(const std::string& what) const;  // about the file as a whole
  const std::string& file() const { return file_; }

  // map[key], or an undefined node when the map or the key is absent (never inserts).
  static YAML::Node child(const YAML::Node& map, const std::string& key);
  // Every key of `map` is one of `keys` (an absent or null map passes).
  void known(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& keys) const;

  // One node: a finite number; the same within `range`; a string scalar; a
  // boolean; a seed (0 to 2^64 − 1, exact).
  double number(const YAML::Node& n, const std::string& field) const;
  double number(const YAML::Node& n, const std::string& field, const Range& range) const;
  std::string text(const YAML::Node& n, const std::string& field) const;
  bool flag(const YAML::Node& n, const std::string& field) const;
  std::uint64_t seed(const YAML::Node& n, const std::string& field) const;

  // map[key] or `def` when absent; numbers are checked against the table's row
  // PREFIX.KEY (std::logic_error if the table has none).
  double number(const YAML::Node& map, const std::string& prefix, const std::string& key, double def) const;
  int integer(const YAML::Node& map, const std::string& prefix, const std::string& key, int def) const;
  std::uint64_t seed(const YAML::Node& map, const std::string& prefix, const std::string& key,
                     std::uint64_t def) const;
  Eigen::VectorXd vec(const YAML::Node& map, const std::string& prefix, const std::string& key,
                      const Eigen::VectorXd& def) const;
  bool flag(const YAML::Node& map, const std::string& prefix, const std::string& key, bool def) const;
  std::string text(const YAML::Node& map, const std::string& prefix, const std::string& key,
                   const std::string& def) const;

 private:
  [[noreturn]] void raise(const std::string& message) const;  // the caller's error type, else InputError
  const Range& rangeOf(const std::string& field) const;
  std::string file_;
  Raise raise_;
  const std::vector<Range>* table_;
  const std::vector<SceneOverride>* overrides_;
};

}  // namespace fitbench::scenes
