// libFuzzer harness: every track format and the smoothing behind it. Any input must end in a
// Track or a TrackError; anything else (crash, other exception, sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "solver/track/track.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the filename hint, which steers the format detection.
  static const char* const kHints[] = {"t.csv", "t.yaml", "t.json", "t.txt"};
  const char* hint = kHints[data[0] % 4];
  const std::string_view content(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const pitwall::TrackSource source = pitwall::parseTrack(content, hint);
    (void)pitwall::Track::fromSource(source);
  } catch (const pitwall::TrackError&) {
  }
  return 0;
}
