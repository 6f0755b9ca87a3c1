// Flights of contact plans (issue 22's flight targets): the first N random goals behind obstacles
// (a straight tether to them is blocked), and of those the ones `plan --tether-contact allow` writes a plan for
// (verified by its 200 flights over the band, as `plan` does), each plan flown again on other seeds in the kinematic
// plant and judged with the wrapped tether:
//   - in the default plant, and in plants 30 % off it (model::PlantBand, its nominal left out);
//   - completed (and how far from the goal the ground truth ended: the executor's completion is
//     its belief), collided (of which by a wrap round an edge the plan did not plan), slipped over a
//     box's corner the plan holds with a contact near it (onto that corner's other edges), ended stuck
//     or timed out (of which contact_unconfirmed: a planned wrap or unwrap never confirmed);
//   - the paper's metrics per segment: cross-track error and angular difference of the flown
//     stretches with 0, 1, 2, ... contacts held, against the plan's reference;
//   - the localiser's error (ground truth against the believed position), 95th percentile, with the
//     tether straight and with one contact held, by A / l (the tether wrapped up to the contact over
//     the length beyond it).
//
// Usage: tetherplan_contact_flights [--goals N] [--flights F] [--seed S] [--scene FILE.json]...
//        [--held-out K] [--contact-offset M] [--dynamic 0|1] [--verbose 1|2|3]
// (default: 20 goals behind obstacles per scene, 50 flights per written plan and plant kind, seed 1,
// data/scenes/cluttered.json and one generated scene, obstacles 0.03 m off the map).
//
// --contact-offset M: each written plan is also flown in the default plant among obstacles that
// are not where its map (the plan's scene) has them — each moved M horizontally in its own seeded
// direction, four such worlds a quarter of the flights each — so that every real contact is off
// where the plan put it: the plant wraps round the real edges and the flights are judged among
// the real obstacles, while the executor and its localiser keep the plan's contacts.  0: not flown.
// --dynamic 1: every plan made for the dynamic plant (`plan --plant data/plants/dynamic.json`) and
// every flight, verification included, in dynamic plants (its nominal, its band 30 % off).
// --verbose 1 names each goal's plan or refusal, and each plan's least "slip room" per flight (how
// near a held contact came to the end of its planned box edge: LeastSlipRoom), 2 also writes the scenes and the plans
// whose flights failed and names every unplanned contact's flight (its seed and index: `simulate PLAN
// --seed S --trials I+1` flies it again), 3 also logs each way round as its verification flies it,
// with its narrowest place (`plan --verbose`).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/model/tether_chain.hpp"
#include "tetherplan/planner/contact_chain.hpp"
#include "tetherplan/planner/contact_plan.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/safety_verification.hpp"

#include "scene_draws.hpp"

namespace tp = tetherplan;
using tp::model::Vec3;

