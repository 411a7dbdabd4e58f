// A minimal JSON writer for results and configurations: numbers with 17
// significant digits (round-trip exact, so a configuration hashes the same on
// every run), escaped strings, keys in the order written.
#pragma once

#include <string>
#include <vector>

namespace fitbench::bench {

std::string jsonNumber(double x);
std::string jsonString(const std::string& s);

class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, long value);
  JsonObject& add(const std::string& key, unsigned long long value);
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add(const std::string& key, const std::vector<double>& values);
  JsonObject& addRaw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  void key(const std::string& k);
  std::string body_;
};

// 64-bit FNV-1a, as 16 hex digits (configuration keys; not cryptographic).
std::string fnv1aHex(const std::string& text);

}  // namespace fitbench::bench
