// LineLoader (clients/car/line_loader.hpp): requests are answered in the order they came, a
// refused one included and without a read; while a read is in progress the loop's take() returns
// at once with nothing and the wake-up descriptor stays quiet; a finished load makes it readable.
#include "clients/car/line_loader.hpp"

#include <poll.h>
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

bool readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) == 1 && (p.revents & POLLIN) != 0;
}

TEST(LineLoader, AnswersInRequestOrderAndNeverHoldsTheLoop) {
  std::mutex m;
  std::condition_variable cv;
  bool release = false;
  std::atomic<int> reads{0};
  LineLoader loader([&](const std::string& path) {
    ++reads;
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return release; });
    if (path == "broken.tum") throw std::runtime_error("broken.tum: line 2: expected 7 fields");
    auto line = std::make_unique<RaceLineController::LoadedLine>();
    line->read_ms = 1.0;
    return line;
  });
  loader.request({"a.tum", {1, false}, ""});
  loader.request({"", {2, false}, "field 'path' is missing"});
  loader.request({"broken.tum", {2, true}, ""});
  // The first read is held: the loop finds nothing to take and is not woken.
  EXPECT_FALSE(loader.take().has_value());
  EXPECT_FALSE(readable(loader.wakeFd(), 50));
  EXPECT_TRUE(loader.pending());
  {
    std::lock_guard<std::mutex> lock(m);
    release = true;
  }
  cv.notify_all();
  ASSERT_TRUE(readable(loader.wakeFd(), 5000));
  std::optional<FinishedLoad> first = loader.take();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->request.path, "a.tum");
  EXPECT_EQ(first->request.origin.seq, 1);
  ASSERT_NE(first->line, nullptr);
  EXPECT_TRUE(first->error.empty());
  const FinishedLoad second = loader.wait();
  EXPECT_EQ(second.request.origin.seq, 2);
  EXPECT_FALSE(second.request.origin.signal);
  EXPECT_EQ(second.line, nullptr);
  EXPECT_EQ(second.error, "field 'path' is missing");
  const FinishedLoad third = loader.wait();
  EXPECT_TRUE(third.request.origin.signal);
  EXPECT_EQ(third.line, nullptr);
  EXPECT_EQ(third.error, "broken.tum: line 2: expected 7 fields");
  EXPECT_EQ(reads.load(), 2);  // the refused request was not read
  EXPECT_FALSE(loader.pending());
  EXPECT_FALSE(loader.take().has_value());
  EXPECT_FALSE(readable(loader.wakeFd(), 0));
}

// A loader destroyed with requests queued drops them and waits only for the read in progress
// (a stop signal ends mpc-curv without reading every line asked for).
TEST(LineLoader, DestroyedWithQueuedRequestsDropsThem) {
  std::atomic<int> reads{0};
  {
    LineLoader loader([&](const std::string&) {
      ++reads;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return std::make_unique<RaceLineController::LoadedLine>();
    });
    for (int i = 0; i < 50; ++i) loader.request({"x.tum", {i, false}, ""});
  }
  EXPECT_LE(reads.load(), 2);
}

// The read runs on the loader's own thread with its small stack (under --realtime every page of
// a thread's stack is locked; the default would be 8 MiB), not on the loop's thread.
TEST(LineLoader, ReadsOnItsOwnThreadWithTheLoadersStack) {
  std::size_t stack_bytes = 0;
  pthread_t reader{};
  LineLoader loader([&](const std::string&) {
    reader = pthread_self();
    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) == 0) {
      pthread_attr_getstacksize(&attr, &stack_bytes);
      pthread_attr_destroy(&attr);
    }
    return std::make_unique<RaceLineController::LoadedLine>();
  });
  loader.request({"a.tum", {1, false}, ""});
  const FinishedLoad done = loader.wait();
  ASSERT_NE(done.line, nullptr);
  EXPECT_EQ(pthread_equal(reader, pthread_self()), 0);
  EXPECT_EQ(stack_bytes, kLoaderStackBytes);
  EXPECT_LT(kLoaderStackBytes, std::size_t{8} << 20);
}

}  // namespace
}  // namespace pitwall::car
