#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pitwall {

// A key a user may write, with other spellings they are likely to try instead (paper symbols,
// fssim/MPCC names, the key without its unit suffix).
struct KnownKey {
  std::string key;
  std::vector<std::string> aliases;
};

// Longer typed keys get no hint (the longest known key has about 40 characters).
inline constexpr std::size_t kMaxTypedKeyLength = 100;

// The known key a user most likely meant by `typed`, or nothing when no key is close enough to
// be a useful hint (a wrong suggestion is worse than none). O(known keys x key length^2).
std::optional<std::string> nearestKey(std::string_view typed, const std::vector<KnownKey>& known);

}  // namespace pitwall
