// A three-component Ornstein-Uhlenbeck process, exactly discretised: the gusts and the
// localisation drift of both plants.  No allocation.
#pragma once

#include <cmath>

#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::model {

class OuProcess3 {
 public:
  // Stationary std `sigma` per component, time constant `tau`, advanced in steps of `dt`.
  void Configure(double sigma, double tau, double dt) {
    sigma_ = sigma;
    decay_ = std::exp(-dt / tau);
    // x' = a x + sigma sqrt(1 - a^2) n, a = exp(-dt / tau): the stationary std stays sigma.
    kick_ = sigma * std::sqrt(1.0 - decay_ * decay_);
  }
  // A draw from the stationary distribution.
  void Start(Rng& rng) {
    for (int i = 0; i < 3; ++i) value_[i] = sigma_ * rng.StandardNormal();
  }
  void Advance(Rng& rng) {
    for (int i = 0; i < 3; ++i) value_[i] = decay_ * value_[i] + kick_ * rng.StandardNormal();
  }
  const Vec3& value() const { return value_; }

 private:
  double sigma_ = 0.0, decay_ = 0.0, kick_ = 0.0;
  Vec3 value_ = Vec3::Zero();
};

}  // namespace tetherplan::model
