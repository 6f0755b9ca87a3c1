// Reading the contract's input path: CSV (header x,y,z or x_m,y_m,z_m; # comments; CRLF; BOM)
// or JSON ({"waypoints": [[x,y,z], ...]} or [{"x":..,"y":..,"z":..}, ...]).
// Errors are tetherplan::Error(kMalformedInput / kCannotOpen) with "FILE:LINE: ..." messages.
#pragma once

#include <cstddef>
#include <string>

#include "tetherplan/model/polyline.hpp"

namespace tetherplan::planner {

// Input size limits: a path is a list of corners, not a point cloud.
inline constexpr std::size_t kMaxInputBytes = 16u << 20;  // 16 MiB
inline constexpr std::size_t kMaxPathPoints = 100000;

// Reads a whole file, refusing anything over `max_bytes` (kCannotOpen if it cannot be read,
// kMalformedInput if too large).
std::string ReadTextFile(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

model::Polyline ParsePathCsv(const std::string& text, const std::string& source);
model::Polyline ParsePathJson(const std::string& text, const std::string& source);
// JSON when the file name ends in .json or the first non-blank character is '{', else CSV.
model::Polyline ParsePath(const std::string& text, const std::string& source);
model::Polyline ReadPathFile(const std::string& path);

// Parses a whole token as a finite decimal number (from_chars: locale-independent; no hex, no
// nan/inf).  The status says why a token was refused.
enum class NumberStatus { kOk, kJunk, kNonFinite };
NumberStatus ParseFiniteDouble(const std::string& token, double* value);

}  // namespace tetherplan::planner
