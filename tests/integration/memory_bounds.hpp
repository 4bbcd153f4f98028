#pragma once

// Peak-memory bounds of the hostile-input tests (issue 28), on the server's VmHWM.
namespace pitwall::testing {

// Under AddressSanitizer every allocation also costs shadow memory and a freed block waits in
// a quarantine (256 MiB by default) before it is reused, so the same work peaks higher.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr double kSanitizerSlackMib = 600;
#else
inline constexpr double kSanitizerSlackMib = 0;
#endif

}  // namespace pitwall::testing
