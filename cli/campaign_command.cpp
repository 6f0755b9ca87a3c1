#include "campaign_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_common.hpp"
#include "output.hpp"
#include "tetherplan/viewer/svg_figures.hpp"
#include "view_command.hpp"
#include "tetherplan/campaign/campaign.hpp"
#include "tetherplan/campaign/flights.hpp"
#include "tetherplan/campaign/shards.hpp"
#include "tetherplan/campaign/summary.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/version.hpp"
#include "tetherplan/viewer/flight_files.hpp"

namespace tetherplan::cli {

namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

campaign::Campaign LoadCampaign(const BenchArgs& args) {
  const std::string& name = args.campaign.empty() ? args.suite : args.campaign;
  campaign::Campaign c;
  std::error_code ec;
  if (campaign::IsBuiltinCampaign(name) && !fs::exists(name, ec)) {
    c = campaign::ParseCampaignJson(campaign::BuiltinCampaignJson(name), name, "");
  } else {
    const std::string dir = fs::path(name).parent_path().string();
    c = campaign::ParseCampaignJson(planner::ReadTextFile(name), name, dir);
  }
  // --flights N: exactly N flights (docs/campaigns.md says which).
  if (args.flights > 0) campaign::SetFlights(c, args.flights);
  campaign::Override(c, c.trials, args.seed_given ? args.seed : c.seed);
  return c;
}

// Box plots of a metric per level of a factor, and completion per plant against a varied field.
void WriteFigures(const campaign::Campaign& c, const std::vector<campaign::FlightRow>& rows, const std::string& dir) {
  int cte = -1;
  for (std::size_t i = 0; i < c.metrics.size(); ++i)
    if (c.metrics[i] == "cross_track_error_mean_m") cte = static_cast<int>(i);
  if (cte >= 0) {
    std::vector<viewer::BoxSeries> boxes;
    for (std::size_t k = 0; k < c.controllers.size(); ++k) {
      viewer::BoxSeries b{control::ToString(c.controllers[k]), {}};
      for (const auto& r : rows)
        if (r.key.controller == static_cast<int>(k) && std::isfinite(r.metrics[static_cast<std::size_t>(cte)]))
          b.values.push_back(r.metrics[static_cast<std::size_t>(cte)]);
      boxes.push_back(b);
    }
    WriteFileAtomically(dir + "/error_by_controller.svg",
                        viewer::BoxPlotSvg("Cross-track error per controller, " + c.name, "cross-track error, mean (m)", boxes));
  }
  // Completion per plant against each field the plants varied.
  std::map<std::string, bool> fields;
  for (const auto& p : c.plants)
    for (const auto& [name, value] : p.varied) fields[name] = true;
  std::vector<std::int64_t> done(c.plants.size(), 0), flown(c.plants.size(), 0);
  for (const auto& r : rows) {
    ++flown[static_cast<std::size_t>(r.key.plant)];
    if (r.status == "completed") ++done[static_cast<std::size_t>(r.key.plant)];
  }
  for (const auto& [field, unused] : fields) {
    viewer::Series kinematic{"kinematic", {}, {}}, dynamic{"dynamic", {}, {}};
    for (std::size_t p = 0; p < c.plants.size(); ++p)
      for (const auto& [name, value] : c.plants[p].varied)
        if (name == field && flown[p] > 0) {
          viewer::Series& s = c.plants[p].params.model == model::PlantModel::kDynamic ? dynamic : kinematic;
          s.x.push_back(value);
          s.y.push_back(100.0 * static_cast<double>(done[p]) / static_cast<double>(flown[p]));
        }
    std::vector<viewer::Series> series;
    for (viewer::Series* s : {&kinematic, &dynamic})
      if (!s->x.empty()) series.push_back(*s);
    if (!series.empty())
      WriteFileAtomically(dir + "/completion_vs_" + field + ".svg",
                          viewer::ScatterSvg("Completion per plant against " + field, field, "completed (%)", series));
  }
}

void WriteOutputs(const campaign::Campaign& c, std::vector<campaign::FlightRow> rows, const campaign::Slice& s,
                  const std::string& dir, bool quiet) {
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.flight < b.flight; });
  // Exactly the slice's flights, each once.
  std::size_t i = 0;
  for (std::int64_t f = 0; f < s.flights; ++f) {
    if (!s.Has(f) || !c.Kept(f)) continue;
    if (i >= rows.size() || rows[i].flight != f)
      throw Error(ErrorKind::kInternal, dir + ": flight " + std::to_string(f) + " is missing or repeated");
    ++i;
  }
  if (i != rows.size())
    throw Error(ErrorKind::kInternal, dir + ": " + std::to_string(rows.size()) + " flights, the slice has " +
                                          std::to_string(i));
  std::string csv = campaign::FlightsCsvHeader(c) + "\n";
  for (const auto& r : rows) csv += r.line + "\n";
  WriteFileAtomically(dir + "/campaign.json", c.canonical);
  WriteFileAtomically(dir + "/manifest.json", campaign::ManifestJson(c, s));
  WriteFileAtomically(dir + "/flights.csv", csv);
  const campaign::CampaignSummary summary = campaign::Summarise(c, rows);
  WriteFileAtomically(dir + "/summary.json", campaign::SummaryJson(c, summary, rows));
  const std::string md = campaign::SummaryMarkdown(c, summary, rows);
  WriteFileAtomically(dir + "/summary.md", md);
  WriteFigures(c, rows, dir);
  std::error_code ec;
  fs::remove(dir + "/flights.partial.csv", ec);
  if (!quiet) WriteStdout(md);
  std::cerr << "tetherplan: wrote " << dir << "/flights.csv (" << rows.size() << " flights), summary.{json,md} and the SVG figures\n";
}

