// The contract's metrics as JSON members, in the contract's order, for every file that writes them
// (simulate --metrics, bench results.json): one place for their names.  A template on the JSON type
// (nlohmann::json or ordered_json), so that control/ itself needs no JSON library.
#pragma once

#include "tetherplan/control/metrics.hpp"

namespace tetherplan::control {

// time_s, cross_track_error_mean_m, cross_track_error_max_m, angular_difference_mean_deg, objective.
template <class JsonT, class MetricsT>
void PutMetrics(JsonT& j, const MetricsT& m) {
  j["time_s"] = m.time_s;
  j["cross_track_error_mean_m"] = m.cross_track_error_mean_m;
  j["cross_track_error_max_m"] = m.cross_track_error_max_m;
  j["angular_difference_mean_deg"] = m.angular_difference_mean_deg;
  j["objective"] = m.objective;
}

}  // namespace tetherplan::control
