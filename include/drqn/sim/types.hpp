/// @file types.hpp  Basic types of the sim module: error type, planar pose, seeded RNG.
#pragma once

#include "drqn/core/math.hpp"
#include "drqn/core/pose.hpp"
#include "drqn/core/rng.hpp"
#include "drqn/perception/error.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace drqn::sim {

/// Thrown for bad input or bad configuration; the message names the offending file, field
/// and value (the perception module's error: the sensing chain throws it too).
using Error = perception::Error;

/// Planar pose of the robot in the world frame (core::Pose2D).
using Pose2D = core::Pose2D;

/// Wraps an angle to [-pi, pi).
using core::wrapAngle;

/// SplitMix64 finaliser: a bijective 64-bit mixing function, used to derive independent
/// seeds (for example one per environment and episode) from a base seed.
std::uint64_t mixSeed(std::uint64_t value);

/// Small, fast, seeded pseudo-random generator (xoshiro256**), identical on every platform.
/// Every random quantity of the simulator comes from one of these; none is seeded from the
/// clock.
class Rng : public core::Xoshiro256 {
 public:
  explicit Rng(std::uint64_t seed = 0) : Xoshiro256(seed) {}
  using Xoshiro256::uniform;
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  int uniformInt(int lo, int hi);
  /// Standard normal deviate (ziggurat method).
  double normal();
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
};

}  // namespace drqn::sim
