// Controller configuration as named values: numbers (scalars or vectors) and
// strings. Controllers read and validate them once, at configure time; every
// error names the field. No YAML here: scenes and the CLI fill a Params.
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fitbench/common/input_error.h"

namespace fitbench::controllers {

// A controller's name or parameter a user gave that it refuses.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

class Params {
 public:
  void set(const std::string& key, std::vector<double> values) { numbers_[key] = std::move(values); }
  void set(const std::string& key, double value) { numbers_[key] = {value}; }
  void setString(const std::string& key, std::string value) { strings_[key] = std::move(value); }

  bool has(const std::string& key) const { return numbers_.count(key) || strings_.count(key); }
  std::set<std::string> keys() const;

  // Each getter returns `fallback` when the key is absent and throws ConfigError
  // naming the key when the value is malformed (wrong size, NaN, infinite).
  double scalar(const std::string& key, double fallback) const;
  std::vector<double> vector(const std::string& key, const std::vector<double>& fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;

  const std::map<std::string, std::vector<double>>& numbers() const { return numbers_; }
  const std::map<std::string, std::string>& strings() const { return strings_; }

  // Throws if a key is present that is not in `known` (a typo must not pass).
  void rejectUnknown(const std::set<std::string>& known, const std::string& owner) const;

 private:
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::string> strings_;
};

}  // namespace fitbench::controllers
