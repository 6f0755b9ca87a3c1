// Deterministic random numbers: the same seed gives the same stream on every platform (the
// standard library's distributions are implementation-defined, so they are not used).
#pragma once

#include <cstdint>

namespace tetherplan::model {

// SplitMix64, used to expand one seed into independent stream states.
std::uint64_t SplitMix64(std::uint64_t& state);

// Derives the seed of an independent stream (a trial, a noise source) from a base seed.
std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t stream);

// xoshiro256** with a Box-Muller normal sampler.  No allocation, no global state.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { Seed(seed); }
  void Seed(std::uint64_t seed);

  std::uint64_t NextU64();
  double Uniform01();       // in [0, 1)
  double StandardNormal();  // N(0, 1)

 private:
  std::uint64_t s_[4] = {0, 0, 0, 0};
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace tetherplan::model
