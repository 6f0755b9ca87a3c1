#include "tetherplan/planner/prediction_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tetherplan/control/metrics.hpp"

namespace tetherplan::planner {

namespace {

// A feature that depends on one variable (0 segments, 1 speed, 2 radius) or none (-1), with its
// first and second derivatives: the Hessian of a sum of them is diagonal.
struct Feature {
  double value = 0.0, d1 = 0.0, d2 = 0.0;
  int var = -1;
};

// The variables the features read.
constexpr int kSegments = 0, kSpeed = 1, kRadius = 2, kShare = 3;

// Which features each primitive fits: position control has no speed (its PD loops ignore it).
constexpr std::array<bool, kErrorFeatures> kPositionErrorFeatures{true, true, true, true, true, false, false};
constexpr std::array<bool, kAngleFeatures> kPositionAngleFeatures{true, true, true, false, false};

std::array<Feature, kErrorFeatures> ErrorFeatures(const LegGeometry& leg, const LegChoice& c) {
  const double x = c.segments, v = c.speed_mps, r = c.acceptance_radius_m, l = leg.length_m;
  const double q = x * x + leg.bow_d;
  const double b = leg.bow_c / q;
  const double b1 = -2.0 * leg.bow_c * x / (q * q);
  const double b2 = leg.bow_c * (6.0 * x * x - 2.0 * leg.bow_d) / (q * q * q);
  const double s = std::sin(0.5 * leg.start_turn_rad);
  return {{
      {1.0, 0.0, 0.0, -1},
      {b * b, 2.0 * b * b1, 2.0 * (b1 * b1 + b * b2), kSegments},
      {x / l, 1.0 / l, 0.0, kSegments},
      {r * r, 2.0 * r, 2.0, kRadius},
      {r * r * r * s / l, 3.0 * r * r * s / l, 6.0 * r * s / l, kRadius},
      {v * v, 2.0 * v, 2.0, kSpeed},
      {1.0 / v, -1.0 / (v * v), 2.0 / (v * v * v), kSpeed},
  }};
}

std::array<Feature, kAngleFeatures> AngleFeatures(const LegGeometry& leg, const LegChoice& c) {
  const double x = c.segments, v = c.speed_mps, l = leg.length_m;
  return {{
      {1.0, 0.0, 0.0, -1},
      {x / l, 1.0 / l, 0.0, kSegments},
      {0.1 * leg.start_turn_rad * model::kRadToDeg / l, 0.0, 0.0, -1},
      {1.0 / v, -1.0 / (v * v), 2.0 / (v * v * v), kSpeed},
      {v, 1.0, 0.0, kSpeed},
  }};
}


// Keeps e = sqrt(u + eps) smooth and finite where every feature vanishes.
constexpr double kErrorEpsilon = 1e-6;

PrimitiveObjective EvaluatePrimitive(const PrimitiveFit& fit, const LegGeometry& leg, const LegChoice& c, double w) {
  double u = 0.0, a = 0.0;
  std::array<double, 3> du{}, d2u{}, da{}, d2a{};
  const auto ef = ErrorFeatures(leg, c);
  for (int k = 0; k < kErrorFeatures; ++k) {
    u += fit.error[k] * ef[k].value;
    if (ef[k].var >= 0) {
      du[ef[k].var] += fit.error[k] * ef[k].d1;
      d2u[ef[k].var] += fit.error[k] * ef[k].d2;
    }
  }
  const auto af = AngleFeatures(leg, c);
  for (int k = 0; k < kAngleFeatures; ++k) {
    a += fit.angle[k] * af[k].value;
    if (af[k].var >= 0) {
      da[af[k].var] += fit.angle[k] * af[k].d1;
      d2a[af[k].var] += fit.angle[k] * af[k].d2;
    }
  }
  PrimitiveObjective out;
  const double e = std::sqrt(std::max(u, 0.0) + kErrorEpsilon);
  out.error_m = e;
  out.angle_deg = a;
  out.value = e + w * a;
  for (int j = 0; j < 3; ++j) {
    out.gradient[j] = du[j] / (2.0 * e) + w * da[j];
    for (int k = 0; k < 3; ++k) {
      // d2 sqrt(u) = d2u / (2e) - du du^T / (4 e^3); the features' own Hessians are diagonal.
      out.hessian[j][k] = -du[j] * du[k] / (4.0 * e * e * e);
      if (j == k) out.hessian[j][k] += d2u[j] / (2.0 * e) + w * d2a[j];
    }
  }
  return out;
}

// Non-negative weighted least squares: min sum_i w_i (A_i . c - y_i)^2 with c >= 0 over the
// allowed columns, by backward elimination: solve, drop the most negative coefficient, repeat.
// Columns are scaled to unit RMS and lightly ridge-regularised so that collinear features (a
// path whose legs all share one geometry) still give a finite, small answer.
template <std::size_t N>
std::array<double, N> NonNegativeFit(const std::vector<std::array<double, N>>& rows, const std::vector<double>& y,
                                     const std::vector<double>& w, std::array<bool, N> allowed) {
  std::array<double, N> coef{};
  const int n = static_cast<int>(rows.size());
  if (n == 0) return coef;
  std::array<double, N> scale{};
  for (std::size_t k = 0; k < N; ++k) {
    double s = 0.0, sw = 0.0;
    for (int i = 0; i < n; ++i) {
      s += w[i] * rows[i][k] * rows[i][k];
      sw += w[i];
    }
    scale[k] = sw > 0.0 && s > 0.0 ? std::sqrt(s / sw) : 0.0;
    if (scale[k] <= 1e-12) allowed[k] = false;  // a feature that never varies from zero says nothing
  }
  while (true) {
    std::vector<int> active;
    for (std::size_t k = 0; k < N; ++k)
      if (allowed[k]) active.push_back(static_cast<int>(k));
    if (active.empty()) return coef;
    const int m = static_cast<int>(active.size());
    Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd aty = Eigen::VectorXd::Zero(m);
    double total_w = 0.0;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd row(m);
      for (int j = 0; j < m; ++j) row[j] = rows[i][active[j]] / scale[active[j]];
      ata += w[i] * row * row.transpose();
      aty += w[i] * y[i] * row;
      total_w += w[i];
    }
    ata.diagonal().array() += 1e-6 * total_w;
    const Eigen::VectorXd c = ata.ldlt().solve(aty);
    int worst = -1;
    double most_negative = 0.0;
    for (int j = 0; j < m; ++j)
      if (!std::isfinite(c[j]) || c[j] < most_negative) {
        most_negative = std::isfinite(c[j]) ? c[j] : -1e300;
        worst = active[j];
      }
    if (worst < 0) {
      coef = {};
      for (int j = 0; j < m; ++j) coef[active[j]] = c[j] / scale[active[j]];
      return coef;
    }
    allowed[worst] = false;
  }
}

}  // namespace

