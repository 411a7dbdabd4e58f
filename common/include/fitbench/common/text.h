// Small text helpers for messages and listings, shared by every module: a
// number in its shortest form, and a list joined with commas.
#pragma once

#include <cstdio>
#include <string>
#include <utility>

namespace fitbench {

// x with at most `digits` significant digits, in the shortest form ("20",
// "6.5", "1e-06"); never "-0".
inline std::string numberText(double x, int digits = 12) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, x + 0.0);
  return b;
}

// "a, b, c": each item as text(item) (default: the item itself).
template <class Items, class Text>
std::string joinComma(const Items& items, Text&& text) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + std::string(text(item));
  return s;
}
template <class Items>
std::string joinComma(const Items& items) {
  return joinComma(items, [](const auto& item) -> const auto& { return item; });
}

}  // namespace fitbench