namespace {

// The plant the plans are made for and flown in (--dynamic 1: the dynamic model's).
tp::model::PlantParams nominal_plant;

struct Tally {
  int flights = 0, completed = 0, collided = 0, unplanned = 0, stuck = 0, unconfirmed = 0, timeout = 0;
  int over_corner = 0;  // flights whose tether slipped over a planned corner onto its other edges
  // Completed flights (the executor believes the UAV at the goal): how far the ground truth ended
  // from the goal, which the executor's completion does not see.
  std::vector<double> end_distance;
  // Per number of contacts held: the flown stretches' metrics, summed over stretches.
  std::map<int, double> cte_sum, angle_sum;
  std::map<int, int> stretches;
  std::string first_failure;
  std::vector<double> slip_room;  // per flight of the plan flown last (LeastSlipRoom)
  // How far the ground truth is from where the executor believes the UAV (Localisation), at 10 Hz:
  // with the tether straight, and with one contact held, the UAV nearer the contact than the
  // tether wrapped up to it (A / l >= 1) or not.
  std::vector<double> localisation[3];
};

// The localiser's error, split by A / l behind a contact (the tether wrapped up to it over the
// length beyond it): where a sensor's drift is read about the virtual reel, the lever of the
// contact's slide amplifies it to about (1 + A / l) delta across the edge, and this split shows
// it (the kinematic plant's sensing until 2026-12-24: docs/planner.md, "How well the UAV knows
// where it is behind a contact").  Read as both plants sense now, the columns agree.
void Localisation(const tp::control::FlightRecord& record, Tally& t) {
  const auto& s = record.samples;
  for (std::size_t i = 0; i < s.size(); i += 12) {
    const double error = (s[i].position - s[i].sensed_position).norm();
    if (s[i].contacts == 0) {
      t.localisation[0].push_back(error);
    } else if (s[i].contacts == 1) {
      const double beyond = (s[i].position - s[i].reel).norm();
      t.localisation[s[i].reel.norm() >= beyond ? 2 : 1].push_back(error);
    }
  }
}

// How near a flight's tether came to slipping off a planned box edge: over its samples, the least
// distance of a held contact on a planned box edge from that edge's nearer end, the chain made
// taut on the edges held at that instant (the flight's wrap and unwrap events) through the ground
// truth.  +inf when no such contact was held.
double LeastSlipRoom(const tp::control::FlightRecord& record, const tp::planner::Scene& scene,
                     const std::vector<tp::model::ContactEdge>& edges, const std::vector<int>& owner,
                     const std::vector<int>& planned) {
  double least = std::numeric_limits<double>::infinity();
  std::vector<int> held;
  std::size_t next = 0;
  for (const tp::control::FlightSample& sample : record.samples) {
    for (; next < record.contact_events.size() && record.contact_events[next].t_s <= sample.t_s + 1e-9; ++next) {
      const tp::control::ContactEvent& e = record.contact_events[next];
      if (e.wrapped)
        held.push_back(e.edge);
      else if (!held.empty())
        held.pop_back();
    }
    if (held.empty()) continue;
    std::vector<tp::model::ContactEdge> chain_edges;
    for (int e : held) chain_edges.push_back(edges[static_cast<std::size_t>(e)]);
    const tp::model::TetherChain chain = tp::model::TautChain(chain_edges, sample.position);
    for (std::size_t k = 0; k < held.size(); ++k) {
      const int e = held[k];
      if (std::find(planned.begin(), planned.end(), e) == planned.end()) continue;
      if (scene.obstacles[static_cast<std::size_t>(owner[static_cast<std::size_t>(e)])].type !=
          tp::planner::Obstacle::Type::kBox)
        continue;
      const double length = (edges[static_cast<std::size_t>(e)].b - edges[static_cast<std::size_t>(e)].a).norm();
      least = std::min(least, length * std::min(chain.at[k], 1.0 - chain.at[k]));
    }
  }
  return least;
}

// The flight cut where the number of contacts held changes; each piece's metrics.
void PerSegment(const tp::control::FlightRecord& record, const tp::model::Polyline& reference, Tally& t) {
  std::size_t begin = 0;
  const auto& s = record.samples;
  for (std::size_t i = 1; i <= s.size(); ++i) {
    if (i < s.size() && s[i].contacts == s[begin].contacts) continue;
    tp::model::Polyline piece;
    for (std::size_t k = begin; k < i; ++k) piece.push_back(s[k].position);
    if (piece.size() >= 10) {
      const int c = s[begin].contacts;
      t.cte_sum[c] += tp::control::ComputeCrossTrackError(piece, reference).mean_m;
      t.angle_sum[c] += tp::control::ComputeAngularDifferenceDeg(piece);
      ++t.stretches[c];
    }
    begin = i;
  }
}

// `world`: the scene as it really is (null: the plan's): the plant wraps round its edges and the
// flights are judged in it, while the executor and the localiser keep the plan's.
int verbose = 0;
double contact_offset_m = 0.03;

void Fly(const tp::planner::Plan& plan, const std::vector<tp::model::PlantParams>& plants, int flights,
         std::uint64_t seed, Tally& t, const tp::planner::Scene* world = nullptr) {
  tp::planner::FlightBatch batch;
  batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, plan.smoothness_weight_m_per_deg,
                         world ? world : &plan.scene});
  if (world) {
    batch.options.contact_edges =
        std::make_shared<const std::vector<tp::model::ContactEdge>>(tp::planner::ContactEdges(plan.scene));
    batch.options.world_contact_edges =
        std::make_shared<const std::vector<tp::model::ContactEdge>>(tp::planner::ContactEdges(*world));
  }
  batch.plants = plants;
  batch.told = nominal_plant;
  batch.flights = tp::planner::TrialsOverBand(0, static_cast<int>(plants.size()), flights, seed, 0);
  for (auto& f : batch.flights) f.keep_samples = true;
  std::vector<int> owner;  // the same obstacles in the plan's scene and the world (moved, not renumbered)
  const std::vector<tp::model::ContactEdge> edges = tp::planner::ContactEdges(world ? *world : plan.scene, {}, &owner);
  const std::vector<int> planned = tp::planner::PlannedEdges(plan.waypoints);
  // The corners' edges the plan holds with its contacts near a box's corner (PlannedEdges with the
  // scene), not on its chains: a wrap round one is the tether slipping over that corner.
  std::vector<int> corner_edges;
  const std::vector<int> with_corners = tp::planner::PlannedEdges(plan.waypoints, plan.scene);
  std::set_difference(with_corners.begin(), with_corners.end(), planned.begin(), planned.end(),
                      std::back_inserter(corner_edges));
  for (const tp::planner::FlownFlight& f : tp::planner::FlyBatch(batch)) {
    t.over_corner += std::any_of(f.record.contact_events.begin(), f.record.contact_events.end(), [&](const auto& e) {
      return e.wrapped && std::binary_search(corner_edges.begin(), corner_edges.end(), e.edge);
    });
    t.slip_room.push_back(LeastSlipRoom(f.record, plan.scene, edges, owner, planned));
    ++t.flights;
    t.completed += f.record.completed();
    if (f.record.completed() && !f.record.samples.empty())
      t.end_distance.push_back((f.record.samples.back().position - plan.waypoints.back().position).norm());
    t.collided += f.safety.collided;
    t.unplanned += f.safety.collided && f.safety.unplanned_edge >= 0;
    t.stuck += f.record.status == tp::control::TrialStatus::kStuck;
    t.unconfirmed += f.record.fault.rfind("contact_unconfirmed", 0) == 0;
    t.timeout += f.record.status == tp::control::TrialStatus::kTimeout;
    PerSegment(f.record, plan.reference, t);
    Localisation(f.record, t);
    // Every unplanned contact named (its flight: the batch's seed and index), to fly it again.
    if (verbose >= 2 && f.safety.collided && f.safety.unplanned_edge >= 0)
      std::fprintf(stderr, "    unplanned contact: flight %d of seed %llu (plant %d): %s\n", f.metrics.trial,
                   static_cast<unsigned long long>(seed), f.metrics.trial % static_cast<int>(plants.size()),
                   f.record.fault.c_str());
    if (!f.record.completed() && t.first_failure.empty())
      t.first_failure = std::string(tp::control::ToString(f.record.status)) + ": " + f.record.fault;
  }
}

