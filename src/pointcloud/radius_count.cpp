#include "drqn/pointcloud/radius_count.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace drqn::pointcloud {

std::uint64_t RadiusCounter::key(int cx, int cy, int cz) const {
  // 21 bits per axis, offset to unsigned: cells of +-1e6 radii around the origin.
  constexpr std::int64_t kOffset = 1 << 20;
  auto u = [](int c) { return static_cast<std::uint64_t>((static_cast<std::int64_t>(c) + kOffset) & 0x1FFFFF); };
  return (u(cx) << 42) | (u(cy) << 21) | u(cz);
}

void RadiusCounter::build(const Cloud& cloud, float radius_m) {
  if (!(std::isfinite(radius_m) && radius_m > 0.f)) {
    throw Error("radius count: radius must be positive, got " + std::to_string(radius_m));
  }
  cloud_ = &cloud;
  radius_ = radius_m;
  const std::size_t n = cloud.size();
  cells_.resize(n);
  cell_xyz_.resize(3 * n);
  const float inv = 1.f / radius_m;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud[i];
    const int c[3] = {static_cast<int>(std::floor(p.x * inv)), static_cast<int>(std::floor(p.y * inv)),
                      static_cast<int>(std::floor(p.z * inv))};
    cell_xyz_[3 * i] = c[0], cell_xyz_[3 * i + 1] = c[1], cell_xyz_[3 * i + 2] = c[2];
    cells_[i] = {key(c[0], c[1], c[2]), static_cast<std::uint32_t>(i)};
  }
  std::sort(cells_.begin(), cells_.end());
}

int RadiusCounter::count(std::size_t i, int cap) const {
  const auto& q = (*cloud_)[i];
  const float r2 = radius_ * radius_;
  int found = 0;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const std::uint64_t k = key(cell_xyz_[3 * i] + dx, cell_xyz_[3 * i + 1] + dy, cell_xyz_[3 * i + 2] + dz);
        auto it = std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(k, std::uint32_t{0}));
        for (; it != cells_.end() && it->first == k; ++it) {
          if (it->second == i) continue;
          const auto& p = (*cloud_)[it->second];
          const float ex = p.x - q.x, ey = p.y - q.y, ez = p.z - q.z;
          if (ex * ex + ey * ey + ez * ez < r2 && ++found >= cap) return found;
        }
      }
    }
  }
  return found;
}

std::size_t radiusRescue(const Cloud& cloud, float radius_m, int min_neighbors, RadiusCounter& counter,
                         std::vector<char>& keep) {
  if (keep.size() != cloud.size()) throw Error("radius rescue: keep mask size differs from the cloud's");
  if (min_neighbors < 1) throw Error("radius rescue: min_neighbors must be >= 1, got " + std::to_string(min_neighbors));
  if (std::all_of(keep.begin(), keep.end(), [](char k) { return k != 0; })) return 0;
  counter.build(cloud, radius_m);
  std::size_t rescued = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!keep[i] && counter.count(i, min_neighbors) >= min_neighbors) keep[i] = 1, ++rescued;
  }
  return rescued;
}

}  // namespace drqn::pointcloud
