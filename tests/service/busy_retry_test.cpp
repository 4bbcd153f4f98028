#include "storage/busy_retry.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace pitwall::storage {
namespace {

using std::chrono::milliseconds;

StorageError busy() {
  return StorageError(Failure::Busy, "database is locked", 5);
}

TEST(RetryOnBusy, ReturnsTheValueOnceATransientFailureClears) {
  int calls = 0;
  const int value = retryOnBusy(
      [&] {
        if (++calls < 3) throw busy();
        return 42;
      },
      5, milliseconds(0));
  EXPECT_EQ(value, 42);
  EXPECT_EQ(calls, 3);
}

TEST(RetryOnBusy, GivesUpAfterTriesAndPropagatesTheLastError) {
  int calls = 0;
  try {
    retryOnBusy(
        [&] {
          ++calls;
          throw StorageError(Failure::Unavailable, "no server, attempt " + std::to_string(calls));
        },
        3, milliseconds(0));
    FAIL() << "no error propagated";
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isUnavailable());
    EXPECT_STREQ(e.what(), "no server, attempt 3");
  }
  EXPECT_EQ(calls, 3);
}

TEST(RetryOnBusy, NeverRetriesAConstraintFailure) {
  int calls = 0;
  EXPECT_THROW(retryOnBusy(
                   [&] {
                     ++calls;
                     throw StorageError(Failure::Constraint, "FOREIGN KEY constraint failed");
                   },
                   5, milliseconds(0)),
               StorageError);
  EXPECT_EQ(calls, 1);
}

TEST(RetryOnBusyUntil, RetriesBusyUntilItClears) {
  int calls = 0;
  retryOnBusyUntil(
      [&] {
        if (++calls < 4) throw busy();
      },
      std::chrono::steady_clock::now() + milliseconds(5000));
  EXPECT_EQ(calls, 4);
}

TEST(RetryOnBusyUntil, StopsAtTheDeadline) {
  int calls = 0;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(retryOnBusyUntil(
                   [&] {
                     ++calls;
                     throw busy();
                   },
                   start + milliseconds(100)),
               StorageError);
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_GE(waited, milliseconds(100));
  EXPECT_LT(waited, milliseconds(2000));  // pauses are at most 50 ms: it stops soon after
  EXPECT_GT(calls, 2);
}

TEST(RetryOnBusyUntil, DoesNotRetryAnUnavailableServer) {
  // SQLite has no server: only a lock is worth waiting for here.
  int calls = 0;
  EXPECT_THROW(retryOnBusyUntil(
                   [&] {
                     ++calls;
                     throw StorageError(Failure::Other, "disk I/O error");
                   },
                   std::chrono::steady_clock::now() + milliseconds(5000)),
               StorageError);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace pitwall::storage
