/// @file types.cpp  Seed mixing and the normal deviates of the generator.
#include "drqn/sim/types.hpp"
#include "drqn/core/math.hpp"

#include <cmath>

namespace drqn::sim {

std::uint64_t mixSeed(std::uint64_t value) { return core::mixSeed(value); }

int Rng::uniformInt(int lo, int hi) {
  if (hi <= lo) return lo;
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(next() % span);
}

namespace {
// Ziggurat tables (Marsaglia & Tsang 2000, 128 layers), built once.
struct Ziggurat {
  std::uint32_t kn[128];
  double wn[128], fn[128];
  Ziggurat() {
    const double m1 = 2147483648.0, vn = 9.91256303526217e-3;
    double dn = 3.442619855899, tn = dn;
    const double q = vn / std::exp(-0.5 * dn * dn);
    kn[0] = static_cast<std::uint32_t>((dn / q) * m1);
    kn[1] = 0;
    wn[0] = q / m1;
    wn[127] = dn / m1;
    fn[0] = 1.0;
    fn[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
      kn[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
      tn = dn;
      fn[i] = std::exp(-0.5 * dn * dn);
      wn[i] = dn / m1;
    }
  }
};
const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}
}  // namespace

double Rng::normal() {
  // Ziggurat with the layer index and the value taken from different bits of one draw.
  const Ziggurat& z = ziggurat();
  constexpr double kR = 3.442619855899;
  for (;;) {
    const std::uint64_t r = next();
    const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(r >> 32));
    const int iz = static_cast<int>(r & 127u);
    const std::uint32_t ahz = hz < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz))
                                     : static_cast<std::uint32_t>(hz);
    const double x = hz * z.wn[iz];
    if (ahz < z.kn[iz]) return x;
    if (iz == 0) {  // the tail beyond kR
      double xt, yt;
      do {
        double u1 = uniform(), u2 = uniform();
        while (u1 <= 0.0) u1 = uniform();
        while (u2 <= 0.0) u2 = uniform();
        xt = -std::log(u1) / kR;
        yt = -std::log(u2);
      } while (yt + yt < xt * xt);
      return hz > 0 ? kR + xt : -kR - xt;
    }
    if (z.fn[iz] + uniform() * (z.fn[iz - 1] - z.fn[iz]) < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace drqn::sim
