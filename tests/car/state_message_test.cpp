#include "clients/car/state_message.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

const std::string kGood =
    R"({"t":1.5,"x":2,"y":-3.25,"psi":0.5,"vx":10,"vy":0.1,"r":-0.2,"delta":0.05,"T":0.3})";

// kGood with the value of `field` replaced by `value` (the raw JSON text).
std::string with(const std::string& field, const std::string& value) {
  std::string s = kGood;
  const std::string key = "\"" + field + "\":";
  const auto pos = s.find(key) + key.size();
  const auto end = s.find_first_of(",}", pos);
  return s.substr(0, pos) + value + s.substr(end);
}

std::string without(const std::string& field) {
  std::string s = kGood;
  const std::string key = "\"" + field + "\":";
  const auto pos = s.find(key);
  auto end = s.find_first_of(",}", pos);
  if (s[end] == ',') ++end;
  s.erase(pos, end - pos);
  if (s[s.size() - 2] == ',') s.erase(s.size() - 2, 1);
  return s;
}

TEST(CarStateMessage, ParsesEveryField) {
  const StateMessage m = parseStateMessage(kGood);
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_TRUE(m.has_time);
  EXPECT_DOUBLE_EQ(m.state.time, 1.5);
  EXPECT_DOUBLE_EQ(m.state.x, 2.0);
  EXPECT_DOUBLE_EQ(m.state.y, -3.25);
  EXPECT_DOUBLE_EQ(m.state.psi, 0.5);
  EXPECT_DOUBLE_EQ(m.state.vx, 10.0);
  EXPECT_DOUBLE_EQ(m.state.vy, 0.1);
  EXPECT_DOUBLE_EQ(m.state.r, -0.2);
  EXPECT_DOUBLE_EQ(m.state.delta, 0.05);
  EXPECT_DOUBLE_EQ(m.state.T, 0.3);
  EXPECT_TRUE(m.field.empty());
}

TEST(CarStateMessage, AcceptsCrlfSpacesKeyOrderAndExtraKeys) {
  const StateMessage m = parseStateMessage(
      R"(  { "T": 0, "delta": 0, "r": 0, "vy": 0, "vx": 5, "psi": 0, "y": 0, "x": 0, "t": 0,)"
      R"( "frame": "map", "cov": [1, 2] }  )"
      "\r");
  EXPECT_TRUE(m.ok) << m.error;
  EXPECT_DOUBLE_EQ(m.state.vx, 5.0);
}

TEST(CarStateMessage, RefusesBadJson) {
  for (const std::string& line : {std::string("{\"t\": 1, \"x\""), std::string("not json"),
                                 kGood + "}", kGood + " {}", with("vx", "NaN"),
                                 with("vx", "Infinity"), with("vx", "-inf"), with("vx", "1e999"),
                                 with("vx", "0x10"), with("vx", "01")}) {
    const StateMessage m = parseStateMessage(line);
    EXPECT_FALSE(m.ok) << line;
    EXPECT_TRUE(m.field.empty()) << line;
    EXPECT_NE(m.error.find("invalid JSON"), std::string::npos) << line << ": " << m.error;
  }
}

TEST(CarStateMessage, NumberOverflowIsNamed) {
  const StateMessage m = parseStateMessage(with("x", "1e999"));
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("does not fit a double"), std::string::npos) << m.error;
}

TEST(CarStateMessage, RefusesEmptyAndOverlongLines) {
  EXPECT_FALSE(parseStateMessage("").ok);
  EXPECT_FALSE(parseStateMessage("   \t").ok);
  EXPECT_EQ(parseStateMessage("").error, "empty line");
  std::string longline = kGood;
  longline.insert(1, std::string(kMaxStateLineBytes, ' '));
  const StateMessage m = parseStateMessage(longline);
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("longer than"), std::string::npos);
}

TEST(CarStateMessage, RefusesNonObjects) {
  for (const char* line : {"[1,2,3]", "42", "\"state\"", "null", "true"}) {
    const StateMessage m = parseStateMessage(line);
    EXPECT_FALSE(m.ok) << line;
    EXPECT_EQ(m.error, "not a JSON object") << line;
  }
}

TEST(CarStateMessage, NamesEveryMissingField) {
  for (const char* field : kStateFields) {
    const StateMessage m = parseStateMessage(without(field));
    EXPECT_FALSE(m.ok) << field;
    EXPECT_EQ(m.field, field);
    EXPECT_NE(m.error.find("missing"), std::string::npos) << m.error;
  }
}

TEST(CarStateMessage, NamesEveryWrongType) {
  for (const char* field : kStateFields) {
    for (const char* value : {"\"1.0\"", "true", "null", "[1]", "{\"v\":1}"}) {
      const StateMessage m = parseStateMessage(with(field, value));
      EXPECT_FALSE(m.ok) << field << "=" << value;
      EXPECT_EQ(m.field, field) << value;
      EXPECT_NE(m.error.find("expected a number"), std::string::npos) << m.error;
    }
  }
}

TEST(CarStateMessage, RefusesDuplicateKeys) {
  const StateMessage m = parseStateMessage(kGood.substr(0, kGood.size() - 1) + ",\"vx\":99}");
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "vx");
  EXPECT_NE(m.error.find("twice"), std::string::npos);
}

TEST(CarStateMessage, IntegersAndNegativeZeroAreNumbers) {
  const StateMessage m = parseStateMessage(with("vx", "7"));
  ASSERT_TRUE(m.ok);
  EXPECT_DOUBLE_EQ(m.state.vx, 7.0);
  EXPECT_TRUE(parseStateMessage(with("y", "-0")).ok);
  EXPECT_TRUE(parseStateMessage(with("y", "-1.5e-3")).ok);
}

TEST(CarStateMessage, KeepsTheTimeWhenALaterFieldIsBad) {
  const StateMessage bad_vx = parseStateMessage(with("vx", "\"x\""));
  EXPECT_FALSE(bad_vx.ok);
  EXPECT_TRUE(bad_vx.has_time);
  EXPECT_DOUBLE_EQ(bad_vx.state.time, 1.5);
  EXPECT_FALSE(parseStateMessage(with("t", "\"x\"")).has_time);
  EXPECT_FALSE(parseStateMessage("garbage").has_time);
}

TEST(CarStateMessage, ValidateStateNamesTheNonFiniteField) {
  StateMessage m;
  m.state.vx = 3.0;
  validateState(m);
  EXPECT_TRUE(m.ok);
  m.state.r = std::numeric_limits<double>::quiet_NaN();
  validateState(m);
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "r");
  m = StateMessage{};
  m.state.time = std::numeric_limits<double>::infinity();
  validateState(m);
  EXPECT_FALSE(m.ok);
  EXPECT_FALSE(m.has_time);
  EXPECT_EQ(m.field, "t");
}

}  // namespace
}  // namespace pitwall::car
