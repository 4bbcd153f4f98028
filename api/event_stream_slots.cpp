#include "api/event_stream_slots.hpp"

#include "api/client_quotas.hpp"
#include "api/problem.hpp"

namespace pitwall::api {

std::unique_ptr<EventStreamSlots::Slot> EventStreamSlots::open(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (total_ >= max_total_) {
    throw ApiError(503, "too_many_streams", "Too many event streams",
                   "the server has " + std::to_string(max_total_) +
                       " event streams open; retry later or poll GET /v1/jobs/{id}")
        .withHeader("Retry-After", "5");
  }
  int& mine = per_client_[client];
  if (mine >= max_per_client_) {
    throw quotaExceeded("event_streams", max_per_client_,
                        "this client has " + std::to_string(mine) +
                            " event streams open, its quota (the server's --max-client-streams); "
                            "close one or poll GET /v1/jobs/{id}",
                        5);
  }
  ++mine;
  ++total_;
  return std::make_unique<Slot>(*this, client);
}

int EventStreamSlots::openCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

void EventStreamSlots::release(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  --total_;
  const auto it = per_client_.find(client);
  if (it != per_client_.end() && --it->second <= 0) per_client_.erase(it);
}

}  // namespace pitwall::api
