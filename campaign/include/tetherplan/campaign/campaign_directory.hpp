// A campaign run into its directory (docs/campaigns.md): DIR/campaign.json, manifest.json,
// flights.csv (flights.partial.csv while it runs), summary.{json,md} and the SVG figures.  A run
// can be a shard, can be resumed after an interruption, and shards merge to the bytes of one run;
// the command line (bench --campaign, merge, replay), tetherplan-mpi and the Python module all
// call these.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tetherplan/campaign/campaign.hpp"
#include "tetherplan/campaign/flights.hpp"
#include "tetherplan/campaign/shards.hpp"

namespace tetherplan::campaign {

// A campaign file, or a built-in campaign by name ("paper", "optimizer", "robustness"; a file of
// that name wins), sized to exactly `flights` flights (0: as it is) and on `seed` (none: its
// own).  Throws Error (64, 65, 66) naming the file.
Campaign LoadCampaign(const std::string& name_or_file, std::int64_t flights = 0,
                      std::optional<std::uint64_t> seed = std::nullopt);

struct DirectoryRun {
  std::string dir;
  std::string shard;    // "K/N" (K from 0); empty: the whole campaign
  bool resume = false;  // keep the flights an interrupted run of the same slice finished
  std::function<void(std::int64_t done, std::int64_t total)> progress, plan_progress;
  std::function<void(const std::string& message)> log;  // "resuming: 12 flights kept", "wrote ..."
};

struct DirectoryResult {
  std::string summary_markdown;  // DIR/summary.md
  std::int64_t flights = 0;      // the rows in DIR/flights.csv
  std::int64_t resumed = 0;      // of them, kept from an interrupted run
  bool already_finished = false; // --resume of a finished run: nothing flown, the outputs rewritten
};

// Flies the slice into `run.dir` (created if needed), appending each row to flights.partial.csv
// as it is done, so that an interrupted run resumes where it stopped.  Throws Error: 64 for a bad
// shard, 65 when --resume meets another campaign's directory, 73 when DIR cannot be written.
DirectoryResult RunCampaignDirectory(const Campaign& c, const DirectoryRun& run);

// Writes the outputs of `rows`, exactly the flights of slice `s` (else Error(kInternal)): what a
// run ends with, and what tetherplan-mpi's rank 0 writes from the gathered rows.
DirectoryResult WriteCampaignDirectory(const Campaign& c, std::vector<FlightRow> rows, const Slice& s,
                                       const std::string& dir, const std::function<void(const std::string&)>& log = {});

// Merges finished shard directories of one campaign into `out`: the bytes one run would write.
// Throws Error(65) for shards of different campaigns, a flight in two shards or in none, Error(66)
// for a shard that is not finished.
DirectoryResult MergeCampaignShards(const std::vector<std::string>& shards, const std::string& out,
                                    const std::function<void(const std::string&)>& log = {});

// One recorded flight flown again from DIR/flights.csv (the campaign read from DIR/campaign.json
// beside it), checked to give the recorded row.  Throws Error(64) for a flight not in the file,
// Error(70) if it replays differently.
struct RecordedReplay {
  Campaign campaign;
  FlightRow row;      // as recorded
  Replayed replayed;  // as flown again, with its record and plan
};
RecordedReplay ReplayRecordedFlight(const std::string& flights_csv, std::int64_t flight);

}  // namespace tetherplan::campaign
