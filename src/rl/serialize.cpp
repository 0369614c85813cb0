/// @file Model / checkpoint container: writing, reading, verification.
#include "drqn/rl/serialize.hpp"

#include "drqn/core/files.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

namespace drqn::rl {

namespace {

constexpr char kMagicModel[8] = {'D', 'R', 'Q', 'N', 'M', 'O', 'D', 'L'};
constexpr char kMagicCheckpoint[8] = {'D', 'R', 'Q', 'N', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeader = 8 + 4 + 4 + 8;  // magic, version, flags, payload length
// Guards against absurd sizes in a corrupt file before anything is allocated.
constexpr std::uint64_t kMaxName = 4096, kMaxDims = 8;

// CRC-32 (IEEE) continued from `c` (start with 0; the result of one call continues in the next).
std::uint32_t crc32(std::uint32_t c, const std::uint8_t* p, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t v = i;
      for (int k = 0; k < 8; ++k) v = (v & 1) ? 0xEDB88320u ^ (v >> 1) : v >> 1;
      t[i] = v;
    }
    return t;
  }();
  c ^= 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Little-endian writer/reader independent of the host byte order.
struct Writer {
  std::vector<std::uint8_t> b;
  template <typename T>
  void put(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<std::uint8_t>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
  }
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
};

struct Reader {
  const std::uint8_t* p;
  std::size_t n, pos = 0;
  std::string path;
  void need(std::size_t k, const char* what) const {
    if (k > n - pos)
      throw FormatError(path + ": truncated or corrupt (" + what + " needs " + std::to_string(k) +
                        " bytes at offset " + std::to_string(pos) + ", " + std::to_string(n - pos) + " left)");
  }
  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p[pos + i]) << (8 * i);
    pos += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str(const char* what, std::uint64_t max) {
    const auto len = get<std::uint32_t>(what);
    if (len > max) throw FormatError(path + ": corrupt (" + what + " length " + std::to_string(len) + ")");
    need(len, what);
    std::string s(reinterpret_cast<const char*>(p + pos), len);
    pos += len;
    return s;
  }
};

bool hostIsLittleEndian() {
  const std::uint16_t x = 1;
  std::uint8_t c;
  std::memcpy(&c, &x, 1);
  return c == 1;
}

}  // namespace

std::size_t dtypeSize(DType t) {
  switch (t) {
    case DType::Float32: return 4;
    case DType::UInt8: return 1;
    case DType::Int32: return 4;
    case DType::UInt64: return 8;
  }
  return 0;
}

std::uint64_t TensorRecord::elements() const {
  std::uint64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

const TensorRecord* Container::find(const std::string& name) const {
  for (const auto& t : tensors)
    if (t.name == name) return &t;
  return nullptr;
}

void writeContainer(const std::string& path, const Container& c) {
  if (!hostIsLittleEndian()) throw FormatError("writeContainer: big-endian hosts are not supported");
  // The payload as parts: small headers here, the tensors' bytes where they are (no copy of a
  // large buffer, such as a checkpoint's replay).
  std::deque<Writer> heads;
  std::vector<std::string_view> parts;
  auto view = [](const void* p, std::size_t n) { return std::string_view(static_cast<const char*>(p), n); };
  heads.emplace_back();
  heads.back().str(c.architecture);
  heads.back().str(c.metadata);
  heads.back().put<std::uint32_t>(static_cast<std::uint32_t>(c.tensors.size()));
  for (const auto& t : c.tensors) {
    const std::uint64_t n = t.elements() * dtypeSize(t.dtype);
    if (!t.view && t.data.size() != n)
      throw FormatError("writeContainer: tensor '" + t.name + "' has " + std::to_string(t.data.size()) +
                        " bytes for " + std::to_string(t.elements()) + " elements");
    Writer& w = heads.back();
    w.str(t.name);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(t.dtype));
    w.put<std::uint8_t>(static_cast<std::uint8_t>(t.shape.size()));
    for (auto d : t.shape) w.put<std::uint64_t>(d);
    parts.push_back(view(w.b.data(), w.b.size()));
    parts.push_back(view(t.view ? t.view : t.data.data(), static_cast<std::size_t>(n)));
    heads.emplace_back();
  }
  parts.push_back(view(heads.back().b.data(), heads.back().b.size()));
  std::uint64_t payload = 0;
  std::uint32_t crc = 0;
  for (const auto& part : parts) {
    payload += part.size();
    crc = crc32(crc, reinterpret_cast<const std::uint8_t*>(part.data()), part.size());
  }
  Writer h;
  h.bytes(c.kind == FileKind::Model ? kMagicModel : kMagicCheckpoint, 8);
  h.put<std::uint32_t>(kFormatVersion);
  h.put<std::uint32_t>(0);  // flags, reserved
  h.put<std::uint64_t>(payload);
  Writer tail;
  tail.put<std::uint32_t>(crc);
  parts.insert(parts.begin(), view(h.b.data(), h.b.size()));
  parts.push_back(view(tail.b.data(), tail.b.size()));
  core::writeFileAtomically<FormatError>(path, parts);
}

