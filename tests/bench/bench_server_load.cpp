// Load figures of the service (issue 4):
//   --mode get      C concurrent keep-alive clients hammer GET /v1/jobs/{id} for S seconds:
//                   requests/s and p50/p99/max latency.
//   --mode workers  2*W LTO jobs on a server with --workers W: from the jobs' started_at and
//                   finished_at, the most that ran at once (should be W) and the wall time.
// Starts its own pitwall-server on a free loopback port with a temporary database unless
// --server URL names a running one. One JSON line on stdout.
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/integration/server_process.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string mode = "get";
  std::string server;  // empty: start one
  std::string binary = PITWALL_SERVER_BINARY;
  std::string track = std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml";
  int clients = 64;
  double seconds = 10;
  int workers = 2;
  int threads = 0;  // 0: the server's default
  int nodes = 0;    // 0: the server's default for the track
};

const char* kUsage =
    "usage: bench_server_load [--mode get|workers] [--server URL] [--clients C] [--seconds S]\n"
    "                         [--workers W] [--threads T] [--nodes N] [--track FILE]\n"
    "                         [--server-binary PATH]\n";

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--mode") {
      o.mode = value();
    } else if (a == "--server") {
      o.server = value();
    } else if (a == "--server-binary") {
      o.binary = value();
    } else if (a == "--track") {
      o.track = value();
    } else if (a == "--clients") {
      o.clients = std::stoi(value());
    } else if (a == "--seconds") {
      o.seconds = std::stod(value());
    } else if (a == "--workers") {
      o.workers = std::stoi(value());
    } else if (a == "--threads") {
      o.threads = std::stoi(value());
    } else if (a == "--nodes") {
      o.nodes = std::stoi(value());
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  if ((o.mode != "get" && o.mode != "workers") || o.clients < 1 || o.seconds <= 0 ||
      o.workers < 1) {
    throw std::invalid_argument("bad arguments");
  }
  return o;
}

std::unique_ptr<httplib::Client> client(const std::string& url) {
  auto c = std::make_unique<httplib::Client>(url);
  c->set_keep_alive(true);
  c->set_tcp_nodelay(true);  // as curl and browsers do
  c->set_connection_timeout(30, 0);
  c->set_read_timeout(120, 0);
  return c;
}

json expectJson(const httplib::Result& r, int status, const std::string& what) {
  if (!r || r->status != status) {
    throw std::runtime_error(
        what + ": " +
        (r ? std::to_string(r->status) + " " + r->body : httplib::to_string(r.error())));
  }
  return json::parse(r->body);
}

std::int64_t uploadTrack(httplib::Client& c, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  const std::string filename = path.substr(path.find_last_of('/') + 1);
  const httplib::MultipartFormDataItems items = {
      {"file", content.str(), filename, "application/octet-stream"}};
  return expectJson(c.Post("/v1/tracks", items), 201, "upload " + path)["id"].get<std::int64_t>();
}

std::int64_t submitLto(httplib::Client& c, std::int64_t track_id, int nodes) {
  json body = {{"type", "lto"}, {"track_id", track_id}};
  if (nodes > 0) body["options"] = {{"nodes", nodes}};
  return expectJson(c.Post("/v1/jobs", body.dump(), "application/json"), 202, "submit")["id"]
      .get<std::int64_t>();
}

json waitTerminal(httplib::Client& c, std::int64_t id) {
  for (;;) {
    const json job = expectJson(c.Get("/v1/jobs/" + std::to_string(id)), 200, "job");
    const std::string state = job["state"];
    if (state == "succeeded" || state == "failed" || state == "cancelled") return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// "2026-12-12T10:11:12.345Z" -> seconds since the epoch.
double parseTimestamp(const std::string& text) {
  std::tm tm{};
  double seconds = 0;
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:") >> seconds;
  if (in.fail()) throw std::runtime_error("bad timestamp " + text);
  tm.tm_sec = 0;
  return static_cast<double>(timegm(&tm)) + seconds;
}

// Nearest rank, as the other benchmarks report it.
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(rank, 1)) - 1];
}

