#include "fitbench/bench/json.h"

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace fitbench::bench {

std::string jsonNumber(double x) {
  if (!std::isfinite(x)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x + 0.0);
  return b;
}

std::string jsonString(const std::string& s) {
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

void JsonObject::key(const std::string& k) {
  if (!body_.empty()) body_ += ", ";
  body_ += jsonString(k) + ": ";
}
JsonObject& JsonObject::add(const std::string& k, double v) { key(k); body_ += jsonNumber(v); return *this; }
JsonObject& JsonObject::add(const std::string& k, long v) { key(k); body_ += std::to_string(v); return *this; }
JsonObject& JsonObject::add(const std::string& k, unsigned long long v) {
  key(k);
  body_ += std::to_string(v);
  return *this;
}
JsonObject& JsonObject::add(const std::string& k, bool v) { key(k); body_ += v ? "true" : "false"; return *this; }
JsonObject& JsonObject::add(const std::string& k, const std::string& v) { key(k); body_ += jsonString(v); return *this; }
JsonObject& JsonObject::add(const std::string& k, const std::vector<double>& v) {
  key(k);
  body_ += "[";
  for (std::size_t i = 0; i < v.size(); ++i) body_ += (i ? ", " : "") + jsonNumber(v[i]);
  body_ += "]";
  return *this;
}
JsonObject& JsonObject::addRaw(const std::string& k, const std::string& json) { key(k); body_ += json; return *this; }

std::string fnv1aHex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace fitbench::bench
