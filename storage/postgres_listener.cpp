#include "storage/postgres_listener.hpp"

#include <libpq-fe.h>
#include <poll.h>

#include <cerrno>

#include <iostream>

#include "storage/open_database.hpp"

namespace pitwall::storage {

namespace {

// How long the thread blocks in poll(2) before it looks at the stop flag again: the bound on
// how long shutdown waits for it.
constexpr int kPollTimeoutMs = 250;
constexpr std::chrono::milliseconds kFirstBackoff{200};
constexpr std::chrono::milliseconds kMaxBackoff{5000};

void ignoreNotice(void*, const char*) {}

}  // namespace

void PostgresListener::ConnFree::operator()(pg_conn* conn) const {
  PQfinish(conn);
}

PostgresListener::PostgresListener(std::string url, std::vector<std::string> channels,
                                   Callbacks callbacks)
    : url_(std::move(url)), channels_(std::move(channels)), callbacks_(std::move(callbacks)) {
  thread_ = std::thread([this] { loop(); });
}

PostgresListener::~PostgresListener() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

bool PostgresListener::pause(std::chrono::milliseconds d) {
  std::unique_lock<std::mutex> lock(mutex_);
  return !cv_.wait_for(lock, d, [this] { return stopping_; });
}

void PostgresListener::setListening(bool listening) {
  listening_ = listening;
  if (callbacks_.listening_changed) callbacks_.listening_changed(listening);
}

PostgresListener::Conn PostgresListener::connect() {
  // Keepalives: a peer that vanished without closing (network, power) must show up as a broken
  // connection within about a minute, not after the kernel's two hours. The URL comes last so
  // that its own settings win.
  const char* keys[] = {"connect_timeout",
                        "application_name",
                        "keepalives_idle",
                        "keepalives_interval",
                        "keepalives_count",
                        "dbname",
                        nullptr};
  const char* values[] = {"5", "pitwall-listener", "30", "10", "3", url_.c_str(), nullptr};
  Conn conn(PQconnectdbParams(keys, values, 1));
  if (!conn || PQstatus(conn.get()) != CONNECTION_OK) {
    std::cerr << "pitwall-server: listener: cannot connect to " << withoutPassword(url_) << ": "
              << (conn ? PQerrorMessage(conn.get()) : "out of memory") << "\n";
    return nullptr;
  }
  PQsetNoticeProcessor(conn.get(), &ignoreNotice, nullptr);
  for (const std::string& channel : channels_) {
    const std::string sql = "LISTEN " + channel;
    const std::unique_ptr<PGresult, decltype(&PQclear)> result(PQexec(conn.get(), sql.c_str()),
                                                               &PQclear);
    if (PQresultStatus(result.get()) != PGRES_COMMAND_OK) {
      std::cerr << "pitwall-server: listener: " << sql << ": " << PQerrorMessage(conn.get());
      return nullptr;
    }
  }
  return conn;
}

bool PostgresListener::drain(pg_conn* conn) {
  if (PQconsumeInput(conn) == 0 || PQstatus(conn) != CONNECTION_OK) return false;
  while (PGnotify* raw = PQnotifies(conn)) {
    const std::unique_ptr<PGnotify, decltype(&PQfreemem)> note(raw, &PQfreemem);
    if (callbacks_.notified) callbacks_.notified(note->relname, note->extra ? note->extra : "");
  }
  return true;
}

void PostgresListener::loop() {
  std::chrono::milliseconds backoff{0};
  while (pause(backoff)) {
    Conn conn = connect();
    if (!conn) {
      backoff = std::min(std::max(2 * backoff, kFirstBackoff), kMaxBackoff);
      continue;
    }
    backoff = std::chrono::milliseconds(0);
    setListening(true);
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stopping_) return;
      }
      pollfd fd{PQsocket(conn.get()), POLLIN, 0};
      const int ready = ::poll(&fd, 1, kPollTimeoutMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready != 0 && !drain(conn.get())) break;
    }
    std::cerr << "pitwall-server: listener: connection to " << withoutPassword(url_)
              << " lost, reconnecting: " << PQerrorMessage(conn.get());
    setListening(false);
    backoff = kFirstBackoff;
  }
}

}  // namespace pitwall::storage
