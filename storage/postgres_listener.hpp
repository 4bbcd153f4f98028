#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

struct pg_conn;

namespace pitwall::storage {

// One dedicated PostgreSQL connection that LISTENs on a few channels, on its own thread (RAII:
// the destructor stops the thread and closes the connection). A notification only says "look
// again": the tables stay the truth, so a notification lost while the connection was down
// costs latency, never an event. When the connection breaks it reconnects with a backoff
// (0.2 s doubling to 5 s); both the break and the reconnect are reported, so that waiters can
// poll meanwhile and re-read once the channel is back (whatever was written in the gap).
class PostgresListener {
 public:
  struct Callbacks {
    std::function<void(const std::string& channel, const std::string& payload)> notified;
    // true: listening (again); false: the connection is gone, notifications may be missed.
    std::function<void(bool listening)> listening_changed;
  };

  PostgresListener(std::string url, std::vector<std::string> channels, Callbacks callbacks);
  ~PostgresListener();
  PostgresListener(const PostgresListener&) = delete;
  PostgresListener& operator=(const PostgresListener&) = delete;

  bool listening() const noexcept { return listening_.load(); }

 private:
  struct ConnFree {
    void operator()(pg_conn* conn) const;
  };
  using Conn = std::unique_ptr<pg_conn, ConnFree>;

  void loop();
  Conn connect();  // null when the server cannot be reached or refuses LISTEN
  // Reads what arrived; false when the connection broke.
  bool drain(pg_conn* conn);
  void setListening(bool listening);
  // Sleeps up to `d` unless stopped; false when stopped.
  bool pause(std::chrono::milliseconds d);

  std::string url_;
  std::vector<std::string> channels_;
  Callbacks callbacks_;
  std::atomic<bool> listening_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace pitwall::storage
