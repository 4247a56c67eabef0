#pragma once
// Number formatting for error messages and report notes ("%g": short, exact enough to quote).
#include <cstdio>
#include <string>

namespace hbvp::detail {

inline std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace hbvp::detail
