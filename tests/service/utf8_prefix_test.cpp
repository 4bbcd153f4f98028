// A stored name cut to its byte limit keeps whole characters: PostgreSQL refuses a text value
// that ends in half a UTF-8 sequence, which would lose the job's outcome with it.
#include "storage/utf8_prefix.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pitwall::storage {
namespace {

TEST(Utf8Prefix, AShortEnoughTextIsKeptWhole) {
  EXPECT_EQ(utf8Prefix("FSG car", 7), "FSG car");
  EXPECT_EQ(utf8Prefix("FSG car", 100), "FSG car");
  EXPECT_EQ(utf8Prefix("", 0), "");
}

TEST(Utf8Prefix, AnAsciiTextIsCutAtTheLimit) {
  EXPECT_EQ(utf8Prefix("FSG car", 3), "FSG");
  EXPECT_EQ(utf8Prefix("FSG car", 0), "");
}

TEST(Utf8Prefix, ACutInsideACharacterDropsTheWholeCharacter) {
  // "Zürich": Z, then ü as two bytes (C3 BC).
  const std::string zurich = "Z\xC3\xBCrich";
  EXPECT_EQ(utf8Prefix(zurich, 1), "Z");
  EXPECT_EQ(utf8Prefix(zurich, 2), "Z");  // would end in C3, the first half of ü
  EXPECT_EQ(utf8Prefix(zurich, 3), "Z\xC3\xBC");
  // Three bytes (€: E2 82 AC) and four (🏁: F0 9F 8F 81), cut after each of their bytes.
  const std::string euro = "a\xE2\x82\xAC";
  EXPECT_EQ(utf8Prefix(euro, 2), "a");
  EXPECT_EQ(utf8Prefix(euro, 3), "a");
  const std::string flag = "a\xF0\x9F\x8F\x81z";
  for (std::size_t bytes = 1; bytes <= 4; ++bytes) EXPECT_EQ(utf8Prefix(flag, bytes), "a") << bytes;
  EXPECT_EQ(utf8Prefix(flag, 5), "a\xF0\x9F\x8F\x81");
}

TEST(Utf8Prefix, EveryCutOfAMultibyteNameEndsOnACharacterBoundary) {
  const std::string name = "Fahrzeug \xC3\xBC\xE2\x82\xAC\xF0\x9F\x8F\x81 (identifiziert)";
  for (std::size_t bytes = 0; bytes <= name.size(); ++bytes) {
    const std::string cut = utf8Prefix(name, bytes);
    ASSERT_LE(cut.size(), bytes);
    EXPECT_EQ(name.compare(0, cut.size(), cut), 0) << bytes;
    // The byte after the cut (if any) starts a character: nothing was cut in two.
    if (cut.size() < name.size()) {
      EXPECT_NE(static_cast<unsigned char>(name[cut.size()]) & 0xC0, 0x80) << bytes;
    }
    // At most one character (4 bytes) shorter than asked.
    EXPECT_GE(cut.size() + 3, bytes) << bytes;
  }
}

}  // namespace
}  // namespace pitwall::storage
