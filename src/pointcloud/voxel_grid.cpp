#include "drqn/pointcloud/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace drqn::pointcloud {
namespace {

constexpr std::int64_t kMaxCells = std::int64_t{1} << 62;
constexpr std::uint32_t kNoSlot = 0xffffffffu;

// floor() of a finite float as an integer; |x| < 2^62 is checked by the caller.
inline std::int64_t floorToInt(float x) {
  const auto i = static_cast<std::int64_t>(x);
  return i - (static_cast<float>(i) > x);
}

// LSD radix sort of (key, value) pairs on the low `bits` bits of the key; stable.
void radixSort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values,
               std::vector<std::uint64_t>& keys_tmp, std::vector<std::uint32_t>& values_tmp,
               int bits) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  const std::size_t n = keys.size();
  keys_tmp.resize(n);
  values_tmp.resize(n);
  std::size_t count[kBuckets];
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(count, count + kBuckets, 0);
    for (std::size_t i = 0; i < n; ++i) ++count[(keys[i] >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      const std::size_t c = count[b];
      count[b] = sum;
      sum += c;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t dst = count[(keys[i] >> shift) & (kBuckets - 1)]++;
      keys_tmp[dst] = keys[i];
      values_tmp[dst] = values[i];
    }
    keys.swap(keys_tmp);
    values.swap(values_tmp);
  }
}

}  // namespace

VoxelGrid::VoxelGrid(float leaf_m) : leaf_m_(leaf_m) {
  if (!(std::isfinite(leaf_m) && leaf_m > 0.f)) {
    std::ostringstream os;
    os << "voxel grid: leaf size must be positive and finite, got " << leaf_m;
    throw Error(os.str());
  }
  inverse_leaf_ = 1.0f / leaf_m_;  // as pcl::VoxelGrid: the float inverse, then products
}

VoxelGrid::Grid VoxelGrid::grid(const Cloud& in) const {
  Grid g;
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  for (const auto& p : in) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
    ++g.finite;
    lo[0] = std::min(lo[0], p.x), hi[0] = std::max(hi[0], p.x);
    lo[1] = std::min(lo[1], p.y), hi[1] = std::max(hi[1], p.y);
    lo[2] = std::min(lo[2], p.z), hi[2] = std::max(hi[2], p.z);
  }
  if (g.finite == 0) return g;
  if (in.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw Error("voxel grid: more than 2^32 points in one cloud");
  }

  // Voxel coordinates as pcl::VoxelGrid computes them (floor of the float product), in 64 bits.
  for (int a = 0; a < 3; ++a) {
    const double fl = std::floor(lo[a] * inverse_leaf_);
    const double fh = std::floor(hi[a] * inverse_leaf_);
    if (std::fabs(fl) > 0x1p61 || std::fabs(fh) > 0x1p61) {
      std::ostringstream os;
      os << "voxel grid: leaf " << leaf_m_ << " m is too small for coordinates up to "
         << std::max(std::fabs(lo[a]), std::fabs(hi[a])) << " m (voxel index overflow)";
      throw Error(os.str());
    }
    g.min_b[a] = static_cast<std::int64_t>(fl);
    g.div[a] = static_cast<std::int64_t>(fh) - g.min_b[a] + 1;
  }
  if (g.div[0] > kMaxCells / g.div[1] || g.div[0] * g.div[1] > kMaxCells / g.div[2]) {
    std::ostringstream os;
    os << "voxel grid: leaf " << leaf_m_ << " m gives more than 2^62 voxels over the cloud's "
       << (hi[0] - lo[0]) << " x " << (hi[1] - lo[1]) << " x " << (hi[2] - lo[2])
       << " m bounding box";
    throw Error(os.str());
  }
  return g;
}

void VoxelGrid::check(const Cloud& in) const { grid(in); }

