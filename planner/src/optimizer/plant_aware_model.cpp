#include "tetherplan/planner/plant_aware_model.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"

namespace tetherplan::planner {

// The shipped models' text (planner/CMakeLists.txt embeds data/models/*.json; empty when absent).
namespace embedded {
extern const char* const kKinematicModel;
extern const char* const kDynamicModel;
}  // namespace embedded

namespace {

constexpr int kSegments = 0, kSpeed = 1, kRadius = 2, kShare = 3;

NetworkInput Constant(double v) { return {v, 0.0, 0.0, -1}; }

// log(max(v, floor)): the plant's fields and the geometry's scales enter as logarithms, so that a
// field scaled by a factor moves its input by the same amount wherever it starts.
double Log(double v, double floor) { return std::log(std::max(v, floor)); }

// The bow and its derivatives over the count (prediction_model.hpp: bow(x) = c / (x^2 + d)).
NetworkInput BowInput(const LegGeometry& leg, double x) {
  const double q = x * x + leg.bow_d;
  return {leg.bow_c / q, -2.0 * leg.bow_c * x / (q * q), leg.bow_c * (6.0 * x * x - 2.0 * leg.bow_d) / (q * q * q),
          kSegments};
}

}  // namespace

const std::vector<std::string>& LegModelInputNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"log_segments",      "log_sub_leg_length", "bow_m",
                               "log_speed",         "azimuth_rate_demand", "elevation_rate_demand",
                               "reel_rate_demand",  "acceptance_radius_m", "radius_over_length",
                               "log_length",        "sin_half_start_turn", "sin_half_end_turn",
                               "start_elevation",   "end_elevation",       "log_start_tether_length",
                               "log_end_tether_length", "azimuth_sweep",   "log_min_axis_radius",
                               "max_elevation",     "first_leg",           "last_leg",
                               "composite"};
    for (const auto& [name, value] : PlantFeatureValues(model::PlantParams{})) n.push_back("log_" + name);
    return n;
  }();
  return names;
}

namespace {

// The inputs the choice moves: LegModelInputs' first kChoiceInputs.
void ChoiceInputs(const LegGeometry& leg, const LegChoice& c, const model::PlantParams& p, NetworkInput* in) {
  const double x = std::max(c.segments, 1e-3), v = std::max(c.speed_mps, 1e-3), r = c.acceptance_radius_m;
  const double l = std::max(leg.length_m, 1e-3);
  const double axis = std::max(leg.min_axis_radius_m, 0.02);
  const double az_cap = std::max(p.max_azimuth_rate_radps, 1e-6) * axis;
  const double el_cap = std::max(p.max_elevation_rate_radps, 1e-6) * std::max(leg.min_length_m, 0.1);
  const double reel_cap = std::max(p.max_length_rate_mps, 1e-6);
  in[0] = {std::log(x), 1.0 / x, -1.0 / (x * x), kSegments};
  in[1] = {std::log(l) - std::log(x), -1.0 / x, 1.0 / (x * x), kSegments};
  in[2] = BowInput(leg, x);
  in[3] = {std::log(v), 1.0 / v, -1.0 / (v * v), kSpeed};
  // How much of what the plant can follow along the leg the speed asks for (the apex's azimuth
  // rate, L theta-dot, the reel).
  in[4] = {v / az_cap, 1.0 / az_cap, 0.0, kSpeed};
  in[5] = {v / el_cap, 1.0 / el_cap, 0.0, kSpeed};
  in[6] = {v / reel_cap, 1.0 / reel_cap, 0.0, kSpeed};
  in[7] = {r, 1.0, 0.0, kRadius};
  in[8] = {r / l, 1.0 / l, 0.0, kRadius};
}

}  // namespace

