// Issue 28's reproductions, run against one pitwall-server binary, so the same patterns give
// the figures of the build before the change and of this one:
//   bench_hardening [--server-binary PATH] [--finding N] [--as-cap-mb MB]
// Each reproduction starts its own server (on a free loopback port, a temporary database, under
// a soft RLIMIT_AS of --as-cap-mb, 3072 by default, as the issue measured: a runaway hurts only
// the server) and prints one JSON line: the answers, whether the server survived, and its peak
// resident memory (VmHWM) or what it added. Timings are figures, not verdicts.
#include <httplib.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_process.hpp"
#include "tests/integration/track_csv.hpp"
#include "tests/service/postgres_test_server.hpp"

namespace {

using nlohmann::json;
using pitwall::testing::processEnvironment;
using pitwall::testing::processMemory;
using pitwall::testing::RawConnection;
using pitwall::testing::ringCsv;
using pitwall::testing::ServerLaunch;
using pitwall::testing::ServerProcess;
using pitwall::testing::TempDir;
using Clock = std::chrono::steady_clock;

std::string binary = PITWALL_SERVER_BINARY;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string fsg() {
  return readFile(std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml");
}

// One server of the binary under test, and what is measured of it.
class Server {
 public:
  explicit Server(std::vector<std::string> args = {},
                  std::vector<std::pair<std::string, std::string>> env = {}, bool pass_db = true) {
    ServerLaunch launch;
    launch.binary = binary;
    launch.data_dir = dir_.path();
    launch.args = std::move(args);
    launch.env = std::move(env);
    launch.pass_db = pass_db;
    process_ = std::make_unique<ServerProcess>(launch);
  }
  std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", process_->port());
    c->set_connection_timeout(10, 0);
    c->set_read_timeout(300, 0);
    c->set_write_timeout(60, 0);
    return c;
  }
  int port() const { return process_->port(); }
  pid_t pid() const { return process_->pid(); }
  bool alive() {
    const auto r = client()->Get("/healthz");
    return r && r->status == 200;
  }
  double peakMib() const { return processMemory(process_->pid()).peak_mib; }
  double residentMib() const { return processMemory(process_->pid()).resident_mib; }
  std::string stderrText() const { return process_->stderrText(); }
  std::string dbPath() const { return process_->dbPath(); }
  std::string dir() const { return dir_.path(); }

 private:
  TempDir dir_;
  std::unique_ptr<ServerProcess> process_;
};

int status(const httplib::Result& r) {
  return r ? r->status : 0;
}

// `n` calls of `call` at once; the statuses, counted.
std::map<int, int> atOnce(int n, const std::function<int(int)>& call) {
  std::vector<int> statuses(static_cast<std::size_t>(n));
  std::vector<std::thread> threads;
  for (int i = 0; i < n; ++i) {
    threads.emplace_back([&, i] { statuses[static_cast<std::size_t>(i)] = call(i); });
  }
  for (auto& t : threads) t.join();
  std::map<int, int> counted;
  for (const int s : statuses) ++counted[s];
  return counted;
}

json counts(const std::map<int, int>& c) {
  json out = json::object();
  for (const auto& [s, n] : c) out[s == 0 ? "no answer" : std::to_string(s)] = n;
  return out;
}

void report(const std::string& finding, const std::string& case_name, json figures) {
  figures["finding"] = finding;
  figures["case"] = case_name;
  std::cout << figures.dump() << std::endl;
}

std::string emptyObjects(std::size_t bytes) {
  std::string body = "{\"type\":\"lto\",\"options\":[";
  body.reserve(bytes + 8);
  while (body.size() + 6 < bytes) body += "{},";
  return body + "{}]}";
}

std::string bareCases(std::size_t bytes) {
  std::string body = "{\"suite\":\"s\",\"passed\":true,\"results\":[";
  while (body.size() + 16 < bytes) body += "{\"case\":\"a\"},";
  return body + "{\"case\":\"a\"}]}";
}

std::int64_t dbBytes(const Server& s) {
  std::int64_t total = 0;
  for (const char* suffix : {"", "-wal"}) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(s.dbPath() + suffix, ec);
    if (!ec) total += static_cast<std::int64_t>(size);
  }
  return total;
}

