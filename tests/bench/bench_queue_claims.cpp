// The job queue's claim rate for trivial jobs: `--workers` threads, each with its own
// connection as a worker node would have, claim and finish `--jobs` empty jobs; SQLite (a file
// in $TMPDIR) against PostgreSQL (a throwaway local server, as the storage tests start).
// Prints jobs per second (claim + finish) and the claim latency percentiles.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "storage/job_store.hpp"
#include "storage/migrations.hpp"
#include "storage/open_database.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"
#include "tests/service/postgres_test_server.hpp"
#include "tests/service/sample_records.hpp"
#include "tests/service/temp_dir.hpp"

using namespace pitwall;
using Clock = std::chrono::steady_clock;

namespace {

struct Figures {
  double jobs_per_s = 0;
  double p50_ms = 0;
  double p99_ms = 0;
  double max_ms = 0;
  std::size_t claimed = 0;
};

Figures run(const std::string& target, int jobs, int workers) {
  {
    const auto db = storage::openDatabase(target);
    storage::migrate(*db);
    const std::int64_t track = storage::TrackStore(*db).insert(testing::sampleTrack()).id;
    const std::int64_t car = storage::VehicleStore(*db).ensureDefault("car", "{}");
    storage::JobStore store(*db);
    storage::NewJob job;
    job.type = "lto";
    job.track_id = track;
    job.vehicle_id = car;
    for (int i = 0; i < jobs; ++i) store.create(job);
  }
  std::mutex mutex;
  std::vector<double> latencies_ms;
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&, w] {
      const auto db = storage::openDatabase(target);
      storage::JobStore store(*db);
      const std::string node = "bench-" + std::to_string(w);
      std::vector<double> mine;
      storage::JobOutcome outcome;
      outcome.state = storage::JobState::Succeeded;
      for (;;) {
        const auto t0 = Clock::now();
        const auto claimed = store.claimNext(node, std::chrono::seconds(30));
        mine.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!claimed) break;
        store.finish(claimed->id, claimed->attempts, outcome);
      }
      mine.pop_back();  // the empty claim that ended the loop
      std::lock_guard<std::mutex> lock(mutex);
      latencies_ms.insert(latencies_ms.end(), mine.begin(), mine.end());
    });
  }
  for (auto& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::sort(latencies_ms.begin(), latencies_ms.end());
  auto pct = [&](double p) {
    return latencies_ms[static_cast<std::size_t>(p * static_cast<double>(latencies_ms.size() - 1))];
  };
  return {static_cast<double>(latencies_ms.size()) / seconds, pct(0.5), pct(0.99),
          latencies_ms.back(), latencies_ms.size()};
}

void print(const char* engine, const Figures& f, int jobs) {
  std::printf("%-10s %8zu/%-6d %10.0f %10.2f %10.2f %10.2f\n", engine, f.claimed, jobs,
              f.jobs_per_s, f.p50_ms, f.p99_ms, f.max_ms);
}

}  // namespace

int main(int argc, char** argv) {
  int jobs = 2000;
  int workers = 8;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--jobs") jobs = std::stoi(argv[i + 1]);
    if (a == "--workers") workers = std::stoi(argv[i + 1]);
  }
  try {
    std::printf("%d trivial jobs, %d workers (threads, one connection each), %u cores\n", jobs,
                workers, std::thread::hardware_concurrency());
    std::printf("%-10s %15s %10s %10s %10s %10s\n", "engine", "claimed", "jobs/s", "p50 ms",
                "p99 ms", "max ms");
    testing::TempDir dir;
    print("sqlite", run(dir.file("bench.db"), jobs, workers), jobs);
    testing::PostgresTestServer postgres;
    print("postgres", run(postgres.url(), jobs, workers), jobs);
  } catch (const std::exception& e) {
    std::cerr << "bench_queue_claims: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
