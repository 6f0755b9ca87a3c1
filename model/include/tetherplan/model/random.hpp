// Deterministic random numbers: the same seed gives the same stream on every platform (the
// standard library's distributions are implementation-defined, so they are not used).
#pragma once

#include <cstdint>

namespace tetherplan::model {

// SplitMix64, used to expand one seed into independent stream states.
std::uint64_t SplitMix64(std::uint64_t& state);

// Derives the seed of an independent stream (a trial, a noise source) from a base seed.
std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t stream);

// The ziggurat's tables (Marsaglia & Tsang 2000, 128 layers): x[1] = R, x[i + 1] = f^-1(f(x[i]) +
// V / x[i]), x[128] = 0, and x[0] = V / f(R), the base layer's width with its tail folded in;
// f(x) = exp(-x^2 / 2) at each.  Built once, from std::exp and std::log.
struct ZigguratTables {
  double x[129];
  double f[129];
};
const ZigguratTables& Ziggurat();

// xoshiro256** with a ziggurat normal sampler.  No allocation, no global state.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : zig_(&Ziggurat()) { Seed(seed); }
  void Seed(std::uint64_t seed);

  inline std::uint64_t NextU64();
  double Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }  // in [0, 1)
  inline double StandardNormal();  // N(0, 1)

 private:
  double NormalOutsideRectangle(std::uint64_t bits, int layer, double x);
  const ZigguratTables* zig_;  // Ziggurat(), looked up once rather than per draw
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

namespace internal {
inline std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace internal

inline std::uint64_t Rng::NextU64() {
  const std::uint64_t result = internal::Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = internal::Rotl(s_[3], 45);
  return result;
}

inline double Rng::StandardNormal() {
  // One 64-bit draw: the layer from bits 0-6, the sign from bit 7, the abscissa from bits 11-63.
  // 98.8 % of draws end here, inside a layer's rectangle: no logarithm, no trigonometry (the
  // flights' hot loop draws sensing noise, gusts and drift from it).
  const std::uint64_t bits = NextU64();
  const int layer = static_cast<int>(bits & 127u);
  const ZigguratTables& z = *zig_;
  const double x = static_cast<double>(bits >> 11) * 0x1.0p-53 * z.x[layer];
  if (x < z.x[layer + 1]) return (bits & 128u) != 0 ? -x : x;
  return NormalOutsideRectangle(bits, layer, x);
}

}  // namespace tetherplan::model
