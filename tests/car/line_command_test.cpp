#include "clients/car/line_command.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

TEST(LineCommand, ALoadLineMessageGivesItsPath) {
  const auto r = parseLineCommand(R"({"type":"load_line","path":"/tmp/b.tum"})");
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->ok()) << r->error;
  EXPECT_EQ(r->path, "/tmp/b.tum");
}

TEST(LineCommand, StatesAreNoCommand) {
  EXPECT_FALSE(
      parseLineCommand(R"({"t":1,"x":0,"y":0,"psi":0,"vx":1,"vy":0,"r":0,"delta":0,"T":0})"));
  // A state may carry extra keys, "type" with another value among them.
  EXPECT_FALSE(parseLineCommand(R"({"type":"state","t":1})"));
  // The word elsewhere, or no JSON object, is no command either: the state parser says why.
  EXPECT_FALSE(parseLineCommand(R"({"note":"load_line","t":1})"));
  EXPECT_FALSE(parseLineCommand(R"(["load_line"])"));
  EXPECT_FALSE(parseLineCommand(R"({"type":"load_line",)"));
}

TEST(LineCommand, ABadPathIsNamed) {
  const auto missing = parseLineCommand(R"({"type":"load_line"})");
  ASSERT_TRUE(missing);
  EXPECT_NE(missing->error.find("'path' is missing"), std::string::npos);
  const auto number = parseLineCommand(R"({"type":"load_line","path":3})");
  ASSERT_TRUE(number);
  EXPECT_NE(number->error.find("not a string"), std::string::npos);
  const auto empty = parseLineCommand(R"({"type":"load_line","path":""})");
  ASSERT_TRUE(empty);
  EXPECT_NE(empty->error.find("empty"), std::string::npos);
  const std::string long_path(kMaxLinePathBytes + 1, 'a');
  const auto too_long = parseLineCommand(R"({"type":"load_line","path":")" + long_path + "\"}");
  ASSERT_TRUE(too_long);
  EXPECT_NE(too_long->error.find("longer than"), std::string::npos);
  const auto nul = parseLineCommand(R"({"type":"load_line","path":"a\u0000b"})");
  ASSERT_TRUE(nul);
  EXPECT_NE(nul->error.find("NUL"), std::string::npos);
}

}  // namespace
}  // namespace pitwall::car
