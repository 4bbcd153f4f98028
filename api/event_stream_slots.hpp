#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace pitwall::api {

// Open event streams, in all and per client: each holds an HTTP thread for as long as it is
// open, so the server caps both (one client must not take every stream slot).
class EventStreamSlots {
 public:
  EventStreamSlots(int max_total, int max_per_client)
      : max_total_(max_total), max_per_client_(max_per_client) {}

  // Held while a stream is open (RAII); frees the slot when destroyed.
  class Slot {
   public:
    Slot(EventStreamSlots& owner, std::string client) : owner_(owner), client_(std::move(client)) {}
    ~Slot() { owner_.release(client_); }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;

   private:
    EventStreamSlots& owner_;
    std::string client_;
  };

  // Throws ApiError: 503 too_many_streams when the server holds its total, 429 quota_exceeded
  // when this client holds its share.
  std::unique_ptr<Slot> open(const std::string& client);
  int openCount() const;

 private:
  void release(const std::string& client);
  const int max_total_;
  const int max_per_client_;
  mutable std::mutex mutex_;
  int total_ = 0;
  std::map<std::string, int> per_client_;
};

}  // namespace pitwall::api
