#pragma once

// Heap-allocation counting for the unit-test binary (allocation_counter.cpp replaces the global
// allocation functions). Used to prove that real-time code paths do not allocate.

namespace pitwall::test {

// Counts every operator new (and malloc-family call where countsMalloc()) while it is alive.
// Windows do not nest.
class AllocationWindow {
 public:
  AllocationWindow();
  ~AllocationWindow();
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;
  long count() const;
};

// False in sanitizer builds, which own malloc: there only operator new is counted.
bool countsMalloc();

}  // namespace pitwall::test
