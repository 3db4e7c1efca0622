// The JSON archive (common/json_archive.hpp) on a struct of its own: strict reading names
// the field, lenient reading keeps what it can, writing omits what each field says.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/json_archive.hpp"

namespace sinew {
namespace {

struct Probe {
  double length = 0.1;
  int count = 3;
  std::vector<std::string> names;
  std::optional<double> extra;
  std::string note;
  bool operator==(const Probe&) const = default;
};
template <class V, FieldsOf<Probe> T>
void visit_fields(V& v, T& p) {
  v(Field("length").in("m").gt(0).le(10, "check the unit, m"), p.length);
  v(Field("count").within(1, 9).required(), p.count);
  v(Field("names"), p.names);
  v(Field("extra").ge(0), p.extra);
  v(Field("note").omit_default(), p.note);
}

// a value whose shape the field list cannot say: a word or an object
struct Design {
  int samples = 0;  // 0: the word "grid"
  bool operator==(const Design&) const = default;
};
void archive_read(const Json& j, const std::string& path, Design& d) {
  if (j == "grid") d.samples = 0;
  else if (j.is_object() && j.contains("samples")) d.samples = json_int(j["samples"], json_key_path(path, "samples"));
  else archive_fail(path, "expected \"grid\" or {\"samples\": n}");
}
Json archive_write(const Design& d) { return d.samples ? Json{{"samples", d.samples}} : Json("grid"); }

struct Shapes {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::VectorXd z;
  Design design;
  Json anything;
  bool operator==(const Shapes&) const = default;
};
template <class V, FieldsOf<Shapes> T>
void visit_fields(V& v, T& s) {
  v(Field("point").le(1e6), s.point);
  v(Field("z"), s.z);
  v(Field("design"), s.design);
  v(Field("anything"), s.anything);
}

TEST(JsonArchive, EigenVectorsSelfArchivedTypesAndRawJson) {
  Shapes s;
  s.point = Eigen::Vector3d(1, 2, 3);
  s.z = Eigen::VectorXd::LinSpaced(4, 0, 1);
  s.design.samples = 7;
  s.anything = Json::parse(R"({"a": [1, "b"]})");
  const Json j = write_fields(s);
  EXPECT_EQ(j["point"], Json::parse("[1.0, 2.0, 3.0]"));
  EXPECT_EQ(j["design"], Json::parse(R"({"samples": 7})"));
  auto back = read_fields(j, "s", Shapes{});
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(*back == s);
  const auto read = [](const char* text) { return read_fields(Json::parse(text), "s", Shapes{}); };
  EXPECT_EQ(read(R"({"point": [1, 2]})").error().message, "s.point: expected 3 numbers in an array");
  EXPECT_EQ(read(R"({"point": [1, 2, 1e7]})").error().message, "s.point[2]: must be <= 1000000, got 10000000");
  EXPECT_EQ(read(R"({"z": [1, "x"]})").error().message, "s.z[1]: expected a number, got string");
  EXPECT_EQ(read(R"({"design": "grid"})")->design.samples, 0);
  EXPECT_EQ(read(R"({"design": 3})").error().message, "s.design: expected \"grid\" or {\"samples\": n}");
  EXPECT_EQ(read(R"({"design": {"samples": "x"}})").error().message, "s.design.samples: expected an integer, got string");
}

// numbers of a diverged simulation: JSON has no NaN or infinity, so they are stored as null
struct Diverged {
  double residual = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<Eigen::VectorXd> states;
  double strict = 0;
};
template <class V, FieldsOf<Diverged> T>
void visit_fields(V& v, T& d) {
  v(Field("residual").ge(0).nonfinite_as_null(), d.residual);
  v(Field("point").nonfinite_as_null(), d.point);
  v(Field("states").nonfinite_as_null(), d.states);
  v(Field("strict"), d.strict);
}

TEST(JsonArchive, NonFiniteNumbersAsNull) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  Diverged d;
  d.residual = inf;
  d.point = Eigen::Vector3d(1, nan, 3);
  d.states = {Eigen::Vector2d(-inf, 2)};
  const Json j = write_fields(d);
  EXPECT_EQ(j.dump(), R"({"residual":null,"point":[1.0,null,3.0],"states":[[null,2.0]],"strict":0.0})");
  auto back = read_fields(Json::parse(j.dump()), "d", Diverged{});
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(std::isnan(back->residual));
  EXPECT_TRUE(std::isnan(back->point[1]));
  EXPECT_EQ(back->point[2], 3.0);
  EXPECT_TRUE(std::isnan(back->states[0][0]));
  EXPECT_TRUE(check_fields(d).ok());  // the range applies to finite values only
  const auto read = [](const char* text) { return read_fields(Json::parse(text), "d", Diverged{}); };
  EXPECT_EQ(read(R"({"residual": -1})").error().message, "d.residual: must be >= 0, got -1");
  EXPECT_EQ(read(R"({"strict": null})").error().message, "d.strict: expected a number, got null");
  EXPECT_EQ(read(R"({"states": [[1, "x"]]})").error().message, "d.states[0][1]: expected a number, got string");
}

TEST(JsonArchive, FileFormatAndVersion) {
  const auto check = [](const char* text) -> std::string {
    try {
      check_file_format(Json::parse(text), "sinew-thing", 2, "a Sinew thing file");
    } catch (const ArchiveFailure& f) {
      return f.message;
    }
    return "";
  };
  EXPECT_EQ(check(R"({"format": "sinew-thing", "version": 2})"), "");
  EXPECT_EQ(check(R"({"format": "sinew-thing"})"), "");
  EXPECT_EQ(check(R"({"format": "other"})"),
            "format: not a Sinew thing file (expected \"format\": \"sinew-thing\", got string \"other\")");
  EXPECT_EQ(check(R"({"format": "sinew-thing", "version": 3})"),
            "version: written by a newer Sinew (version 3, this one reads up to 2): update Sinew to read it");
}

TEST(JsonArchive, StrictReadingNamesTheField) {
  const auto read = [](const char* text) { return read_fields(Json::parse(text), "probe", Probe{}); };
  EXPECT_TRUE(read(R"({"count": 2})").ok());
  EXPECT_EQ(read(R"({})").error().message, "probe.count: missing");
  EXPECT_EQ(read(R"({"count": 2, "length": 0})").error().message, "probe.length: must be > 0, got 0");
  EXPECT_EQ(read(R"({"count": 2, "length": 20})").error().message,
            "probe.length: must be <= 10, got 20 (check the unit, m)");
  EXPECT_EQ(read(R"({"count": 10})").error().message, "probe.count: must be in [1, 9], got 10");
  EXPECT_EQ(read(R"({"count": 2, "names": ["a", 3]})").error().message, "probe.names[1]: expected a string, got number");
  EXPECT_EQ(read(R"({"count": 2, "lenght": 1})").error().message,
            "probe.lenght: unknown key (expected one of: length, count, names, extra, note)");
}

TEST(JsonArchive, LenientReadingKeepsWhatItCan) {
  const Probe p = read_fields_lenient(Json::parse(R"({"length": "long", "count": 4, "names": ["a"], "new_key": 1})"), Probe{});
  EXPECT_EQ(p.length, 0.1);  // unreadable: the default
  EXPECT_EQ(p.count, 4);
  EXPECT_EQ(p.names, (std::vector<std::string>{"a"}));
  EXPECT_TRUE(read_fields_lenient(Json::parse("[1, 2]"), Probe{}) == Probe{});
}

TEST(JsonArchive, WritesWhatEachFieldSaysAndReadsItBack) {
  Probe p;
  Json j = write_fields(p);
  EXPECT_FALSE(j.contains("extra"));  // an absent optional stays absent
  EXPECT_FALSE(j.contains("note"));   // omitted at its default
  p.extra = 2.5;
  p.note = "n";
  p.names = {"x", "y"};
  j = write_fields(p);
  EXPECT_EQ(j["extra"], 2.5);
  EXPECT_EQ(j["note"], "n");
  auto back = read_fields(j, "probe", Probe{});
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(*back == p);
}

TEST(JsonArchive, DuplicateKeysAndOverflowAreFoundInTheText) {
  EXPECT_EQ(parse_json_text(R"({"a": {"b": 1, "b": 2}})", "the file").error().message,
            "a.b: duplicate key (each key may appear only once; line 1, column 16)");
  // the line of the second key, past a string value holding escaped quotes and a colon
  EXPECT_EQ(parse_json_text("{\n  \"s\": \"a\\\"b\\\": c\",\n  \"t\": 1,\n  \"s\": 2\n}", "the file").error().message,
            "s: duplicate key (each key may appear only once; line 4, column 3)");
  const std::string e = parse_json_text("{\n  \"a\": [1, 1e999]\n}", "the file").error().message;
  EXPECT_EQ(e.rfind("a[1]: must be a finite number, got 1e999", 0), 0u) << e;
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  EXPECT_EQ(parse_json_text("  ", "the file").error().message, "the file is empty (expected a JSON object)");
}

}  // namespace
}  // namespace sinew
