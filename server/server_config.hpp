#pragma once

#include <optional>
#include <string>
#include <vector>

#include "api/service_context.hpp"
#include "server/budgeted_track_parser.hpp"
#include "server/http_server.hpp"
#include "server/job_supervisor.hpp"

namespace pitwall::server {

// What a node does: `all` serves HTTP and runs jobs (one machine, as before); `api` serves HTTP
// only; `worker` runs jobs only. API and worker nodes share a PostgreSQL database.
enum class NodeRole { All, Api, Worker };

struct ServerConfig {
  NodeRole role = NodeRole::All;
  HttpOptions http;
  SupervisorOptions supervisor;
  api::ServiceLimits limits;
  TrackParseBudget track_parse;
  std::string db_path;  // empty: <data dir>/pitwall.sqlite3
  // PostgreSQL: hold a LISTEN connection so streams and claims wake on notifications; off only
  // to measure or diagnose (everything then polls every --poll-ms).
  bool listen = true;
  std::string data_dir;
};

struct WorkerInvocation {
  std::string db_path;
  bool db_on_stdin = false;  // the database is the first line of stdin (never in argv or env)
  std::int64_t job_id = 0;
  int attempt = 0;
  std::size_t memory_mib = 4096;  // --worker-memory-mb: the budget its refinement plans with
};

// What the command line asks for.
struct ServerCommand {
  enum class Kind { Serve, Worker, HashToken, Help } kind = Kind::Serve;
  ServerConfig config;
  WorkerInvocation worker;
};

// Flags override environment variables (PITWALL_HOST, PITWALL_PORT, PITWALL_DB,
// PITWALL_DATA_DIR, PITWALL_WORKERS, PITWALL_TOKEN_FILE, PITWALL_TOKENS, ...), which override
// the defaults; docs/server.md lists them. Throws std::invalid_argument naming the flag.
ServerCommand parseServerCommand(const std::vector<std::string>& args);
std::string serverUsage();

// $PITWALL_DATA_DIR, else $XDG_DATA_HOME/pitwall, else ~/.local/share/pitwall.
std::string defaultDataDir();

}  // namespace pitwall::server
