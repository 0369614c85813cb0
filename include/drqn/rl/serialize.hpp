/// @file The versioned binary container of model and checkpoint files (docs/model-format.md).
#pragma once

#include "drqn/rl/network.hpp"
#include "drqn/rl/tensor.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace drqn::rl {

/// Version of the container layout written by this build; other versions are refused.
constexpr std::uint32_t kFormatVersion = 1;
/// File kinds, each with its 8-byte magic: "DRQNMODL" (a network) and "DRQNCKPT" (training state).
enum class FileKind { Model, Checkpoint };

/// Element type of a stored tensor.
enum class DType : std::uint8_t { Float32 = 1, UInt8 = 2, Int32 = 3, UInt64 = 4 };
/// Bytes per element of a DType.
std::size_t dtypeSize(DType t);

/// One named tensor: row-major (C order: last dimension fastest), little-endian elements.
struct TensorRecord {
  std::string name;
  DType dtype = DType::Float32;
  std::vector<std::uint64_t> shape;
  std::vector<std::uint8_t> data;  ///< raw little-endian bytes, product(shape)·dtypeSize
  /// When set, the bytes writeContainer writes instead of `data`: product(shape)·dtypeSize bytes
  /// that the caller keeps alive until the write returns (a large buffer written without a copy).
  const std::uint8_t* view = nullptr;
  std::uint64_t elements() const;
};

/// Contents of a model or checkpoint file.
struct Container {
  FileKind kind = FileKind::Model;
  std::string architecture;  ///< NetworkConfig::toText()
  std::string metadata;      ///< free key=value lines (counters, config of the agent, …)
  std::vector<TensorRecord> tensors;
  /// The tensor called `name`, or null.
  const TensorRecord* find(const std::string& name) const;
};

/// Writes `c` to `path` atomically (a temporary file renamed over `path`, so no partial file is
/// ever left under that name). Throws FormatError when the file cannot be written.
void writeContainer(const std::string& path, const Container& c);
/// Reads and verifies a file of kind `expected`. Throws FormatError naming the problem: missing
/// file, foreign magic, other kind, other version, truncation, checksum mismatch, bad tensor.
Container readContainer(const std::string& path, FileKind expected);

/// A float matrix as a tensor of `shape` (row-major; product must equal m.size(); rows of m are
/// the slowest dimension group). An empty shape means {rows, cols}.
TensorRecord toTensor(const std::string& name, const Matrix<float>& m, std::vector<std::uint64_t> shape = {});
/// Reads a Float32 tensor into a (rows, cols) matrix; throws FormatError when the element count
/// or type differs.
Matrix<float> fromTensor(const TensorRecord& t, Eigen::Index rows, Eigen::Index cols);

/// Logical shape of a network parameter in files: conv weights [Cout, kh, kw, Cin], biases [n],
/// other weights [rows, cols].
std::vector<std::uint64_t> parameterShape(const Parameter<float>& p, const NetworkConfig& config);
/// Appends the network's parameters as tensors named `prefix` + parameter name.
void appendParameters(const Network<float>& net, const std::string& prefix, std::vector<TensorRecord>& out);
/// Loads parameters named `prefix` + name from `c` into `net`; throws FormatError when one is
/// missing or has another shape.
void loadParameters(const Container& c, const std::string& prefix, Network<float>& net);

/// Parses `key=value` lines (blank lines and lines starting with '#' skipped); throws
/// FormatError for a line without '='.
std::map<std::string, std::string> parseKeyValues(const std::string& text);
/// The value of `key` in `kv`; throws FormatError naming the missing key.
const std::string& requireKey(const std::map<std::string, std::string>& kv, const std::string& key);

/// Saves a network to a model file (architecture text + parameters).
void saveModel(const Network<float>& net, const std::string& path, const std::string& metadata = "");
/// Loads a model file: builds the network from the stored architecture, then its parameters.
Network<float> loadModel(const std::string& path);

}  // namespace drqn::rl
