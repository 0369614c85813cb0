/// @file The tools' guards for the user's files: no output is one of the inputs, no folder that
/// is replaced holds an input, every output path is checked before the work starts, and an
/// output appears only when it is complete.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace drqn::core {

/// A file refused or not writable; the message names the option and the path.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A path the user gave, with what gave it ("--config", "IN", "the recording's poses.csv").
struct NamedPath {
  std::string what;
  std::string path;
};

/// True when `a` and `b` both exist and are one file or folder: through symlinks, "./" and "..",
/// and hard links (the same device and inode).
inline bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (a.empty() || b.empty() || !std::filesystem::exists(a, ec) || !std::filesystem::exists(b, ec)) return false;
  const bool same = std::filesystem::equivalent(a, b, ec);
  return !ec && same;
}

/// True when `path` is `dir` or lies below it, both resolved (symlinks of their existing parts,
/// "./", ".."); `path` need not exist.
inline bool isWithin(const std::string& path, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) return false;
  const fs::path d = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (ec) return false;
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) continue;  // the trailing "" of "dir/"
    if (pi == p.end() || *pi != *di) return false;
  }
  return true;
}

/// Throws FileError when the output file `out` is one of `inputs`.
inline void refuseInputAsOutput(const NamedPath& out, const std::vector<NamedPath>& inputs) {
  for (const auto& in : inputs) {
    if (sameFile(out.path, in.path)) {
      throw FileError(out.what + " '" + out.path + "' is " + in.what + " '" + in.path +
                      "': refusing to overwrite an input");
    }
  }
}

/// Throws FileError when the output folder `out` (to be written into or replaced) is an input,
/// holds one, or lies inside an input folder.
inline void refuseFolderHoldingInputs(const NamedPath& out, const std::vector<NamedPath>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (in.path.empty() || !std::filesystem::exists(in.path, ec)) continue;
    const bool in_is_dir = std::filesystem::is_directory(in.path, ec);
    if (sameFile(out.path, in.path) || isWithin(in.path, out.path) || (in_is_dir && isWithin(out.path, in.path))) {
      throw FileError(out.what + " '" + out.path + "' holds or is inside " + in.what + " '" + in.path +
                      "': choose an output folder apart from the inputs");
    }
  }
}

/// A temporary sibling of `path` for writeAtomically and checkWritable: same folder (so the
/// rename stays on one filesystem), unique to this process and call.
inline std::string temporarySibling(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                             std::to_string(counter++)))
      .string();
}

/// Checks, before the work starts, that the file `out` can be written: it is not a folder, its
/// folder exists, and a file can be created there (a temporary sibling is created and removed).
inline void checkWritable(const NamedPath& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (out.path.empty()) throw FileError(out.what + ": empty path");
  if (fs::is_directory(out.path, ec)) throw FileError(out.what + " '" + out.path + "' is a folder, not a file");
  const fs::path parent = fs::path(out.path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw FileError(out.what + " '" + out.path + "': folder '" + parent.string() + "' does not exist");
  }
  const std::string probe = temporarySibling(out.path);
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) {
    throw FileError(out.what + " '" + out.path + "': cannot create a file there (" +
                    std::generic_category().message(errno) + ")");
  }
  std::fclose(f);
  fs::remove(probe, ec);
}

/// Writes `path` through a temporary sibling, renamed over `path` once `write(tmp)` returns: the
/// file at `path` is the old one or the complete new one. On an exception the temporary is
/// removed and the exception passes on.
inline void writeAtomically(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string tmp = temporarySibling(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FileError("cannot move the finished '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

/// writeAtomically of `parts`, one after the other, as the file's bytes. Throws E (FileError by
/// default) whose message names `path` and the reason.
template <class E = FileError, class Parts>
void writeFileAtomicallyParts(const std::string& path, const Parts& parts) {
  try {
    writeAtomically(path, [&](const std::string& tmp) {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      if (!f) throw FileError(path + ": cannot open for writing: " + std::generic_category().message(errno));
      for (const auto& part : parts) f.write(part.data(), static_cast<std::streamsize>(part.size()));
      f.close();
      if (!f) throw FileError(path + ": write failed");
    });
  } catch (const FileError& e) {
    throw E(e.what());
  }
}

template <class E = FileError>
void writeFileAtomically(const std::string& path, std::initializer_list<std::string_view> parts) {
  writeFileAtomicallyParts<E>(path, parts);
}

/// writeFileAtomically of parts gathered at run time.
template <class E = FileError>
void writeFileAtomically(const std::string& path, const std::vector<std::string_view>& parts) {
  writeFileAtomicallyParts<E>(path, parts);
}

template <class E = FileError>
void writeFileAtomically(const std::string& path, std::string_view bytes) {
  writeFileAtomically<E>(path, {bytes});
}

/// A folder written under a temporary sibling name: removed with its contents when destroyed,
/// unless commit() moved it to its final path first. A failed run so leaves nothing behind.
class PartialFolder {
 public:
  explicit PartialFolder(std::string final_path)
      : final_(std::move(final_path)), path_(temporarySibling(final_)) {
    std::filesystem::create_directories(path_);
  }
  PartialFolder(const PartialFolder&) = delete;
  PartialFolder& operator=(const PartialFolder&) = delete;
  ~PartialFolder() {
    std::error_code ec;
    if (!committed_) std::filesystem::remove_all(path_, ec);
  }
  /// The temporary folder to write into.
  const std::filesystem::path& path() const { return path_; }
  /// Renames the temporary folder to the final path, which must not exist.
  void commit() {
    std::error_code ec;
    std::filesystem::rename(path_, final_, ec);
    if (ec) throw FileError("cannot move the finished '" + path_.string() + "' to '" + final_ + "': " + ec.message());
    committed_ = true;
  }
  /// Moves every file of the temporary folder into the final folder (created if missing),
  /// replacing files of the same names, then removes the temporary folder.
  void commitInto() {
    namespace fs = std::filesystem;
    fs::create_directories(final_);
    for (const auto& e : fs::directory_iterator(path_)) fs::rename(e.path(), fs::path(final_) / e.path().filename());
    fs::remove(path_);
    committed_ = true;
  }

 private:
  std::string final_;
  std::filesystem::path path_;
  bool committed_ = false;
};

}  // namespace drqn::core