// The scene with every obstacle moved `offset` horizontally, each in its own seeded direction: a
// map a few centimetres off, so that every real contact is off where the plan put it.
tp::planner::Scene Moved(const tp::planner::Scene& scene, double offset, std::uint64_t seed) {
  tp::planner::Scene moved = scene;
  tp::model::Rng rng(seed);
  for (tp::planner::Obstacle& o : moved.obstacles) {
    const double a = 2.0 * M_PI * rng.Uniform01();
    const Vec3 d(offset * std::cos(a), 0.0, offset * std::sin(a));
    o.min += d;
    o.max += d;
    o.base += d;
  }
  return moved;
}

std::size_t MostContacts(const tp::planner::Plan& plan) {
  std::size_t most = 0;
  for (const auto& w : plan.waypoints) most = std::max(most, w.contacts.size());
  return most;
}

std::string Percent(int k, int n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", n > 0 ? 100.0 * k / n : 0.0);
  return buf;
}

// The q quantile of `values` in metres, "-" when there are none.
std::string Quantile(std::vector<double> values, double q) {
  if (values.empty()) return "-";
  const std::size_t at = std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(at), values.end());
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", values[at]);
  return buf;
}

void Print(const std::string& scene, const char* plants, int plans, const Tally& t) {
  std::string segments;
  for (const auto& [c, n] : t.stretches) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%d: %.3f m, %.1f deg", segments.empty() ? "" : "; ", c, t.cte_sum.at(c) / n,
                  t.angle_sum.at(c) / n);
    segments += buf;
  }
  std::string localisation;
  for (int k = 0; k < 3; ++k) localisation += (k == 0 ? "" : " / ") + Quantile(t.localisation[k], 0.95);
  std::printf(
      "| %s | %s | %d | %d | %s (95 %% ended within %s of the goal) | %d (%d unplanned contacts) | %d | %d (%d "
      "contact_unconfirmed) | %d | %s | %s |\n",
      scene.c_str(), plants, plans, t.flights, Percent(t.completed, t.flights).c_str(),
      Quantile(t.end_distance, 0.95).c_str(), t.collided, t.unplanned, t.over_corner, t.stuck, t.unconfirmed, t.timeout,
      segments.c_str(), localisation.c_str());
  std::fflush(stdout);
}

