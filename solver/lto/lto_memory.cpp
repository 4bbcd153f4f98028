#include "solver/lto/lto_memory.hpp"

namespace pitwall {

namespace {

constexpr std::size_t kFixedBytes = std::size_t{16} << 20;

// Bytes per interval: Hermite-Simpson has two collocation points per interval and a larger
// KKT block per stage than Euler's one.
std::size_t bytesPerInterval(LtoScheme scheme) {
  return scheme == LtoScheme::Euler ? std::size_t{36} << 10 : std::size_t{80} << 10;
}

}  // namespace

std::size_t ltoMemoryBytes(int intervals, LtoScheme scheme) {
  return kFixedBytes +
         static_cast<std::size_t>(intervals > 0 ? intervals : 0) * bytesPerInterval(scheme);
}

int ltoIntervalsWithin(std::size_t bytes, LtoScheme scheme) {
  if (bytes <= kFixedBytes) return 0;
  const std::size_t n = (bytes - kFixedBytes) / bytesPerInterval(scheme);
  return n > 1000000000 ? 1000000000 : static_cast<int>(n);
}

}  // namespace pitwall