std::function<void(std::int64_t, std::int64_t)> CampaignProgress(const char* what) {
  if (isatty(STDERR_FILENO) == 0) return {};
  const auto start = std::chrono::steady_clock::now();
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(start);
  return [start, last, what](std::int64_t done, std::int64_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done != total && now - *last < std::chrono::milliseconds(200)) return;
    *last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    const double left = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
    std::fprintf(stderr, "\r%lld/%lld %s, %.0f/s, %.0f s left   ", static_cast<long long>(done),
                 static_cast<long long>(total), what, rate, left);
    if (done == total) std::fprintf(stderr, "\n");
  };
}

// tetherplan-mpi: rank r flies its own interleaved part of the slice; rank 0 gathers the rows and
// writes the outputs.
int FlyOnRanks(const campaign::Campaign& c, const campaign::Slice& s, const BenchArgs& args, RankExchange& mpi) {
  // Rank r flies its own interleaved part of the slice; rank 0 gathers the rows and writes.
  campaign::Slice rank_slice;
  rank_slice.k = mpi.rank;
  rank_slice.n = mpi.ranks;
  rank_slice.flights = s.flights;
  rank_slice.chunk = std::max<std::int64_t>(1, s.flights / (static_cast<std::int64_t>(mpi.ranks) * 256));
  campaign::RunOptions o;
  o.skip = [&](std::int64_t f) { return !s.Has(f) || !rank_slice.Has(f); };
  if (mpi.rank == 0) {
    o.progress = CampaignProgress("flights");
    o.plan_progress = CampaignProgress("plans");
  }
  std::string text;
  for (const std::string& row : campaign::RunFlights(c, o)) text += row + "\n";
  const std::string all = mpi.gather(text);
  if (mpi.rank != 0) return 0;
  std::vector<campaign::FlightRow> rows;
  // The ranks' rows arrive rank after rank; WriteOutputs puts them in flight order.
  std::istringstream in(all);
  std::string line;
  long number = 0;
  while (std::getline(in, line)) rows.push_back(campaign::ParseFlightsCsvRow(c, line, "gathered rows", ++number));
  WriteOutputs(c, rows, s, args.out, args.quiet);
  return 0;
}

// --resume: the rows an interrupted run finished (true: the run had finished, and its outputs are
// rewritten from its rows); without it, the directory's old outputs removed.
bool FinishedOrKept(const campaign::Campaign& c, const campaign::Slice& s, const BenchArgs& args,
                    const std::string& manifest, std::vector<campaign::FlightRow>& kept) {
  const std::string& dir = args.out;
  const std::string partial = dir + "/flights.partial.csv";
  std::error_code ec;
  if (args.resume) {
    std::ifstream m(dir + "/manifest.json");
    if (m) {
      std::string text((std::istreambuf_iterator<char>(m)), std::istreambuf_iterator<char>());
      if (text != manifest)
        throw Error(ErrorKind::kMalformedInput,
                    dir + "/manifest.json: not this campaign's slice (another campaign, seed, size or shard); "
                          "resume with the same arguments, or run without --resume");
      if (fs::exists(dir + "/flights.csv", ec) && !fs::exists(partial, ec)) {
        // Finished already: nothing is flown again, the outputs are rewritten from the rows.
        WriteOutputs(c, campaign::ReadFlightsCsv(c, dir + "/flights.csv", false), s, dir, args.quiet);
        return true;
      }
      for (auto& r : campaign::ReadFlightsCsv(c, partial, true))
        if (s.Has(r.flight)) kept.push_back(std::move(r));
    }
  } else {
    for (const char* f : {"/flights.partial.csv", "/flights.csv", "/summary.json", "/summary.md"}) fs::remove(dir + f, ec);
  }
  return false;
}

}  // namespace

