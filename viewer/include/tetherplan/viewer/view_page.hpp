// The view page (docs/viewer.md): one HTML file, opened from disk with no network, showing a plan
// in 3-D round the reel — its scene (length limits, singular cone, obstacles), its reference and
// waypoints, and any number of flights with a time slider.  three.js is inlined.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::viewer {

// One trial to draw.  `record.samples` is what is drawn (truth and sensed); a trial read from a
// trajectory CSV alone has no status (has_status false) and its figures are computed from it.
struct TrialView {
  int trial = 0;
  control::FlightRecord record;
  bool has_status = false;
  std::string status;  // completed, timeout, stuck, fault, collision
  bool completed = false;
  bool has_metrics = false;
  control::TrialMetrics metrics;  // as reported (simulate, --metrics); else computed
  // The trial's least UAV and tether clearance (+inf: nothing to clear).
  double uav_clearance_m = planner::ClearanceQuantiles::kNone;
  double tether_clearance_m = planner::ClearanceQuantiles::kNone;
};

struct ViewInput {
  std::string title;     // e.g. the plan's file name
  std::string subtitle;  // free text under it
  planner::Plan plan;
  planner::Scene scene;  // the scene the flights were judged in
  std::vector<TrialView> trials;
  // Where the measured figures come from, shown on the page ("simulate", "the metrics file", ...).
  std::string measured_source;
};

struct ViewOptions {
  // Samples drawn over all trials together: above it, every trial is drawn at the same lower
  // rate (every k-th sample, its last kept).  The default keeps a 100-trial, 60 s flight at
  // 120 Hz under 10 MB and smooth in the browser.
  std::int64_t max_samples = 120000;

  std::string Validate() const;  // empty when valid
};

struct ViewSummary {
  int trials = 0;
  std::int64_t samples = 0;       // logged samples over all trials
  std::int64_t samples_kept = 0;  // drawn
  int stride = 1;                 // every stride-th sample drawn
  std::size_t bytes = 0;          // of the page
};

// One flown trial with its metrics (its status theirs).
TrialView TrialViewOf(const control::FlightRecord& record, const control::TrialMetrics& metrics);

// The trials of judged flights (planner::FlyJudged with keep_samples), with their statuses,
// metrics and clearances: what `simulate --view` draws.
std::vector<TrialView> TrialViewsOf(const planner::JudgedFlights& flights);

// Fills the figures a trial lacks from its samples: the metrics against the plan's reference and
// the clearances against the scene.  Trials with has_metrics keep theirs.
void ComputeMissingFigures(ViewInput& input);

// The page.  Deterministic: the same input gives the same bytes.  Throws Error(kUsage) on invalid
// options.
std::string ViewPageHtml(const ViewInput& input, const ViewOptions& options = {}, ViewSummary* summary = nullptr);

// The version of the inlined three.js (third_party/three/VERSION).
std::string ThreeJsVersion();

}  // namespace tetherplan::viewer
