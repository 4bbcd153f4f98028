// solve() must not touch the heap once the solver is constructed. This file replaces the global
// operator new/delete (and, outside sanitizer builds, glibc's malloc family, which Eigen uses
// directly) with counting forwarders; counting is only switched on around the solves under test.
#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include <gtest/gtest.h>

#include "solver/qp/ocp_qp_solver.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void noteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PITWALL_QP_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define PITWALL_QP_COUNT_MALLOC 0
#endif
#endif
#if !defined(PITWALL_QP_COUNT_MALLOC) && defined(__GLIBC__)
#define PITWALL_QP_COUNT_MALLOC 1
#endif
#if !defined(PITWALL_QP_COUNT_MALLOC)
#define PITWALL_QP_COUNT_MALLOC 0
#endif

#if PITWALL_QP_COUNT_MALLOC
// glibc documents replacing malloc by defining these in the program; the __libc_* entry points
// are its own allocator, so every behaviour except the count stays the same.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  noteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  noteAllocation();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  noteAllocation();
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}
void free(void* pointer) {
  __libc_free(pointer);
}
}
#endif

// The replacements pair new with malloc and delete with free on purpose.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  noteAllocation();
  if (void* pointer = std::malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  noteAllocation();
  if (void* pointer = std::malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void operator delete(void* pointer) noexcept {
  std::free(pointer);
}
void operator delete[](void* pointer) noexcept {
  std::free(pointer);
}
void operator delete(void* pointer, std::size_t) noexcept {
  std::free(pointer);
}
void operator delete[](void* pointer, std::size_t) noexcept {
  std::free(pointer);
}

namespace pitwall {
namespace {

struct CountingWindow {
  CountingWindow() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountingWindow() { g_counting = false; }
};

TEST(OcpQpAllocation, CounterSeesAllocations) {
  // Guards the test itself: a counted window must notice a vector and an Eigen heap matrix.
  long seen = 0;
  {
    CountingWindow window;
    std::vector<double> v(16);
    Eigen::MatrixXd m(8, 8);
    m.setZero();
    v[0] = m(0, 0);
    seen = g_allocations.load();
  }
  EXPECT_GE(seen, PITWALL_QP_COUNT_MALLOC ? 2 : 1);
}

TEST(OcpQpAllocation, SolveAllocatesNothing) {
  constexpr int kHorizon = 40;
  std::mt19937 rng(3);
  auto qp = ocp_qp_test::makeRandomLqQp<7, 2, 8>(kHorizon, rng);
  ocp_qp_test::addFeasibleConstraints(qp, 2, 6, 0.3, rng);
  for (int k = 1; k <= kHorizon; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    s.soft_g[0] = true;
    s.z_g(0) = 10.0;
    s.Z_g(0) = 1.0;
    s.soft_bx[0] = true;
    s.z_bx(0) = 10.0;
  }
  OcpQpSettings settings;
  OcpQpSolver<7, 2, 8> solver(kHorizon, settings);
  ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);  // warm-up

  long allocations = 0;
  OcpQpStatus cold = OcpQpStatus::MaxIterations;
  OcpQpStatus warm = OcpQpStatus::MaxIterations;
  {
    CountingWindow window;
    cold = solver.solve(qp).status;
    settings.warm_start = true;
    solver.setSettings(settings);
    solver.shiftSolution();
    qp.x0 *= 1.01;
    warm = solver.solve(qp).status;
    allocations = g_allocations.load();
  }
  EXPECT_EQ(cold, OcpQpStatus::Solved);
  EXPECT_EQ(warm, OcpQpStatus::Solved);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace pitwall
