/// @file navigator_detail.hpp  Number formatting shared by the Navigator's files (internal).
#pragma once

#include <cstdio>
#include <string>

namespace drqn::nav::detail {

/// Six significant digits, for messages.
inline std::string num6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace drqn::nav::detail