Container readContainer(const std::string& path, FileKind expected) {
  // Read in two passes over the file, so that only the tensors are ever held in memory: the
  // checksum first (a damaged file is named as such before its contents are believed), then
  // the contents, each tensor's bytes read straight into it.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FormatError(path + ": is a folder, not a drqn file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw FormatError("cannot open '" + path + "'");
  const auto size = static_cast<std::uint64_t>(std::filesystem::file_size(path, ec));
  if (ec) throw FormatError("cannot read the size of '" + path + "': " + ec.message());
  std::uint8_t head[kHeader] = {};
  f.read(reinterpret_cast<char*>(head), static_cast<std::streamsize>(std::min<std::uint64_t>(size, kHeader)));
  if (size < 8) throw FormatError(path + ": not a drqn file (only " + std::to_string(size) + " bytes)");
  const bool is_model = std::memcmp(head, kMagicModel, 8) == 0;
  const bool is_ckpt = std::memcmp(head, kMagicCheckpoint, 8) == 0;
  if (!is_model && !is_ckpt) throw FormatError(path + ": not a drqn model or checkpoint file (bad magic)");
  const FileKind kind = is_model ? FileKind::Model : FileKind::Checkpoint;
  if (kind != expected)
    throw FormatError(path + ": is a " + (is_model ? "model" : "checkpoint") + " file, expected a " +
                      (expected == FileKind::Model ? "model" : "checkpoint") + " file");
  Reader r{head, static_cast<std::size_t>(std::min<std::uint64_t>(size, kHeader)), 8, path};
  const auto version = r.get<std::uint32_t>("version");
  if (version != kFormatVersion)
    throw FormatError(path + ": format version " + std::to_string(version) + ", this build reads version " +
                      std::to_string(kFormatVersion));
  r.get<std::uint32_t>("flags");
  const auto payload = r.get<std::uint64_t>("payload length");
  if (payload > size || size - kHeader < payload + 4)
    throw FormatError(path + ": truncated (header announces " + std::to_string(payload + kHeader + 4) +
                      " bytes, file has " + std::to_string(size) + ")");
  if (size != kHeader + payload + 4)
    throw FormatError(path + ": " + std::to_string(size - kHeader - payload - 4) + " unexpected bytes after the checksum");

  // Pass 1: the checksum, in chunks.
  {
    std::vector<std::uint8_t> chunk(1u << 20);
    std::uint32_t crc = 0;
    for (std::uint64_t left = payload; left > 0;) {
      const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(left, chunk.size()));
      if (!f.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(n)))
        throw FormatError(path + ": read failed");
      crc = crc32(crc, chunk.data(), n);
      left -= n;
    }
    std::uint8_t tail[4];
    if (!f.read(reinterpret_cast<char*>(tail), 4)) throw FormatError(path + ": read failed");
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) stored |= static_cast<std::uint32_t>(tail[i]) << (8 * i);
    if (crc != stored) throw FormatError(path + ": corrupt (checksum mismatch)");
  }

  // Pass 2: the contents. Small fields go through `buffer` (a window on the payload); tensor
  // bytes are read into their tensor directly.
  f.clear();
  f.seekg(static_cast<std::streamoff>(kHeader));
  std::uint64_t pos = 0;  // offset in the payload
  std::vector<std::uint8_t> buffer;
  auto fill = [&](std::uint64_t k, const char* what) -> const std::uint8_t* {
    if (k > payload - pos)
      throw FormatError(path + ": truncated or corrupt (" + what + " needs " + std::to_string(k) +
                        " bytes at offset " + std::to_string(pos) + ", " + std::to_string(payload - pos) + " left)");
    buffer.resize(static_cast<std::size_t>(k));
    if (k && !f.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(k)))
      throw FormatError(path + ": read failed");
    pos += k;
    return buffer.data();
  };
  auto get = [&](auto zero, const char* what) {
    using T = decltype(zero);
    Reader one{fill(sizeof(T), what), sizeof(T), 0, path};
    return one.template get<T>(what);
  };
  auto str = [&](const char* what, std::uint64_t max) {
    const auto len = get(std::uint32_t{}, what);
    if (len > max) throw FormatError(path + ": corrupt (" + what + " length " + std::to_string(len) + ")");
    const auto* p = fill(len, what);
    return std::string(reinterpret_cast<const char*>(p), len);
  };
  Container c;
  c.kind = kind;
  c.architecture = str("architecture", payload);
  c.metadata = str("metadata", payload);
  const auto count = get(std::uint32_t{}, "tensor count");
  for (std::uint32_t i = 0; i < count; ++i) {
    TensorRecord t;
    t.name = str("tensor name", kMaxName);
    const auto dt = get(std::uint8_t{}, "dtype");
    if (dt < 1 || dt > 4) throw FormatError(path + ": tensor '" + t.name + "' has unknown dtype " + std::to_string(dt));
    t.dtype = static_cast<DType>(dt);
    const auto nd = get(std::uint8_t{}, "rank");
    if (nd > kMaxDims) throw FormatError(path + ": tensor '" + t.name + "' has rank " + std::to_string(nd));
    std::uint64_t n = 1;
    for (int d = 0; d < nd; ++d) {
      t.shape.push_back(get(std::uint64_t{}, "dimension"));
      if (t.shape.back() != 0 && n > payload / t.shape.back())
        throw FormatError(path + ": tensor '" + t.name + "' is larger than the file");
      n *= t.shape.back();
    }
    const std::uint64_t nbytes = n * dtypeSize(t.dtype);
    if (nbytes > payload - pos)
      throw FormatError(path + ": truncated or corrupt (tensor data needs " + std::to_string(nbytes) +
                        " bytes at offset " + std::to_string(pos) + ", " + std::to_string(payload - pos) + " left)");
    t.data.resize(static_cast<std::size_t>(nbytes));
    if (nbytes && !f.read(reinterpret_cast<char*>(t.data.data()), static_cast<std::streamsize>(nbytes)))
      throw FormatError(path + ": read failed");
    pos += nbytes;
    c.tensors.push_back(std::move(t));
  }
  if (pos != payload) throw FormatError(path + ": corrupt (" + std::to_string(payload - pos) + " stray bytes)");
  return c;
}

