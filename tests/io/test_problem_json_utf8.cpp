// The reader's messages are valid UTF-8 whatever bytes the input holds: a byte that is not
// part of a well-formed UTF-8 sequence is written \xNN (the Python bindings turn messages
// into str, which needs valid UTF-8).

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "cli_run.hpp"
#include "zmpc/io/problem_json.hpp"

namespace zmpc {
namespace {

using test::valid_utf8;

std::string error_of(const std::string& text) {
  try {
    problem_from_json(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ProblemJsonUtf8, InvalidBytesAreEscapedInParseErrors) {
  const std::string e = error_of("\xff\xfe");
  EXPECT_EQ(e.rfind("invalid JSON at line 1, column 1", 0), 0u) << e;
  EXPECT_NE(e.find("\\xff"), std::string::npos) << e;
  EXPECT_TRUE(valid_utf8(e)) << e;
  for (const char* text : {"{\"weights\xc3\": 1}", "{\"w\xed\xa0\x80\": 1}", "[1, \xe2\x82]",
                           "{\"weights\": {\"zmp\": 1\x80}}", "\xef\xbb\xbf\xff"}) {
    const std::string m = error_of(text);
    EXPECT_NE(m, "") << text;
    EXPECT_TRUE(valid_utf8(m)) << m;
  }
}

TEST(ProblemJsonUtf8, ValidCharactersStayAsTheyAre) {
  // An unknown key with an accent: quoted with the accent as \u escape or as is, but valid.
  const std::string m = error_of("{\"w\xc3\xa9ights\": 1}");
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
  EXPECT_TRUE(valid_utf8(m)) << m;
  // A parse error right after a valid multi-byte character keeps the character.
  const std::string p = error_of("[\"\xc3\xa9\" x]");
  EXPECT_TRUE(valid_utf8(p)) << p;
  EXPECT_EQ(p.find("\\xc3"), std::string::npos) << p;
}

}  // namespace
}  // namespace zmpc
