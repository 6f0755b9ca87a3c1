// Strict JSON reading for every file the project takes (plant, path, scene, plan, campaign,
// metrics, QGroundControl plans): one error naming the file and the line, and no key outside the
// ones a reader knows.  It lives in the lowest layer because the plant parameters are read here.
// And the one writing rule the files share: JSON has no NaN or infinity.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "tetherplan/model/error.hpp"

namespace tetherplan::model {

// Parses a JSON document (nlohmann::json or nlohmann::ordered_json).  A syntax error becomes
// Error(kMalformedInput) "SOURCE:LINE: invalid JSON: ..."; a number beyond a double (1e400)
// "SOURCE: invalid JSON: ...".
template <class JsonT>
JsonT ParseJsonDocument(const std::string& text, const std::string& source) {
  try {
    return JsonT::parse(text);
  } catch (const typename JsonT::exception& e) {
    // nlohmann reports a byte offset for syntax errors; a line number is what people look for.
    std::string where = source;
    if (const auto* pe = dynamic_cast<const typename JsonT::parse_error*>(&e)) {
      const std::size_t upto = std::min<std::size_t>(pe->byte, text.size());
      where +=
          ":" + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    }
    throw Error(ErrorKind::kMalformedInput, where + ": invalid JSON: " + e.what());
  }
}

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

// A finite number, or null: a clearance where there was nothing to clear.
inline nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace tetherplan::model