void finding1() {
  const std::string body = emptyObjects(16000000);
  {
    Server s;
    const auto t0 = Clock::now();
    const auto r = s.client()->Post("/v1/jobs", body, "application/json");
    report("1", "16 MB of {} in one POST /v1/jobs",
           {{"status", status(r)},
            {"seconds", seconds(t0)},
            {"alive", s.alive()},
            {"peak_mib", s.peakMib()}});
  }
  Server s;
  const auto answers = atOnce(
      6, [&](int) { return status(s.client()->Post("/v1/jobs", body, "application/json")); });
  const bool alive = s.alive();
  report("1", "six at once",
         {{"statuses", counts(answers)}, {"alive", alive}, {"peak_mib", alive ? s.peakMib() : 0}});
}

void finding2() {
  for (const std::size_t mb : {1, 4}) {
    Server s;
    const auto t0 = Clock::now();
    const auto r = s.client()->Post("/v1/regress-runs", bareCases(mb << 20), "application/json");
    const std::int64_t stored = dbBytes(s);
    report("2", std::to_string(mb) + " MB of bare cases",
           {{"status", status(r)},
            {"seconds", seconds(t0)},
            {"alive", s.alive()},
            {"db_bytes", stored},
            {"peak_mib", s.peakMib()}});
  }
  {
    std::map<int, int> answers;
    int survived = 0;
    for (int i = 0; i < 3; ++i) {
      Server s;
      ++answers[status(
          s.client()->Post("/v1/regress-runs", bareCases(16600000), "application/json"))];
      survived += s.alive() ? 1 : 0;
    }
    report("2", "16.6 MB of bare cases, three tries (a fresh server each)",
           {{"statuses", counts(answers)}, {"survived", survived}});
  }
  // The listing: as many of the largest rows each build stores as make 75 MB, read by one GET.
  Server s;
  std::string run = bareCases(1 << 20);
  std::string largest = "1 MB of bare cases";
  if (status(s.client()->Post("/v1/regress-runs", run, "application/json")) != 201) {
    run = "{\"suite\":\"s\",\"passed\":true,\"results\":[";
    for (int i = 0; i < 1000; ++i) {
      run += (i ? "," : "") + std::string("{\"case\":\"") + std::to_string(i) +
             std::string(290, 'c') + "\",\"error\":\"" + std::string(2000, 'e') + "\"}";
    }
    run += "]}";
    largest = "1000 cases of 2.3 KB";
    if (status(s.client()->Post("/v1/regress-runs", run, "application/json")) != 201) {
      throw std::runtime_error("no regression run was stored");
    }
  }
  int stored = 1;
  while (dbBytes(s) < (75 << 20) && stored < 60) {
    s.client()->Post("/v1/regress-runs", run, "application/json");
    ++stored;
  }
  const double before = s.peakMib();
  const auto t0 = Clock::now();
  const auto r = s.client()->Get("/v1/regress-runs?suite=s&limit=1000");
  report("2",
         "GET /v1/regress-runs?suite=s&limit=1000 after " + std::to_string(stored) + " runs of " +
             largest,
         {{"status", status(r)},
          {"seconds", seconds(t0)},
          {"db_bytes", dbBytes(s)},
          {"response_bytes", r ? r->body.size() : 0},
          {"peak_before_mib", before},
          {"peak_after_mib", s.peakMib()},
          {"alive", s.alive()}});
}

void finding3() {
  Server s({"--parse-time-limit", "120"});
  const auto up =
      s.client()->Post("/v1/tracks?filename=narrow.csv", ringCsv(100000, 49000, 1.0), "text/csv");
  if (status(up) != 201) throw std::runtime_error("upload: " + std::to_string(status(up)));
  const std::string job = json{{"type", "lto"}, {"track_id", json::parse(up->body)["id"]}}.dump();
  const double before = s.peakMib();
  auto t0 = Clock::now();
  const auto one = s.client()->Post("/v1/jobs", job, "application/json");
  report("3", "POST /v1/jobs on a 49 km, 100 000-point circle 1 m wide",
         {{"status", status(one)},
          {"seconds", seconds(t0)},
          {"peak_before_mib", before},
          {"peak_after_mib", s.peakMib()}});
  t0 = Clock::now();
  std::atomic<int> other_errors{0};
  const auto answers = atOnce(15, [&](int i) {
    if (i % 2 == 0) return status(s.client()->Post("/v1/jobs", job, "application/json"));
    const int st = status(s.client()->Get("/v1/tracks"));
    if (st != 200) ++other_errors;
    return st;
  });
  report("3", "eight at once, and seven other requests",
         {{"statuses", counts(answers)},
          {"other_requests_failed", other_errors.load()},
          {"seconds", seconds(t0)},
          {"alive", s.alive()},
          {"peak_mib", s.peakMib()}});
}

