// The text side of the controls and trajectory files: a record per line, and parse
// errors with the file in front.
#include "io/json_text.hpp"

#include <string>

#include <gtest/gtest.h>

namespace sinew {
namespace {

TEST(JsonText, RecordsStayOnOneLine) {
  const Json j = Json::parse(R"({"n": 1, "empty": [], "flat": [1, 2.5, null], "nested": [[1, 2], [3]],
                                 "records": [{"a": "x", "u": [1]}, {"b": true}], "deep": {"o": {"p": 1}}})");
  EXPECT_EQ(json_with_records_on_lines(j),
            "{\n"
            "  \"n\": 1,\n"
            "  \"empty\": [],\n"
            "  \"flat\": [1, 2.5, null],\n"
            "  \"nested\": [\n"
            "    [1, 2],\n"
            "    [3]\n"
            "  ],\n"
            "  \"records\": [\n"
            "    {\"a\": \"x\", \"u\": [1]},\n"
            "    {\"b\": true}\n"
            "  ],\n"
            "  \"deep\": {\n"
            "    \"o\": {\"p\": 1}\n"
            "  }\n"
            "}\n");
  // the top level is never a one-line record, and what it writes parses back to the same
  EXPECT_EQ(json_with_records_on_lines(Json::parse(R"({"dt": 0.5})")), "{\n  \"dt\": 0.5\n}\n");
  EXPECT_EQ(Json::parse(json_with_records_on_lines(j)), j);
}

TEST(JsonText, BytesThatAreNotUtf8DoNotFailTheWrite) {
  Json j;
  j["robot"] = std::string("robots/\xff.json");
  EXPECT_EQ(json_with_records_on_lines(j), "{\n  \"robot\": \"robots/\xef\xbf\xbd.json\"\n}\n");
}

TEST(JsonText, ParseErrorsNameTheFile) {
  EXPECT_EQ(parse_file_json(" \n", "u.json", "SHAPE").error().message, "u.json: the file is empty; SHAPE");
  const std::string syntax = parse_file_json("step,m\n", "u.json", "SHAPE").error().message;
  EXPECT_EQ(syntax.rfind("u.json: not valid JSON (parse error at line 1, column 1", 0), 0u) << syntax;
  EXPECT_EQ(syntax.substr(syntax.size() - 8), "); SHAPE") << syntax;
  EXPECT_EQ(parse_file_json("{\"a\": 1,\n \"a\": 2}", "u.json", "SHAPE").error().message,
            "u.json: a: duplicate key (each key may appear only once; line 2, column 2)");
  EXPECT_TRUE(parse_file_json("{\"a\": [1, 2]}", "u.json", "SHAPE").ok());
}

}  // namespace
}  // namespace sinew