TensorRecord toTensor(const std::string& name, const Matrix<float>& m, std::vector<std::uint64_t> shape) {
  TensorRecord t;
  t.name = name;
  t.dtype = DType::Float32;
  t.shape = shape.empty() ? std::vector<std::uint64_t>{static_cast<std::uint64_t>(m.rows()),
                                                       static_cast<std::uint64_t>(m.cols())}
                          : std::move(shape);
  if (t.elements() != static_cast<std::uint64_t>(m.size()))
    throw FormatError("toTensor: shape of '" + name + "' does not match its matrix");
  t.data.resize(static_cast<std::size_t>(m.size()) * 4);
  // row-major: row i of m, then row i+1 …
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
  std::memcpy(t.data.data(), rm.data(), t.data.size());
  return t;
}

Matrix<float> fromTensor(const TensorRecord& t, Eigen::Index rows, Eigen::Index cols) {
  if (t.dtype != DType::Float32) throw FormatError("tensor '" + t.name + "' is not float32");
  if (t.elements() != static_cast<std::uint64_t>(rows * cols))
    throw FormatError("tensor '" + t.name + "' has " + std::to_string(t.elements()) + " elements, expected " +
                      std::to_string(rows * cols));
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm(rows, cols);
  std::memcpy(rm.data(), t.data.data(), t.data.size());
  return rm;
}