int RunCampaignBench(const BenchArgs& args, RankExchange* mpi) {
  campaign::Campaign c;
  campaign::Slice s;
  std::exception_ptr setup_error;
  try {
    if (!args.plant.empty()) throw Error(ErrorKind::kUsage, "--plant: a campaign names its plants itself (\"plants\")");
    if (mpi != nullptr && args.resume)
      throw Error(ErrorKind::kUsage, "--resume: tetherplan-mpi runs a campaign whole (use shards to resume)");
    if (args.threads > 0) control::SetDefaultThreads(args.threads);
    c = LoadCampaign(args);
    s = campaign::SliceOf(args.shard, c.Slots());
    if (mpi == nullptr || mpi->rank == 0) PrepareOutputDirectory(args.out);
  } catch (...) {
    setup_error = std::current_exception();
  }
  if (mpi != nullptr && !mpi->all_ok(setup_error == nullptr)) {
    mpi->stopped_together = true;
    if (setup_error) std::rethrow_exception(setup_error);
    throw Error(ErrorKind::kInternal, "");  // another rank failed to start; rank 0 reports why
  }
  if (setup_error) std::rethrow_exception(setup_error);
  const std::string dir = args.out;
  const std::string partial = dir + "/flights.partial.csv";
  const std::string manifest = campaign::ManifestJson(c, s);

  if (mpi != nullptr) return FlyOnRanks(c, s, args, *mpi);

  std::vector<campaign::FlightRow> kept;
  if (FinishedOrKept(c, s, args, manifest, kept)) return 0;
  WriteFileAtomically(dir + "/manifest.json", manifest);
  WriteFileAtomically(dir + "/campaign.json", c.canonical);
  // Rewrite the partial file with the rows kept (a line cut short is gone), then append.
  {
    std::string text;
    std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.flight < b.flight; });
    kept.erase(std::unique(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.flight == b.flight; }),
               kept.end());
    for (const auto& r : kept) text += r.line + "\n";
    WriteFileAtomically(partial, text);
  }
  std::vector<char> done(static_cast<std::size_t>(s.flights), 0);
  for (const auto& r : kept) done[static_cast<std::size_t>(r.flight)] = 1;
  if (!kept.empty()) std::cerr << "tetherplan: resuming: " << kept.size() << " flights kept\n";

  std::FILE* out = std::fopen(partial.c_str(), "ab");
  if (out == nullptr) throw Error(ErrorKind::kCannotWrite, partial + ": cannot append");
  campaign::RunOptions o;
  o.skip = [&](std::int64_t f) { return !s.Has(f) || done[static_cast<std::size_t>(f)] != 0; };
  o.on_row = [&](const std::string& row) {
    std::fputs((row + "\n").c_str(), out);
    std::fflush(out);
  };
  o.progress = CampaignProgress("flights");
  o.plan_progress = CampaignProgress("plans");
  std::vector<std::string> fresh;
  try {
    fresh = campaign::RunFlights(c, o);
  } catch (...) {
    std::fclose(out);
    throw;
  }
  std::fclose(out);
  std::vector<campaign::FlightRow> rows = std::move(kept);
  long number = 0;
  for (const std::string& row : fresh) rows.push_back(campaign::ParseFlightsCsvRow(c, row, "flown rows", ++number));
  WriteOutputs(c, rows, s, dir, args.quiet);
  return 0;
}

