// A campaign in pieces (docs/campaigns.md): the slice a shard or an MPI rank flies, the manifest
// that says which slice a directory holds, and the flights files read back (to resume, merge or
// replay).  The command line's bench --shard, --resume, merge and replay are built on these.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/campaign/campaign.hpp"
#include "tetherplan/campaign/flights.hpp"

namespace tetherplan::campaign {

// A shard (or an MPI rank): the flights whose chunk index is k modulo n.  Interleaved chunks, not
// one contiguous range, balance the work: flights differ in cost by path and controller (a stuck
// flight runs to its timeout), and those are the slow indices of the canonical order.
struct Slice {
  int k = 0, n = 1;
  std::int64_t chunk = 1, flights = 0;
  bool Has(std::int64_t f) const { return n == 1 || (f / chunk) % n == k; }
};

// The slice "K/N" (empty: the whole) of a campaign of `flights` flights, 256 chunks per shard at
// least so that every shard meets every kind of flight.  Throws Error(kUsage) for a malformed
// K/N, naming --shard.
Slice SliceOf(const std::string& shard, std::int64_t flights);

// FNV-1a 64 of the campaign's canonical JSON, 16 hex digits: shards of one campaign share it.
std::string CampaignHash(const std::string& canonical);

// DIR/manifest.json: the version, the campaign's name and hash, its flights, the slice.
std::string ManifestJson(const Campaign& c, const Slice& s);

// The rows of a flights file: the final one (header checked, every line must parse: else
// Error(kMalformedInput) naming the file and line) or, with `partial`, the one an interrupted run
// was appending to (every complete line that parses; a line cut short is dropped).  A missing file
// has no rows.
std::vector<FlightRow> ReadFlightsCsv(const Campaign& c, const std::string& path, bool partial);

}  // namespace tetherplan::campaign
