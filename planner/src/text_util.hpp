// Helpers private to the planner's parsers and messages.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace tetherplan::planner::internal {

// A number for a message: 4 significant digits ("52.31", "45", "0.0001").
std::string FormatNumber(double v);

// Parses a JSON document; a syntax error (or a number too large for a double) becomes
// Error(kMalformedInput) "SOURCE:LINE: invalid JSON: ...".
template <class JsonT>
JsonT ParseJsonDocument(const std::string& text, const std::string& source);

extern template nlohmann::json ParseJsonDocument<nlohmann::json>(const std::string&, const std::string&);
extern template nlohmann::ordered_json ParseJsonDocument<nlohmann::ordered_json>(const std::string&,
                                                                                 const std::string&);

}  // namespace tetherplan::planner::internal