int RunMerge(const MergeArgs& args) {
  if (args.shards.empty()) throw Error(ErrorKind::kUsage, "merge: no shard directories given");
  std::string canonical;
  std::vector<campaign::FlightRow> rows;
  campaign::Campaign c;
  std::vector<std::string> holder;  // which shard holds each flight, for the messages
  for (const std::string& dir : args.shards) {
    const std::string text = planner::ReadTextFile(dir + "/campaign.json");
    if (canonical.empty()) {
      canonical = text;
      c = campaign::ParseCampaignJson(text, dir + "/campaign.json", dir);
    } else if (text != canonical) {
      throw Error(ErrorKind::kMalformedInput, dir + "/campaign.json: not the campaign of " + args.shards.front());
    }
    std::error_code ec;
    if (!fs::exists(dir + "/flights.csv", ec))
      throw Error(ErrorKind::kCannotOpen, dir + "/flights.csv: the shard is not finished (run it again with --resume)");
    if (holder.empty()) holder.assign(static_cast<std::size_t>(c.Slots()), std::string());
    for (auto& r : campaign::ReadFlightsCsv(c, dir + "/flights.csv", false)) {
      std::string& h = holder[static_cast<std::size_t>(r.flight)];
      if (!h.empty())
        throw Error(ErrorKind::kMalformedInput, "merge: flight " + std::to_string(r.flight) + " is in both " + h +
                                                    " and " + dir);
      h = dir;
      rows.push_back(std::move(r));
    }
  }
  std::int64_t missing = 0, first_missing = -1;
  for (std::size_t f = 0; f < holder.size(); ++f)
    if (holder[f].empty() && c.Kept(static_cast<std::int64_t>(f))) {
      if (missing++ == 0) first_missing = static_cast<std::int64_t>(f);
    }
  if (missing > 0)
    throw Error(ErrorKind::kMalformedInput, "merge: " + std::to_string(missing) + " flights (the first " +
                                                std::to_string(first_missing) + ") are in no shard given");
  PrepareOutputDirectory(args.out);
  campaign::Slice whole;
  whole.flights = c.Slots();
  WriteOutputs(c, rows, whole, args.out, true);
  return 0;
}

int RunReplay(const ReplayArgs& args) {
  const std::string dir = fs::path(args.flights).parent_path().string();
  const std::string campaign_file = (dir.empty() ? std::string(".") : dir) + "/campaign.json";
  const campaign::Campaign c = campaign::ParseCampaignJson(planner::ReadTextFile(campaign_file), campaign_file, dir);
  const std::vector<campaign::FlightRow> rows = campaign::ReadFlightsCsv(c, args.flights, false);
  const campaign::FlightRow* row = nullptr;
  for (const auto& r : rows)
    if (r.flight == args.flight) row = &r;
  if (row == nullptr)
    throw Error(ErrorKind::kUsage, args.flights + ": no flight " + std::to_string(args.flight) + " in it (" +
                                       std::to_string(rows.size()) + " rows)");
  for (const std::string* out : {&args.trajectory, &args.plan, &args.view})
    if (!out->empty()) CheckWritable(*out, {args.flights});
  const campaign::Replayed r = campaign::ReplayFlight(c, args.flight);
  if (r.row != row->line)
    throw Error(ErrorKind::kInternal, args.flights + ": flight " + std::to_string(args.flight) +
                                          " replays differently:\n  recorded " + row->line + "\n  replayed " + r.row);
  if (!r.planned && (!args.trajectory.empty() || !args.plan.empty() || !args.view.empty()))
    throw Error(row->note.rfind("infeasible", 0) == 0 ? ErrorKind::kInfeasible : ErrorKind::kNoPlan,
                args.flights + ": flight " + std::to_string(args.flight) +
                                            " has no plan to fly or draw (" + row->status + ": " + row->note + ")");
  if (!args.trajectory.empty()) WriteFileAtomically(args.trajectory, viewer::TrajectoryCsv({r.record}));
  if (!args.plan.empty()) WriteFileAtomically(args.plan, planner::PlanToJson(r.plan));
  if (!args.view.empty()) {
    viewer::ViewInput view;
    view.title = "flight " + std::to_string(args.flight) + " of " + c.name;
    const campaign::FlightKey k = campaign::KeyOf(c, args.flight);
    view.subtitle = c.paths[static_cast<std::size_t>(k.path)].name + ", " +
                    control::ToString(c.controllers[static_cast<std::size_t>(k.controller)]) + " control, " +
                    c.spacings[static_cast<std::size_t>(k.spacing)] + ", plant " +
                    c.plants[static_cast<std::size_t>(k.plant)].name + ", trial " + std::to_string(k.trial);
    view.plan = r.plan;
    view.scene = r.plan.scene;
    viewer::TrialView t;
    t.trial = k.trial;
    t.record = r.record;
    t.has_status = true;
    t.status = row->status;
    t.completed = row->status == "completed";
    view.trials.push_back(std::move(t));
    view.measured_source = "computed from the replayed flight";
    WriteViewPage(args.view, std::move(view), {args.flights});
  }
  WriteStdout(r.row + "\n");
  std::cerr << "tetherplan: flight " << args.flight << " replayed: the same row"
            << (args.trajectory.empty() ? "" : ", trajectory in " + args.trajectory) << "\n";
  return 0;
}

}  // namespace tetherplan::cli
