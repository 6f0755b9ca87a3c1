#include "tetherplan/planner/path_io.hpp"

#include <gtest/gtest.h>

#include <clocale>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner {
namespace {

std::string ErrorOf(const std::string& text, const std::string& source = "path.csv") {
  try {
    ParsePath(text, source);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput) << e.what();
    return e.what();
  }
  return "accepted";
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(PathCsv, AcceptsHeaderVariantsBomCrlfCommentsAndBlanks) {
  const auto a = ParsePath("x,y,z\n1,2,3\n4,5,6\n", "p.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].z(), 6.0);
  const auto b =
      ParsePath("\xEF\xBB\xBF# a comment\r\nx_m, y_m , z_m\r\n\r\n 1.5 , -2e-1, +3 \r\n# mid\r\n4,5,6   \r\n", "p.csv");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_DOUBLE_EQ(b[0].y(), -0.2);
  EXPECT_DOUBLE_EQ(b[0].z(), 3.0);
}

TEST(PathCsv, RejectsEachBadInputWithLineAndReason) {
  EXPECT_TRUE(Contains(ErrorOf(""), "no waypoints"));
  EXPECT_TRUE(Contains(ErrorOf("# only comments\n#\n"), "no waypoints"));
  EXPECT_TRUE(Contains(ErrorOf("x,y,z\n"), "no waypoints"));
  EXPECT_TRUE(Contains(ErrorOf("x,y,z\n1,2,3\n"), "need at least 2 waypoints"));
  EXPECT_TRUE(Contains(ErrorOf("x,y,z\n1,2,3\n1,2\n"), "path.csv:3: expected 3 fields (x,y,z), found 2"));
  EXPECT_TRUE(Contains(ErrorOf("x,y,z\n1,2,3\n1,2,3,4\n"), "found 4"));
  EXPECT_TRUE(Contains(ErrorOf("a,b,c\n1,2,3\n"), "path.csv:1: expected the header"));
  for (const char* junk : {"abc", "1.0.0", "1e", "0x1p3", "--1", "1..", "", "1 2"}) {
    const std::string e = ErrorOf(std::string("x,y,z\n1,2,3\n4,") + junk + ",6\n");
    EXPECT_TRUE(Contains(e, "path.csv:3: column 2 (y): not a number")) << junk << " -> " << e;
  }
  // A decimal comma splits the field: the row has too many fields.
  EXPECT_TRUE(Contains(ErrorOf("x,y,z\n1,2,3\n1,5,2,3\n"), "found 4"));
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "Infinity", "1e400", "-1e999"}) {
    const std::string e = ErrorOf(std::string("x,y,z\n1,2,3\n") + bad + ",2,3\n");
    EXPECT_TRUE(Contains(e, "path.csv:3: column 1 (x): non-finite coordinate")) << bad << " -> " << e;
  }
  EXPECT_TRUE(Contains(ErrorOf(std::string("x,y,z\n1,2,3\n4,5,\0"
                                           "6\n",
                                           19)),
                       "NUL byte"));
}

TEST(PathCsv, SameUnderAnyLocale) {
  // from_chars ignores the locale; a German locale (decimal comma) must not change a thing.
  const char* old = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = old ? old : "C";
  std::setlocale(LC_NUMERIC, "de_DE.UTF-8");
  const auto p = ParsePath("x,y,z\n1.5,2,3\n4,5,6\n", "p.csv");
  std::setlocale(LC_NUMERIC, saved.c_str());
  EXPECT_DOUBLE_EQ(p[0].x(), 1.5);
}

TEST(PathCsv, TooManyPointsIsAnErrorNotAnExhaustion) {
  std::string text = "x,y,z\n";
  for (std::size_t i = 0; i <= kMaxPathPoints; ++i) text += "1,2,3\n";
  EXPECT_TRUE(Contains(ErrorOf(text), "more than the limit"));
}

TEST(PathJson, BothFormsAndErrors) {
  const auto a = ParsePath(R"({"waypoints": [[1,2,3],[4,5,6]]})", "p.json");
  ASSERT_EQ(a.size(), 2u);
  const auto b = ParsePath(R"({"waypoints": [{"x":1,"y":2,"z":3},{"x":4,"y":5,"z":6}]})", "p.json");
  EXPECT_EQ(b[1].y(), 5.0);
  EXPECT_TRUE(Contains(ErrorOf(R"({"waypoints": [[1,2,3]]})", "p.json"), "need at least 2 waypoints"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"waypoints": [[1,2],[1,2,3]]})", "p.json"), "waypoints[0]: expected 3 coordinates"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"waypoints": [[1,"2",3],[1,2,3]]})", "p.json"), "waypoints[0].y: not a number"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"waypoints": [{"x":1,"y":2},[1,2,3]]})", "p.json"), "missing key \"z\""));
  EXPECT_TRUE(Contains(ErrorOf("{\n\"waypoints\": [[1,2,3],\n[1,2,3]\n", "p.json"), "p.json:4: invalid JSON"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"points": []})", "p.json"), "\"waypoints\""));
  EXPECT_NE(ErrorOf(R"({"waypoints": [[1e400,2,3],[1,2,3]]})", "p.json"), "accepted");
}

TEST(NumberParsing, WholeTokenFiniteDecimalOnly) {
  double v = 0;
  EXPECT_EQ(ParseFiniteDouble("1.25", &v), NumberStatus::kOk);
  EXPECT_EQ(v, 1.25);
  EXPECT_EQ(ParseFiniteDouble("-3e2", &v), NumberStatus::kOk);
  EXPECT_EQ(v, -300.0);
  EXPECT_EQ(ParseFiniteDouble("1e-400", &v), NumberStatus::kOk);  // underflow is zero
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(ParseFiniteDouble("0x10", &v), NumberStatus::kJunk);
  EXPECT_EQ(ParseFiniteDouble("+", &v), NumberStatus::kJunk);
  EXPECT_EQ(ParseFiniteDouble("++1", &v), NumberStatus::kJunk);
  EXPECT_EQ(ParseFiniteDouble("nan(0x1)", &v), NumberStatus::kNonFinite);
}

TEST(ReadTextFile, MissingFileIsCannotOpen) {
  try {
    ReadTextFile("/nonexistent/dir/path.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCannotOpen);
    EXPECT_TRUE(Contains(e.what(), "/nonexistent/dir/path.csv: cannot open: No such file"));
  }
}

}  // namespace
}  // namespace tetherplan::planner