void Measure(const std::string& name, const tp::planner::Scene& scene, int goals, int flights, std::uint64_t seed) {
  if (verbose >= 2) {
    // The scene, for `tetherplan plan --scene` to plan a refused goal again.
    std::string file = "contact_flights_scene_" + name;
    if (file.size() < 5 || file.compare(file.size() - 5, 5, ".json") != 0) file += ".json";
    for (char& c : file) c = c == ' ' ? '_' : c;
    if (std::FILE* out = std::fopen(file.c_str(), "w")) {
      std::fputs(tp::planner::SceneToJson(scene).c_str(), out);
      std::fclose(out);
    }
  }
  const std::vector<Vec3> drawn = scene_draws::DrawGoals(scene, 20 * goals, seed);
  tp::model::PlantBandOptions band;
  band.plants = 9;
  band.fraction = 0.3;
  band.seed = seed;
  std::vector<tp::model::PlantParams> off = tp::model::PlantBand(nominal_plant, band);
  off.erase(off.begin());  // the nominal plant is the first
  Tally nominal, perturbed, off_map;
  int plans = 0, refused = 0, refused_by_flights = 0;
  double slowest_s = 0.0;
  int attempted = 0;
  for (std::size_t k = 0; k < drawn.size() && attempted < goals; ++k) {
    const Vec3& g = drawn[k];
    const auto v = tp::planner::CheckPoint(scene, g);
    if (!v || v->kind != tp::planner::Violation::Kind::kTether) continue;  // reachable straight, or not at all
    ++attempted;
    tp::planner::PlanRequest r;
    r.path = {scene_draws::kStart, g};
    r.scene = scene;
    r.tether_contact = tp::planner::TetherContactMode::kAllow;
    r.plant = nominal_plant;
    r.spacing.kind = tp::planner::SpacingSpec::Kind::kUniform;
    r.spacing.interval_m = tp::planner::kContactSpacingM;
    r.prediction_trials = 0;  // the plan verified as `plan` verifies it (200 flights), then flown anew below
    r.seed = tp::model::DeriveSeed(seed, k);
    if (verbose >= 3)
      r.log = [](const std::string& m) {
        if (m.rfind("contacts:", 0) == 0) std::fprintf(stderr, "    %s\n", m.c_str());
      };
    tp::planner::Plan plan;
    const auto begin = std::chrono::steady_clock::now();
    try {
      plan = tp::planner::MakePlan(r).plan;
    } catch (const tp::Error& e) {
      const bool by_flights = std::string(e.what()).find("safety flight") != std::string::npos;
      refused_by_flights += by_flights;
      ++refused;
      if (verbose || refused <= 3) std::fprintf(stderr, "%s: goal (%.2f, %.2f, %.2f) refused: %s\n", name.c_str(), g.x(), g.y(), g.z(), e.what());
      continue;
    }
    slowest_s = std::max(slowest_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
    ++plans;
    const int before = nominal.completed + perturbed.completed;
    nominal.first_failure.clear();
    perturbed.first_failure.clear();
    off_map.first_failure.clear();
    nominal.slip_room.clear();
    perturbed.slip_room.clear();
    off_map.slip_room.clear();
    Fly(plan, {nominal_plant}, flights, tp::model::DeriveSeed(seed, 1000 + k), nominal);
    Fly(plan, off, flights, tp::model::DeriveSeed(seed, 2000 + k), perturbed);
    if (contact_offset_m > 0.0) {
      // Four maps off, each flown by a quarter of the flights in the default plant.
      for (int m = 0; m < 4; ++m) {
        const tp::planner::Scene world = Moved(scene, contact_offset_m, tp::model::DeriveSeed(tp::model::DeriveSeed(seed, 4000), 4 * k + m));
        Fly(plan, {nominal_plant}, std::max(1, flights / 4), tp::model::DeriveSeed(tp::model::DeriveSeed(seed, 3000), 4 * k + m),
            off_map, &world);
      }
    }
    if (verbose)
      std::fprintf(stderr, "%s: goal (%.2f, %.2f, %.2f): %zu waypoints, up to %zu contacts, margin %.2f m: %d of %d completed\n",
                   name.c_str(), g.x(), g.y(), g.z(), plan.waypoints.size(), MostContacts(plan),
                   plan.safety.legs.empty() ? 0.0 : plan.safety.legs.front().margin_m,
                   nominal.completed + perturbed.completed - before, 2 * flights);
    if (verbose) {
      // How near the plan's flights came to slipping off a planned box edge: the flights' least
      // room, its quantiles and its lower tail at one flight in 33 333 (as the clearances are read).
      std::vector<double> room;
      for (const Tally* t : {&nominal, &perturbed, &off_map})
        for (double least : t->slip_room)
          if (std::isfinite(least)) room.push_back(least);
      if (!room.empty())
        std::fprintf(stderr,
                     "    slip room on planned box edges (%zu flights): least %.3f m, 1 %% %.3f m, median %.3f m; "
                     "tail at one flight in 33 333 %.3f m\n",
                     room.size(), *std::min_element(room.begin(), room.end()), tp::planner::Quantile(room, 0.01),
                     tp::planner::Quantile(room, 0.5), tp::planner::TailExtrapolation(room, 3e-5, false));
    }
    if (verbose >= 2 && !(nominal.first_failure + perturbed.first_failure + off_map.first_failure).empty()) {
      // The plan, for `tetherplan simulate` to fly again.
      const std::string file = "contact_flights_" + std::to_string(plans) + ".json";
      if (std::FILE* out = std::fopen(file.c_str(), "w")) {
        std::fputs(tp::planner::PlanToJson(plan).c_str(), out);
        std::fclose(out);
      }
    }
    if (verbose && !(nominal.first_failure + perturbed.first_failure + off_map.first_failure).empty())
      std::fprintf(stderr, "    first failure: %s\n",
                   (!nominal.first_failure.empty()     ? nominal.first_failure
                    : !perturbed.first_failure.empty() ? perturbed.first_failure
                                                       : "map off: " + off_map.first_failure)
                       .c_str());
  }
  Print(name, "default", plans, nominal);
  Print(name, "30 % off", plans, perturbed);
  if (contact_offset_m > 0.0) {
    char what[64];
    std::snprintf(what, sizeof what, "default, obstacles %.0f cm off the map", 100.0 * contact_offset_m);
    Print(name, what, plans, off_map);
  }
  std::fprintf(stderr, "%s: of %d goals behind obstacles, %d planned, %d refused (%d of them by the verification's "
               "flights), slowest plan written %.2f s\n",
               name.c_str(), attempted, plans, refused, refused_by_flights, slowest_s);
}

}  // namespace