void VoxelGrid::filter(const Cloud& in, Cloud& out) {
  if (&in == &out) throw Error("voxel grid: output must not alias input");
  out.clear();
  out.header = in.header;
  out.height = 1;
  out.is_dense = true;

  const Grid g = grid(in);
  const std::size_t finite = g.finite;
  if (finite == 0) {
    out.width = 0;
    return;
  }
  const std::int64_t* min_b = g.min_b;
  const std::int64_t* div = g.div;
  const std::uint64_t mul1 = static_cast<std::uint64_t>(div[0]);
  const std::uint64_t mul2 = mul1 * static_cast<std::uint64_t>(div[1]);
  const std::uint64_t cells = mul2 * static_cast<std::uint64_t>(div[2]);

  // Dense path (depth frames): a slot table over the grid, one pass over the points.
  // Sparse path (huge or spread-out clouds): sort the 64-bit keys.
  const bool dense = cells <= std::max<std::uint64_t>(std::uint64_t{1} << 16, 8 * finite) &&
                     cells <= (std::uint64_t{1} << 26);
  auto key = [&](const Point& p) {
    return static_cast<std::uint64_t>(floorToInt(p.x * inverse_leaf_) - min_b[0]) +
           static_cast<std::uint64_t>(floorToInt(p.y * inverse_leaf_) - min_b[1]) * mul1 +
           static_cast<std::uint64_t>(floorToInt(p.z * inverse_leaf_) - min_b[2]) * mul2;
  };
  if (dense) {
    if (slot_of_cell_.size() < cells) slot_of_cell_.resize(cells, kNoSlot);
    keys_.clear();
    sums_.clear();
    for (const auto& p : in) {
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
      const std::uint64_t k = key(p);
      std::uint32_t slot = slot_of_cell_[k];
      if (slot == kNoSlot) {
        slot = static_cast<std::uint32_t>(keys_.size());
        slot_of_cell_[k] = slot;
        keys_.push_back(k);
        sums_.push_back({0.0, 0.0, 0.0, 0.0});
      }
      auto& acc = sums_[slot];
      acc[0] += p.x, acc[1] += p.y, acc[2] += p.z, acc[3] += 1.0;
    }
    // Output in PCL's order: by voxel index.
    order_.resize(keys_.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    int bits = 1;
    while (bits < 64 && (cells - 1) >> bits) ++bits;
    sorted_keys_.assign(keys_.begin(), keys_.end());
    radixSort(sorted_keys_, order_, keys_tmp_, order_tmp_, bits);
    out.resize(keys_.size());
    for (std::size_t o = 0; o < order_.size(); ++o) {
      const auto& acc = sums_[order_[o]];
      out[o].x = static_cast<float>(acc[0] / acc[3]);
      out[o].y = static_cast<float>(acc[1] / acc[3]);
      out[o].z = static_cast<float>(acc[2] / acc[3]);
    }
    for (const std::uint64_t k : keys_) slot_of_cell_[k] = kNoSlot;  // ready for the next frame
    out.width = static_cast<std::uint32_t>(out.size());
    return;
  }

  keys_.clear();
  order_.clear();
  keys_.reserve(finite);
  order_.reserve(finite);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto& p = in[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
    keys_.push_back(key(p));
    order_.push_back(static_cast<std::uint32_t>(i));
  }

  int bits = 1;
  while (bits < 64 && (cells - 1) >> bits) ++bits;
  radixSort(keys_, order_, keys_tmp_, order_tmp_, bits);

  // One centroid per run of equal keys; sums in double like pcl::CentroidPoint.
  std::size_t voxels = 0;
  for (std::size_t i = 0; i < keys_.size(); ++i) voxels += (i == 0 || keys_[i] != keys_[i - 1]);
  out.resize(voxels);
  std::size_t o = 0;
  for (std::size_t i = 0; i < keys_.size();) {
    std::size_t j = i;
    double sx = 0, sy = 0, sz = 0;
    for (; j < keys_.size() && keys_[j] == keys_[i]; ++j) {
      const auto& p = in[order_[j]];
      sx += p.x, sy += p.y, sz += p.z;
    }
    const double count = static_cast<double>(j - i);
    auto& q = out[o++];
    q.x = static_cast<float>(sx / count);
    q.y = static_cast<float>(sy / count);
    q.z = static_cast<float>(sz / count);
    i = j;
  }
  out.width = static_cast<std::uint32_t>(out.size());
}

}  // namespace drqn::pointcloud
