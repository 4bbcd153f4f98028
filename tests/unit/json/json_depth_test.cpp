#include <gtest/gtest.h>

#include <string>

#include "solver/json/json_depth.hpp"

namespace pitwall {
namespace {

TEST(JsonDepth, CountsArraysAndObjectsOutsideStrings) {
  EXPECT_FALSE(findJsonDepthExcess("{\"a\":[{\"b\":[]}]}", 4));
  const auto excess = findJsonDepthExcess("{\"a\":[{\"b\":[]}]}", 3);
  ASSERT_TRUE(excess);
  EXPECT_EQ(excess->offset, 11u);
  EXPECT_EQ(excess->line, 1);
  EXPECT_EQ(excess->column, 12);
  // Brackets in strings, also after escaped quotes, are text.
  EXPECT_FALSE(findJsonDepthExcess(R"({"a":"[[[[\"[[[[","b":"\\"})", 1));
  EXPECT_TRUE(findJsonDepthExcess(R"({"a":"\\","b":[]})", 1));
}

TEST(JsonDepth, NamesTheLineAndColumn) {
  const auto excess = findJsonDepthExcess("{\n  \"x\":\n    [[1]]}", 2);
  ASSERT_TRUE(excess);
  EXPECT_EQ(excess->line, 3);
  EXPECT_EQ(excess->column, 6);
}

TEST(JsonDepth, ParseRefusesBeforeBuildingAnything) {
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  try {
    parseJsonWithinDepth(deep);
    FAIL() << "no JsonTooDeep";
  } catch (const JsonTooDeep& e) {
    EXPECT_EQ(e.where().offset, static_cast<std::size_t>(kMaxJsonDepth));
    EXPECT_NE(std::string(e.what()).find("deeper than 64 levels at line 1, column 65"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(parseJsonWithinDepth(std::string(64, '[') + std::string(64, ']')).dump().size(), 128u);
  EXPECT_THROW(parseJsonWithinDepth("{\"a\":"), nlohmann::json::parse_error);
}

TEST(JsonDepth, NumberOutOfRangeIsAParseErrorAtTheNumber) {
  // Found by fuzz_vehicle: nlohmann throws out_of_range (not parse_error) for 1e400.
  try {
    parseJsonWithinDepth("{\"a\":\n 1e400}");
    FAIL() << "no parse_error";
  } catch (const nlohmann::json::parse_error& e) {
    EXPECT_EQ(e.byte, 8u);  // 1-based, like nlohmann's own: the '1' is at offset 7
    EXPECT_NE(std::string(e.what()).find("number out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pitwall
