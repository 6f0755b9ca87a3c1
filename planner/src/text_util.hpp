// Helpers private to the planner's parsers and messages.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner::internal {

// A number for a message: 4 significant digits ("52.31", "45", "0.0001").
std::string FormatNumber(double v);

// Parses a JSON document; a syntax error (or a number too large for a double) becomes
// Error(kMalformedInput) "SOURCE:LINE: invalid JSON: ...".
template <class JsonT>
JsonT ParseJsonDocument(const std::string& text, const std::string& source);

// Every key of `obj` must be one of `keys`: a typo must not silently fall back to a default.
// Throws Error(kMalformedInput) "SOURCE: unknown key "PREFIX KEY"".
template <class JsonT>
void OnlyKeys(const JsonT& obj, std::initializer_list<const char*> keys, const std::string& source,
              const std::string& prefix) {
  for (const auto& item : obj.items()) {
    bool ok = false;
    for (const char* k : keys) ok = ok || item.key() == k;
    if (!ok) throw Error(ErrorKind::kMalformedInput, source + ": unknown key \"" + prefix + item.key() + "\"");
  }
}

extern template nlohmann::json ParseJsonDocument<nlohmann::json>(const std::string&, const std::string&);
extern template nlohmann::ordered_json ParseJsonDocument<nlohmann::ordered_json>(const std::string&,
                                                                                 const std::string&);

}  // namespace tetherplan::planner::internal
