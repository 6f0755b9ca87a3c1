#include "ompl_tether_space.hpp"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/motion_validity.hpp"

namespace tetherplan::planner::internal {

TetherStateSpace::TetherStateSpace(const Scene& scene) : max_length_(scene.max_length_m) {
  setName("Tether");
  auto length_elevation = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, scene.min_length_m);
  bounds.setHigh(0, scene.max_length_m);
  // The ground below, the singular cone above: theta in [0, 90 deg - kappa].  About a virtual reel
  // above the floor (a contact point, issue 22: the scene seen from it has its least height below
  // 0) the UAV may fly below the reel, down to the same cone about the downward vertical, where the
  // last segment is as singular; the ground is the validity checker's.
  bounds.setLow(1, scene.min_height_m < 0.0 ? -scene.cone().EdgeElevation() : 0.0);
  bounds.setHigh(1, scene.cone().EdgeElevation());
  length_elevation->setBounds(bounds);
  addSubspace(length_elevation, 1.0);
  addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
  lock();
}

model::TetherState TetherStateSpace::Get(const ob::State* s) {
  const auto* c = s->as<ob::CompoundState>();
  const auto* le = c->as<ob::RealVectorStateSpace::StateType>(0);
  return {le->values[0], le->values[1], c->as<ob::SO2StateSpace::StateType>(1)->value};
}

void TetherStateSpace::Set(ob::State* s, const model::TetherState& q) const {
  auto* c = s->as<ob::CompoundState>();
  auto* le = c->as<ob::RealVectorStateSpace::StateType>(0);
  le->values[0] = q.length;
  le->values[1] = q.elevation;
  auto* phi = c->as<ob::SO2StateSpace::StateType>(1);
  phi->value = q.azimuth;
  getSubspace(1)->enforceBounds(phi);  // SO2 spans [-pi, pi); WrapAngle gives (-pi, pi]
}

ob::State* TetherStateSpace::allocState() const {
  auto* state = new StateType();
  allocStateComponents(state);
  return state;
}

void TetherStateSpace::freeState(ob::State* state) const {
  auto* s = static_cast<StateType*>(state);
  for (unsigned int i = 0; i < componentCount_; ++i) components_[i]->freeState(s->components[i]);
  delete[] s->components;
  delete s;
}

Vec3 TetherStateSpace::Position(const ob::State* s) {
  const auto* t = static_cast<const StateType*>(s);
  const model::TetherState q = Get(s);
  const double key[3] = {q.length, q.elevation, q.azimuth};
  // Bit for bit (-0 is not 0 to ToCartesian's sines, nor to the atan2 of what is made of them).
  if (std::memcmp(key, t->key, sizeof key) != 0) {
    t->position = model::ToCartesian(q);
    std::memcpy(t->key, key, sizeof key);
  }
  return t->position;
}

double TetherStateSpace::distance(const ob::State* a, const ob::State* b) const {
  return (Position(a) - Position(b)).norm();
}

void TetherStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, ob::State* out) const {
  // The ends exactly (OMPL's sanity checks compare them to machine epsilon).
  if (t <= 0.0) return copyState(out, from);
  if (t >= 1.0) return copyState(out, to);
  const Vec3 p = Position(from) + t * (Position(to) - Position(from));
  const model::TetherConversion q = model::ToTether(p);
  model::TetherState state = q.state;
  // Above the reel the azimuth is undefined: keep the start's rather than an arbitrary 0.
  if (!q.azimuth_defined) state.azimuth = Get(from).azimuth;
  Set(out, state);
}

double TetherStateSpace::getMaximumExtent() const { return 2.0 * max_length_; }

bool TetherValidityChecker::isValid(const ob::State* state) const {
  return si_->satisfiesBounds(state) &&
         !CheckPoint(scene_, TetherStateSpace::Position(state), true, Report::kVerdictOnly);
}

double TetherValidityChecker::clearance(const ob::State* state) const {
  const Vec3 p = TetherStateSpace::Position(state);
  double c = scene_.cone().SignedDistance(p);
  for (const Obstacle& o : scene_.obstacles) c = std::min(c, o.Distance(p) - scene_.uav_radius_m);
  return c;
}

bool TetherMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  // OMPL's valid_/invalid_ counters are left alone: incrementing them from several threads would
  // be a data race, and this validator promises to be thread-safe.
  return !CheckMotion(scene_, TetherStateSpace::Position(s1), TetherStateSpace::Position(s2), Report::kVerdictOnly);
}

bool TetherMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                        std::pair<ob::State*, double>& last_valid) const {
  if (checkMotion(s1, s2)) return true;
  // The last valid fraction, to 1 cm: bisection would assume one transition, so walk.
  const Vec3 a = TetherStateSpace::Position(s1), b = TetherStateSpace::Position(s2);
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
  double good = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    if (CheckMotion(scene_, a, a + t * (b - a), Report::kVerdictOnly)) break;
    good = t;
  }
  last_valid.second = good;
  if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, good, last_valid.first);
  return false;
}

