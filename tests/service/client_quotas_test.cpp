// The pieces of the per-client quotas that need no server: who a client is, the canonical hash
// that makes two uploads one track, and the event-stream slots.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "api/client_identity.hpp"
#include "api/event_stream_slots.hpp"
#include "api/problem.hpp"
#include "storage/content_hash.hpp"

namespace pitwall::testing {
namespace {

TEST(ClientIdentity, AnAcceptedTokenIsTheClientElseTheAddress) {
  const std::string a = api::clientKey(std::string("alpha"), "127.0.0.1");
  EXPECT_EQ(a.rfind("token:", 0), 0u);
  EXPECT_EQ(a.size(), 6u + 16u);
  EXPECT_EQ(a, api::clientKey(std::string("alpha"), "10.0.0.9"));  // the token, wherever from
  EXPECT_NE(a, api::clientKey(std::string("beta"), "127.0.0.1"));
  // Not the token's digest of --token-file: the database holds nothing a token file holds.
  EXPECT_EQ(storage::sha256Hex("alpha").find(a.substr(6)), std::string::npos);
  EXPECT_EQ(api::clientKey(std::nullopt, "10.0.0.9"), "addr:10.0.0.9");
  EXPECT_EQ(api::bearerToken("Bearer x y"), "x y");
  EXPECT_FALSE(api::bearerToken("Basic abc"));
  EXPECT_FALSE(api::bearerToken("Bearer "));
}

TEST(CanonicalHash, LineEndingsAndTrailingBlanksAreOneFile) {
  const std::string unix = "# x,y\n1,2\n3,4\n";
  const std::string h = storage::canonicalTextSha256(unix);
  EXPECT_EQ(storage::canonicalTextSha256("# x,y\r\n1,2\r\n3,4\r\n"), h);
  EXPECT_EQ(storage::canonicalTextSha256("# x,y  \n1,2\t\n3,4"), h);
  EXPECT_EQ(storage::canonicalTextSha256("# x,y\n1,2\n3,4\n\n \n\r\n"), h);
  // The canonical text of a file without any of these is the file: its plain SHA-256.
  EXPECT_EQ(storage::canonicalTextSha256("# x,y\n1,2\n3,4"), storage::sha256Hex("# x,y\n1,2\n3,4"));
  // Every other byte counts.
  EXPECT_NE(storage::canonicalTextSha256("# x,y\n1,2\n3,5\n"), h);
  EXPECT_NE(storage::canonicalTextSha256("# x, y\n1,2\n3,4\n"), h);
  EXPECT_NE(storage::canonicalTextSha256("\n# x,y\n1,2\n3,4\n"), h);  // leading lines stay
  EXPECT_NE(storage::canonicalTextSha256("# x,y\r1,2\r3,4"), h);      // a lone CR is not LF
  // Larger than the 64 KiB it hashes at a time, and blanks across that boundary.
  std::string big, big_crlf;
  for (int i = 0; i < 20000; ++i) {
    big += std::to_string(i) + ",1,2,3\n";
    big_crlf += std::to_string(i) + ",1,2,3 \r\n";
  }
  EXPECT_EQ(storage::canonicalTextSha256(big_crlf), storage::canonicalTextSha256(big));
}

TEST(EventStreamSlots, TheServerTotalIs503AClientsShareIs429) {
  api::EventStreamSlots slots(3, 2);
  std::vector<std::unique_ptr<api::EventStreamSlots::Slot>> held;
  held.push_back(slots.open("a"));
  held.push_back(slots.open("a"));
  try {
    slots.open("a");
    FAIL() << "a third stream of one client";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.status(), 429);
    EXPECT_EQ(e.extra()["quota"], "event_streams");
    EXPECT_EQ(e.extra()["limit"], 2);
  }
  held.push_back(slots.open("b"));
  EXPECT_EQ(slots.openCount(), 3);
  try {
    slots.open("c");
    FAIL() << "a stream past the total";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.status(), 503);
    EXPECT_EQ(e.type(), "too_many_streams");
  }
  held.erase(held.begin());  // one of a's is closed
  EXPECT_EQ(slots.openCount(), 2);
  held.push_back(slots.open("a"));
  held.clear();
  EXPECT_EQ(slots.openCount(), 0);
}

}  // namespace
}  // namespace pitwall::testing
