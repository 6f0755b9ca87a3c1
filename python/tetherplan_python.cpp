// The Python module `tetherplan` (pybind11): plan, simulate, metrics and the tether kinematics,
// the same code and the same numbers as the command line (docs/api.md).  Errors are
// tetherplan.Error carrying the contract's exit code; the GIL is released while planning and
// flying, which run on all cores as the command line does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "tetherplan/campaign/campaign_directory.hpp"
#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/file_output.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/version.hpp"

namespace py = pybind11;
using namespace tetherplan;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array Points(const model::Polyline& points) {
  Array out({static_cast<py::ssize_t>(points.size()), static_cast<py::ssize_t>(3)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), k) = points[i][k];
  return out;
}

// An N x 3 array of finite numbers, as a polyline; else Error(kMalformedInput) naming `what`.
model::Polyline ToPolyline(const py::handle& object, const std::string& what) {
  Array a = Array::ensure(object);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw Error(ErrorKind::kMalformedInput, what + ": must be an N x 3 array of (x, y, z) in metres");
  auto v = a.unchecked<2>();
  model::Polyline out;
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    const model::Vec3 p{v(i, 0), v(i, 1), v(i, 2)};
    if (!p.allFinite())
      throw Error(ErrorKind::kMalformedInput,
                  what + ": row " + std::to_string(i) + " is not finite (" + std::to_string(p.x()) + ", " +
                      std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
    out.push_back(p);
  }
  return out;
}

// One row (3,) or N rows (N, 3) of finite numbers; else Error(kMalformedInput) naming `what` and
// what a row holds.
model::Polyline RowsOf(const py::handle& object, const std::string& what, const std::string& row) {
  Array a = Array::ensure(object);
  if (!a || !((a.ndim() == 1 && a.shape(0) == 3) || (a.ndim() == 2 && a.shape(1) == 3)))
    throw Error(ErrorKind::kMalformedInput, what + ": must be one row (3,) or N rows (N, 3) of " + row);
  return ToPolyline(a.reshape({static_cast<py::ssize_t>(a.size() / 3), static_cast<py::ssize_t>(3)}), what);
}

// f applied to every row, in the input's shape.
template <typename F>
Array Rows(const py::object& object, const std::string& what, const std::string& row, F f) {
  const bool one = Array::ensure(object) && Array::ensure(object).ndim() == 1;
  model::Polyline rows = RowsOf(object, what, row);
  for (model::Vec3& r : rows) r = f(r);
  Array out = Points(rows);
  return one ? Array(out.reshape({3})) : out;
}

// A flight's log as a T x 4 array (t, x, y, z): the ground truth, or what the UAV sensed.
Array Trajectory(const control::FlightRecord& record, bool sensed) {
  const auto& s = record.samples;
  Array a({static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(4)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    const model::Vec3& p = sensed ? s[i].sensed_position : s[i].position;
    v(k, 0) = s[i].t_s;
    for (int c = 0; c < 3; ++c) v(k, c + 1) = p[c];
  }
  return a;
}

py::dict DirectoryDict(const campaign::DirectoryResult& r, const std::string& dir) {
  py::dict d;
  d["flights"] = r.flights;
  d["resumed"] = r.resumed;
  d["already_finished"] = r.already_finished;
  d["summary"] = r.summary_markdown;
  d["directory"] = dir;
  return d;
}

model::PlantParams Plant(const std::optional<std::string>& file) {
  if (!file) return {};
  return model::ParsePlantParamsJson(planner::ReadTextFile(*file), *file);
}

struct PyPlan {
  planner::Plan plan;
  std::vector<std::string> warnings;
};

py::dict Aggregate(const control::AggregateMetrics& a, int collisions) {
  py::dict d;
  d["trials"] = a.trials;
  d["completed"] = a.completion_rate;
  d["time_s"] = a.time_s;
  d["cross_track_error_mean_m"] = a.cross_track_error_mean_m;
  d["cross_track_error_max_m"] = a.cross_track_error_max_m;
  d["angular_difference_mean_deg"] = a.angular_difference_mean_deg;
  d["objective"] = a.objective;
  d["collisions"] = collisions;
  return d;
}

py::object Clearance(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }

}  // namespace

