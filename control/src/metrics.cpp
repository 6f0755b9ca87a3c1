#include "tetherplan/control/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace tetherplan::control {

CrossTrackError ComputeCrossTrackError(const model::Polyline& trajectory, const model::Polyline& reference) {
  CrossTrackError out;
  const model::Polyline samples = model::ResampleByArcLength(trajectory, kCrossTrackStepM);
  if (samples.empty() || reference.empty()) return out;
  double sum = 0.0;
  model::PolylineDistance distance(reference);
  for (const auto& p : samples) {
    const double d = distance(p);
    sum += d;
    out.max_m = std::max(out.max_m, d);
  }
  out.mean_m = sum / static_cast<double>(samples.size());
  return out;
}

double ComputeAngularDifferenceDeg(const model::Polyline& trajectory) {
  model::Polyline samples = model::ResampleByArcLength(trajectory, kAngularStepM);
  // Only whole 0.1 m chords: a short remainder chord would weigh a few millimetres as much as a
  // full step.
  if (samples.size() >= 2 && (samples.back() - samples[samples.size() - 2]).norm() < kAngularStepM * (1.0 - 1e-9))
    samples.pop_back();
  if (samples.size() < 3) return 0.0;
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 2; i < samples.size(); ++i) {
    const model::Vec3 a = samples[i - 1] - samples[i - 2];
    const model::Vec3 b = samples[i] - samples[i - 1];
    // atan2(|a x b|, a . b) is accurate for small and near-straight angles alike.
    sum += std::atan2(a.cross(b).norm(), a.dot(b));
    ++count;
  }
  return sum / count * model::kRadToDeg;
}

model::Polyline TruthTrajectory(const FlightRecord& record) {
  model::Polyline out;
  out.reserve(record.samples.size());
  for (const auto& s : record.samples) out.push_back(s.position);
  return out;
}

TrialMetrics EvaluateTrial(int trial, const FlightRecord& record, const model::Polyline& reference,
                           double smoothness_weight_m_per_deg) {
  TrialMetrics m;
  m.trial = trial;
  m.completed = record.completed();
  m.status = ToString(record.status);
  m.time_s = record.time_s;
  const model::Polyline truth = TruthTrajectory(record);
  const CrossTrackError cte = ComputeCrossTrackError(truth, reference);
  m.cross_track_error_mean_m = cte.mean_m;
  m.cross_track_error_max_m = cte.max_m;
  m.angular_difference_mean_deg = ComputeAngularDifferenceDeg(truth);
  m.objective = m.cross_track_error_mean_m + smoothness_weight_m_per_deg * m.angular_difference_mean_deg;
  return m;
}

AggregateMetrics Aggregate(const std::vector<TrialMetrics>& trials) {
  AggregateMetrics a;
  a.trials = static_cast<int>(trials.size());
  if (trials.empty()) return a;
  for (const auto& t : trials) {
    a.completion_rate += t.completed ? 1.0 : 0.0;
    a.time_s += t.time_s;
    a.cross_track_error_mean_m += t.cross_track_error_mean_m;
    a.cross_track_error_max_m += t.cross_track_error_max_m;
    a.angular_difference_mean_deg += t.angular_difference_mean_deg;
    a.objective += t.objective;
  }
  const double n = static_cast<double>(trials.size());
  a.completion_rate /= n;
  a.time_s /= n;
  a.cross_track_error_mean_m /= n;
  a.cross_track_error_max_m /= n;
  a.angular_difference_mean_deg /= n;
  a.objective /= n;
  return a;
}

}  // namespace tetherplan::control
