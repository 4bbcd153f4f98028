#include "solver/vehicle/nearest_key.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>

namespace pitwall {
namespace {

std::string lowered(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Levenshtein distance; keys are short, so the quadratic table is cheap.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::optional<std::string> nearestKey(std::string_view typed, const std::vector<KnownKey>& known) {
  // Keys are short: a long "key" is no typo of one, and Levenshtein of a 4 MB key against every
  // known key took seconds (issue 14 #11).
  if (typed.empty() || typed.size() > kMaxTypedKeyLength) return std::nullopt;
  const std::string t = lowered(typed);

  // An alias or a key without its unit suffix ("mass" for "mass_kg") is an unambiguous intent.
  for (const KnownKey& k : known) {
    for (const std::string& alias : k.aliases) {
      if (lowered(alias) == t) return k.key;
    }
  }
  for (const KnownKey& k : known) {
    const std::string key = lowered(k.key);
    if (key == t || key.rfind(t + "_", 0) == 0) return k.key;
  }

  // Otherwise a typo: allow about one edit per three characters, at least two.
  std::optional<std::string> best;
  std::size_t bestDistance = 0;
  for (const KnownKey& k : known) {
    const std::string key = lowered(k.key);
    const std::size_t allowed = std::max<std::size_t>(2, key.size() / 3);
    const std::size_t length_gap =
        t.size() > key.size() ? t.size() - key.size() : key.size() - t.size();
    if (length_gap > allowed) continue;  // the distance is at least the length difference
    const std::size_t d = editDistance(t, key);
    if (d <= allowed && (!best || d < bestDistance)) {
      best = k.key;
      bestDistance = d;
    }
  }
  return best;
}

}  // namespace pitwall
