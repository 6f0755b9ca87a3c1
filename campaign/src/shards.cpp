#include "tetherplan/campaign/shards.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "tetherplan/model/error.hpp"
#include "tetherplan/version.hpp"

namespace tetherplan::campaign {

namespace {

using Json = nlohmann::ordered_json;

}  // namespace

std::string CampaignHash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Slice SliceOf(const std::string& shard, std::int64_t flights) {
  Slice s;
  if (!shard.empty()) {
    const auto slash = shard.find('/');
    char* end = nullptr;
    const long k = slash == std::string::npos ? -1 : std::strtol(shard.c_str(), &end, 10);
    const bool k_ok = slash != std::string::npos && end == shard.c_str() + slash;
    const long n = k_ok ? std::strtol(shard.c_str() + slash + 1, &end, 10) : -1;
    if (!k_ok || *end != '\0' || n < 1 || n > 1000000 || k < 0 || k >= n)
      throw Error(ErrorKind::kUsage, "--shard '" + shard + "' must be K/N with 0 <= K < N <= 1000000");
    s.k = static_cast<int>(k);
    s.n = static_cast<int>(n);
  }
  // 256 chunks per shard at least, so that every shard meets every kind of flight.
  s.flights = flights;
  s.chunk = std::max<std::int64_t>(1, flights / (static_cast<std::int64_t>(s.n) * 256));
  return s;
}

std::string ManifestJson(const Campaign& c, const Slice& s) {
  Json m;
  m["tetherplan"] = kVersion;
  m["campaign"] = c.name;
  m["hash"] = CampaignHash(c.canonical);
  m["flights"] = c.Flights();
  m["shard"] = {s.k, s.n};
  m["chunk"] = s.chunk;
  return m.dump(2) + "\n";
}

std::vector<FlightRow> ReadFlightsCsv(const Campaign& c, const std::string& path, bool partial) {
  std::vector<FlightRow> rows;
  std::ifstream in(path, std::ios::binary);
  if (!in) return rows;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  long line_number = 0;
  const std::string header = FlightsCsvHeader(c);
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      if (partial) break;  // an interrupted write: that flight is flown again
      throw Error(ErrorKind::kMalformedInput, path + ":" + std::to_string(line_number + 1) + ": no final newline");
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_number;
    if (line_number == 1 && !partial) {
      if (line != header)
        throw Error(ErrorKind::kMalformedInput, path + ":1: the header is not this campaign's (" + header + ")");
      continue;
    }
    try {
      rows.push_back(ParseFlightsCsvRow(c, line, path, line_number));
    } catch (const Error&) {
      if (!partial) throw;
    }
  }
  return rows;
}

}  // namespace tetherplan::campaign