std::string LegBounds::Validate() const {
  std::ostringstream os;
  if (!(std::isfinite(min_interval_m) && min_interval_m >= 0.01 && min_interval_m <= 100.0))
    os << "minimum waypoint interval " << min_interval_m << " m must be within [0.01, 100]";
  else if (!(std::isfinite(max_speed_mps) && max_speed_mps > 0.0 && max_speed_mps <= 10.0))
    os << "--max-speed " << max_speed_mps << " m/s must be within (0, 10]";
  else if (!(std::isfinite(min_speed_mps) && min_speed_mps > 0.0))
    os << "minimum speed " << min_speed_mps << " m/s must be > 0";
  else if (!(min_acceptance_radius_m > 0.0 && min_acceptance_radius_m <= max_acceptance_radius_m &&
             max_acceptance_radius_m <= 10.0))
    os << "acceptance radius bounds [" << min_acceptance_radius_m << ", " << max_acceptance_radius_m
       << "] m must satisfy 0 < min <= max <= 10";
  return os.str();
}

double ExactBow(const Vec3& a, const Vec3& b, int segments) {
  segments = std::max(1, segments);
  constexpr int kSamples = 16;
  double sum = 0.0;
  for (int k = 0; k < segments; ++k) {
    const Vec3 p0 = a + (b - a) * (static_cast<double>(k) / segments);
    const Vec3 p1 = a + (b - a) * (static_cast<double>(k + 1) / segments);
    const model::TetherState q0 = model::ToTether(p0).state, q1 = model::ToTether(p1).state;
    // The PD loops close the wrapped azimuth error: the short way round.
    const double dphi = model::WrapAngle(q1.azimuth - q0.azimuth);
    for (int s = 0; s < kSamples; ++s) {
      const double t = (s + 0.5) / kSamples;
      const model::TetherState q{q0.length + t * (q1.length - q0.length),
                                 q0.elevation + t * (q1.elevation - q0.elevation), q0.azimuth + t * dphi};
      sum += model::DistanceToSegment(model::ToCartesian(q), p0, p1);
    }
  }
  return sum / (segments * kSamples);
}