PYBIND11_MODULE(tetherplan, m) {
  m.doc() = "Planning and execution of paths for tethered UAVs (tetherplan)";
  m.attr("__version__") = kVersion;

  // tetherplan.Error(message) with .exit_code, the command line's exit code for it.
  static py::exception<Error> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const py::object cls = error;  // as a plain object: calling it constructs an instance
      py::object instance = cls(e.what());
      instance.attr("exit_code") = ExitCode(e.kind());
      instance.attr("kind") = ToString(e.kind());
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });

  py::class_<PyPlan>(m, "Plan", "a waypoint plan, as `tetherplan plan` writes it")
      .def_property_readonly("waypoints",
                             [](const PyPlan& p) {
                               model::Polyline w;
                               for (const auto& x : p.plan.waypoints) w.push_back(x.position);
                               return Points(w);
                             },
                             "N x 3 array, reel frame (x east, y up, z north), m")
      .def_property_readonly("modes",
                             [](const PyPlan& p) {
                               std::vector<std::string> out;
                               for (const auto& x : p.plan.waypoints) out.emplace_back(control::ToString(x.mode));
                               return out;
                             })
      .def_property_readonly("acceptance_radii",
                             [](const PyPlan& p) {
                               std::vector<double> out;
                               for (const auto& x : p.plan.waypoints) out.push_back(x.acceptance_radius_m);
                               return out;
                             })
      .def_property_readonly("speeds",
                             [](const PyPlan& p) {
                               std::vector<double> out;
                               for (const auto& x : p.plan.waypoints) out.push_back(x.speed_mps);
                               return out;
                             })
      .def_property_readonly("reference", [](const PyPlan& p) { return Points(p.plan.reference); })
      .def_property_readonly("controller", [](const PyPlan& p) { return control::ToString(p.plan.controller); })
      .def_readonly("warnings", &PyPlan::warnings)
      .def("to_json", [](const PyPlan& p) { return planner::PlanToJson(p.plan); },
           "the plan file's JSON, byte for byte what `tetherplan plan` writes")
      .def("save",
           [](const PyPlan& p, const std::string& path) {
             model::WriteFileAtomically(path, planner::PlanToJson(p.plan));
           })
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) { return PyPlan{planner::ParsePlanJson(text, source), {}}; },
          py::arg("text"), py::arg("source") = "plan")
      .def_static(
          "load",
          [](const std::string& path) { return PyPlan{planner::ParsePlanJson(planner::ReadTextFile(path), path), {}}; },
          py::arg("path"))
      .def("__len__", [](const PyPlan& p) { return p.plan.waypoints.size(); })
      .def("__repr__", [](const PyPlan& p) {
        return "<tetherplan.Plan " + std::to_string(p.plan.waypoints.size()) + " waypoints, " +
               control::ToString(p.plan.controller) + ">";
      });

  m.def(
      "plan",
      [](const py::object& path, const std::optional<std::string>& scene, const std::optional<std::string>& plant,
         const std::string& controller, const std::string& spacing, const std::string& planning, std::uint64_t seed,
         int safety_trials, double smoothness_weight) {
        planner::ConfigureOmpl(seed);
        planner::PlanRequest request;
        if (py::isinstance<py::str>(path)) {
          request.source = path.cast<std::string>();
          request.path = planner::ReadPathFile(request.source);
        } else {
          request.path = ToPolyline(path, "path");
        }
        if (!control::ParseControllerKind(controller.c_str(), &request.controller))
          throw Error(ErrorKind::kUsage, "controller: '" + controller + "' is not composite, position or velocity");
        if (!planner::ParsePlanningMode(planning.c_str(), &request.planning))
          throw Error(ErrorKind::kUsage, "planning: '" + planning + "' is not auto or off");
        request.spacing = planner::ParseSpacingSpec(spacing);
        if (scene) request.scene = planner::ParseSceneJson(planner::ReadTextFile(*scene), *scene);
        request.plant = Plant(plant);
        request.seed = seed;
        request.smoothness_weight_m_per_deg = smoothness_weight;
        if (safety_trials < 0 || safety_trials > 100000)
          throw Error(ErrorKind::kUsage,
                      "safety_trials " + std::to_string(safety_trials) + " must be within [0, 100000]");
        request.safety.trials = safety_trials;
        PyPlan out;
        {
          py::gil_scoped_release release;
          planner::PlanResult result = planner::MakePlan(request);
          out.plan = std::move(result.plan);
          out.warnings = std::move(result.warnings);
        }
        return out;
      },
      py::arg("path"), py::kw_only(), py::arg("scene") = py::none(), py::arg("plant") = py::none(),
      py::arg("controller") = "composite", py::arg("spacing") = "optimized", py::arg("planning") = "auto",
      py::arg("seed") = 0, py::arg("safety_trials") = 200, py::arg("smoothness_weight") = 0.01,
      "plan(path, *, scene=None, plant=None, controller='composite', spacing='optimized', planning='auto', "
      "seed=0, safety_trials=200, smoothness_weight=0.01) -> Plan.  `path`: an N x 3 array (reel frame, m) "
      "or a CSV/JSON file name; `scene`, `plant`: JSON file names.  As `tetherplan plan`.");

  m.def(
      "simulate",
      [](const PyPlan& p, int trials, std::uint64_t seed, const std::optional<std::string>& plant_file,
         bool trajectories) {
        if (trials < 1 || trials > 100000)
          throw Error(ErrorKind::kUsage, "trials " + std::to_string(trials) + " must be within [1, 100000]");
        const model::PlantParams plant = Plant(plant_file);
        const planner::Plan& plan = p.plan;
        planner::CheckPlanWithinLimits(plan, plan.scene, plant, "plan");
        control::FlightOptions options;
        options.executor.controller = plan.controller;
        options.executor.limits = control::RateLimits::FromPlant(plant);
        planner::JudgedFlights flights;
        {
          py::gil_scoped_release release;
          flights = planner::FlyJudged(plan, plan.scene, plant, options, trials, seed, trajectories);
        }
        const auto& records = flights.records;
        const auto& metrics = flights.metrics;
        const auto& safety = flights.safety;
        py::list per_trial, truth, sensed;
        for (std::size_t t = 0; t < records.size(); ++t) {
          const control::TrialMetrics& mt = metrics[t];
          py::dict d;
          d["trial"] = mt.trial;
          d["status"] = mt.status;
          d["completed"] = mt.completed;
          d["time_s"] = mt.time_s;
          d["cross_track_error_mean_m"] = mt.cross_track_error_mean_m;
          d["cross_track_error_max_m"] = mt.cross_track_error_max_m;
          d["angular_difference_mean_deg"] = mt.angular_difference_mean_deg;
          d["objective"] = mt.objective;
          d["collided"] = safety[t].collided;
          d["uav_clearance_min_m"] = Clearance(safety[t].uav_clearance_m);
          d["tether_clearance_min_m"] = Clearance(safety[t].tether_clearance_m);
          d["ground_clearance_min_m"] = Clearance(safety[t].ground_clearance_m);
          per_trial.append(d);
          if (!trajectories) continue;
          truth.append(Trajectory(records[t], false));
          sensed.append(Trajectory(records[t], true));
        }
        py::dict out;
        out["trials"] = per_trial;
        out["aggregate"] = Aggregate(control::Aggregate(metrics), flights.collisions);
        out["trajectories"] = truth;
        out["sensed"] = sensed;
        return out;
      },
      py::arg("plan"), py::kw_only(), py::arg("trials") = 1, py::arg("seed") = 0, py::arg("plant") = py::none(),
      py::arg("trajectories") = true,
      "simulate(plan, *, trials=1, seed=0, plant=None, trajectories=True) -> dict with 'trials' (per-trial "
      "metrics), 'aggregate', and 'trajectories' / 'sensed' (per trial a T x 4 array: t, x, y, z; ground truth "
      "and what the UAV sensed).  The same flights as `tetherplan simulate --seed`.");

  m.def(
      "metrics",
      [](const py::object& trajectory, const py::object& reference, double smoothness_weight) {
        const model::Polyline traj = ToPolyline(trajectory, "trajectory");
        const model::Polyline ref = ToPolyline(reference, "reference");
        if (traj.empty() || ref.size() < 2)
          throw Error(ErrorKind::kMalformedInput, "metrics: need a trajectory and a reference of at least 2 points");
        const control::CrossTrackError cte = control::ComputeCrossTrackError(traj, ref);
        const double angle = control::ComputeAngularDifferenceDeg(traj);
        py::dict d;
        d["cross_track_error_mean_m"] = cte.mean_m;
        d["cross_track_error_max_m"] = cte.max_m;
        d["angular_difference_mean_deg"] = angle;
        d["objective"] = cte.mean_m + smoothness_weight * angle;
        return d;
      },
      py::arg("trajectory"), py::arg("reference"), py::arg("smoothness_weight") = 0.01,
      "metrics(trajectory, reference, smoothness_weight=0.01): the contract's metrics (docs/metrics.md) of an "
      "N x 3 trajectory against an M x 3 reference");

  // Campaigns as the command line runs them (bench --campaign, --shard, --resume; merge; replay):
  // the same directory, the same bytes (docs/campaigns.md).
  m.def(
      "run_campaign",
      [](const std::string& campaign, const std::string& out, const std::string& shard, bool resume,
         std::int64_t flights, const std::optional<std::uint64_t>& seed, unsigned threads) {
        if (flights < 0) throw Error(ErrorKind::kUsage, "flights " + std::to_string(flights) + " must be >= 0");
        if (threads > 4096) throw Error(ErrorKind::kUsage, "threads " + std::to_string(threads) + " must be <= 4096");
        campaign::DirectoryResult r;
        {
          py::gil_scoped_release release;
          if (threads > 0) control::SetDefaultThreads(threads);
          const campaign::Campaign c = campaign::LoadCampaign(campaign, flights, seed);
          campaign::DirectoryRun run;
          run.dir = out;
          run.shard = shard;
          run.resume = resume;
          r = campaign::RunCampaignDirectory(c, run);
        }
        return DirectoryDict(r, out);
      },
      py::arg("campaign"), py::arg("out"), py::kw_only(), py::arg("shard") = "", py::arg("resume") = false,
      py::arg("flights") = 0, py::arg("seed") = py::none(), py::arg("threads") = 0,
      "run_campaign(campaign, out, *, shard='', resume=False, flights=0, seed=None, threads=0) -> dict with "
      "'flights', 'resumed', 'already_finished', 'summary' (summary.md) and 'directory'.  `campaign`: a campaign "
      "JSON file or a built-in one ('paper', 'optimizer', 'robustness'); `shard` 'K/N'; as `tetherplan bench "
      "--campaign FILE --out OUT`.");
  m.def(
      "merge_campaign",
      [](const std::vector<std::string>& shards, const std::string& out) {
        campaign::DirectoryResult r;
        {
          py::gil_scoped_release release;
          r = campaign::MergeCampaignShards(shards, out);
        }
        return DirectoryDict(r, out);
      },
      py::arg("shards"), py::arg("out"),
      "merge_campaign(shards, out) -> dict as run_campaign's: finished shard directories merged into `out`, the "
      "bytes one run writes; as `tetherplan merge`.");
  m.def(
      "replay_flight",
      [](const std::string& flights_csv, std::int64_t flight) {
        campaign::RecordedReplay r;
        {
          py::gil_scoped_release release;
          r = campaign::ReplayRecordedFlight(flights_csv, flight);
        }
        py::dict d;
        d["row"] = r.row.line;
        d["status"] = r.row.status;
        d["planned"] = r.replayed.planned;
        d["trajectory"] = Trajectory(r.replayed.record, false);
        if (r.replayed.planned) d["plan"] = PyPlan{r.replayed.plan, {}};
        return d;
      },
      py::arg("flights_csv"), py::arg("flight"),
      "replay_flight(flights_csv, flight) -> dict with 'row' (checked to be the recorded one), 'status', "
      "'planned', 'trajectory' (T x 4: t, x, y, z, ground truth) and 'plan'; as `tetherplan replay`.");

  // The kinematics take what numpy users hold: one row (3,) or N rows (N, 3), and give back the
  // same shape, so that to_cartesian(to_tether(p)) is p.  The three-float forms stay.
  m.def(
      "to_tether",
      [](const py::object& points) {
        return Rows(points, "points", "(x, y, z) in metres", [](const model::Vec3& p) {
          const model::TetherState q = model::ToTether(p).state;
          return model::Vec3{q.length, q.elevation, q.azimuth};
        });
      },
      py::arg("points"),
      "to_tether(points) -> (L m, elevation rad, azimuth rad) per row: the paper's Eq. 1 inverted; points (3,) or "
      "(N, 3); the azimuth is 0 where it is undefined (on the vertical)");
  m.def(
      "to_cartesian",
      [](const py::object& states) {
        return Rows(states, "states", "(L m, elevation rad, azimuth rad)", [](const model::Vec3& q) {
          return model::ToCartesian({q.x(), q.y(), q.z()});
        });
      },
      py::arg("states"), "to_cartesian(states) -> (x, y, z) per row: the paper's Eq. 1; states (3,) or (N, 3)");
  m.def(
      "to_cartesian",
      [](double length, double elevation, double azimuth) {
        return Points({model::ToCartesian({length, elevation, azimuth})}).reshape({3});
      },
      py::arg("length"), py::arg("elevation"), py::arg("azimuth"),
      "to_cartesian(L, elevation, azimuth) -> array (x, y, z): the paper's Eq. 1");
  auto jacobians = [](const py::object& states) {
    const Array a = Array::ensure(states);
    const bool one = a && a.ndim() == 1;
    const model::Polyline q = RowsOf(states, "states", "(L m, elevation rad, azimuth rad)");
    Array out(one ? std::vector<py::ssize_t>{3, 3}
                  : std::vector<py::ssize_t>{static_cast<py::ssize_t>(q.size()), 3, 3});
    double* o = out.mutable_data();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const model::Mat3 j = model::Jacobian({q[i].x(), q[i].y(), q[i].z()});
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) o[9 * i + 3 * r + c] = j(r, c);
    }
    return out;
  };
  m.def("jacobian", jacobians, py::arg("states"),
        "jacobian(states) -> d(x, y, z)/d(L, elevation, azimuth), the paper's Eq. 6: (3, 3) for a state (3,), "
        "(N, 3, 3) for states (N, 3)");
  m.def(
      "jacobian",
      [](double length, double elevation, double azimuth) {
        const model::Mat3 j = model::Jacobian({length, elevation, azimuth});
        Array out({static_cast<py::ssize_t>(3), static_cast<py::ssize_t>(3)});
        auto a = out.mutable_unchecked<2>();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) a(r, c) = j(r, c);
        return out;
      },
      py::arg("length"), py::arg("elevation"), py::arg("azimuth"),
      "jacobian(L, elevation, azimuth) -> 3 x 3 array d(x, y, z)/d(L, elevation, azimuth), the paper's Eq. 6");
}
