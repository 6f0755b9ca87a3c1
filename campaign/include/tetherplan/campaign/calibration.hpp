// The calibration campaign behind `tetherplan calibrate` (docs/optimizer.md): the plant-aware
// prediction model (planner/plant_aware_model.hpp), fitted once, offline, on many flights, instead
// of on 48 flights of each plan.
//
// Flight f of a campaign is drawn from DeriveSeed(seed, f) alone: a generated path (2 to 7
// corners, tether lengths from 1 to 40 m, some legs across the reel's axis), a plant drawn from a
// wide band round the campaign's nominal (each field scaled by a log-uniform factor), the nominal
// the executor is told, and for every leg a random design: waypoint count (log-uniform up to one
// per 0.15 m), speed, acceptance radius and primitive (velocity legs near and over the apex
// included).  Each leg the flight starts is one observation: its mean cross-track error and
// angular difference when it finished, and whether it finished.  So any slice of the flights (a
// shard, an MPI rank) can be flown anywhere, and the observations merged in flight order give the
// same model bytes as one run.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/leg_network.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"
#include "tetherplan/planner/prediction_model.hpp"

namespace tetherplan::campaign {

struct CalibrationCampaign {
  model::PlantParams nominal;      // its `model` is the model kind calibrated
  double band_min = 0.5, band_max = 1.6;  // each plant field scaled by a factor in [min, max]
  double told_fraction = 0.3;      // the executor is told the flown plant scaled by 1 +- this
  std::int64_t flights = 200000;
  int min_corners = 2, max_corners = 7;
  std::uint64_t seed = 1;
  int held_out_every = 20;         // flights f with f % this == this - 1 are the held-out rows
  planner::TrainingOptions network;
  // Which networks are fitted with Polyak averaging (`"network": {"average": "position"}`; the
  // velocity network's averaged fits flew worse, docs/optimizer.md): none, the position legs', both.
  enum class Averaged { kNone, kPosition, kBoth } averaged = Averaged::kNone;

  std::string Validate() const;
  // The campaign's canonical JSON (what the model file records).
  std::string ToJson() const;
};

// Throws Error(kMalformedInput) naming `source` (and the key) on a malformed campaign.
CalibrationCampaign ParseCalibrationCampaign(const std::string& text, const std::string& source);

// Flight f, as drawn.
struct CalibrationFlight {
  model::Polyline reference;
  std::vector<planner::LegGeometry> legs;
  std::vector<planner::LegChoice> choices;  // velocity_share 0 or 1
  // Half the flights are the composite's (a random primitive per leg), a quarter each the paper's
  // pure position and velocity control (every leg the one primitive, no apex guard).
  control::ControllerKind controller = control::ControllerKind::kComposite;
  model::PlantParams plant, told;
};
CalibrationFlight DrawCalibrationFlight(const CalibrationCampaign& campaign, std::int64_t flight);

// One leg a flight started.
struct LegOutcome {
  std::int64_t flight = 0;
  int leg = 0;
  bool finished = false;
  double error_m = 0.0, angle_deg = 0.0;  // when finished
};

// Flies the campaign's flights that `has(f)` admits (all cores), in flight order.  progress(done,
// total) after each flight.
std::vector<LegOutcome> FlyCalibration(const CalibrationCampaign& campaign, const std::function<bool(std::int64_t)>& has,
                                       const std::function<void(std::int64_t, std::int64_t)>& progress = {});

// The outcomes as text (one line per leg, every number exactly round-tripped) and back; a shard
// writes them, `calibrate --merge` reads them.
std::string LegOutcomesCsv(const std::vector<LegOutcome>& outcomes);
std::vector<LegOutcome> ParseLegOutcomesCsv(const std::string& text, const std::string& source);

struct CalibrationFit {
  planner::PlantAwareModel model;
  planner::TrainingSummary velocity, position;
};
// Trains the model on the outcomes (sorted by flight and leg, duplicates refused); `command` is
// recorded in the model file.
CalibrationFit FitCalibration(const CalibrationCampaign& campaign, std::vector<LegOutcome> outcomes,
                              const std::string& command);

}  // namespace tetherplan::campaign
