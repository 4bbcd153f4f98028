#pragma once

#include <sys/types.h>

#include <cstddef>

namespace pitwall::server {

// Resident set of a running process, from /proc/PID/statm; 0 when it cannot be read (gone).
std::size_t residentBytes(pid_t pid);

// Whether RLIMIT_AS can fence a child's memory in this build: not under AddressSanitizer, whose
// shadow memory alone is terabytes of address space. Such builds rely on the resident-memory
// watchdogs alone.
constexpr bool addressSpaceLimitWorks() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return false;
#else
  return true;
#endif
#else
  return true;
#endif
}

}  // namespace pitwall::server
