// A temporary folder of this test process's own: ctest runs each test in its own process, in
// parallel, so a fixed name under /tmp would be shared by tests running at the same time.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace drqn::test {

/// /tmp/drqn-test-<pid>, created on first use and removed when the process exits.
inline const std::filesystem::path& tempDir() {
  struct Owned {
    std::filesystem::path path;
    Owned() : path(std::filesystem::temp_directory_path() / ("drqn-test-" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Owned() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Owned dir;
  return dir.path;
}

}  // namespace drqn::test
