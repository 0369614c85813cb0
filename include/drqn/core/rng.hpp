/// @file rng.hpp  The one pseudo-random engine of the project: xoshiro256** seeded through
/// SplitMix64 (Blackman and Vigna), identical on every platform. sim::Rng and rl::Rng add their
/// distributions on top of it.
#pragma once

#include <array>
#include <cstdint>

namespace drqn::core {

/// SplitMix64: advances `state` by the golden-ratio increment and returns its mixed value.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// SplitMix64's output for one value: a bijective 64-bit mixing function, used to derive
/// independent seeds (one per environment and episode, say) from a base seed.
inline std::uint64_t mixSeed(std::uint64_t value) { return splitmix64(value); }

/// xoshiro256**: 256 bits of state, period 2^256 − 1. Its sequence depends only on the seed;
/// the state can be saved and restored.
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed = 0) { reseed(seed); }
  /// Restarts the stream from a seed (expanded with SplitMix64).
  void reseed(std::uint64_t seed) {
    for (auto& v : s_) v = splitmix64(seed);
  }
  /// Next raw 64-bit value.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1), from the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// The full state (for checkpoints).
  std::array<std::uint64_t, 4> state() const { return s_; }
  void setState(const std::array<std::uint64_t, 4>& s) { s_ = s; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace drqn::core