std::vector<NetworkInput> LegModelInputs(const LegGeometry& leg, const LegChoice& c, const model::PlantParams& p,
                                         control::ControllerKind controller) {
  const double l = std::max(leg.length_m, 1e-3);
  const double axis = std::max(leg.min_axis_radius_m, 0.02);
  std::vector<NetworkInput> in(kChoiceInputs);
  in.reserve(LegModelInputNames().size());
  ChoiceInputs(leg, c, p, in.data());
  in.push_back(Constant(std::log(l)));
  in.push_back(Constant(std::sin(0.5 * leg.start_turn_rad)));
  in.push_back(Constant(std::sin(0.5 * leg.end_turn_rad)));
  in.push_back(Constant(leg.start_state.elevation));
  in.push_back(Constant(leg.end_state.elevation));
  in.push_back(Constant(Log(leg.start_state.length, 0.05)));
  in.push_back(Constant(Log(leg.end_state.length, 0.05)));
  in.push_back(Constant(leg.azimuth_sweep_rad));
  in.push_back(Constant(std::log(axis)));
  in.push_back(Constant(leg.max_elevation_rad));
  in.push_back(Constant(leg.first ? 1.0 : 0.0));
  in.push_back(Constant(leg.last ? 1.0 : 0.0));
  in.push_back(Constant(controller == control::ControllerKind::kComposite ? 1.0 : 0.0));
  for (const auto& f : PlantFeatureFields().shared) in.push_back(Constant(Log(p.*f.second, 1e-9)));
  for (const auto& f : PlantFeatureFields().dynamic) in.push_back(Constant(Log(p.dynamic.*f.second, 1e-9)));
  return in;
}

const PlantFeatureFieldList& PlantFeatureFields() {
  using P = model::PlantParams;
  using D = model::DynamicParams;
  static const PlantFeatureFieldList fields{
      {{"reel_time_constant_s", &P::reel_time_constant_s},
       {"airframe_time_constant_s", &P::airframe_time_constant_s},
       {"max_length_rate_mps", &P::max_length_rate_mps},
       {"max_elevation_rate_radps", &P::max_elevation_rate_radps},
       {"max_azimuth_rate_radps", &P::max_azimuth_rate_radps},
       {"max_length_accel_mps2", &P::max_length_accel_mps2},
       {"max_angular_accel_radps2", &P::max_angular_accel_radps2},
       {"gust_std_mps", &P::gust_std_mps},
       {"gust_time_constant_s", &P::gust_time_constant_s},
       {"localisation_drift_std_m", &P::localisation_drift_std_m},
       {"localisation_drift_time_constant_s", &P::localisation_drift_time_constant_s},
       {"direction_noise_std_deg", &P::direction_noise_std_deg},
       {"length_noise_std_m", &P::length_noise_std_m}},
      {{"mass_kg", &D::mass_kg},
       {"attitude_time_constant_s", &D::attitude_time_constant_s},
       {"motor_time_constant_s", &D::motor_time_constant_s},
       {"drag_area_m2", &D::drag_area_m2},
       {"tether_mass_kg_per_m", &D::tether_mass_kg_per_m},
       {"max_speed_mps", &D::max_speed_mps}}};
  return fields;
}

std::vector<std::pair<std::string, double>> PlantFeatureValues(const model::PlantParams& plant) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& f : PlantFeatureFields().shared) out.emplace_back(f.first, plant.*f.second);
  for (const auto& f : PlantFeatureFields().dynamic) out.emplace_back(std::string("dynamic.") + f.first, plant.dynamic.*f.second);
  return out;
}

LegChoice AsFlown(const LegGeometry& leg, const LegChoice& choice, control::ControllerKind controller,
                  const control::SingularityGuard& guard) {
  LegChoice c = choice;
  if (AsFlownFixesShare(leg, controller) && c.guarded)
    c.velocity_share = leg.min_axis_radius_m > guard.exit_radius_m ? 1.0 : 0.0;
  return c;
}

