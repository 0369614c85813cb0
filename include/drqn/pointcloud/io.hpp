/// @file io.hpp  PCD reading and writing through PCL, with errors that name the file.
#pragma once

#include "drqn/pointcloud/types.hpp"

#include <string>

namespace drqn::pointcloud {

/// Reads the x, y, z fields of a PCD file (ASCII, binary or binary_compressed). Throws Error
/// naming the path if the file is missing, unreadable, corrupt or has no x/y/z fields.
Cloud loadPcd(const std::string& path);

/// Writes a binary (or binary_compressed) PCD. The file appears only when complete (written
/// to a temporary name beside it, then renamed). Throws Error naming the path on failure.
void savePcd(const std::string& path, const Cloud& cloud, bool compressed = false);

}  // namespace drqn::pointcloud