std::vector<LegGeometry> DescribeLegs(const model::Polyline& reference, control::ControllerKind controller,
                                      const control::SingularityGuard& guard, const model::PlantParams& plant,
                                      const LegBounds& bounds) {
  std::vector<LegGeometry> legs;
  for (std::size_t i = 1; i < reference.size(); ++i) {
    LegGeometry leg;
    leg.start = reference[i - 1];
    leg.end = reference[i];
    const Vec3 d = leg.end - leg.start;
    leg.length_m = std::max(d.norm(), 1e-9);
    leg.last = i + 1 == reference.size();
    if (i >= 2) {
      const Vec3 prev = reference[i - 1] - reference[i - 2];
      leg.start_turn_rad = std::atan2(prev.cross(d).norm(), prev.dot(d));
    }
    leg.first = i == 1;
    if (i + 1 < reference.size()) {
      const Vec3 next = reference[i + 1] - reference[i];
      leg.end_turn_rad = std::atan2(d.cross(next).norm(), d.dot(next));
    }
    // The guard's thresholds (AssignModes' rule), and what the plant can follow along the leg.
    const bool near_apex = control::LegNearApex(leg.start, leg.end, guard);
    double min_length = 1e300, min_radius = 1e300, max_elevation = -1e300;
    constexpr int kSamples = 32;
    for (int k = 0; k <= kSamples; ++k) {
      const model::TetherState q = model::ToTether(leg.start + d * (static_cast<double>(k) / kSamples)).state;
      min_length = std::min(min_length, q.length);
      min_radius = std::min(min_radius, q.length * std::cos(q.elevation));
      max_elevation = std::max(max_elevation, q.elevation);
    }
    leg.start_state = model::ToTether(leg.start).state;
    leg.end_state = model::ToTether(leg.end).state;
    leg.azimuth_sweep_rad = std::abs(model::WrapAngle(leg.end_state.azimuth - leg.start_state.azimuth));
    leg.min_length_m = min_length;
    leg.min_axis_radius_m = min_radius;
    leg.max_elevation_rad = max_elevation;
    switch (controller) {
      case control::ControllerKind::kComposite:
        leg.velocity_allowed = !near_apex;
        break;
      case control::ControllerKind::kVelocity:
        leg.velocity_allowed = true;
        break;
      case control::ControllerKind::kPosition:
        leg.velocity_allowed = false;
        break;
    }
    // What the plant can follow: the reel's speed, and the tangential speed the airframe can give,
    // its angular rate limits times the lever arm (the horizontal radius floored at the guard's:
    // closer in, position control takes over anyway).  `tune` found the reel's full speed best
    // and completing over the whole band (docs/optimizer.md), so no further reserve is kept.
    const double capacity =
        std::min({plant.max_length_rate_mps, plant.max_elevation_rate_radps * std::max(min_length, 0.1),
                  plant.max_azimuth_rate_radps * std::max(min_radius, guard.exit_radius_m)});
    leg.max_speed_mps = std::min(bounds.max_speed_mps, capacity);
    leg.min_speed_mps = std::min(bounds.min_speed_mps, leg.max_speed_mps);
    leg.min_acceptance_radius_m = bounds.min_acceptance_radius_m;
    leg.max_acceptance_radius_m = bounds.max_acceptance_radius_m;
    leg.max_segments = std::max(1.0, std::floor(leg.length_m / bounds.min_interval_m));
    // bow(x) = c / (x^2 + d): linear least squares in (c, d) on c - b_n d = b_n n^2, n = 1..8.
    Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
    Eigen::Vector2d aty = Eigen::Vector2d::Zero();
    double b1 = 0.0;
    for (int n = 1; n <= 8; ++n) {
      const double b = ExactBow(leg.start, leg.end, n);
      if (n == 1) b1 = b;
      const Eigen::Vector2d row(1.0, -b);
      ata += row * row.transpose();
      aty += row * (b * n * n);
    }
    const Eigen::Vector2d cd = ata.ldlt().solve(aty);
    if (b1 > 1e-9 && std::isfinite(cd[0]) && std::isfinite(cd[1]) && cd[0] > 0.0 && cd[1] > -0.5) {
      leg.bow_c = cd[0];
      leg.bow_d = cd[1];
    } else {
      leg.bow_c = b1;  // a leg that is (nearly) straight in tether coordinates: bow(1) = b1
      leg.bow_d = 0.0;
    }
    legs.push_back(leg);
  }
  return legs;
}

