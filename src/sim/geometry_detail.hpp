/// @file geometry_detail.hpp  Inline ray/primitive intersection shared by World and the
/// camera (internal header).
#pragma once

#include "drqn/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace drqn::sim::detail {

/// Ray (o + t d) against an upright box with precomputed cos/sin of its yaw. On a hit with
/// t in [0, t_max) sets t, the outward normal and returns true. Inside -> t = 0.
inline bool intersectBox(const Primitive& p, double c, double s, const double o[3],
                         const double d[3], double t_max, double& t_out, double n_out[3]) {
  const double rx = o[0] - p.x_m, ry = o[1] - p.y_m;
  const double lo[3] = {c * rx + s * ry, -s * rx + c * ry, o[2]};
  const double ld[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
  const double bmin[3] = {-p.half_x_m, -p.half_y_m, p.z_min_m};
  const double bmax[3] = {p.half_x_m, p.half_y_m, p.z_max_m};
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ld[k]) < 1e-15) {
      if (lo[k] < bmin[k] || lo[k] > bmax[k]) return false;
      continue;
    }
    const double inv = 1.0 / ld[k];
    double t0 = (bmin[k] - lo[k]) * inv, t1 = (bmax[k] - lo[k]) * inv;
    double sg = -1.0;
    if (t0 > t1) {
      std::swap(t0, t1);
      sg = 1.0;
    }
    if (t0 > t_near) {
      t_near = t0;
      axis = k;
      sign = sg;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  if (t_far < 0.0) return false;
  double t = t_near;
  if (t < 0.0) t = 0.0;  // origin inside
  if (t >= t_max) return false;
  t_out = t;
  double ln[3] = {0.0, 0.0, 0.0};
  if (axis >= 0) ln[axis] = sign;
  n_out[0] = c * ln[0] - s * ln[1];
  n_out[1] = s * ln[0] + c * ln[1];
  n_out[2] = ln[2];
  return true;
}

/// Ray against an upright cylinder (radius half_x_m) with flat caps.
inline bool intersectCylinder(const Primitive& p, const double o[3], const double d[3],
                              double t_max, double& t_out, double n_out[3]) {
  const double r = p.half_x_m;
  const double ox = o[0] - p.x_m, oy = o[1] - p.y_m;
  const double cc = ox * ox + oy * oy - r * r;
  if (cc <= 0.0 && o[2] >= p.z_min_m && o[2] <= p.z_max_m) {
    t_out = 0.0;
    n_out[0] = n_out[1] = 0.0;
    n_out[2] = 1.0;
    return true;
  }
  double best = t_max;
  bool found = false;
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a > 1e-18) {
    const double b = ox * d[0] + oy * d[1];
    const double disc = b * b - a * cc;
    if (disc >= 0.0 && cc > 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t >= 0.0 && t < best) {
        const double z = o[2] + t * d[2];
        if (z >= p.z_min_m && z <= p.z_max_m) {
          best = t;
          found = true;
          n_out[0] = (ox + t * d[0]) / r;
          n_out[1] = (oy + t * d[1]) / r;
          n_out[2] = 0.0;
        }
      }
    }
  }
  if (std::abs(d[2]) > 1e-15) {
    const double zc = d[2] < 0.0 ? p.z_max_m : p.z_min_m;
    if ((d[2] < 0.0 && o[2] >= zc) || (d[2] > 0.0 && o[2] <= zc)) {
      const double t = (zc - o[2]) / d[2];
      if (t >= 0.0 && t < best) {
        const double x = ox + t * d[0], y = oy + t * d[1];
        if (x * x + y * y <= r * r) {
          best = t;
          found = true;
          n_out[0] = n_out[1] = 0.0;
          n_out[2] = d[2] < 0.0 ? 1.0 : -1.0;
        }
      }
    }
  }
  if (found) t_out = best;
  return found;
}

}  // namespace drqn::sim::detail
