// The one strict JSON reader and the one number format.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/number_text.hpp"

namespace tetherplan::model {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseJsonDocument<nlohmann::json>(text, "f.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    return e.what();
  }
  return "accepted";
}

TEST(ParseJsonDocument, NamesTheFileAndTheLine) {
  EXPECT_EQ(ErrorOf("{\"a\": 1}"), "accepted");
  EXPECT_EQ(ErrorOf("{\n\"a\": 1,\n\"b\": }").rfind("f.json:3: invalid JSON", 0), 0u);
  EXPECT_EQ(ErrorOf("").rfind("f.json:1: invalid JSON", 0), 0u);
  // A number beyond a double is out of range, not a syntax error: no line, still the file.
  EXPECT_EQ(ErrorOf("{\"a\": 1e400}").rfind("f.json: invalid JSON", 0), 0u);
  EXPECT_EQ(ParseJsonDocument<nlohmann::ordered_json>("{\"b\": 1, \"a\": 2}", "f").begin().key(), "b");
}

TEST(OnlyKeys, AnUnknownKeyIsAnErrorNamingIt) {
  const auto j = nlohmann::json::parse(R"({"speed": 1, "radus": 2})");
  EXPECT_NO_THROW(OnlyKeys(j, {"speed", "radus"}, "f", ""));
  try {
    OnlyKeys(j, {"speed", "radius"}, "f.json", "legs[2].");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "f.json: unknown key \"legs[2].radus\"");
  }
}

TEST(Fixed, LocaleFreeNeverMinusZeroAndBoundedForHugeValues) {
  EXPECT_EQ(Fixed(1.23456, 3), "1.235");
  EXPECT_EQ(Fixed(-0.0001, 3), "0.000");
  EXPECT_EQ(Fixed(-0.0, 2), "0.00");
  EXPECT_EQ(Fixed(-1.5, 1), "-1.5");
  EXPECT_EQ(Fixed(std::numeric_limits<double>::quiet_NaN(), 2), "nan");
  EXPECT_EQ(Fixed(-std::numeric_limits<double>::infinity(), 2), "-inf");
  // More than 64 characters: "nan", never a buffer's stale bytes.
  EXPECT_EQ(Fixed(1e300, 4), "nan");
  EXPECT_EQ(FixedOr(std::numeric_limits<double>::infinity(), 4, ""), "");
  EXPECT_EQ(FixedOr(2.0, 4, ""), "2.0000");
}

}  // namespace
}  // namespace tetherplan::model