LegObjective BlendPrimitives(const PrimitiveObjective& v, const PrimitiveObjective& p, double s) {
  LegObjective out;
  out.value = s * v.value + (1.0 - s) * p.value;
  out.error_m = s * v.error_m + (1.0 - s) * p.error_m;
  out.angle_deg = s * v.angle_deg + (1.0 - s) * p.angle_deg;
  for (int j = 0; j < 3; ++j) {
    out.gradient[j] = s * v.gradient[j] + (1.0 - s) * p.gradient[j];
    for (int k = 0; k < 3; ++k) out.hessian[j][k] = s * v.hessian[j][k] + (1.0 - s) * p.hessian[j][k];
    out.hessian[j][kShare] = out.hessian[kShare][j] = v.gradient[j] - p.gradient[j];
  }
  out.gradient[kShare] = v.value - p.value;
  out.hessian[kShare][kShare] = 0.0;
  return out;
}

LegObjective PredictionModel::Leg(const LegGeometry& leg, const LegChoice& choice, double w) const {
  return BlendPrimitives(EvaluatePrimitive(velocity, leg, choice, w), EvaluatePrimitive(position, leg, choice, w),
                         choice.velocity_share);
}

PredictionModel::Totals PredictionModel::Plan(const std::vector<LegGeometry>& legs,
                                              const std::vector<LegChoice>& choices, double w) const {
  return PlanTotals(legs, [&](std::size_t i) { return Leg(legs[i], choices[i], w); });
}

control::WaypointList BuildWaypoints(const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                                     control::ControllerKind controller, double final_acceptance_radius_m,
                                     std::vector<int>* first_index, const control::SingularityGuard& guard) {
  control::WaypointList out;
  if (first_index) first_index->clear();
  if (legs.empty()) return out;
  auto mode_of = [&](std::size_t i) {
    if (controller == control::ControllerKind::kPosition) return control::Primitive::kPosition;
    if (controller == control::ControllerKind::kVelocity) return control::Primitive::kVelocity;
    return legs[i].velocity_allowed && choices[i].velocity_share >= 0.5 ? control::Primitive::kVelocity
                                                                        : control::Primitive::kPosition;
  };
  control::Waypoint start;
  start.position = legs.front().start;
  start.mode = mode_of(0);
  start.speed_mps = choices.front().speed_mps;
  start.acceptance_radius_m = choices.front().acceptance_radius_m;
  out.push_back(start);
  for (std::size_t i = 0; i < legs.size(); ++i) {
    if (first_index) first_index->push_back(static_cast<int>(out.size()) - 1);
    const int n = std::max(1, static_cast<int>(std::lround(choices[i].segments)));
    for (int k = 1; k <= n; ++k) {
      control::Waypoint w;
      w.position = k == n ? legs[i].end : Vec3(legs[i].start + (legs[i].end - legs[i].start) * (double(k) / n));
      w.mode = mode_of(i);
      if (controller == control::ControllerKind::kComposite && !legs[i].velocity_allowed)
        w.mode = control::LegNearApex(out.back().position, w.position, guard) ? control::Primitive::kPosition
                                                                             : control::Primitive::kVelocity;
      w.speed_mps = choices[i].speed_mps;
      w.acceptance_radius_m = choices[i].acceptance_radius_m;
      w.guarded = choices[i].guarded || w.mode != control::Primitive::kVelocity ||
                  controller != control::ControllerKind::kComposite;
      out.push_back(w);
    }
  }
  out.back().acceptance_radius_m = final_acceptance_radius_m;
  out.front().mode = out[1].mode;  // the start flies no leg: it takes the first leg's (AssignModes)
  if (first_index) first_index->push_back(static_cast<int>(out.size()) - 1);
  return out;
}

