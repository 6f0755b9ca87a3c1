#include "tetherplan/planner/path_io.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tetherplan/model/error.hpp"
#include "text_util.hpp"

namespace tetherplan::planner {

namespace {

[[noreturn]] void Malformed(const std::string& message) { throw Error(ErrorKind::kMalformedInput, message); }

std::string Trim(const std::string& s) {
  const char* ws = " \t\r\v\f";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Quoted(const std::string& token) {
  std::string out = "'";
  for (char c : token) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
    if (out.size() > 40) {
      out += "...";
      break;
    }
  }
  return out + "'";
}

}  // namespace

NumberStatus ParseFiniteDouble(const std::string& token, double* value) {
  if (token.empty()) return NumberStatus::kJunk;
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (*begin == '+') ++begin;  // from_chars refuses a leading '+'; people write it
  if (begin == end || *begin == '+' || (*begin == '-' && begin + 1 == end)) return NumberStatus::kJunk;
  // from_chars accepts "nan", "inf" and "infinity": name them as non-finite, not junk.
  const std::string lowered = Lower(std::string(begin, end));
  const std::string unsigned_part = lowered[0] == '-' ? lowered.substr(1) : lowered;
  if (unsigned_part.rfind("nan", 0) == 0 || unsigned_part == "inf" || unsigned_part == "infinity")
    return NumberStatus::kNonFinite;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    // Overflow (1e400) is non-finite; underflow (1e-400) is a perfectly good zero.
    const bool overflow = unsigned_part.find('e') != std::string::npos && unsigned_part.find("e-") == std::string::npos;
    if (overflow) return NumberStatus::kNonFinite;
    *value = 0.0;
    return ptr == end ? NumberStatus::kOk : NumberStatus::kJunk;
  }
  if (ec != std::errc() || ptr != end) return NumberStatus::kJunk;
  if (!std::isfinite(v)) return NumberStatus::kNonFinite;
  *value = v;
  return NumberStatus::kOk;
}

std::string ReadTextFile(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw Error(ErrorKind::kCannotOpen, path + ": cannot open: " + (err ? std::strerror(err) : "unknown error"));
  }
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      std::ostringstream os;
      os << path << ": file is larger than the limit of " << max_bytes << " bytes";
      Malformed(os.str());
    }
  }
  if (in.bad()) throw Error(ErrorKind::kCannotOpen, path + ": cannot read: I/O error");
  return text;
}

model::Polyline ParsePathCsv(const std::string& text, const std::string& source) {
  model::Polyline points;
  std::size_t pos = 0;
  // A UTF-8 byte order mark is accepted.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  bool have_header = false;
  int line_no = 0;
  while (pos <= text.size()) {
    if (pos == text.size()) break;
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (line.find('\0') != std::string::npos) Malformed(where + "binary data (NUL byte) in a text path file");
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitComma(trimmed);
    if (!have_header) {
      std::vector<std::string> names;
      for (const auto& f : fields) names.push_back(Lower(f));
      const bool plain = names == std::vector<std::string>{"x", "y", "z"};
      const bool with_units = names == std::vector<std::string>{"x_m", "y_m", "z_m"};
      if (!plain && !with_units)
        Malformed(where + "expected the header x,y,z (or x_m,y_m,z_m), found " + Quoted(trimmed));
      have_header = true;
      continue;
    }
    if (fields.size() != 3) {
      std::ostringstream os;
      os << where << "expected 3 fields (x,y,z), found " << fields.size();
      Malformed(os.str());
    }
    model::Vec3 p;
    for (int c = 0; c < 3; ++c) {
      double v = 0.0;
      const NumberStatus st = ParseFiniteDouble(fields[c], &v);
      const std::string column = "column " + std::to_string(c + 1) + " (" + "xyz"[c] + ")";
      if (st == NumberStatus::kJunk) Malformed(where + column + ": not a number: " + Quoted(fields[c]));
      if (st == NumberStatus::kNonFinite) Malformed(where + column + ": non-finite coordinate " + Quoted(fields[c]));
      p[c] = v;
    }
    if (points.size() >= kMaxPathPoints) {
      std::ostringstream os;
      os << where << "more than the limit of " << kMaxPathPoints << " waypoints";
      Malformed(os.str());
    }
    points.push_back(p);
  }
  if (!have_header) Malformed(source + ": no waypoints (the file has no header and no data)");
  if (points.empty()) Malformed(source + ": no waypoints");
  if (points.size() < 2) Malformed(source + ": need at least 2 waypoints, found 1");
  return points;
}

model::Polyline ParsePathJson(const std::string& text, const std::string& source) {
  using Json = nlohmann::json;
  const Json doc = internal::ParseJsonDocument<Json>(text, source);
  if (!doc.is_object() || !doc.contains("waypoints"))
    Malformed(source + ": expected an object with a \"waypoints\" array");
  const Json& list = doc["waypoints"];
  if (!list.is_array()) Malformed(source + ": \"waypoints\" must be an array");
  if (list.size() > kMaxPathPoints) {
    std::ostringstream os;
    os << source << ": " << list.size() << " waypoints exceed the limit of " << kMaxPathPoints;
    Malformed(os.str());
  }
  model::Polyline points;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Json& w = list[i];
    const std::string where = source + ": waypoints[" + std::to_string(i) + "]";
    model::Vec3 p;
    for (int c = 0; c < 3; ++c) {
      const char* name = c == 0 ? "x" : c == 1 ? "y" : "z";
      const Json* v = nullptr;
      if (w.is_array()) {
        if (w.size() != 3) {
          std::ostringstream os;
          os << where << ": expected 3 coordinates, found " << w.size();
          Malformed(os.str());
        }
        v = &w[c];
      } else if (w.is_object()) {
        if (!w.contains(name)) Malformed(where + ": missing key \"" + name + "\"");
        v = &w[name];
      } else {
        Malformed(where + ": expected [x, y, z] or {\"x\":..., \"y\":..., \"z\":...}");
      }
      if (!v->is_number()) Malformed(where + "." + name + ": not a number");
      const double value = v->get<double>();
      if (!std::isfinite(value)) Malformed(where + "." + name + ": non-finite coordinate");
      p[c] = value;
    }
    if (w.is_object() && w.size() > 3) {
      for (const auto& [key, unused] : w.items())
        if (key != "x" && key != "y" && key != "z") Malformed(where + ": unknown key \"" + key + "\"");
    }
    points.push_back(p);
  }
  if (points.empty()) Malformed(source + ": no waypoints");
  if (points.size() < 2) Malformed(source + ": need at least 2 waypoints, found 1");
  return points;
}

model::Polyline ParsePath(const std::string& text, const std::string& source) {
  const bool json_name = source.size() >= 5 && Lower(source.substr(source.size() - 5)) == ".json";
  std::size_t first = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  first = text.find_first_not_of(" \t\r\n", first);
  const bool json_content = first != std::string::npos && text[first] == '{';
  if (json_name || json_content) {
    return ParsePathJson(
        first != std::string::npos && first >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text,
        source);
  }
  return ParsePathCsv(text, source);
}

model::Polyline ReadPathFile(const std::string& path) { return ParsePath(ReadTextFile(path), path); }

}  // namespace tetherplan::planner
