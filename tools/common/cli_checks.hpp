/// @file cli_checks.hpp  CLI11 validators for the drivers whose refusals state the bound in
/// words ("must be at least 1, got 0"), where CLI11's own print the type's limits to 300 digits,
/// and that refuse a negative seed that unsigned parsing would wrap to 2^64 - 1.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace drqn::tools {

namespace detail {
inline bool parseNumber(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(out);
}
inline std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace detail

/// A whole number >= 0: a seed, a count, a level.
inline CLI::Validator wholeNumber() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
          return "must be a whole number 0 or more, got '" + s + "'";
        return "";
      },
      "INT>=0");
}

/// A number >= lo.
inline CLI::Validator atLeast(double lo) {
  return CLI::Validator(
      [lo](std::string& s) -> std::string {
        double v = 0;
        if (!detail::parseNumber(s, v)) return "must be a number, got '" + s + "'";
        if (v < lo) return "must be at least " + detail::shown(lo) + ", got " + s;
        return "";
      },
      ">=" + detail::shown(lo));
}

/// A number in [lo, hi].
inline CLI::Validator between(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double v = 0;
        if (!detail::parseNumber(s, v)) return "must be a number, got '" + s + "'";
        if (v < lo || v > hi) return "must be between " + detail::shown(lo) + " and " + detail::shown(hi) + ", got " + s;
        return "";
      },
      detail::shown(lo) + ".." + detail::shown(hi));
}

}  // namespace drqn::tools
