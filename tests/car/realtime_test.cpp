// The car binary's real-time request (clients/car/realtime.hpp) in the test process itself: the
// paths that must not change the process. A SCHED_FIFO test would put gtest on the real-time
// scheduler, so that path is the binary's ctest (car.realtime_*).
#include "clients/car/realtime.hpp"

#include <sched.h>

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

TEST(Realtime, NothingAskedChangesNothing) {
  const int before = sched_getscheduler(0);
  const RealtimeState state = enterRealtime({});
  EXPECT_EQ(state.policy, "SCHED_OTHER");
  EXPECT_EQ(state.priority, 0);
  EXPECT_FALSE(state.memory_locked);
  EXPECT_EQ(state.cpu, -1);
  EXPECT_EQ(sched_getscheduler(0), before);
}

// A CPU the machine does not have: refused, naming the option and the call, and the process
// keeps every core it had.
TEST(Realtime, ACpuTheMachineLacksIsRefusedNamingIt) {
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  for (const int cpu : {1000, 5000}) {
    try {
      enterRealtime({0, cpu});
      ADD_FAILURE() << "cpu " << cpu << " was taken";
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("--cpu " + std::to_string(cpu)), std::string::npos) << message;
    }
  }
  cpu_set_t after;
  ASSERT_EQ(sched_getaffinity(0, sizeof after, &after), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
}

}  // namespace
}  // namespace pitwall::car