std::string PlantAwareModel::OutsideBand(const model::PlantParams& plant) const {
  std::ostringstream os;
  if (plant.model != plant_model) {
    os << "the plant is " << model::ToString(plant.model) << ", the model " << model::ToString(plant_model);
    return os.str();
  }
  const bool dynamic = plant_model == model::PlantModel::kDynamic;
  for (const auto& [name, value] : PlantFeatureValues(plant)) {
    if (!dynamic && name.rfind("dynamic.", 0) == 0) continue;
    const auto it = trained_band.find(name);
    if (it == trained_band.end()) continue;
    // A relative tolerance: the band's own ends are inside it.
    const double lo = it->second.first, hi = it->second.second;
    const double tol = 1e-9 * std::max(std::abs(lo), std::abs(hi));
    if (value < lo - tol || value > hi + tol) {
      os << name << " " << value << " is outside the model's trained band [" << lo << ", " << hi << "]";
      return os.str();
    }
  }
  return "";
}

namespace {

// A smooth floor at zero for a predicted error, angle or chance: softplus with a small scale,
// and its first and second derivatives.  The networks are fitted to non-negative targets, but a
// fit may dip below zero at the edge of the data.
struct Floored {
  double value, d1, d2;
};
Floored SmoothFloor(double y, double scale) {
  const double t = y / scale;
  if (t > 30.0) return {y, 1.0, 0.0};
  const double e = std::exp(t);
  const double s = e / (1.0 + e);
  return {scale * std::log1p(e), s, s * (1.0 - s) / scale};
}
constexpr double kOutputFloorScale[kLegModelOutputs] = {0.002, 0.02, 0.002};


// The band's mean of one primitive's floored, weighted outputs; outputs(k) is plant k's.
template <class Outputs>
PrimitiveObjective Combine(std::size_t plants, double w, bool derivatives, Outputs outputs) {
  PrimitiveObjective out;
  const double weights[kLegModelOutputs] = {1.0, w, kUnfinishedPenaltyM};
  for (std::size_t k = 0; k < plants; ++k) {
    const NetworkOutput y = outputs(k);
    for (int o = 0; o < kLegModelOutputs; ++o) {
      const Floored f = SmoothFloor(y.value[o], kOutputFloorScale[o]);
      if (o == 0) out.error_m += f.value;
      if (o == 1) out.angle_deg += f.value;
      out.value += weights[o] * f.value;
      if (!derivatives) continue;
      for (int j = 0; j < 3; ++j) {
        out.gradient[j] += weights[o] * f.d1 * y.gradient[o][j];
        for (int i = 0; i < 3; ++i)
          out.hessian[j][i] +=
              weights[o] * (f.d2 * y.gradient[o][j] * y.gradient[o][i] + f.d1 * y.hessian[o][j][i]);
      }
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(plants, 1));
  out.value /= n;
  out.error_m /= n;
  out.angle_deg /= n;
  for (int j = 0; j < 3; ++j) {
    out.gradient[j] /= n;
    for (int i = 0; i < 3; ++i) out.hessian[j][i] /= n;
  }
  return out;
}

PrimitiveObjective EvaluatePrimitive(const LegNetwork& net, const LegGeometry& leg, const LegChoice& choice,
                                 const std::vector<model::PlantParams>& plants, control::ControllerKind controller,
                                 double w) {
  return Combine(plants.size(), w, true, [&](std::size_t k) {
    return net.EvaluateWithDerivatives(LegModelInputs(leg, choice, plants[k], controller));
  });
}

}  // namespace

LegObjective PlantAwareModel::Leg(const LegGeometry& leg, const LegChoice& choice,
                                  const std::vector<model::PlantParams>& plants, control::ControllerKind controller,
                                  double w) const {
  // Both primitives' values: the share's derivatives need them wherever it sits.
  return BlendPrimitives(EvaluatePrimitive(velocity, leg, choice, plants, controller, w),
               EvaluatePrimitive(position, leg, choice, plants, controller, w), choice.velocity_share);
}

PreparedLeg PlantAwareModel::Prepare(const LegGeometry& leg, const std::vector<model::PlantParams>& plants,
                                     control::ControllerKind controller) const {
  PreparedLeg out;
  const LegNetwork* nets[2] = {&velocity, &position};
  for (const model::PlantParams& plant : plants) {
    const std::vector<NetworkInput> in = LegModelInputs(leg, LegChoice{}, plant, controller);
    std::vector<double> x(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) x[i] = in[i].value;
    for (int p = 0; p < 2; ++p) out.preactivation[p].push_back(nets[p]->PartialPreactivation(x.data(), kChoiceInputs));
  }
  return out;
}

// The choice inputs that depend on the plant (the speed's share of its rate limits, ChoiceInputs
// 4-6) and the ones that do not, which a band's evaluations share.
constexpr int kPlantChoiceInputs[] = {4, 5, 6};
constexpr int kSharedChoiceInputs[] = {0, 1, 2, 3, 7, 8};
static_assert(std::size(kPlantChoiceInputs) + std::size(kSharedChoiceInputs) == kChoiceInputs);

LegObjective PlantAwareModel::Leg(const LegGeometry& leg, const PreparedLeg& prepared, const LegChoice& choice,
                                  const std::vector<model::PlantParams>& plants, double w, bool derivatives) const {
  const std::array<PrimitiveObjective, 2> values = Primitives(leg, prepared, choice, plants, w, derivatives);
  return BlendPrimitives(values[0], values[1], choice.velocity_share);
}

void PlantAwareModel::LegAtShares(const LegGeometry& leg, const PreparedLeg& prepared, const LegChoice& choice,
                                  const std::vector<model::PlantParams>& plants, double w, const double* shares,
                                  int count, LegObjective* out) const {
  // The primitives do not depend on the share: evaluated once, blended per share (the same bits
  // as Leg() at each share).
  const std::array<PrimitiveObjective, 2> values = Primitives(leg, prepared, choice, plants, w, false);
  for (int i = 0; i < count; ++i) out[i] = BlendPrimitives(values[0], values[1], shares[i]);
}

std::array<PrimitiveObjective, 2> PlantAwareModel::Primitives(const LegGeometry& leg, const PreparedLeg& prepared,
                                                              const LegChoice& choice,
                                                              const std::vector<model::PlantParams>& plants, double w,
                                                              bool derivatives) const {
  const LegNetwork* nets[2] = {&velocity, &position};
  std::array<PrimitiveObjective, 2> values;
  thread_local LegNetwork::HiddenState shared;
  // Each plant's choice inputs (thread-local: no allocation in Ipopt's loop once grown).
  thread_local std::vector<std::array<NetworkInput, kChoiceInputs>> in;
  in.resize(plants.size());
  for (std::size_t k = 0; k < plants.size(); ++k) ChoiceInputs(leg, choice, plants[k], in[k].data());
  for (int p = 0; p < 2; ++p) {
    const LegNetwork& net = *nets[p];
    // The shared inputs once for the band (from zero pre-activations), then each plant's own.
    shared.Reset(net.hidden());
    if (!plants.empty())
      net.AccumulateInputs(in[0].data(), kSharedChoiceInputs, static_cast<int>(std::size(kSharedChoiceInputs)),
                           derivatives, shared);
    values[p] = Combine(plants.size(), w, derivatives, [&](std::size_t k) {
      return net.OutputWith(prepared.preactivation[p][k].data(), shared, in[k].data(), kPlantChoiceInputs,
                            static_cast<int>(std::size(kPlantChoiceInputs)), derivatives);
    });
  }
  return values;
}

namespace {

using Json = nlohmann::ordered_json;

Json VectorJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
Json MatrixJson(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    a.push_back(row);
  }
  return a;
}
Json NetworkJson(const LegNetwork& n) {
  Json j;
  j["hidden"] = n.hidden();
  j["in_mean"] = VectorJson(n.in_mean);
  j["in_scale"] = VectorJson(n.in_scale);
  j["out_mean"] = VectorJson(n.out_mean);
  j["out_scale"] = VectorJson(n.out_scale);
  j["w1"] = MatrixJson(n.w1);
  j["b1"] = VectorJson(n.b1);
  j["w2"] = MatrixJson(n.w2);
  j["b2"] = VectorJson(n.b2);
  return j;
}

[[noreturn]] void Bad(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

Eigen::VectorXd ReadVector(const Json& j, const char* key, Eigen::Index size, const std::string& source) {
  if (!j.contains(key) || !j[key].is_array() || static_cast<Eigen::Index>(j[key].size()) != size)
    Bad(source, std::string("\"") + key + "\" must be an array of " + std::to_string(size) + " numbers");
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    const Json& e = j[key][static_cast<std::size_t>(i)];
    if (!e.is_number() || !std::isfinite(e.get<double>())) Bad(source, std::string("\"") + key + "\" has a non-number");
    v[i] = e.get<double>();
  }
  return v;
}

Eigen::MatrixXd ReadMatrix(const Json& j, const char* key, Eigen::Index rows, Eigen::Index cols,
                           const std::string& source) {
  if (!j.contains(key) || !j[key].is_array() || static_cast<Eigen::Index>(j[key].size()) != rows)
    Bad(source, std::string("\"") + key + "\" must have " + std::to_string(rows) + " rows");
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Json& row = j[key][static_cast<std::size_t>(r)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
      Bad(source, std::string("\"") + key + "\" rows must have " + std::to_string(cols) + " numbers");
    for (Eigen::Index c = 0; c < cols; ++c) {
      const Json& e = row[static_cast<std::size_t>(c)];
      if (!e.is_number() || !std::isfinite(e.get<double>())) Bad(source, std::string("\"") + key + "\" has a non-number");
      m(r, c) = e.get<double>();
    }
  }
  return m;
}

LegNetwork ReadNetwork(const Json& j, const std::string& source) {
  if (!j.is_object()) Bad(source, "a network must be an object");
  model::OnlyKeys(j, {"hidden", "in_mean", "in_scale", "out_mean", "out_scale", "w1", "b1", "w2", "b2"}, source, "");
  const Eigen::Index n = static_cast<Eigen::Index>(LegModelInputNames().size()), k = kLegModelOutputs;
  if (!j.contains("hidden") || !j["hidden"].is_number_integer() || j["hidden"].get<int>() < 1 ||
      j["hidden"].get<int>() > 1024)
    Bad(source, "\"hidden\" must be an integer within [1, 1024]");
  const Eigen::Index m = j["hidden"].get<int>();
  LegNetwork net;
  net.in_mean = ReadVector(j, "in_mean", n, source);
  net.in_scale = ReadVector(j, "in_scale", n, source);
  net.out_mean = ReadVector(j, "out_mean", k, source);
  net.out_scale = ReadVector(j, "out_scale", k, source);
  net.w1 = ReadMatrix(j, "w1", m, n, source);
  net.b1 = ReadVector(j, "b1", m, source);
  net.w2 = ReadMatrix(j, "w2", k, m, source);
  net.b2 = ReadVector(j, "b2", k, source);
  return net;
}

}  // namespace

