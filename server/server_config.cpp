#include "server/server_config.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "server/child_environment.hpp"
#include "server/request_auth.hpp"
#include "storage/content_hash.hpp"

namespace pitwall::server {

namespace {

std::optional<std::string> env(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  return std::string(v);
}

long long integer(const std::string& flag, const std::string& text, long long min, long long max) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < min || v > max) {
    throw std::invalid_argument(flag + " must be an integer from " + std::to_string(min) + " to " +
                                std::to_string(max) + ", got '" + text + "'");
  }
  return v;
}

double number(const std::string& flag, const std::string& text, double min, double max) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= min && v <= max)) {
    std::ostringstream m;
    m << flag << " must be a number from " << min << " to " << max << ", got '" << text << "'";
    throw std::invalid_argument(m.str());
  }
  return v;
}

NodeRole role(const std::string& flag, const std::string& text) {
  if (text == "all") return NodeRole::All;
  if (text == "api") return NodeRole::Api;
  if (text == "worker") return NodeRole::Worker;
  throw std::invalid_argument(flag + " must be all, api or worker, got '" + text + "'");
}

std::string hostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "localhost";
  return name;
}

// "a,b, c" -> {"a", "b", "c"}
std::set<std::string> commaList(const std::string& text) {
  std::set<std::string> out;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const std::size_t a = item.find_first_not_of(' ');
    if (a != std::string::npos) out.insert(item.substr(a, item.find_last_not_of(' ') - a + 1));
  }
  return out;
}

}  // namespace

std::string defaultDataDir() {
  if (auto d = env("PITWALL_DATA_DIR")) return *d;
  if (auto d = env("XDG_DATA_HOME")) return *d + "/pitwall";
  if (auto h = env("HOME")) return *h + "/.local/share/pitwall";
  return "./pitwall-data";
}

std::string serverUsage() {
  return R"(usage: pitwall-server [options]
  --host ADDR            listen address (PITWALL_HOST, default 127.0.0.1)
  --port N               port, 0 = any free port (PITWALL_PORT, default 8080)
  --db PATH|URL          SQLite database file, or a PostgreSQL server as
                         postgresql://user:password@host:port/db (PITWALL_DB,
                         default <data dir>/pitwall.sqlite3)
  --data-dir DIR         data folder (PITWALL_DATA_DIR, default ~/.local/share/pitwall)
  --role all|api|worker  serve HTTP and run jobs (all), HTTP only (api), jobs only (worker)
                         (PITWALL_ROLE, default all)
  --node-name NAME       this node in the jobs' worker_node (PITWALL_NODE_NAME, default the
                         host name)
  --lease S              a running job's lease, renewed every S/3; a job whose node stops
                         renewing is re-queued by any node after S (PITWALL_LEASE_S, default 30)
  --workers N            jobs run at once, one process each (PITWALL_WORKERS, default: cores)
  --threads N            HTTP threads = connections served at once (PITWALL_HTTP_THREADS, default 64)
  --token-file FILE      SHA-256 digests of accepted bearer tokens, one per line
                         (PITWALL_TOKEN_FILE); PITWALL_TOKENS=a,b gives plain tokens by env
  --reads-need-token     GET requests need a token too (PITWALL_READS_NEED_TOKEN=1)
  --web-root DIR         static web page served at / (PITWALL_WEB_ROOT)
  --allowed-hosts LIST   host names besides loopback accepted in Host, comma-separated
                         (PITWALL_ALLOWED_HOSTS; needed behind a proxy that passes its name)
  --allowed-origins LIST page origins besides the server's own that may POST, e.g.
                         https://pitwall.example.org (PITWALL_ALLOWED_ORIGINS)
  --job-time-limit S     wall-clock limit per job attempt; a job's max_cpu_time_s may not pass
                         it (default 900)
  --worker-memory-mb N   memory of one worker process in MiB (RLIMIT_AS and a watchdog on its
                         resident memory); LTO grids that would need more are refused at
                         submission (PITWALL_WORKER_MEMORY_MB, default 4096, at least 512)
  --max-attempts N       attempts per job when workers die (default 3)
  --max-body-mb N        request body limit (default 16)
  --max-streams N        open event streams, at most half the threads (default 32)
  --max-client-streams N open event streams of one client (a token, or an address without
                         tokens), at most --max-streams (default 8)
  --max-stream-s S       an event stream is ended after S seconds; clients resume with
                         Last-Event-ID (default 600)
  --max-queued-jobs N    queued jobs of one client (PITWALL_MAX_QUEUED_JOBS, default 100)
  --max-stored-mb N      MiB of uploads (tracks, vehicles, regression runs) one client may
                         store (PITWALL_MAX_STORED_MB, default 1024)
  --head-timeout S       seconds a client has to send a request's line and headers, which may
                         hold at most 64 KiB (default 10)
  --poll-ms N            how often streams and the job claimer look at the database when no
                         notification wakes them (PITWALL_POLL_MS, default 100)
  --no-listen            PostgreSQL: no LISTEN connection, only polling (to measure)
  --drain S              on SIGTERM, seconds running jobs may finish (default 10)
  --parse-time-limit S   wall-clock (and CPU) limit for parsing and smoothing one track
                         upload, in its own process (PITWALL_PARSE_TIME_LIMIT, default 20)
  --parse-memory-mb N    memory limit of that process in MiB, at least 64; it counts the
                         whole process, about 50 MiB of it libraries (PITWALL_PARSE_MEMORY_MB,
                         default 1024)
  --parse-processes N    uploads parsed at once (PITWALL_PARSE_PROCESSES, default: cores)
  --hash-token           read a token on stdin, print its SHA-256 for --token-file
)";
}

