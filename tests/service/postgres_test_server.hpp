#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pitwall::testing {

// A throwaway PostgreSQL 15 server (RAII): initdb into a fresh temporary folder, then postgres
// on a unix socket in that folder only (no TCP port, so parallel tests never collide). As root
// (CI) both run as `nobody`, since postgres refuses to run as root. The destructor stops the
// server and deletes the folder.
class PostgresTestServer {
 public:
  // Throws std::runtime_error naming what is missing or what failed (initdb's or the server's
  // log is in the message): a machine without PostgreSQL fails the tests, it does not skip them.
  PostgresTestServer();
  ~PostgresTestServer();
  PostgresTestServer(const PostgresTestServer&) = delete;
  PostgresTestServer& operator=(const PostgresTestServer&) = delete;

  // A libpq URL of database `db` on this server.
  std::string url(const std::string& db = "postgres") const;
  void stop();   // fast shutdown; connections see the server go away
  void start();  // again, on the same data

  // PITWALL_SKIP_POSTGRES_TESTS=1: the explicit opt-out for machines without PostgreSQL.
  static bool optedOut();
  // Where initdb, pg_ctl and postgres are (PITWALL_PG_BIN, default Debian's 15).
  static std::filesystem::path binDir();

 private:
  void runTool(const std::string& tool, const std::vector<std::string>& args,
               const std::string& log_name) const;
  std::filesystem::path dir_;
  bool running_ = false;
};

}  // namespace pitwall::testing
