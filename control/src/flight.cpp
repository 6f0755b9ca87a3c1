#include "tetherplan/control/flight.hpp"

#include <cmath>
#include <sstream>
#include <type_traits>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/dynamic_plant.hpp"
#include "tetherplan/model/kinematic_plant.hpp"
#include "tetherplan/model/plant.hpp"

namespace tetherplan::control {

const char* ToString(TrialStatus s) {
  switch (s) {
    case TrialStatus::kCompleted:
      return "completed";
    case TrialStatus::kTimeout:
      return "timeout";
    case TrialStatus::kStuck:
      return "stuck";
    case TrialStatus::kFault:
      return "fault";
    case TrialStatus::kCollision:
      return "collision";
  }
  return "completed";
}

std::string FlightOptions::Validate() const {
  std::string why = executor.Validate();
  if (!why.empty()) return why;
  std::ostringstream os;
  if (!(std::isfinite(log_rate_hz) && log_rate_hz > 0.0 && log_rate_hz <= 10000.0))
    os << "log_rate_hz = " << log_rate_hz << " must be within (0, 10000]";
  else if (!(std::isfinite(timeout_factor) && timeout_factor >= 1.0))
    os << "timeout_factor = " << timeout_factor << " must be finite and >= 1";
  else if (!(std::isfinite(timeout_margin_s) && timeout_margin_s >= 0.0))
    os << "timeout_margin_s = " << timeout_margin_s << " must be finite and >= 0";
  else if (!(std::isfinite(edge_friction) && edge_friction >= 0.0 && edge_friction <= 2.0))
    os << "edge-friction " << edge_friction << " must be within [0, 2]";
  return os.str();
}

double TimeLimit(const WaypointList& waypoints, const FlightOptions& options) {
  // Position control has no speed of its own; the leg's nominal speed still sets the pace.
  double seconds = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const double speed = std::max(waypoints[i].speed_mps, 1e-3);
    seconds += (waypoints[i].position - waypoints[i - 1].position).norm() / speed;
  }
  return options.timeout_factor * seconds + options.timeout_margin_s;
}

namespace {

// The closed loop on a concrete plant type: the physics steps between two control steps are the
// hot loop of every flight, and through the final class their calls are direct (time_s and dt_s
// inlined) rather than virtual.
template <typename P>
ExecutorState RunLoop(P& plant, Executor& executor, const FlightOptions& options, FlightRecord& record) {
  // The plants that wrap their tether round contact edges.
  constexpr bool kWraps = std::is_same_v<P, model::KinematicPlant> || std::is_same_v<P, model::DynamicPlant>;
  const double control_dt = 1.0 / options.executor.control_rate_hz;
  const double log_dt = 1.0 / options.log_rate_hz;
  record.samples.reserve(static_cast<std::size_t>(record.time_limit_s / log_dt) + 2);

  ExecutorOutput out;
  ExecutorState state = ExecutorState::kRunning;
  std::int64_t control_tick = 0, log_tick = 0;
  auto log_due = [&] { return static_cast<double>(log_tick) * log_dt <= plant.time_s() + 1e-12; };
  auto log_sample = [&] {
    FlightSample s;
    s.t_s = static_cast<double>(log_tick) * log_dt;
    s.position = plant.Position();
    s.sensed_position = out.sensed_position;
    if (options.log_tether_state) s.tether = plant.Tether();
    s.command = out.rates;
    s.mode = out.mode;
    s.waypoint = out.waypoint;
    if constexpr (kWraps) {
      if (plant.has_contacts()) {
        s.reel = plant.virtual_reel();
        s.contacts = static_cast<int>(plant.tether_chain().wrapped().size());
      }
    }
    record.samples.push_back(s);
    ++log_tick;
  };
  // Contact flights: the tether's wraps and unwraps, seen at each control step.
  std::vector<int> held;
  auto note_contacts = [&] {
    if constexpr (kWraps) {
      if (!plant.has_contacts()) return;
      const model::WrappedTether& t = plant.tether_chain();
      const std::vector<int>& now = t.wrapped();
      std::size_t common = 0;
      while (common < held.size() && common < now.size() && held[common] == now[common]) ++common;
      for (std::size_t i = held.size(); i-- > common;)
        record.contact_events.push_back({plant.time_s(), held[i], false, Vec3::Zero()});
      for (std::size_t i = common; i < now.size(); ++i)
        record.contact_events.push_back({plant.time_s(), now[i], true, t.chain().contacts[i]});
      if (common != held.size() || common != now.size()) held.assign(now.begin(), now.end());
    }
  };
  note_contacts();  // a flight that starts wrapped: its contacts at 0 s

  while (true) {
    const model::SensorReading reading = plant.Sense();
    state = executor.Step(reading, out);
    ++record.control_steps;
    if (out.status == StepStatus::kDegraded) ++record.degraded_steps;
    if (out.switched) record.switches.push_back({plant.time_s(), out.mode, out.waypoint});
    note_contacts();
    // The dynamic plant's flight controller turns the rates into a velocity about the reel the
    // executor believes the last segment is about (the kinematic plant's rates are its own).
    if constexpr (std::is_same_v<P, model::DynamicPlant>) {
      if (plant.has_contacts()) plant.CommandFrame(executor.virtual_reel(), executor.wrapped_m());
    }
    plant.Command(out.rates);
    while (log_due()) log_sample();
    if (state != ExecutorState::kRunning) break;
    if (plant.time_s() >= record.time_limit_s) break;
    ++control_tick;
    const double next_control = static_cast<double>(control_tick) * control_dt;
    const double half_dt = 0.5 * plant.dt_s();
    while (plant.time_s() + half_dt < next_control) {
      plant.Step();
      while (log_due()) log_sample();
    }
  }
  return state;
}

}  // namespace

