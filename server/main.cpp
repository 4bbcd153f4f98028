#include <malloc.h>

#include <charconv>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <thread>

#include "api/service_context.hpp"
#include "server/budgeted_track_parser.hpp"
#include "server/child_process.hpp"
#include "server/http_server.hpp"
#include "server/job_supervisor.hpp"
#include "server/job_worker.hpp"
#include "server/server_config.hpp"
#include "server/track_parse_protocol.hpp"
#include "server/track_parser_process.hpp"
#include "solver/mpc/qp_kernel.hpp"
#include "storage/content_hash.hpp"
#include "storage/open_database.hpp"
#include "storage/postgres_listener.hpp"

#ifndef PITWALL_DEFAULT_WEB_ROOT
#define PITWALL_DEFAULT_WEB_ROOT ""
#endif

namespace {

using namespace pitwall;

// Channels of the triggers of migration 6 (storage/postgres_migrations.cpp).
constexpr const char* kEventsChannel = "pitwall_job_events";
constexpr const char* kJobsChannel = "pitwall_jobs";

// On PostgreSQL, one LISTEN connection per node: new events wake the streams of that job,
// queued (or cancelled) jobs wake the claimer. Null on SQLite, where workers are children of
// this process and streams poll.
std::unique_ptr<storage::PostgresListener> listenForWakeups(const server::ServerConfig& config,
                                                            api::ServiceContext& ctx,
                                                            server::JobSupervisor& supervisor) {
  if (!storage::isPostgresUrl(config.db_path) || !config.listen) return nullptr;
  std::vector<std::string> channels;
  if (config.role != server::NodeRole::Worker) channels.push_back(kEventsChannel);
  const bool claims = config.supervisor.claim;
  if (claims) channels.push_back(kJobsChannel);
  storage::PostgresListener::Callbacks callbacks;
  callbacks.notified = [&ctx, &supervisor, claims](const std::string& channel,
                                                   const std::string& payload) {
    if (channel == kJobsChannel) {
      if (claims) supervisor.wake();
      return;
    }
    std::int64_t job_id = 0;
    const auto [end, ec] = std::from_chars(payload.data(), payload.data() + payload.size(), job_id);
    if (ec == std::errc() && end == payload.data() + payload.size()) {
      ctx.jobWakeups().wake(job_id);
    } else {
      ctx.jobWakeups().wakeAll();  // not ours to parse: let every stream look
    }
  };
  callbacks.listening_changed = [&ctx, &supervisor, claims](bool listening) {
    // Up again: whatever was queued or written in the gap is in the tables; look now.
    ctx.jobWakeups().setLive(listening);
    if (listening && claims) supervisor.wake();
  };
  return std::make_unique<storage::PostgresListener>(config.db_path, std::move(channels),
                                                     std::move(callbacks));
}

// glibc keeps what a thread frees in that thread's arena, and raises its mmap threshold after
// every large free, so large buffers too come from the arenas from then on: with 64 HTTP threads
// the server's resident size grew towards the sum of every thread's largest request (258 MB
// after 32 sequential 2.3 MB uploads, each bounded on its own). A fixed threshold gives every
// large buffer back when it is freed; a few arenas let threads reuse each other's small blocks.
// The server only: a worker's solver allocates large vectors every iteration.
void boundServerHeap() {
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  mallopt(M_ARENA_MAX, 4);
}

int serve(server::ServerConfig config) {
  boundServerHeap();
  // Sim jobs make their controller's QP engine as PITWALL_QP_KERNEL says: a value that names no
  // kernel of this build stops the server here (exit 2), not every sim job later.
  resolveQpKernel(QpKernel::Auto);
  // SIGTERM/SIGINT are taken by one thread with sigwait: blocked here, before any thread
  // exists, so every thread inherits the mask and no handler runs inside a solve or a write.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  if (!storage::isPostgresUrl(config.db_path)) {
    const std::filesystem::path db_dir = std::filesystem::path(config.db_path).parent_path();
    if (!db_dir.empty()) std::filesystem::create_directories(db_dir);
  }
  if (config.http.web_root.empty() && std::filesystem::is_directory(PITWALL_DEFAULT_WEB_ROOT)) {
    config.http.web_root = PITWALL_DEFAULT_WEB_ROOT;
  }