std::vector<LegObservation> ObserveLegs(const control::FlightRecord& record, const model::Polyline& reference,
                                        const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                                        const std::vector<int>& first_index) {
  std::vector<LegObservation> out;
  int furthest = 0;
  for (const auto& s : record.samples) furthest = std::max(furthest, s.waypoint);
  std::size_t cursor = 0;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const int lo = first_index[i] + 1, hi = first_index[i + 1];
    const bool finished = record.completed() || furthest > hi;
    model::Polyline portion;
    // The last sample before the leg keeps the portions continuous (no chord is lost between them).
    while (cursor < record.samples.size() && record.samples[cursor].waypoint < lo) ++cursor;
    if (cursor > 0) portion.push_back(record.samples[cursor - 1].position);
    std::size_t k = cursor;
    while (k < record.samples.size() && record.samples[k].waypoint <= hi) portion.push_back(record.samples[k++].position);
    cursor = k;
    if (!finished || portion.size() < 2) continue;
    LegObservation o;
    o.leg = static_cast<int>(i);
    o.choice = choices[i];
    o.choice.segments = std::max(1.0, std::round(choices[i].segments));
    o.choice.velocity_share = legs[i].velocity_allowed && choices[i].velocity_share >= 0.5 ? 1.0 : 0.0;
    o.error_m = control::ComputeCrossTrackError(portion, reference).mean_m;
    o.angle_deg = control::ComputeAngularDifferenceDeg(portion);
    out.push_back(o);
  }
  return out;
}

PredictionModel FitPredictionModel(control::ControllerKind controller, const std::vector<LegGeometry>& legs,
                                   const std::vector<LegObservation>& observations) {
  PredictionModel model;
  model.controller = controller;
  for (int primitive = 0; primitive < 2; ++primitive) {
    const bool velocity = primitive == 0;
    std::vector<std::array<double, kErrorFeatures>> er;
    std::vector<std::array<double, kAngleFeatures>> ar;
    std::vector<double> ey, ay, w;
    for (const auto& o : observations) {
      if ((o.choice.velocity_share >= 0.5) != velocity) continue;
      const LegGeometry& leg = legs[o.leg];
      std::array<double, kErrorFeatures> e{};
      std::array<double, kAngleFeatures> a{};
      const auto ef = ErrorFeatures(leg, o.choice);
      const auto af = AngleFeatures(leg, o.choice);
      for (int k = 0; k < kErrorFeatures; ++k) e[k] = ef[k].value;
      for (int k = 0; k < kAngleFeatures; ++k) a[k] = af[k].value;
      er.push_back(e);
      ar.push_back(a);
      ey.push_back(o.error_m * o.error_m);
      ay.push_back(o.angle_deg);
      w.push_back(leg.length_m);
    }
    // The error is fitted in e^2 (linear in the coefficients) but judged in e: a residual r in e^2
    // is about r / (2e) in e, so weighting by 1 / (4 e^2) makes the fit least squares in e to first
    // order, and a few calibration flights that went badly wrong do not dominate it.  The weights
    // use the fitted e, not the observed one (which would bias the fit low), iterated (IRLS).
    PrimitiveFit& fit = velocity ? model.velocity : model.position;
    std::array<bool, kErrorFeatures> error_allowed;
    std::array<bool, kAngleFeatures> angle_allowed;
    error_allowed.fill(true);
    angle_allowed.fill(true);
    if (!velocity) {
      error_allowed = kPositionErrorFeatures;
      angle_allowed = kPositionAngleFeatures;
    }
    fit.error = NonNegativeFit(er, ey, w, error_allowed);
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<double> we = w;
      for (std::size_t i = 0; i < we.size(); ++i) {
        double u = 0.0;
        for (int k = 0; k < kErrorFeatures; ++k) u += fit.error[k] * er[i][k];
        we[i] /= 4.0 * std::max(u, 0.05 * 0.05);
      }
      fit.error = NonNegativeFit(er, ey, we, error_allowed);
    }
    fit.angle = NonNegativeFit(ar, ay, w, angle_allowed);
    fit.observations = static_cast<int>(er.size());
    double se = 0.0, sa = 0.0, sw = 0.0;
    for (std::size_t i = 0; i < er.size(); ++i) {
      double u = 0.0, a = 0.0;
      for (int k = 0; k < kErrorFeatures; ++k) u += fit.error[k] * er[i][k];
      for (int k = 0; k < kAngleFeatures; ++k) a += fit.angle[k] * ar[i][k];
      const double de = std::sqrt(std::max(u, 0.0) + kErrorEpsilon) - std::sqrt(ey[i]);
      se += w[i] * de * de;
      sa += w[i] * (a - ay[i]) * (a - ay[i]);
      sw += w[i];
    }
    if (sw > 0.0) {
      fit.error_rms_residual_m = std::sqrt(se / sw);
      fit.angle_rms_residual_deg = std::sqrt(sa / sw);
    }
  }
  return model;
}

}  // namespace tetherplan::planner