FlightRecord Fly(const WaypointList& waypoints, const model::PlantParams& plant_params, const FlightOptions& options,
                 std::uint64_t seed) {
  FlightRecord record;
  FlyInto(waypoints, plant_params, options, seed, record);
  return record;
}

Executor PreparedExecutor(const WaypointList& waypoints, const FlightOptions& options) {
  const std::string why = options.Validate();
  if (!why.empty()) throw Error(ErrorKind::kMalformedInput, "flight: " + why);
  Executor executor(options.executor);
  executor.Reset(waypoints, options.contact_edges ? options.contact_edges.get() : nullptr);
  return executor;
}

void FlyInto(const WaypointList& waypoints, const model::PlantParams& plant_params, const FlightOptions& options,
             std::uint64_t seed, FlightRecord& record) {
  FlyInto(PreparedExecutor(waypoints, options), waypoints, plant_params, options, seed, record);
}

void FlyInto(const Executor& prepared, const WaypointList& waypoints, const model::PlantParams& plant_params,
             const FlightOptions& options, std::uint64_t seed, FlightRecord& record) {
  const std::unique_ptr<model::Plant> plant_ptr = model::MakePlant(plant_params);
  model::Plant& plant = *plant_ptr;
  Executor executor = prepared;

  std::vector<FlightSample> storage = std::move(record.samples);
  storage.clear();
  record = FlightRecord{};
  record.samples = std::move(storage);
  record.time_limit_s = TimeLimit(waypoints, options);
  const model::TetherState start = waypoints.empty() ? model::TetherState{plant_params.min_length_m, 0.0, 0.0}
                                                     : model::ToTether(waypoints.front().position).state;
  const bool contacts = options.contact_edges && !options.contact_edges->empty();
  if (contacts) {
    auto* kinematic = dynamic_cast<model::KinematicPlant*>(&plant);
    auto* dynamic = dynamic_cast<model::DynamicPlant*>(&plant);
    const std::vector<model::ContactEdge>& world =
        options.world_contact_edges ? *options.world_contact_edges : *options.contact_edges;
    if (world.size() != options.contact_edges->size())
      throw Error(ErrorKind::kUsage, "flight: the world's " + std::to_string(world.size()) +
                                         " contact edges are not the map's " +
                                         std::to_string(options.contact_edges->size()));
    if (kinematic)
      kinematic->SetContactEdges(world);
    else if (dynamic)
      dynamic->SetContactEdges(world, options.edge_friction);
    std::vector<int> wrapped;
    if (!waypoints.empty())
      for (const TetherContact& c : waypoints.front().contacts) wrapped.push_back(c.edge);
    for (int e : wrapped)
      if (e < 0 || e >= static_cast<int>(options.contact_edges->size()))
        throw Error(ErrorKind::kMalformedInput, "flight: waypoint 0's contact edge " + std::to_string(e) +
                                                    " is not one of the scene's " +
                                                    std::to_string(options.contact_edges->size()) + " edges");
    const Vec3 at = waypoints.empty() ? model::ToCartesian(start) : waypoints.front().position;
    if (kinematic)
      kinematic->ResetWrapped(at, wrapped, seed);
    else if (dynamic)
      dynamic->ResetWrapped(at, wrapped, seed);
  } else {
    plant.Reset(start, seed);
  }
  ExecutorState state;
  if (auto* kinematic = dynamic_cast<model::KinematicPlant*>(&plant))
    state = RunLoop(*kinematic, executor, options, record);
  else if (auto* dynamic = dynamic_cast<model::DynamicPlant*>(&plant))
    state = RunLoop(*dynamic, executor, options, record);
  else
    state = RunLoop(plant, executor, options, record);
  record.time_s = plant.time_s();
  record.recoveries = executor.recoveries();
  switch (state) {
    case ExecutorState::kCompleted:
      record.status = TrialStatus::kCompleted;
      break;
    case ExecutorState::kStuck: {
      record.status = TrialStatus::kStuck;
      // Which waypoint, how close the UAV believed it got, and where it was held (an elevation at
      // the plant's stop says the apex; elsewhere, the waypoint is out of the primitive's reach).
      const int k = executor.waypoint();
      const Vec3& w = waypoints[static_cast<std::size_t>(k)].position;
      const double stop_deg = options.executor.limits.max_elevation_deg;
      const double elevation_deg = plant.Tether().elevation * model::kRadToDeg;
      std::ostringstream os;
      os.precision(3);
      os << "waypoint " << k << " (" << w.x() << ", " << w.y() << ", " << w.z() << "): no closer than "
         << executor.closest_distance_m() << " m for " << options.executor.stuck_time_s << " s, held at elevation "
         << elevation_deg << " deg"
         << (stop_deg < 90.0 && elevation_deg >= stop_deg - 0.5 ? " (the plant's elevation stop)" : "");
      if (record.recoveries > 0) os << ", after " << record.recoveries << " apex recovery attempt(s)";
      record.fault = os.str();
      if (executor.contact_unconfirmed())
        record.fault = "contact_unconfirmed: the wrap or unwrap planned on the leg to " + record.fault;
      break;
    }
    case ExecutorState::kFault:
      record.status = TrialStatus::kFault;
      record.fault = executor.fault_reason();
      break;
    case ExecutorState::kRunning:
      record.status = TrialStatus::kTimeout;
      break;
  }
}

}  // namespace tetherplan::control