void finding4() {
  Server s;
  // 48 uploads of 16 MB stalled before their last kilobyte: the server holds 0.8-1.5 GB.
  const auto stalled = pitwall::testing::stalledUploads(s.port(), 48);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double resident = s.residentMib();
  std::map<int, int> answers;
  for (int i = 0; i < 5; ++i) {
    ++answers[status(s.client()->Post("/v1/tracks?filename=FSG.yaml&name=F" + std::to_string(i),
                                      fsg() + std::string(static_cast<std::size_t>(i), '\n') + "#",
                                      "application/x-yaml"))];
  }
  report("4", "FSG five times, --parse-memory-mb 1024, the server grown by stalled uploads",
         {{"server_resident_mib", resident}, {"statuses", counts(answers)}});
}

void finding5() {
  {
    Server s({"--workers", "1"});
    const auto up = s.client()->Post("/v1/tracks?filename=FSG.yaml", fsg(), "application/x-yaml");
    const json maximal = {
        {"type", "lto"},
        {"track_id", json::parse(up->body)["id"]},
        {"options", {{"nodes", 20000}, {"tolerance", 1e-10}, {"max_cpu_time_s", 3600}}}};
    const json legal = {
        {"type", "lto"},
        {"track_id", json::parse(up->body)["id"]},
        {"options", {{"nodes", 20000}, {"tolerance", 1e-10}, {"max_cpu_time_s", 900}}}};
    for (const json* body : {&maximal, &legal}) {
      auto c = s.client();
      std::map<int, int> answers;
      const auto t0 = Clock::now();
      for (int i = 0; i < 5000; ++i)
        ++answers[status(c->Post("/v1/jobs", body->dump(), "application/json"))];
      report("5",
             std::string("5000 POST /v1/jobs, nodes 20000, tolerance 1e-10, max_cpu_time_s ") +
                 (body == &maximal ? "3600" : "900"),
             {{"statuses", counts(answers)}, {"seconds", seconds(t0)}});
    }
  }
  {
    // Fairness: one token floods, another submits one job.
    Server s({"--workers", "1"}, {{"PITWALL_TOKENS", "flood,single"}});
    const httplib::Headers flood = {{"Authorization", "Bearer flood"}};
    const auto up =
        s.client()->Post("/v1/tracks?filename=FSG.yaml", flood, fsg(), "application/x-yaml");
    const std::string body = json{
        {"type", "lto"},
        {"track_id", json::parse(up->body)["id"]},
        {"options",
         {{"nodes", 800}}}}.dump();
    for (int i = 0; i < 30; ++i) s.client()->Post("/v1/jobs", flood, body, "application/json");
    const auto t0 = Clock::now();
    const auto mine = s.client()->Post("/v1/jobs", {{"Authorization", "Bearer single"}}, body,
                                       "application/json");
    const std::string path = "/v1/jobs/" + std::to_string(json::parse(mine->body)["id"].get<int>());
    double waited = -1;
    while (seconds(t0) < 600) {
      const auto r = s.client()->Get(path);
      if (r && json::parse(r->body)["state"] != "queued") {
        waited = seconds(t0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    int ahead = 0;
    const auto list = s.client()->Get("/v1/jobs?limit=200&state=succeeded");
    if (list) ahead = static_cast<int>(json::parse(list->body)["items"].size());
    report("5", "30 LTO jobs of one token (N = 800, 1 worker), then one of another token",
           {{"other_job_started_after_s", waited}, {"flood_jobs_finished_before_it", ahead}});
  }
  {
    Server s;
    const std::string big = ringCsv(80, 188.5, 4.0, 16000000);
    const std::int64_t before = dbBytes(s);
    const auto t0 = Clock::now();
    std::map<int, int> answers;
    for (int i = 0; i < 20; ++i) {
      ++answers[status(s.client()->Post("/v1/tracks?filename=big.csv", big, "text/csv"))];
    }
    report("5", "20 uploads of one 16 MB file",
           {{"statuses", counts(answers)},
            {"seconds", seconds(t0)},
            {"db_growth_mb", static_cast<double>(dbBytes(s) - before) / 1e6}});
  }
}

void finding6() {
  Server s;
  const auto up = s.client()->Post("/v1/tracks?filename=big.csv", ringCsv(80, 188.5, 4.0, 16000000),
                                   "text/csv");
  const std::string id = std::to_string(json::parse(up->body)["id"].get<int>());
  const double before = s.peakMib();
  const auto answers =
      atOnce(16, [&](int) { return status(s.client()->Get("/v1/tracks/" + id + "/deployment")); });
  report("6", "16 GETs of /v1/tracks/1/deployment at once on a 16 MB track",
         {{"statuses", counts(answers)},
          {"peak_before_mib", before},
          {"peak_after_mib", s.peakMib()}});
}

void finding7() {
  pitwall::testing::PostgresTestServer postgres;
  Server s({"--db", postgres.url(), "--workers", "1"});
  const auto up = s.client()->Post("/v1/tracks?filename=FSG.yaml", fsg(), "application/x-yaml");
  const std::string body = json{
      {"type", "lto"},
      {"track_id", json::parse(up->body)["id"]},
      {"options",
       {{"nodes", 300}}}}.dump();
  json batches = json::array();
  for (int b = 0; b < 6; ++b) {
    const std::string key = "bench-key-" + std::to_string(b);
    batches.push_back(counts(atOnce(8, [&](int) {
      return status(
          s.client()->Post("/v1/jobs", {{"Idempotency-Key", key}}, body, "application/json"));
    })));
  }
  report("7", "six batches of eight identical POST /v1/jobs with a new key, PostgreSQL",
         {{"batches", batches},
          {"log_shows_a_key", s.stderrText().find("bench-key-") != std::string::npos}});
}

void finding8() {
  Server s({"--workers", "1"});
  const auto up = s.client()->Post("/v1/tracks?filename=FSG.yaml", fsg(), "application/x-yaml");
  const json id = json::parse(up->body)["id"];
  s.client()->Post("/v1/jobs",
                   json{{"type", "lto"}, {"track_id", id}, {"options", {{"nodes", 8000}}}}.dump(),
                   "application/json");
  const auto queued = s.client()->Post(
      "/v1/jobs", json{{"type", "lto"}, {"track_id", id}, {"options", {{"nodes", 300}}}}.dump(),
      "application/json");
  const std::string get = "GET /v1/jobs/" +
                          std::to_string(json::parse(queued->body)["id"].get<int>()) +
                          "/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  std::vector<std::unique_ptr<RawConnection>> streams;
  std::map<int, int> mine;
  for (int i = 0; i < 33; ++i) {
    streams.push_back(std::make_unique<RawConnection>(s.port()));
    streams.back()->send(get);
    char buffer[13] = {};
    // The status line of each answer.
    std::string head;
    while (head.size() < 12) {
      const ssize_t n = ::recv(streams.back()->fd(), buffer, 12 - head.size(), 0);
      if (n <= 0) break;
      head.append(buffer, static_cast<std::size_t>(n));
    }
    ++mine[head.size() >= 12 ? std::stoi(head.substr(9, 3)) : 0];
  }
  RawConnection other(s.port(), "127.0.0.2");
  other.send(get);
  char buffer[13] = {};
  const ssize_t n = ::recv(other.fd(), buffer, 12, MSG_WAITALL);
  report("8", "33 event streams of one client on a queued job, then one of another client",
         {{"first_client", counts(mine)},
          {"other_client", n == 12 ? std::stoi(std::string(buffer + 9, 3)) : 0}});
}

void finding9() {
  pitwall::testing::PostgresTestServer postgres;
  std::string url = postgres.url();
  url.replace(url.find("pitwall@"), 8, "pitwall:pg-s3cret@");
  Server s({"--workers", "1"}, {{"PITWALL_DB", url}, {"PITWALL_TOKENS", "tok-s3cret"}}, false);
  const httplib::Headers auth = {{"Authorization", "Bearer tok-s3cret"}};
  std::string parser_env;
  std::thread upload([&] {
    s.client()->Post("/v1/tracks?filename=slow.csv", auth, ringCsv(99000, 25000, 4.0), "text/csv");
  });
  const auto t0 = Clock::now();
  while (parser_env.empty() && seconds(t0) < 60) {
    for (const pid_t p : pitwall::testing::childProcesses(s.pid(), "--parse-track")) {
      parser_env = processEnvironment(p);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  upload.join();
  const auto track = json::parse(s.client()->Get("/v1/tracks")->body)["items"][0]["id"];
  const auto job = s.client()->Post(
      "/v1/jobs", auth,
      json{{"type", "lto"}, {"track_id", track}, {"options", {{"nodes", 3000}}}}.dump(),
      "application/json");
  const std::string path = "/v1/jobs/" + std::to_string(json::parse(job->body)["id"].get<int>());
  std::string worker_env;
  while (worker_env.empty() && seconds(t0) < 120) {
    const json j = json::parse(s.client()->Get(path)->body);
    if (j["worker_pid"].is_number()) worker_env = processEnvironment(j["worker_pid"].get<pid_t>());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto has = [](const std::string& env, const std::string& what) {
    return env.find(what) != std::string::npos;
  };
  report("9", "what /proc/PID/environ shows, PostgreSQL URL with a password and tokens by env",
         {{"server_token", has(processEnvironment(s.pid()), "tok-s3cret")},
          {"server_password", has(processEnvironment(s.pid()), "pg-s3cret")},
          {"parser_token", has(parser_env, "tok-s3cret")},
          {"parser_password", has(parser_env, "pg-s3cret")},
          {"worker_token", has(worker_env, "tok-s3cret")},
          {"worker_password", has(worker_env, "pg-s3cret")},
          {"parser_seen", !parser_env.empty()},
          {"worker_seen", !worker_env.empty()}});
}

void finding10() {
  for (const bool line : {true, false}) {
    Server s;
    RawConnection c(s.port());
    std::string answer;
    std::thread reader([&] { answer = c.readUntilClosed(); });
    const auto t0 = Clock::now();
    const std::string chunk = line ? std::string(1 << 20, 'a') : [] {
      std::string h;
      for (int i = 0; i < 1024; ++i) {
        h += "X-" + std::to_string(i) + ": " + std::string(1000, 'b') + "\r\n";
      }
      return h;
    }();
    c.send(line ? "GET /" : "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n");
    std::size_t sent = 0;
    while (sent < (std::size_t{512} << 20) && c.sendSome(chunk)) sent += chunk.size();
    c.send(line ? " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n" : "\r\n");
    c.shutdownWrite();
    reader.join();
    const bool alive = s.alive();
    report("10", line ? "512 MiB in one request line" : "512 MiB of headers",
           {{"answer", answer.substr(0, answer.find("\r\n"))},
            {"sent_mib", sent >> 20},
            {"seconds", seconds(t0)},
            {"alive", alive},
            {"resident_mib", alive ? s.residentMib() : 0},
            {"peak_mib", alive ? s.peakMib() : 0}});
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string finding;
  long cap_mb = 3072;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "usage: bench_hardening [--server-binary PATH] [--finding N] [--as-cap-mb MB]\n";
      return 2;
    }
    if (a == "--server-binary") binary = argv[++i];
    if (a == "--finding") finding = argv[++i];
    if (a == "--as-cap-mb") cap_mb = std::stol(argv[++i]);
  }
  // Soft only: children may set their own limits, the hard one stays where it was.
  rlimit as{};
  getrlimit(RLIMIT_AS, &as);
  as.rlim_cur = static_cast<rlim_t>(cap_mb) << 20;
  setrlimit(RLIMIT_AS, &as);
  const std::map<std::string, void (*)()> findings = {
      {"1", finding1}, {"2", finding2}, {"3", finding3}, {"4", finding4}, {"5", finding5},
      {"6", finding6}, {"7", finding7}, {"8", finding8}, {"9", finding9}, {"10", finding10}};
  for (const auto& [name, run] : findings) {
    if (!finding.empty() && finding != name) continue;
    try {
      run();
    } catch (const std::exception& e) {
      report(name, "bench error", {{"error", e.what()}});
    }
  }
  return 0;
}
