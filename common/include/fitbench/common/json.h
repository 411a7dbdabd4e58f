// A minimal JSON writer for results, configurations and manifests: numbers with 17
// significant digits (round-trip exact, so a configuration hashes the same on
// every run), escaped strings, keys in the order written.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace fitbench {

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

// Definitions (header-only: common has no library).
inline std::string jsonNumber(double x) {
  if (!std::isfinite(x)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x + 0.0);
  return b;
}

inline std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

inline void JsonObject::key(const std::string& k) {
  if (!body_.empty()) body_ += ", ";
  body_ += jsonString(k) + ": ";
}
inline JsonObject& JsonObject::add(const std::string& k, double v) { key(k); body_ += jsonNumber(v); return *this; }
inline JsonObject& JsonObject::add(const std::string& k, long v) { key(k); body_ += std::to_string(v); return *this; }
inline JsonObject& JsonObject::add(const std::string& k, unsigned long long v) {
  key(k);
  body_ += std::to_string(v);
  return *this;
}
inline JsonObject& JsonObject::add(const std::string& k, bool v) { key(k); body_ += v ? "true" : "false"; return *this; }
inline JsonObject& JsonObject::add(const std::string& k, const std::string& v) { key(k); body_ += jsonString(v); return *this; }
inline JsonObject& JsonObject::add(const std::string& k, const std::vector<double>& v) {
  key(k);
  body_ += "[";
  for (std::size_t i = 0; i < v.size(); ++i) body_ += (i ? ", " : "") + jsonNumber(v[i]);
  body_ += "]";
  return *this;
}
inline JsonObject& JsonObject::addRaw(const std::string& k, const std::string& json) { key(k); body_ += json; return *this; }

inline std::string fnv1aHex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace fitbench