std::vector<std::uint64_t> parameterShape(const Parameter<float>& p, const NetworkConfig& config) {
  const auto rows = static_cast<std::uint64_t>(p.value.rows()), cols = static_cast<std::uint64_t>(p.value.cols());
  if (cols == 1 && p.name.size() > 5 && p.name.compare(p.name.size() - 5, 5, ".bias") == 0) return {rows};
  if (p.name.rfind("conv", 0) == 0 && p.name.size() > 7 && p.name.compare(p.name.size() - 7, 7, ".weight") == 0) {
    const int i = std::stoi(p.name.substr(4));
    const auto k = static_cast<std::uint64_t>(config.convs.at(static_cast<std::size_t>(i)).kernel);
    return {rows, k, k, cols / (k * k)};
  }
  return {rows, cols};
}

void appendParameters(const Network<float>& net, const std::string& prefix, std::vector<TensorRecord>& out) {
  for (const auto* p : net.parameters())
    out.push_back(toTensor(prefix + p->name, p->value, parameterShape(*p, net.config())));
}

void loadParameters(const Container& c, const std::string& prefix, Network<float>& net) {
  for (auto* p : net.parameters()) {
    const TensorRecord* t = c.find(prefix + p->name);
    if (!t) throw FormatError("tensor '" + prefix + p->name + "' missing from file");
    if (t->shape != parameterShape(*p, net.config())) {
      std::string s;
      for (auto d : t->shape) s += (s.empty() ? "" : "x") + std::to_string(d);
      throw FormatError("tensor '" + t->name + "' has shape " + s + ", the architecture needs another");
    }
    p->value = fromTensor(*t, p->value.rows(), p->value.cols());
    if (!p->value.allFinite()) throw FormatError("tensor '" + t->name + "' holds a NaN or an infinity");
  }
}

std::map<std::string, std::string> parseKeyValues(const std::string& text) {
  std::map<std::string, std::string> kv;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw FormatError("metadata line without '=': '" + line + "'");
    kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

const std::string& requireKey(const std::map<std::string, std::string>& kv, const std::string& key) {
  const auto it = kv.find(key);
  if (it == kv.end()) throw FormatError("metadata key '" + key + "' missing");
  return it->second;
}

void saveModel(const Network<float>& net, const std::string& path, const std::string& metadata) {
  Container c;
  c.kind = FileKind::Model;
  c.architecture = net.config().toText();
  c.metadata = metadata;
  appendParameters(net, "", c.tensors);
  writeContainer(path, c);
}

Network<float> loadModel(const std::string& path) {
  const Container c = readContainer(path, FileKind::Model);
  NetworkConfig cfg;
  try {
    cfg = NetworkConfig::fromText(c.architecture);
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  }
  Network<float> net(cfg, 0);
  try {
    loadParameters(c, "", net);
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  }
  if (c.tensors.size() != net.parameters().size())
    throw FormatError(path + ": " + std::to_string(c.tensors.size()) + " tensors, the architecture has " +
                      std::to_string(net.parameters().size()));
  return net;
}

}  // namespace drqn::rl
