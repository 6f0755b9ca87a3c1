// One closed-loop trial: the executor flies a waypoint list in the simulated plant, and the
// ground truth is logged at 120 Hz (the paper's motion-capture rate).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tetherplan/control/executor.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/tether_chain.hpp"

namespace tetherplan::control {

// kCollision is given by the planner's judgement of the flight against the scene
// (planner::AssessFlight): the plant itself knows no obstacles.
enum class TrialStatus { kCompleted, kTimeout, kStuck, kFault, kCollision };
const char* ToString(TrialStatus s);

struct FlightOptions {
  ExecutorOptions executor;
  double log_rate_hz = 120.0;
  // Whether each sample logs the ground-truth tether state (FlightSample::tether): a conversion
  // to angles at every sample, which nothing but the kept trajectories reads (a batch's flights
  // whose samples are dropped leave it out; docs/performance.md).
  bool log_tether_state = true;
  // The time limit: timeout_factor * (path length / mean speed) + timeout_margin_s.
  double timeout_factor = 3.0;
  double timeout_margin_s = 15.0;
  // Plans with tether contacts (Waypoint::contacts): the scene's edges the plant's tether may wrap
  // round (planner::ContactEdges), which the waypoints' contacts index.  Null or empty: the
  // straight tether.  Both plants wrap round them (docs/model.md, "The tether round an edge").
  std::shared_ptr<const std::vector<model::ContactEdge>> contact_edges;
  // Where the edges really are, when the map the plan and the executor use (contact_edges) is off
  // (the same edges, in the same order, moved): the plant's tether wraps round these.  Null: the
  // map is right.  What a contact a few centimetres from where the plan put it does to a flight
  // (benchmarks/contact_flights.cpp --contact-offset).
  std::shared_ptr<const std::vector<model::ContactEdge>> world_contact_edges;
  // The dynamic plant's friction coefficient where the tether bends round an edge (the capstan
  // equation: model::DynamicPlant::SetContactEdges), within [0, 2]; 0 passes the tension on
  // unchanged.  The kinematic plant has no tension and ignores it.
  double edge_friction = 0.0;

  std::string Validate() const;
};

// One row of the execution record (the contract's trajectory CSV).
struct FlightSample {
  double t_s = 0.0;
  Vec3 position = Vec3::Zero();         // ground truth
  Vec3 sensed_position = Vec3::Zero();  // what the UAV believes
  TetherState tether;                   // ground-truth tether state
  TetherState command;                  // commanded rates
  Primitive mode = Primitive::kVelocity;
  int waypoint = 0;
  // Contact flights: the ground truth's virtual reel (the last contact) and how many contacts
  // the tether holds; the origin and 0 otherwise.
  Vec3 reel = Vec3::Zero();
  int contacts = 0;
};

// Contact flights: the plant's tether wrapped round an edge, or left it.
struct ContactEvent {
  double t_s = 0.0;
  int edge = 0;  // into FlightOptions::contact_edges
  bool wrapped = true;
  Vec3 at = Vec3::Zero();  // the contact when it wrapped (or last held)
};

struct ModeSwitch {
  double t_s = 0.0;
  Primitive to = Primitive::kPosition;
  int waypoint = 0;
};

struct FlightRecord {
  TrialStatus status = TrialStatus::kCompleted;
  double time_s = 0.0;
  double time_limit_s = 0.0;
  // kFault: which fault; kStuck: which waypoint and why; kCollision: what touched what.
  std::string fault;
  std::vector<FlightSample> samples;
  std::vector<ModeSwitch> switches;
  std::vector<ContactEvent> contact_events;
  int degraded_steps = 0;
  int control_steps = 0;
  int recoveries = 0;  // apex recoveries the executor began (ApexRecovery)
  bool completed() const { return status == TrialStatus::kCompleted; }
};

// The time limit for a waypoint list (see FlightOptions).
double TimeLimit(const WaypointList& waypoints, const FlightOptions& options);

// Flies `waypoints` from rest at the first waypoint.  Deterministic in `seed`.
// Throws tetherplan::Error(kMalformedInput) on invalid options or plant parameters.
FlightRecord Fly(const WaypointList& waypoints, const model::PlantParams& plant, const FlightOptions& options,
                 std::uint64_t seed);
// The same flight into `record`, whose samples' storage is reused: a long flight logs megabytes at
// 120 Hz, and fresh storage for each of a batch's flights costs more in page faults than the
// logging itself.  Every other field of `record` is overwritten.
void FlyInto(const WaypointList& waypoints, const model::PlantParams& plant, const FlightOptions& options,
             std::uint64_t seed, FlightRecord& record);
// The executor FlyInto makes for `waypoints`: made with options.executor and Reset with the
// waypoints and options.contact_edges.  Its Reset converts every waypoint to tether coordinates;
// a batch that flies one plan many times makes it once and passes it to FlyInto below.
Executor PreparedExecutor(const WaypointList& waypoints, const FlightOptions& options);
// The same flight with `prepared` (PreparedExecutor of these waypoints and options) copied for
// it: bit for bit the flight above.
void FlyInto(const Executor& prepared, const WaypointList& waypoints, const model::PlantParams& plant,
             const FlightOptions& options, std::uint64_t seed, FlightRecord& record);

}  // namespace tetherplan::control
