#include "text_util.hpp"

#include <algorithm>
#include <sstream>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner::internal {

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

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

template nlohmann::json ParseJsonDocument<nlohmann::json>(const std::string&, const std::string&);
template nlohmann::ordered_json ParseJsonDocument<nlohmann::ordered_json>(const std::string&, const std::string&);

}  // namespace tetherplan::planner::internal
