#include "tetherplan/model/random.hpp"

#include <cmath>

namespace tetherplan::model {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t stream) {
  std::uint64_t s = base_seed ^ (0xA0761D6478BD642Full * (stream + 1));
  SplitMix64(s);
  return SplitMix64(s);
}

void Rng::Seed(std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (auto& word : s_) word = SplitMix64(sm);
}

namespace {

double Gauss(double x) { return std::exp(-0.5 * x * x); }

ZigguratTables MakeZiggurat() {
  // R and V for 128 layers (Marsaglia & Tsang, "The Ziggurat Method for Generating Random
  // Variables", J. Stat. Softw. 5(8), 2000): every layer, and the base with its tail, has area V.
  constexpr double kR = 3.442619855899, kV = 9.91256303526217e-3;
  ZigguratTables z{};
  z.x[0] = kV / Gauss(kR);
  z.x[1] = kR;
  for (int i = 1; i < 127; ++i) z.x[i + 1] = std::sqrt(-2.0 * std::log(Gauss(z.x[i]) + kV / z.x[i]));
  z.x[128] = 0.0;
  for (int i = 0; i <= 128; ++i) z.f[i] = Gauss(z.x[i]);
  return z;
}

}  // namespace

const ZigguratTables& Ziggurat() {
  static const ZigguratTables tables = MakeZiggurat();
  return tables;
}

double Rng::NormalOutsideRectangle(std::uint64_t bits, int layer, double x) {
  const ZigguratTables& z = *zig_;
  for (;;) {
    const bool negative = (bits & 128u) != 0;
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964): exact, by rejection from an exponential.
      const double r = z.x[1];
      double a = 0.0, b = 0.0;
      do {
        a = -std::log(1.0 - Uniform01()) / r;
        b = -std::log(1.0 - Uniform01());
      } while (b + b < a * a);
      return negative ? -(r + a) : r + a;
    }
    // The wedge between the layer's inner rectangle and the curve: under it or not.
    const double y = z.f[layer] + Uniform01() * (z.f[layer + 1] - z.f[layer]);
    if (y < Gauss(x)) return negative ? -x : x;
    // Rejected: a fresh draw, as StandardNormal makes it.
    bits = NextU64();
    layer = static_cast<int>(bits & 127u);
    x = static_cast<double>(bits >> 11) * 0x1.0p-53 * z.x[layer];
    if (x < z.x[layer + 1]) return (bits & 128u) != 0 ? -x : x;
  }
}

}  // namespace tetherplan::model
