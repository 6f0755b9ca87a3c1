#include "tetherplan/campaign/campaign_directory.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "campaign_figures.hpp"
#include "tetherplan/campaign/summary.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/file_output.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tetherplan::campaign {

namespace fs = std::filesystem;

namespace {

void Log(const std::function<void(const std::string&)>& log, const std::string& message) {
  if (log) log(message);
}

void SortUnique(std::vector<FlightRow>& rows) {
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.flight < b.flight; });
  rows.erase(std::unique(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.flight == b.flight; }),
             rows.end());
}

// --resume: the rows an interrupted run of this slice finished, or (a finished run) its final
// rows with `finished` set.  Without --resume, the directory's old outputs are removed.
std::vector<FlightRow> KeptRows(const Campaign& c, const Slice& s, const DirectoryRun& run, const std::string& manifest,
                                bool& finished) {
  const std::string& dir = run.dir;
  const std::string partial = dir + "/flights.partial.csv";
  std::error_code ec;
  std::vector<FlightRow> kept;
  finished = false;
  if (!run.resume) {
    for (const char* f : {"/flights.partial.csv", "/flights.csv", "/summary.json", "/summary.md"}) fs::remove(dir + f, ec);
    return kept;
  }
  std::ifstream m(dir + "/manifest.json");
  if (!m) return kept;
  const std::string text((std::istreambuf_iterator<char>(m)), std::istreambuf_iterator<char>());
  if (text != manifest)
    throw Error(ErrorKind::kMalformedInput,
                dir + "/manifest.json: not this campaign's slice (another campaign, seed, size or shard); "
                      "resume with the same arguments, or run without --resume");
  if (fs::exists(dir + "/flights.csv", ec) && !fs::exists(partial, ec)) {
    finished = true;
    return ReadFlightsCsv(c, dir + "/flights.csv", false);
  }
  for (auto& r : ReadFlightsCsv(c, partial, true))
    if (s.Has(r.flight)) kept.push_back(std::move(r));
  return kept;
}

}  // namespace

Campaign LoadCampaign(const std::string& name, std::int64_t flights, std::optional<std::uint64_t> seed) {
  Campaign c;
  std::error_code ec;
  if (IsBuiltinCampaign(name) && !fs::exists(name, ec)) {
    c = ParseCampaignJson(BuiltinCampaignJson(name), name, "");
  } else {
    c = ParseCampaignJson(planner::ReadTextFile(name), name, fs::path(name).parent_path().string());
  }
  if (flights > 0) SetFlights(c, flights);  // exactly N flights (docs/campaigns.md says which)
  Override(c, c.trials, seed ? *seed : c.seed);
  return c;
}

DirectoryResult WriteCampaignDirectory(const Campaign& c, std::vector<FlightRow> rows, const Slice& s,
                                       const std::string& dir, const std::function<void(const std::string&)>& log) {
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
  std::string csv = FlightsCsvHeader(c) + "\n";
  for (const auto& r : rows) csv += r.line + "\n";
  model::WriteFileAtomically(dir + "/campaign.json", c.canonical);
  model::WriteFileAtomically(dir + "/manifest.json", ManifestJson(c, s));
  model::WriteFileAtomically(dir + "/flights.csv", csv);
  const CampaignSummary summary = Summarise(c, rows);
  model::WriteFileAtomically(dir + "/summary.json", SummaryJson(c, summary, rows));
  DirectoryResult result;
  result.summary_markdown = SummaryMarkdown(c, summary, rows);
  result.flights = static_cast<std::int64_t>(rows.size());
  model::WriteFileAtomically(dir + "/summary.md", result.summary_markdown);
  for (const auto& [name, svg] : CampaignFigures(c, rows)) model::WriteFileAtomically(dir + "/" + name, svg);
  std::error_code ec;
  fs::remove(dir + "/flights.partial.csv", ec);
  Log(log, "wrote " + dir + "/flights.csv (" + std::to_string(rows.size()) +
               " flights), summary.{json,md} and the SVG figures");
  return result;
}