int main(int argc, char** argv) {
  int goals = 20, flights = 50, held_out = 1;
  std::uint64_t seed = 1;
  std::vector<std::string> scene_files;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--goals")) goals = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--flights")) flights = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--scene")) scene_files.push_back(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--held-out")) held_out = std::max(0, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--verbose")) verbose = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--contact-offset")) contact_offset_m = std::max(0.0, std::atof(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--dynamic") && std::atoi(argv[i + 1]) != 0)
      nominal_plant.model = tp::model::PlantModel::kDynamic;
  }
  if (scene_files.empty()) scene_files.push_back(std::string(TETHERPLAN_SOURCE_DIR) + "/data/scenes/cluttered.json");
  tp::planner::ConfigureOmpl(seed);
  std::printf(
      "| scene | plants | contact plans | flights | completed | collided | over a planned corner | stuck | timed out | "
      "per segment (contacts held: cross-track error, angular difference) "
      "| localisation error, 95 %%: straight / 1 contact, A/l < 1 / A/l >= 1 "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : scene_files) {
    const tp::planner::Scene scene = tp::planner::ParseSceneJson(tp::planner::ReadTextFile(file, 1u << 20), file);
    Measure(file.substr(file.find_last_of('/') + 1), scene, goals, flights, seed);
  }
  for (int k = 0; k < held_out; ++k)
    Measure("generated " + std::to_string(k),
            scene_draws::GeneratedScene(tp::model::DeriveSeed(0x7265616368, k), 6.0), goals, flights, seed);
  return 0;
}
