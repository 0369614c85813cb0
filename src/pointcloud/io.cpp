#include "drqn/pointcloud/io.hpp"

#include "drqn/core/files.hpp"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace drqn::pointcloud {

namespace {

// PCL's reader crashes on some malformed headers: check the header's shape first.
void checkHeader(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  static const std::set<std::string> keys = {"VERSION", "FIELDS", "SIZE",      "TYPE",  "COUNT",
                                             "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS"};
  std::set<std::string> seen;
  std::string line;
  // numbers of SIZE, COUNT, WIDTH, HEIGHT, POINTS (checked against the file's size below:
  // PCL allocates what the header announces before it reads anything)
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 0, points = 0;
  auto numbers = [&](std::istringstream& words, const std::string& first, int n) {
    std::vector<std::uint64_t> out;
    std::string w = first;
    do {
      if (w.empty() || w.find_first_not_of("0123456789") != std::string::npos || w.size() > 12) {
        throw Error(path + ": not a valid PCD file (line " + std::to_string(n) + ": '" + w + "' is not a count)");
      }
      out.push_back(std::stoull(w));
    } while (words >> w);
    return out;
  };
  for (int n = 1; n <= 64 && std::getline(f, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key, value;
    words >> key >> value;
    if (seen.count(key)) {
      throw Error(path + ": not a valid PCD file (line " + std::to_string(n) + ": a second " + key + " line)");
    }
    if (key == "SIZE") sizes = numbers(words, value, n);
    if (key == "COUNT") counts = numbers(words, value, n);
    if (key == "WIDTH") width = numbers(words, value, n).front();
    if (key == "HEIGHT") height = numbers(words, value, n).front();
    if (key == "POINTS") points = numbers(words, value, n).front();
    if (key == "DATA") {
      if (value != "ascii" && value != "binary" && value != "binary_compressed") {
        throw Error(path + ": not a valid PCD file (line " + std::to_string(n) +
                    ": unknown DATA type '" + value + "')");
      }
      for (const char* required : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"}) {
        if (!seen.count(required)) {
          throw Error(path + ": not a valid PCD file (no " + required + " line in the header)");
        }
      }
      std::uint64_t point_step = 0;
      for (std::size_t i = 0; i < sizes.size(); ++i) point_step += sizes[i] * (i < counts.size() ? counts[i] : 1);
      const std::uint64_t announced = std::max(width * height, points);
      const std::streamoff at = f.tellg();
      std::error_code ec;
      const std::uint64_t file_size = std::filesystem::file_size(path, ec);
      const std::uint64_t rest = at > 0 && static_cast<std::uint64_t>(at) <= file_size ? file_size - static_cast<std::uint64_t>(at) : 0;
      // bytes the data needs at least: binary its payload, ASCII 2 per point (a value and a
      // line end), LZF-compressed at most about 90x smaller than its payload
      const double need = value == "binary" ? double(announced) * double(point_step)
                          : value == "ascii" ? 2.0 * double(announced) - 1.0
                                             : double(announced) * double(point_step) / 100.0;
      if (width > 0xffffffffull || height > 0xffffffffull || need > double(rest)) {
        throw Error(path + ": PCD data is truncated or its header is inconsistent (WIDTH " + std::to_string(width) +
                    ", HEIGHT " + std::to_string(height) + ", POINTS " + std::to_string(points) + " of " +
                    std::to_string(point_step) + " bytes, " + std::to_string(rest) + " bytes of " + value + " data)");
      }
      return;
    }
    if (!keys.count(key)) {
      throw Error(path + ": not a valid PCD file (line " + std::to_string(n) + " of the header: '" +
                  line.substr(0, 40) + "')");
    }
    seen.insert(key);
  }
  throw Error(path + ": not a valid PCD file (no DATA line)");
}

// PCL reads a word of ASCII data that is not a number as 0: every word must be one (nan and
// inf included, as PCL writes them).
void checkAsciiNumbers(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  int n = 0;
  bool data = false;
  while (std::getline(f, line)) {
    ++n;
    if (!data) {
      data = line.rfind("DATA", 0) == 0;
      continue;
    }
    std::istringstream words(line);
    std::string w;
    while (words >> w) {
      char* end = nullptr;
      std::strtod(w.c_str(), &end);
      if (end != w.c_str() + w.size()) {
        throw Error(path + ": line " + std::to_string(n) + ": '" + w.substr(0, 32) + "' is not a number");
      }
    }
  }
}

}  // namespace

Cloud loadPcd(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, not a PCD file");
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(path + ": cannot be opened for reading");
  }
  checkHeader(path);
  // PCL reports parse problems on stderr; the error thrown here says it once, with the path.
  const auto verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  try {
    pcl::PCDReader reader;
    // PCL's reader trusts the header and reads past the end of a truncated binary file:
    // check the sizes first.
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_idx = 0;
    if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx) < 0) {
      pcl::console::setVerbosityLevel(verbosity);
      throw Error(path + ": not a valid PCD file (bad header)");
    }
    const std::uintmax_t file_size = fs::file_size(path, ec);
    const std::uintmax_t payload = static_cast<std::uintmax_t>(blob.width) * blob.height * blob.point_step;
    if (data_type == 1 && file_size < data_idx + payload) {
      pcl::console::setVerbosityLevel(verbosity);
      throw Error(path + ": PCD data is truncated (" + std::to_string(file_size - data_idx) +
                  " bytes of binary data, the header announces " + std::to_string(payload) + ")");
    }
    if (data_type == 2) {
      std::uint32_t sizes[2] = {0, 0};
      std::ifstream f(path, std::ios::binary);
      f.seekg(data_idx);
      f.read(reinterpret_cast<char*>(sizes), sizeof sizes);
      if (!f || file_size < data_idx + 8 + std::uintmax_t{sizes[0]} || sizes[1] != payload) {
        pcl::console::setVerbosityLevel(verbosity);
        throw Error(path + ": PCD compressed data is truncated or inconsistent with its header");
      }
    }
    if (data_type == 0) checkAsciiNumbers(path);
    rc = reader.read(path, blob);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    pcl::console::setVerbosityLevel(verbosity);
    throw Error(path + ": not a valid PCD file (" + e.what() + ")");
  }
  pcl::console::setVerbosityLevel(verbosity);
  if (rc < 0) throw Error(path + ": not a valid PCD file (corrupt header or data)");
  for (const char* field : {"x", "y", "z"}) {
    const int index = pcl::getFieldIndex(blob, field);
    if (index < 0) throw Error(path + ": PCD has no '" + field + "' field");
    // PCL would leave a coordinate of another type at 0 with a warning: refuse it instead.
    const auto& f = blob.fields[static_cast<std::size_t>(index)];
    if (f.datatype != pcl::PCLPointField::FLOAT32 || f.count != 1) {
      throw Error(path + ": PCD field '" + field + "' must be TYPE F, SIZE 4, COUNT 1 (datatype " +
                  std::to_string(static_cast<int>(f.datatype)) + ", count " + std::to_string(f.count) + ")");
    }
  }
  if (blob.data.size() < static_cast<std::size_t>(blob.row_step) * blob.height) {
    throw Error(path + ": PCD data is truncated");
  }
  Cloud cloud;
  if (static_cast<std::uint64_t>(blob.width) * blob.height == 0) return cloud;  // PCL indexes [0]
  pcl::fromPCLPointCloud2(blob, cloud);
  return cloud;
}

void savePcd(const std::string& path, const Cloud& cloud, bool compressed) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(path + ": directory " + dir.string() + " does not exist");
  try {
    core::writeAtomically(path, [&](const std::string& tmp) {
      pcl::PCDWriter writer;
      int rc = -1;
      try {
        if (cloud.empty()) {
          // PCL refuses to write an empty cloud; its header with DATA binary is a valid empty PCD.
          Cloud empty;
          std::ofstream f(tmp, std::ios::binary);
          f << pcl::PCDWriter::generateHeader(empty, 0) << "DATA binary\n";
          rc = f.good() ? 0 : -1;
        } else {
          rc = compressed ? writer.writeBinaryCompressed(tmp, cloud) : writer.writeBinary(tmp, cloud);
        }
      } catch (const std::exception& e) {
        throw Error(path + ": cannot write PCD (" + e.what() + ")");
      }
      if (rc < 0) throw Error(path + ": cannot write PCD");
    });
  } catch (const core::FileError& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace drqn::pointcloud
