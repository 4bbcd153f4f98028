// Replaces the global operator new/delete (and, outside sanitizer builds, glibc's malloc family,
// which Eigen uses directly) of the unit-test binary with counting forwarders; counting is only
// switched on inside an AllocationWindow.
#include "tests/unit/qp/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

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
// The nothrow forms too: std::stable_sort's buffer comes from operator new(size, nothrow) and
// goes back through the sized delete above, which under ASan is an alloc-dealloc mismatch
// unless both sides are ours.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  noteAllocation();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  noteAllocation();
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* pointer, const std::nothrow_t&) noexcept {
  std::free(pointer);
}
void operator delete[](void* pointer, const std::nothrow_t&) noexcept {
  std::free(pointer);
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

namespace pitwall::test {

AllocationWindow::AllocationWindow() {
  g_allocations = 0;
  g_counting = true;
}
AllocationWindow::~AllocationWindow() {
  g_counting = false;
}
long AllocationWindow::count() const {
  return g_allocations.load();
}
bool countsMalloc() {
  return PITWALL_QP_COUNT_MALLOC != 0;
}

}  // namespace pitwall::test
