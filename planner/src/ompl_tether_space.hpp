// OMPL adapters (private to tetherplan::planner; the public API speaks the project's types).
//
// TetherStateSpace: the compound of RealVector(L, theta) and SO2(phi).  Its bounds are the tether
// limits and the singular cone as an elevation bound, theta <= 90 deg - kappa; its distance is the
// Euclidean distance in metres between the two positions in the reel frame; its interpolation is
// the straight Cartesian segment (what the executor flies), converted back to tether coordinates.
// So nearest neighbours, "range" and every motion are in metres, and the subspace weights are not
// used.
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner::internal {

namespace ob = ompl::base;
namespace og = ompl::geometric;

class TetherStateSpace : public ob::CompoundStateSpace {
 public:
  // The compound state with its position in the reel frame kept beside it: the planners' nearest
  // neighbours ask for a state's distance many times, and its sines and cosines were a third of a
  // detour's time.  The position is kept with the (L, theta, phi) it was computed from, and
  // computed again whenever they differ (whoever changed them: OMPL writes a state's components
  // directly), so it is never stale and always ToCartesian's own bits.
  class StateType : public ob::CompoundState {
   public:
    mutable double key[3] = {std::nan(""), std::nan(""), std::nan("")};
    mutable Vec3 position = Vec3::Zero();
  };

  explicit TetherStateSpace(const Scene& scene);

  ob::State* allocState() const override;
  void freeState(ob::State* state) const override;

  static model::TetherState Get(const ob::State* s);
  void Set(ob::State* s, const model::TetherState& q) const;
  // Only for states of this space (allocState's).
  static Vec3 Position(const ob::State* s);

  double distance(const ob::State* a, const ob::State* b) const override;
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* out) const override;
  double getMaximumExtent() const override;

 private:
  double max_length_;
};

// Point validity (CheckPoint): const, no shared mutable state, so safe from any thread.
class TetherValidityChecker : public ob::StateValidityChecker {
 public:
  TetherValidityChecker(const ob::SpaceInformationPtr& si, const Scene& scene)
      : ob::StateValidityChecker(si), scene_(scene) {}
  bool isValid(const ob::State* state) const override;
  double clearance(const ob::State* state) const override;

 private:
  Scene scene_;
};

// Motion validity (CheckMotion): exact for limits and the cone, conservative at a stated
// resolution for obstacles (motion_validity.hpp).  Const and thread-safe.
class TetherMotionValidator : public ob::MotionValidator {
 public:
  TetherMotionValidator(const ob::SpaceInformationPtr& si, const Scene& scene)
      : ob::MotionValidator(si), scene_(scene) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override;
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override;

 private:
  Scene scene_;
};

// A SimpleSetup with the space, the checkers and the chosen planner, every random generator of
// the sampler and the planner seeded from `seed` (OMPL would otherwise draw each generator's seed
// from one process-wide sequence, so a detour would depend on what was planned before it).
std::unique_ptr<og::SimpleSetup> MakeSetup(const Scene& scene, PlannerKind planner, std::uint64_t seed);

// Replaces the setup's path simplifier (made by its solve()) with one whose generator is seeded.
void SeedSimplifier(og::SimpleSetup& setup, std::uint64_t seed);

// The setup of one detour query as PlanDetour plans it (and the benchmark measures it): the
// sampling region bounded near the leg (DetourOptions::length_region_factor), start and goal set.
std::unique_ptr<og::SimpleSetup> MakeQuerySetup(const Scene& scene, const Vec3& start, const Vec3& goal,
                                                const DetourOptions& options);

}  // namespace tetherplan::planner::internal