ServerCommand parseServerCommand(const std::vector<std::string>& args) {
  ServerCommand cmd;
  ServerConfig& c = cmd.config;
  c.http.host = env("PITWALL_HOST").value_or("127.0.0.1");
  if (auto p = env("PITWALL_PORT"))
    c.http.port = static_cast<int>(integer("PITWALL_PORT", *p, 0, 65535));
  // Secrets: read once and removed from the environment, which children do not inherit
  // anyway (server/child_environment.hpp).
  c.db_path = takeSecretFromEnvironment("PITWALL_DB");
  const std::string plain_tokens = takeSecretFromEnvironment("PITWALL_TOKENS");
  if (auto r = env("PITWALL_ROLE")) c.role = role("PITWALL_ROLE", *r);
  c.supervisor.node_name = env("PITWALL_NODE_NAME").value_or(hostName());
  double lease_s = 30;
  if (auto l = env("PITWALL_LEASE_S")) lease_s = number("PITWALL_LEASE_S", *l, 1, 3600);
  c.data_dir = defaultDataDir();
  const unsigned cores = std::thread::hardware_concurrency();
  c.supervisor.workers = cores > 0 ? static_cast<int>(cores) : 2;
  if (auto w = env("PITWALL_WORKERS"))
    c.supervisor.workers = static_cast<int>(integer("PITWALL_WORKERS", *w, 1, 256));
  if (auto t = env("PITWALL_HTTP_THREADS"))
    c.http.threads = static_cast<int>(integer("PITWALL_HTTP_THREADS", *t, 2, 1024));
  std::optional<std::string> token_file = env("PITWALL_TOKEN_FILE");
  c.http.reads_need_token = env("PITWALL_READS_NEED_TOKEN").value_or("0") == "1";
  c.http.web_root = env("PITWALL_WEB_ROOT").value_or("");
  c.http.allowed_hosts = commaList(env("PITWALL_ALLOWED_HOSTS").value_or(""));
  c.http.allowed_origins = commaList(env("PITWALL_ALLOWED_ORIGINS").value_or(""));
  c.track_parse.processes = cores > 0 ? static_cast<int>(cores) : 2;
  if (auto t = env("PITWALL_PARSE_TIME_LIMIT"))
    c.track_parse.time_limit_s = number("PITWALL_PARSE_TIME_LIMIT", *t, 0.01, 3600);
  if (auto m = env("PITWALL_PARSE_MEMORY_MB"))
    c.track_parse.memory_mib =
        static_cast<std::size_t>(integer("PITWALL_PARSE_MEMORY_MB", *m, 64, 1 << 20));
  if (auto p = env("PITWALL_PARSE_PROCESSES"))
    c.track_parse.processes = static_cast<int>(integer("PITWALL_PARSE_PROCESSES", *p, 1, 256));
  if (auto m = env("PITWALL_WORKER_MEMORY_MB"))
    c.supervisor.worker_memory_mib =
        static_cast<std::size_t>(integer("PITWALL_WORKER_MEMORY_MB", *m, 512, 1 << 20));
  if (auto q = env("PITWALL_MAX_QUEUED_JOBS"))
    c.limits.quotas.max_queued_jobs =
        static_cast<int>(integer("PITWALL_MAX_QUEUED_JOBS", *q, 1, 1000000));
  if (auto m = env("PITWALL_MAX_STORED_MB"))
    c.limits.quotas.max_stored_bytes = integer("PITWALL_MAX_STORED_MB", *m, 1, 1 << 30) << 20;

  std::chrono::milliseconds poll{100};
  if (auto p = env("PITWALL_POLL_MS"))
    poll = std::chrono::milliseconds(integer("PITWALL_POLL_MS", *p, 1, 600000));
  bool streams_given = false;
  bool client_streams_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      cmd.kind = ServerCommand::Kind::Help;
    } else if (a == "--host") {
      c.http.host = value();
    } else if (a == "--port") {
      c.http.port = static_cast<int>(integer(a, value(), 0, 65535));
    } else if (a == "--db") {
      c.db_path = value();
    } else if (a == "--role") {
      c.role = role(a, value());
    } else if (a == "--node-name") {
      c.supervisor.node_name = value();
      if (c.supervisor.node_name.empty()) throw std::invalid_argument("--node-name is empty");
    } else if (a == "--lease") {
      lease_s = number(a, value(), 1, 3600);
    } else if (a == "--data-dir") {
      c.data_dir = value();
    } else if (a == "--workers") {
      c.supervisor.workers = static_cast<int>(integer(a, value(), 1, 256));
    } else if (a == "--threads") {
      c.http.threads = static_cast<int>(integer(a, value(), 2, 1024));
    } else if (a == "--token-file") {
      token_file = value();
    } else if (a == "--reads-need-token") {
      c.http.reads_need_token = true;
    } else if (a == "--web-root") {
      c.http.web_root = value();
    } else if (a == "--allowed-hosts") {
      c.http.allowed_hosts = commaList(value());
    } else if (a == "--allowed-origins") {
      c.http.allowed_origins = commaList(value());
    } else if (a == "--job-time-limit") {
      c.supervisor.job_time_limit_s = number(a, value(), 1, 86400);
    } else if (a == "--worker-memory-mb") {
      c.supervisor.worker_memory_mib = static_cast<std::size_t>(integer(a, value(), 512, 1 << 20));
    } else if (a == "--max-client-streams") {
      c.limits.quotas.max_streams = static_cast<int>(integer(a, value(), 1, 10000));
      client_streams_given = true;
    } else if (a == "--max-stream-s") {
      c.limits.max_stream_duration = std::chrono::seconds(integer(a, value(), 1, 86400));
    } else if (a == "--max-queued-jobs") {
      c.limits.quotas.max_queued_jobs = static_cast<int>(integer(a, value(), 1, 1000000));
    } else if (a == "--max-stored-mb") {
      c.limits.quotas.max_stored_bytes = integer(a, value(), 1, 1 << 30) << 20;
    } else if (a == "--head-timeout") {
      c.http.head_timeout_s = number(a, value(), 0.1, 3600);
    } else if (a == "--max-attempts") {
      c.limits.default_max_attempts = static_cast<int>(integer(a, value(), 1, 100));
    } else if (a == "--max-body-mb") {
      c.limits.max_body_bytes = static_cast<std::size_t>(integer(a, value(), 1, 1024)) << 20;
    } else if (a == "--max-streams") {
      c.limits.max_open_streams = static_cast<int>(integer(a, value(), 1, 10000));
      streams_given = true;
    } else if (a == "--poll-ms") {
      poll = std::chrono::milliseconds(integer(a, value(), 1, 600000));
    } else if (a == "--no-listen") {
      c.listen = false;
    } else if (a == "--drain") {
      c.supervisor.drain_s = number(a, value(), 0, 3600);
    } else if (a == "--parse-time-limit") {
      c.track_parse.time_limit_s = number(a, value(), 0.01, 3600);
    } else if (a == "--parse-memory-mb") {
      c.track_parse.memory_mib = static_cast<std::size_t>(integer(a, value(), 64, 1 << 20));
    } else if (a == "--parse-processes") {
      c.track_parse.processes = static_cast<int>(integer(a, value(), 1, 256));
    } else if (a == "--hash-token") {
      cmd.kind = ServerCommand::Kind::HashToken;
    } else if (a == "--worker-job") {
      cmd.kind = ServerCommand::Kind::Worker;
      cmd.worker.job_id = integer(a, value(), 1, INT64_MAX);
    } else if (a == "--worker-attempt") {
      cmd.worker.attempt = static_cast<int>(integer(a, value(), 1, 1000000));
    } else if (a == "--db-on-stdin") {
      cmd.worker.db_on_stdin = true;
    } else {
      throw std::invalid_argument("unknown option '" + a + "' (see --help)");
    }
  }
  if (c.db_path.empty()) c.db_path = c.data_dir + "/pitwall.sqlite3";
  c.supervisor.lease = std::chrono::milliseconds(static_cast<long long>(lease_s * 1000));
  c.supervisor.claim = c.role != NodeRole::Api;
  c.supervisor.poll = poll;
  c.limits.stream_poll = poll;
  if (c.role == NodeRole::Api) c.supervisor.workers = 0;  // runs no jobs; says so in /healthz
  // Each open event stream holds an HTTP thread: past half of them, ordinary requests would
  // wait behind streams.
  if (!streams_given)
    c.limits.max_open_streams = std::min(c.limits.max_open_streams, c.http.threads / 2);
  if (c.limits.max_open_streams > c.http.threads / 2) {
    throw std::invalid_argument("--max-streams " + std::to_string(c.limits.max_open_streams) +
                                " must be at most half of --threads " +
                                std::to_string(c.http.threads) + " (each stream holds a thread)");
  }
  if (!client_streams_given)
    c.limits.quotas.max_streams = std::min(c.limits.quotas.max_streams, c.limits.max_open_streams);
  if (c.limits.quotas.max_streams > c.limits.max_open_streams) {
    throw std::invalid_argument(
        "--max-client-streams " + std::to_string(c.limits.quotas.max_streams) +
        " must be at most --max-streams " + std::to_string(c.limits.max_open_streams));
  }
  c.limits.worker.job_time_limit_s = c.supervisor.job_time_limit_s;
  c.limits.worker.memory_mib = c.supervisor.worker_memory_mib;
  cmd.worker.db_path = c.db_path;
  cmd.worker.memory_mib = c.supervisor.worker_memory_mib;
  if (token_file) c.http.token_sha256 = loadTokenDigests(*token_file);
  if (!plain_tokens.empty()) {
    std::stringstream list(plain_tokens);
    std::string token;
    while (std::getline(list, token, ',')) {
      if (!token.empty()) c.http.token_sha256.insert(storage::sha256Hex(token));
    }
  }
  return cmd;
}

}  // namespace pitwall::server