json runGet(const Options& o, const std::string& url) {
  auto setup = client(url);
  const std::int64_t track = uploadTrack(*setup, o.track);
  const std::int64_t id = submitLto(*setup, track, o.nodes > 0 ? o.nodes : 300);
  waitTerminal(*setup, id);  // measure reads only, with no solve competing for the CPU
  const std::string path = "/v1/jobs/" + std::to_string(id);

  std::vector<std::vector<double>> latencies(static_cast<std::size_t>(o.clients));
  std::atomic<long> errors{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> threads;
  Clock::time_point end;
  for (int t = 0; t < o.clients; ++t) {
    threads.emplace_back([&, t] {
      auto c = client(url);
      std::vector<double>& mine = latencies[static_cast<std::size_t>(t)];
      mine.reserve(100000);
      while (!go) std::this_thread::yield();
      while (Clock::now() < end) {
        const auto t0 = Clock::now();
        const auto r = c->Get(path);
        const auto t1 = Clock::now();
        if (!r || r->status != 200) {
          ++errors;
          continue;
        }
        mine.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
    });
  }
  const auto start = Clock::now();
  end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  go = true;
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  std::vector<double> all;
  for (const auto& v : latencies) all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  return {{"mode", "get"},
          {"path", path},
          {"clients", o.clients},
          {"seconds", elapsed},
          {"requests", all.size()},
          {"errors", errors.load()},
          {"requests_per_s", static_cast<double>(all.size()) / elapsed},
          {"latency_ms",
           {{"p50", percentile(all, 0.50)},
            {"p99", percentile(all, 0.99)},
            {"max", all.empty() ? 0.0 : all.back()}}}};
}

json runWorkers(const Options& o, const std::string& url) {
  auto c = client(url);
  const int workers = expectJson(c->Get("/healthz"), 200, "healthz")["workers"].get<int>();
  const std::int64_t track = uploadTrack(*c, o.track);
  const auto t0 = Clock::now();
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 2 * workers; ++i) ids.push_back(submitLto(*c, track, o.nodes));
  std::vector<std::pair<double, int>> edges;  // (time, +1 start / -1 finish)
  double first = INFINITY, last = -INFINITY, busy = 0;
  int succeeded = 0;
  for (const std::int64_t id : ids) {
    const json job = waitTerminal(*c, id);
    succeeded += job["state"] == "succeeded" ? 1 : 0;
    const double s = parseTimestamp(job["started_at"]), f = parseTimestamp(job["finished_at"]);
    edges.emplace_back(s, +1);
    edges.emplace_back(f, -1);
    first = std::min(first, s);
    last = std::max(last, f);
    busy += f - s;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  // Finishes sort before starts at the same instant: back-to-back jobs do not overlap.
  std::sort(edges.begin(), edges.end());
  int running = 0, max_running = 0;
  for (const auto& [t, d] : edges) {
    running += d;
    max_running = std::max(max_running, running);
  }
  return {{"mode", "workers"},
          {"workers", workers},
          {"jobs", ids.size()},
          {"succeeded", succeeded},
          {"nodes", o.nodes},
          {"max_running_at_once", max_running},
          {"first_start_to_last_finish_s", last - first},
          {"wall_s", wall},
          {"mean_job_s", busy / static_cast<double>(ids.size())}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::unique_ptr<pitwall::testing::TempDir> dir;
    std::unique_ptr<pitwall::testing::ServerProcess> server;
    std::string url = o.server;
    if (url.empty()) {
      dir = std::make_unique<pitwall::testing::TempDir>();
      pitwall::testing::ServerLaunch launch;
      launch.binary = o.binary;
      launch.data_dir = dir->path();
      launch.args = {"--workers", std::to_string(o.workers)};
      if (o.threads > 0) {
        launch.args.push_back("--threads");
        launch.args.push_back(std::to_string(o.threads));
      }
      server = std::make_unique<pitwall::testing::ServerProcess>(launch);
      url = server->baseUrl();
    }
    json out = o.mode == "get" ? runGet(o, url) : runWorkers(o, url);
    if (o.threads > 0) out["server_threads"] = o.threads;
    out["server"] = o.server.empty() ? "started" : o.server;
    std::cout << out.dump() << std::endl;
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "bench_server_load: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_server_load: " << e.what() << "\n";
    return 1;
  }
}