namespace {

// OMPL's seeds are 32-bit and 0 is not a usable one.
std::uint_fast32_t Seed32(std::uint64_t seed) {
  return static_cast<std::uint_fast32_t>(seed % 0xFFFFFFFBu + 1u);
}

// The space's sampler with a generator of its own, seeded: uniform in (L, theta) within the bounds
// and in phi, as OMPL's compound of RealVector and SO2 samplers draws them.
class SeededTetherSampler : public ob::StateSampler {
 public:
  SeededTetherSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(Seed32(seed));
    bounds_ = space->as<ob::CompoundStateSpace>()->getSubspace(0)->as<ob::RealVectorStateSpace>()->getBounds();
  }
  void sampleUniform(ob::State* state) override {
    double* le = Values(state);
    for (int i = 0; i < 2; ++i) le[i] = rng_.uniformReal(bounds_.low[i], bounds_.high[i]);
    Azimuth(state) = rng_.uniformReal(-M_PI, M_PI);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    double* le = Values(state);
    const double* from = Values(near);
    for (int i = 0; i < 2; ++i)
      le[i] = rng_.uniformReal(std::max(bounds_.low[i], from[i] - distance), std::min(bounds_.high[i], from[i] + distance));
    Azimuth(state) = Azimuth(near) + rng_.uniformReal(-distance, distance);
    space_->as<ob::CompoundStateSpace>()->getSubspace(1)->enforceBounds(
        state->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    double* le = Values(state);
    const double* from = Values(mean);
    for (int i = 0; i < 2; ++i)
      le[i] = std::clamp(rng_.gaussian(from[i], std_dev), bounds_.low[i], bounds_.high[i]);
    Azimuth(state) = rng_.gaussian(Azimuth(mean), std_dev);
    space_->as<ob::CompoundStateSpace>()->getSubspace(1)->enforceBounds(
        state->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1));
  }

 private:
  static double* Values(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values;
  }
  static const double* Values(const ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values;
  }
  static double& Azimuth(ob::State* s) { return s->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value; }
  static double Azimuth(const ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value;
  }
  ob::RealVectorBounds bounds_{2};
};

// A planner whose own generator (goal bias, roadmap expansion) is seeded.
template <class Planner>
class Seeded : public Planner {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint64_t seed) : Planner(si) { this->rng_.setLocalSeed(Seed32(seed)); }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal, const ob::OptimizationObjectivePtr& obj,
                   std::uint64_t seed)
      : og::PathSimplifier(si, goal, obj) {
    rng_.setLocalSeed(Seed32(seed));
  }
};

// Path length in metres (the space's distance).  OMPL's default informed sampler for path length
// supports only RealVector, SE2 and SE3 spaces; rejection sampling against the same admissible
// heuristic works in any space, this one included (BIT* always samples informed).
class TetherPathLength : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(problem, max_calls);
  }
};
}  // namespace

std::unique_ptr<og::SimpleSetup> MakeSetup(const Scene& scene, PlannerKind planner, std::uint64_t seed) {
  auto space = std::make_shared<TetherStateSpace>(scene);
  // Every sampler the planner allocates (RRTConnect one, PRM* two, informed sampling its base
  // sampler) gets the next seed of this query's own sequence: the allocation order is fixed.
  auto allocated = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, allocated](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededTetherSampler>(s, model::DeriveSeed(seed, 0x73616d00 + (*allocated)++));
  });
  auto setup = std::make_unique<og::SimpleSetup>(space);
  const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
  setup->setStateValidityChecker(std::make_shared<TetherValidityChecker>(si, scene));
  si->setMotionValidator(std::make_shared<TetherMotionValidator>(si, scene));
  setup->setOptimizationObjective(std::make_shared<TetherPathLength>(si));
  switch (planner) {
    case PlannerKind::kRRTConnect:
      setup->setPlanner(std::make_shared<Seeded<og::RRTConnect>>(si, model::DeriveSeed(seed, 0x706c6e)));
      break;
    case PlannerKind::kRRTstar:
      setup->setPlanner(std::make_shared<Seeded<og::RRTstar>>(si, model::DeriveSeed(seed, 0x706c6e)));
      break;
    case PlannerKind::kBITstar:
      // BIT*'s implicit graph keeps a generator of its own that OMPL gives no way to seed: it
      // draws from the process-wide sequence (ConfigureOmpl).
      setup->setPlanner(std::make_shared<og::BITstar>(si));
      break;
    case PlannerKind::kPRMstar:
      setup->setPlanner(std::make_shared<Seeded<og::PRMstar>>(si, model::DeriveSeed(seed, 0x706c6e)));
      break;
  }
  return setup;
}

void SeedSimplifier(og::SimpleSetup& setup, std::uint64_t seed) {
  const ob::ProblemDefinitionPtr& problem = setup.getProblemDefinition();
  setup.getPathSimplifier() = std::make_shared<SeededSimplifier>(
      setup.getSpaceInformation(), problem->getGoal(), problem->getOptimizationObjective(),
      model::DeriveSeed(seed, 0x73696d));
}

}  // namespace tetherplan::planner::internal

namespace tetherplan::planner::internal {

std::unique_ptr<og::SimpleSetup> MakeQuerySetup(const Scene& scene, const Vec3& start, const Vec3& goal,
                                                const DetourOptions& options) {
  Scene region = scene;
  region.max_length_m =
      std::min(scene.max_length_m, std::max(start.norm(), goal.norm()) * options.length_region_factor + 0.5);
  auto setup = MakeSetup(region, options.planner, options.seed);
  const auto* space = setup->getStateSpace()->as<TetherStateSpace>();
  ob::ScopedState<> s(setup->getStateSpace()), g(setup->getStateSpace());
  space->Set(s.get(), model::ToTether(start).state);
  space->Set(g.get(), model::ToTether(goal).state);
  setup->setStartAndGoalStates(s, g);
  return setup;
}

}  // namespace tetherplan::planner::internal
