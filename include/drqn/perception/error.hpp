/// @file error.hpp  The error type of the perception module (and of the simulator built on it).
#pragma once

#include <stdexcept>
#include <string>

namespace drqn::perception {

/// Thrown for bad input or bad configuration; the message names the offending field and value.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace drqn::perception
