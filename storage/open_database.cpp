#include "storage/open_database.hpp"

#include <algorithm>

#include "storage/postgres_database.hpp"
#include "storage/sqlite_database.hpp"

namespace pitwall::storage {

bool isPostgresUrl(const std::string& target) {
  return target.rfind("postgresql://", 0) == 0 || target.rfind("postgres://", 0) == 0;
}

std::string withoutPassword(const std::string& target) {
  const std::size_t scheme = target.find("://");
  if (scheme == std::string::npos) return target;
  std::string out = target;
  const std::size_t at = out.find('@', scheme + 3);
  const std::size_t colon = out.find(':', scheme + 3);
  if (at != std::string::npos && colon != std::string::npos && colon < at) {
    out = out.substr(0, colon + 1) + "***" + out.substr(at);
  }
  // libpq also takes it as a parameter: ?password=... or &password=...
  for (std::size_t p = out.find("password=", scheme); p != std::string::npos;
       p = out.find("password=", p + 1)) {
    if (p == 0 || (out[p - 1] != '?' && out[p - 1] != '&')) continue;
    const std::size_t value = p + 9;
    const std::size_t end = std::min(out.find('&', value), out.size());
    out = out.substr(0, value) + "***" + out.substr(end);
  }
  return out;
}

std::unique_ptr<Database> openDatabase(const std::string& target) {
  if (isPostgresUrl(target)) return std::make_unique<PostgresDatabase>(target);
  return std::make_unique<SqliteDatabase>(target);
}

}  // namespace pitwall::storage
