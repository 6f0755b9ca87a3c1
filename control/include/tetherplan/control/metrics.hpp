// The contract's metrics (docs/metrics.md): cross-track error against the reference polyline,
// the paper's angular difference (path smoothness), and the objective J.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/polyline.hpp"

namespace tetherplan::control {

inline constexpr double kCrossTrackStepM = 0.05;
inline constexpr double kAngularStepM = 0.1;
inline constexpr double kDefaultSmoothnessWeightMPerDeg = 0.01;

struct CrossTrackError {
  double mean_m = 0.0;
  double max_m = 0.0;
};

// Resample the trajectory every 0.05 m of arc length; for each sample, the distance to the
// nearest point of the reference; mean and max.  A trajectory that never moves is one sample.
CrossTrackError ComputeCrossTrackError(const model::Polyline& trajectory, const model::Polyline& reference);

// Resample every 0.1 m of arc length; the mean absolute angle between consecutive chords, in
// degrees.  Fewer than two full chords: 0.
double ComputeAngularDifferenceDeg(const model::Polyline& trajectory);

struct TrialMetrics {
  int trial = 0;
  bool completed = false;
  std::string status;
  double time_s = 0.0;
  double cross_track_error_mean_m = 0.0;
  double cross_track_error_max_m = 0.0;
  double angular_difference_mean_deg = 0.0;
  double objective = 0.0;  // J = CTE mean + w * angular difference
};

TrialMetrics EvaluateTrial(int trial, const FlightRecord& record, const model::Polyline& reference,
                           double smoothness_weight_m_per_deg);

// The mean of every field over the trials; completed is the completion fraction.
struct AggregateMetrics {
  int trials = 0;
  double completion_rate = 0.0;
  double time_s = 0.0;
  double cross_track_error_mean_m = 0.0;
  double cross_track_error_max_m = 0.0;
  double angular_difference_mean_deg = 0.0;
  double objective = 0.0;
};
AggregateMetrics Aggregate(const std::vector<TrialMetrics>& trials);

// The ground-truth positions of a record.
model::Polyline TruthTrajectory(const FlightRecord& record);

}  // namespace tetherplan::control
