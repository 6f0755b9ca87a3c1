#include "campaign_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "output.hpp"
#include "view_command.hpp"
#include "tetherplan/campaign/campaign_directory.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/viewer/flight_files.hpp"

namespace tetherplan::cli {

namespace {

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

void Say(const std::string& message) { std::cerr << "tetherplan: " << message << "\n"; }

// tetherplan-mpi: rank r flies its own interleaved part of the slice; rank 0 gathers the rows and
// writes the outputs.
int FlyOnRanks(const campaign::Campaign& c, const campaign::Slice& s, const BenchArgs& args, RankExchange& mpi) {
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
  // The ranks' rows arrive rank after rank; WriteCampaignDirectory puts them in flight order.
  std::istringstream in(all);
  std::string line;
  long number = 0;
  while (std::getline(in, line)) rows.push_back(campaign::ParseFlightsCsvRow(c, line, "gathered rows", ++number));
  const campaign::DirectoryResult r = campaign::WriteCampaignDirectory(c, std::move(rows), s, args.out, Say);
  if (!args.quiet) WriteStdout(r.summary_markdown);
  return 0;
}

}  // namespace

void SetUpTogether(RankExchange* mpi, const std::function<void()>& setup) {
  std::exception_ptr setup_error;
  try {
    setup();
  } catch (...) {
    setup_error = std::current_exception();
  }
  if (mpi != nullptr && !mpi->all_ok(setup_error == nullptr)) {
    mpi->stopped_together = true;
    if (setup_error) std::rethrow_exception(setup_error);
    throw Error(ErrorKind::kInternal, "");  // another rank failed to start; rank 0 reports why
  }
  if (setup_error) std::rethrow_exception(setup_error);
}

int RunCampaignBench(const BenchArgs& args, RankExchange* mpi) {
  campaign::Campaign c;
  campaign::Slice s;
  SetUpTogether(mpi, [&] {
    if (!args.plant.empty()) throw Error(ErrorKind::kUsage, "--plant: a campaign names its plants itself (\"plants\")");
    if (mpi != nullptr && args.resume)
      throw Error(ErrorKind::kUsage, "--resume: tetherplan-mpi runs a campaign whole (use shards to resume)");
    if (args.threads > 0) control::SetDefaultThreads(args.threads);
    c = campaign::LoadCampaign(args.campaign.empty() ? args.suite : args.campaign, args.flights,
                               args.seed_given ? std::optional<std::uint64_t>(args.seed) : std::nullopt);
    s = campaign::SliceOf(args.shard, c.Slots());
    if (mpi == nullptr || mpi->rank == 0) PrepareOutputDirectory(args.out);
  });
  if (mpi != nullptr) return FlyOnRanks(c, s, args, *mpi);

  campaign::DirectoryRun run;
  run.dir = args.out;
  run.shard = args.shard;
  run.resume = args.resume;
  run.progress = CampaignProgress("flights");
  run.plan_progress = CampaignProgress("plans");
  run.log = Say;
  const campaign::DirectoryResult r = campaign::RunCampaignDirectory(c, run);
  if (!args.quiet) WriteStdout(r.summary_markdown);
  return 0;
}

int RunMerge(const MergeArgs& args) {
  campaign::MergeCampaignShards(args.shards, args.out, Say);
  return 0;
}

int RunReplay(const ReplayArgs& args) {
  for (const std::string* out : {&args.trajectory, &args.plan, &args.view})
    if (!out->empty()) CheckWritable(*out, {args.flights});
  const campaign::RecordedReplay replay = campaign::ReplayRecordedFlight(args.flights, args.flight);
  const campaign::Campaign& c = replay.campaign;
  const campaign::FlightRow* row = &replay.row;
  const campaign::Replayed& r = replay.replayed;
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