DirectoryResult RunCampaignDirectory(const Campaign& c, const DirectoryRun& run) {
  const Slice s = SliceOf(run.shard, c.Slots());
  model::PrepareOutputDirectory(run.dir);
  const std::string partial = run.dir + "/flights.partial.csv";
  const std::string manifest = ManifestJson(c, s);
  bool finished = false;
  std::vector<FlightRow> kept = KeptRows(c, s, run, manifest, finished);
  if (finished) {  // nothing is flown again; the outputs are rewritten from the rows
    DirectoryResult r = WriteCampaignDirectory(c, std::move(kept), s, run.dir, run.log);
    r.resumed = r.flights;
    r.already_finished = true;
    return r;
  }
  model::WriteFileAtomically(run.dir + "/manifest.json", manifest);
  model::WriteFileAtomically(run.dir + "/campaign.json", c.canonical);
  // Rewrite the partial file with the rows kept (a line cut short is gone), then append.
  SortUnique(kept);
  {
    std::string text;
    for (const auto& r : kept) text += r.line + "\n";
    model::WriteFileAtomically(partial, text);
  }
  std::vector<char> done(static_cast<std::size_t>(s.flights), 0);
  for (const auto& r : kept) done[static_cast<std::size_t>(r.flight)] = 1;
  if (!kept.empty()) Log(run.log, "resuming: " + std::to_string(kept.size()) + " flights kept");

  std::FILE* out = std::fopen(partial.c_str(), "ab");
  if (out == nullptr) throw Error(ErrorKind::kCannotWrite, partial + ": cannot append");
  RunOptions o;
  o.skip = [&](std::int64_t f) { return !s.Has(f) || done[static_cast<std::size_t>(f)] != 0; };
  o.on_row = [&](const std::string& row) {
    std::fputs((row + "\n").c_str(), out);
    std::fflush(out);
  };
  o.progress = run.progress;
  o.plan_progress = run.plan_progress;
  std::vector<std::string> fresh;
  try {
    fresh = RunFlights(c, o);
  } catch (...) {
    std::fclose(out);
    throw;
  }
  std::fclose(out);
  const auto resumed = static_cast<std::int64_t>(kept.size());
  std::vector<FlightRow> rows = std::move(kept);
  long number = 0;
  for (const std::string& row : fresh) rows.push_back(ParseFlightsCsvRow(c, row, "flown rows", ++number));
  DirectoryResult r = WriteCampaignDirectory(c, std::move(rows), s, run.dir, run.log);
  r.resumed = resumed;
  return r;
}

DirectoryResult MergeCampaignShards(const std::vector<std::string>& shards, const std::string& out,
                                    const std::function<void(const std::string&)>& log) {
  if (shards.empty()) throw Error(ErrorKind::kUsage, "merge: no shard directories given");
  std::string canonical;
  std::vector<FlightRow> rows;
  Campaign c;
  std::vector<std::string> holder;  // which shard holds each flight, for the messages
  for (const std::string& dir : shards) {
    const std::string text = planner::ReadTextFile(dir + "/campaign.json");
    if (canonical.empty()) {
      canonical = text;
      c = ParseCampaignJson(text, dir + "/campaign.json", dir);
    } else if (text != canonical) {
      throw Error(ErrorKind::kMalformedInput, dir + "/campaign.json: not the campaign of " + shards.front());
    }
    std::error_code ec;
    if (!fs::exists(dir + "/flights.csv", ec))
      throw Error(ErrorKind::kCannotOpen, dir + "/flights.csv: the shard is not finished (run it again with --resume)");
    if (holder.empty()) holder.assign(static_cast<std::size_t>(c.Slots()), std::string());
    for (auto& r : ReadFlightsCsv(c, dir + "/flights.csv", false)) {
      std::string& h = holder[static_cast<std::size_t>(r.flight)];
      if (!h.empty())
        throw Error(ErrorKind::kMalformedInput,
                    "merge: flight " + std::to_string(r.flight) + " is in both " + h + " and " + dir);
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
  model::PrepareOutputDirectory(out);
  Slice whole;
  whole.flights = c.Slots();
  return WriteCampaignDirectory(c, std::move(rows), whole, out, log);
}

RecordedReplay ReplayRecordedFlight(const std::string& flights_csv, std::int64_t flight) {
  const std::string dir = fs::path(flights_csv).parent_path().string();
  const std::string campaign_file = (dir.empty() ? std::string(".") : dir) + "/campaign.json";
  RecordedReplay out;
  out.campaign = ParseCampaignJson(planner::ReadTextFile(campaign_file), campaign_file, dir);
  const std::vector<FlightRow> rows = ReadFlightsCsv(out.campaign, flights_csv, false);
  const auto row = std::find_if(rows.begin(), rows.end(), [&](const FlightRow& r) { return r.flight == flight; });
  if (row == rows.end())
    throw Error(ErrorKind::kUsage, flights_csv + ": no flight " + std::to_string(flight) + " in it (" +
                                       std::to_string(rows.size()) + " rows)");
  out.row = *row;
  out.replayed = ReplayFlight(out.campaign, flight);
  if (out.replayed.row != out.row.line)
    throw Error(ErrorKind::kInternal, flights_csv + ": flight " + std::to_string(flight) +
                                          " replays differently:\n  recorded " + out.row.line + "\n  replayed " +
                                          out.replayed.row);
  return out;
}

}  // namespace tetherplan::campaign
