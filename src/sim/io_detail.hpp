/// @file io_detail.hpp  Atomic file writing (internal header).
#pragma once

#include <string>

namespace drqn::sim::detail {

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path`, so that
/// the file appears complete or not at all. Throws Error naming the path on failure.
void writeFileAtomic(const std::string& path, const std::string& bytes);

}  // namespace drqn::sim::detail