std::string PlantAwareModelToJson(const PlantAwareModel& m) {
  Json j;
  j["tetherplan_model"] = 1;
  j["plant_model"] = model::ToString(m.plant_model);
  Json made;
  made["command"] = m.command;
  made["seed"] = m.seed;
  made["flights"] = m.flights;
  made["observations"] = m.observations;
  made["campaign"] = m.campaign_json.empty() ? Json(nullptr) : Json::parse(m.campaign_json);
  j["made_by"] = made;
  Json fit;
  fit["velocity_held_out_rms"] = m.velocity_held_out_rms;
  fit["position_held_out_rms"] = m.position_held_out_rms;
  j["held_out"] = fit;
  j["inputs"] = LegModelInputNames();
  j["outputs"] = {"cross_track_error_m", "angular_difference_deg", "unfinished"};
  Json band = Json::object();
  for (const auto& [name, range] : m.trained_band) band[name] = {range.first, range.second};
  j["trained_band"] = band;
  j["velocity"] = NetworkJson(m.velocity);
  j["position"] = NetworkJson(m.position);
  return j.dump(1) + "\n";
}

PlantAwareModel ParsePlantAwareModelJson(const std::string& text, const std::string& source) {
  const Json j = model::ParseJsonDocument<Json>(text, source);
  if (!j.is_object()) Bad(source, "a model must be a JSON object");
  model::OnlyKeys(j,
                  {"tetherplan_model", "plant_model", "made_by", "held_out", "inputs", "outputs", "trained_band",
                   "velocity", "position"},
                  source, "");
  if (!j.contains("tetherplan_model") || j["tetherplan_model"] != 1) Bad(source, "\"tetherplan_model\" must be 1");
  PlantAwareModel m;
  const std::string kind = j.value("plant_model", "");
  if (kind == "kinematic")
    m.plant_model = model::PlantModel::kKinematic;
  else if (kind == "dynamic")
    m.plant_model = model::PlantModel::kDynamic;
  else
    Bad(source, "\"plant_model\" must be \"kinematic\" or \"dynamic\"");
  if (!j.contains("inputs") || j["inputs"] != Json(LegModelInputNames()))
    Bad(source, "its inputs are not this build's (a model made by another version: run tetherplan calibrate)");
  if (j.contains("made_by") && j["made_by"].is_object()) {
    const Json& made = j["made_by"];
    if (made.contains("command") && made["command"].is_string()) m.command = made["command"].get<std::string>();
    if (made.contains("seed") && made["seed"].is_number_unsigned()) m.seed = made["seed"].get<std::uint64_t>();
    if (made.contains("flights") && made["flights"].is_number_integer()) m.flights = made["flights"].get<long>();
    if (made.contains("observations") && made["observations"].is_number_integer())
      m.observations = made["observations"].get<long>();
    if (made.contains("campaign") && made["campaign"].is_object()) m.campaign_json = made["campaign"].dump();
  }
  if (j.contains("held_out") && j["held_out"].is_object()) {
    for (const char* key : {"velocity_held_out_rms", "position_held_out_rms"}) {
      std::vector<double>& dst = std::string(key)[0] == 'v' ? m.velocity_held_out_rms : m.position_held_out_rms;
      if (j["held_out"].contains(key) && j["held_out"][key].is_array())
        for (const Json& e : j["held_out"][key])
          if (e.is_number()) dst.push_back(e.get<double>());
    }
  }
  if (!j.contains("trained_band") || !j["trained_band"].is_object()) Bad(source, "\"trained_band\" must be an object");
  for (const auto& item : j["trained_band"].items()) {
    const Json& r = item.value();
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() || r[0].get<double>() > r[1].get<double>())
      Bad(source, "trained_band \"" + item.key() + "\" must be [min, max]");
    m.trained_band[item.key()] = {r[0].get<double>(), r[1].get<double>()};
  }
  if (!j.contains("velocity") || !j.contains("position")) Bad(source, "\"velocity\" and \"position\" networks are required");
  m.velocity = ReadNetwork(j["velocity"], source + " (velocity)");
  m.position = ReadNetwork(j["position"], source + " (position)");
  return m;
}

const PlantAwareModel& ShippedModel(model::PlantModel kind) {
  static std::once_flag once;
  static PlantAwareModel kinematic, dynamic;
  std::call_once(once, [] {
    if (*embedded::kKinematicModel)
      kinematic = ParsePlantAwareModelJson(embedded::kKinematicModel, "data/models/kinematic.json");
    if (*embedded::kDynamicModel)
      dynamic = ParsePlantAwareModelJson(embedded::kDynamicModel, "data/models/dynamic.json");
  });
  return kind == model::PlantModel::kDynamic ? dynamic : kinematic;
}

}  // namespace tetherplan::planner
