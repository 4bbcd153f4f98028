#include "storage/open_database.hpp"

#include "storage/postgres_database.hpp"
#include "storage/sqlite_database.hpp"

namespace pitwall::storage {

bool isPostgresUrl(const std::string& target) {
  return target.rfind("postgresql://", 0) == 0 || target.rfind("postgres://", 0) == 0;
}

std::string withoutPassword(const std::string& target) {
  const std::size_t scheme = target.find("://");
  if (scheme == std::string::npos) return target;
  const std::size_t at = target.find('@', scheme + 3);
  if (at == std::string::npos) return target;
  const std::size_t colon = target.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return target;
  return target.substr(0, colon + 1) + "***" + target.substr(at);
}

std::unique_ptr<Database> openDatabase(const std::string& target) {
  if (isPostgresUrl(target)) return std::make_unique<PostgresDatabase>(target);
  return std::make_unique<SqliteDatabase>(target);
}

}  // namespace pitwall::storage
