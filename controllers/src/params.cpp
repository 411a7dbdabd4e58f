#include "fitbench/controllers/params.h"
#include "fitbench/common/text.h"

#include <cmath>

namespace fitbench::controllers {

std::set<std::string> Params::keys() const {
  std::set<std::string> k;
  for (const auto& [key, v] : numbers_) k.insert(key);
  for (const auto& [key, v] : strings_) k.insert(key);
  return k;
}

double Params::scalar(const std::string& key, double fallback) const {
  if (strings_.count(key)) throw ConfigError("controller parameter '" + key + "': expected a number");
  auto it = numbers_.find(key);
  if (it == numbers_.end()) return fallback;
  if (it->second.size() != 1)
    throw ConfigError("controller parameter '" + key + "': expected one number, got " +
                      std::to_string(it->second.size()));
  if (!std::isfinite(it->second[0]))
    throw ConfigError("controller parameter '" + key + "': value must be finite, got " + std::to_string(it->second[0]));
  return it->second[0];
}

std::vector<double> Params::vector(const std::string& key, const std::vector<double>& fallback) const {
  if (strings_.count(key)) throw ConfigError("controller parameter '" + key + "': expected numbers");
  auto it = numbers_.find(key);
  if (it == numbers_.end()) return fallback;
  for (std::size_t i = 0; i < it->second.size(); ++i)
    if (!std::isfinite(it->second[i]))
      throw ConfigError("controller parameter '" + key + "[" + std::to_string(i) + "]': value must be finite, got " +
                        std::to_string(it->second[i]));
  return it->second;
}

std::string Params::string(const std::string& key, const std::string& fallback) const {
  if (numbers_.count(key)) throw ConfigError("controller parameter '" + key + "': expected a string");
  auto it = strings_.find(key);
  return it == strings_.end() ? fallback : it->second;
}

void Params::rejectUnknown(const std::set<std::string>& known, const std::string& owner) const {
  for (const auto& k : keys())
    if (!known.count(k)) throw ConfigError(owner + ": unknown parameter '" + k + "' (known: " + joinComma(known) + ")");
}

}  // namespace fitbench::controllers
