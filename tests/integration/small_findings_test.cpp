// Issue 14 #11, the smaller findings: stored track geometry, a bounded key hint, Idempotency-Key
// per token, worker processes without the server's client sockets.
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "storage/sqlite_database.hpp"
#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

class SmallFindingsTest : public ServerTest {
 protected:
  void SetUp() override { start(); }
};

TEST_F(SmallFindingsTest, TrackGeometryIsStoredAtUploadNotRebuiltOnGet) {
  const json track = uploadFsg(client());
  ASSERT_TRUE(track.is_object());
  const std::string path = "/v1/tracks/" + std::to_string(track["id"].get<std::int64_t>());
  const auto before = client().Get(path);
  ASSERT_TRUE(before && before->status == 200) << describe(before);
  {
    // Were GET to rebuild the track from its source, this source would fail it.
    storage::SqliteDatabase db(server().dbPath());
    db.execute("UPDATE tracks SET source = 'not a track'");
  }
  const auto after = client().Get(path);
  ASSERT_TRUE(after && after->status == 200) << describe(after);
  EXPECT_EQ(bodyJson(after)["geometry"], bodyJson(before)["geometry"]);
  EXPECT_GT(bodyJson(after)["geometry"]["x"].size(), 100u);
}

TEST_F(SmallFindingsTest, AHugeUnknownVehicleKeyIsNamedShortly) {
  const std::string key(4 << 20, 'm');  // 4 MiB
  const auto r = client().Post("/v1/vehicles", "{\"" + key + "\": 1}", "application/json");
  EXPECT_TRUE(isProblem(r, 422, "vehicle_rejected"));
  ASSERT_TRUE(r);
  EXPECT_LT(r->body.size(), 2000u) << r->body.substr(0, 300);
  EXPECT_EQ(bodyJson(r)["field"], std::string(100, 'm') + "...");
  // A short typo still gets its hint.
  const auto typo = client().Post("/v1/vehicles", "{\"mass_kgg\": 1}", "application/json");
  EXPECT_NE(bodyJson(typo).value("detail", "").find("did you mean \"mass_kg\""), std::string::npos)
      << describe(typo);
}

TEST_F(SmallFindingsTest, IdempotencyKeysAreScopedPerToken) {
  start({}, {{"PITWALL_TOKENS", "alpha,beta"}});
  const json track = [&] {
    httplib::MultipartFormDataItems form = {{"file", readFsg(), "FSG.yaml", "text/yaml"}};
    const auto r = client().Post("/v1/tracks", {{"Authorization", "Bearer alpha"}}, form);
    return bodyJson(r);
  }();
  ASSERT_TRUE(track.contains("id")) << track;
  const auto post = [&](const std::string& token, int nodes) {
    return client().Post(
        "/v1/jobs", {{"Authorization", "Bearer " + token}, {"Idempotency-Key", "k1"}},
        json{{"type", "lto"}, {"track_id", track["id"]}, {"options", {{"nodes", nodes}}}}.dump(),
        "application/json");
  };
  const auto a = post("alpha", 300);
  ASSERT_TRUE(a && a->status == 202) << describe(a);
  // Another token's client with the same key and another body: its own job, not a 422 or a
  // replay of alpha's job.
  const auto b = post("beta", 400);
  ASSERT_TRUE(b && b->status == 202) << describe(b);
  EXPECT_NE(bodyJson(a)["id"], bodyJson(b)["id"]);
  const auto again = post("alpha", 300);
  ASSERT_TRUE(again && again->status == 200) << describe(again);
  EXPECT_EQ(bodyJson(again)["id"], bodyJson(a)["id"]);
  EXPECT_TRUE(isProblem(post("alpha", 500), 422, "idempotency_key_reused"));
}

// The sockets among a process's open descriptors.
int socketCount(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  DIR* d = opendir(dir.c_str());
  if (!d) return -1;
  int sockets = 0;
  while (const dirent* e = readdir(d)) {
    struct stat st {};
    if (stat((dir + "/" + e->d_name).c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) ++sockets;
  }
  closedir(d);
  return sockets;
}

TEST_F(SmallFindingsTest, WorkersHoldNoSocketsOfTheServer) {
  const json track = uploadFsg(client());
  // A client connection is open (mid-request) while the worker is started.
  RawConnection idle(port());
  idle.send("GET /healthz HTTP/1.1\r\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const json job = submitJob(
      client(), {{"type", "lto"}, {"track_id", track["id"]}, {"options", {{"nodes", 1500}}}});
  const json running = waitForJob(client(), job["id"].get<std::int64_t>(),
                                  [](const json& j) { return j["worker_pid"].is_number(); });
  ASSERT_TRUE(running["worker_pid"].is_number()) << running;
  EXPECT_GT(socketCount(server().pid()), 1);  // the listener and the clients
  // The worker closes what it inherited first thing after it starts; worker_pid is visible from
  // the fork on, so give a loaded machine a moment to get there.
  const auto worker = static_cast<pid_t>(running["worker_pid"].get<int>());
  int sockets = socketCount(worker);
  for (int i = 0; i < 30 && sockets > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    sockets = socketCount(worker);
  }
  EXPECT_EQ(sockets, 0);
}

}  // namespace
}  // namespace pitwall::testing
