#include <gtest/gtest.h>

#include <functional>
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

TEST(JsonLimits, CountsEveryValueAndKeyOutsideStrings) {
  // {"a":[1,-2.5e-3,true,null,"s"],"b":{}}: the object, 2 keys, the array, 5 values, {}.
  const std::string doc = R"({"a":[1,-2.5e-3,true,null,"s"],"b":{}})";
  EXPECT_FALSE(findJsonLimitExcess(doc, 64, 10));
  const auto excess = findJsonLimitExcess(doc, 64, 9);
  ASSERT_TRUE(excess);
  EXPECT_EQ(excess->limit, JsonLimitExcess::Limit::Elements);
  EXPECT_EQ(excess->where.offset, doc.find("{}"));
  // Brackets, commas and digits inside strings are text.
  EXPECT_FALSE(findJsonLimitExcess(R"(["[1,2,3]{}\"x\"", "a,b"])", 64, 3));
  // The depth is found first when it breaks first.
  EXPECT_EQ(findJsonLimitExcess("[[[1]]]", 2, 100)->limit, JsonLimitExcess::Limit::Depth);
}

TEST(JsonLimits, AParsedDocumentHasNoMoreValuesThanCounted) {
  // Whatever the scan passes, the DOM holds at most that many values and keys: judged by
  // counting the DOM the parser built (an independent count).
  const std::function<std::size_t(const nlohmann::json&)> count = [&](const nlohmann::json& v) {
    std::size_t n = 1;
    if (v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it) n += 1 + count(it.value());
    } else if (v.is_array()) {
      for (const auto& e : v) n += count(e);
    }
    return n;
  };
  for (const std::string doc :
       {R"({"a":[1,2,{"b":[true,false,null]}],"c":"x","d":-1e5})", R"([[],[[]],{},""])",
        R"({"k":{"k":{"k":{}}}})", R"([0,1.5,-2,3e3,"4",{"5":6}])"}) {
    const nlohmann::json parsed = parseJsonWithinLimits(doc, 64, 1000);
    std::size_t scanned = 0;
    while (findJsonLimitExcess(doc, 64, scanned)) ++scanned;
    EXPECT_EQ(count(parsed), scanned) << doc;
  }
}

TEST(JsonLimits, ParseRefusesTooManyElementsBeforeBuildingAnything) {
  std::string doc = "[";
  for (int i = 0; i < 1000000; ++i) doc += "{},";
  doc += "{}]";
  try {
    parseJsonWithinLimits(doc, 64, 50000);
    FAIL() << "no JsonTooLarge";
  } catch (const JsonTooLarge& e) {
    EXPECT_EQ(e.maxElements(), 50000u);
    EXPECT_EQ(e.where().column, 2 + 3 * (50000 - 1));  // the 50 000th object, after the '['
    EXPECT_NE(std::string(e.what()).find("more than 50000 elements"), std::string::npos);
  }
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