  api::ServiceContext ctx(config.db_path, config.limits);
  server::BudgetedTrackParser track_parser(server::selfExecutable(), config.track_parse);
  ctx.setTrackSummarizer([&track_parser](const std::string& content, const std::string& filename) {
    return track_parser(content, filename);
  });
  server::JobSupervisor supervisor(ctx, config.supervisor, server::selfExecutable());
  // After the supervisor and the context, so it is stopped before what its callbacks touch.
  const std::unique_ptr<storage::PostgresListener> listener =
      listenForWakeups(config, ctx, supervisor);
  if (config.role == server::NodeRole::Worker) {
    // Jobs only: no HTTP listener. Queued jobs wake the supervisor through PostgreSQL's
    // notifications (or are found by polling).
    supervisor.start();
    std::cout << "pitwall-server: worker node " << config.supervisor.node_name
              << " running jobs (database " << storage::withoutPassword(config.db_path) << ", "
              << config.supervisor.workers << " workers)" << std::endl;
    int sig = 0;
    sigwait(&stop_signals, &sig);
    std::cerr << "pitwall-server: signal " << sig << ", shutting down\n";
    supervisor.stop();
    std::cerr << "pitwall-server: stopped\n";
    return 0;
  }
  if (config.supervisor.claim) ctx.setJobQueuedHook([&supervisor] { supervisor.wake(); });
  server::HttpServer http(ctx, config.http);
  const int port = http.bind();
  supervisor.start();

  std::thread signal_thread([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    std::cerr << "pitwall-server: signal " << sig << ", shutting down\n";
    http.stop();
  });
  std::cout << "pitwall-server: listening on http://" << config.http.host << ":" << port
            << " (database " << storage::withoutPassword(config.db_path) << ", "
            << config.supervisor.workers << " workers"
            << (config.http.token_sha256.empty() ? ", no tokens" : ", tokens on")
            << (config.role == server::NodeRole::Api ? ", api node " : ", node ")
            << config.supervisor.node_name << ")" << std::endl;
  http.serve();
  supervisor.stop();  // drain, then hand back what is still running
  // The signal thread may still wait if serve() ended by itself: wake it to join.
  pthread_kill(signal_thread.native_handle(), SIGTERM);
  signal_thread.join();
  std::cerr << "pitwall-server: stopped\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The track parser process the server starts per upload: no configuration, no database.
  if (argc == 2 && std::string(argv[1]) == server::kParseTrackFlag) {
    return server::runTrackParserProcess();
  }
  try {
    const server::ServerCommand cmd =
        server::parseServerCommand(std::vector<std::string>(argv + 1, argv + argc));
    switch (cmd.kind) {
      case server::ServerCommand::Kind::Help:
        std::cout << server::serverUsage();
        return 0;
      case server::ServerCommand::Kind::HashToken: {
        std::string token;
        std::getline(std::cin, token);
        if (token.empty()) {
          std::cerr << "pitwall-server: --hash-token reads the token from stdin\n";
          return 2;
        }
        std::cout << storage::sha256Hex(token) << "\n";
        return 0;
      }
      case server::ServerCommand::Kind::Worker: {
        std::string db_path = cmd.worker.db_path;
        if (cmd.worker.db_on_stdin && !std::getline(std::cin, db_path)) {
          std::cerr << "pitwall-server: --db-on-stdin: no database on stdin\n";
          return 2;
        }
        return server::runWorker(db_path, cmd.worker.job_id, cmd.worker.attempt,
                                 cmd.worker.memory_mib);
      }
      case server::ServerCommand::Kind::Serve:
        return serve(cmd.config);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "pitwall-server: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pitwall-server: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
