#include "storage/migrations.hpp"

#include <string>

#include "storage/migration_list.hpp"

namespace pitwall::storage {

namespace {

const std::vector<const char*>& migrationsFor(Dialect dialect) {
  return dialect == Dialect::Postgres ? postgresMigrations() : sqliteMigrations();
}

}  // namespace

int latestSchemaVersion() {
  return static_cast<int>(sqliteMigrations().size());
}

void migrate(Database& db) {
  const std::vector<const char*>& steps = migrationsFor(db.dialect());
  const int latest = static_cast<int>(steps.size());
  for (;;) {
    WriteTransaction tx(db);
    db.lockSchema();
    const int version = db.schemaVersion();
    if (version > latest) {
      throw StorageError(Failure::Other, "database " + db.path() + " has schema version " +
                                             std::to_string(version) +
                                             ", newer than this build's " + std::to_string(latest) +
                                             "; upgrade pitwall-server");
    }
    if (version == latest) return;
    db.execute(steps[static_cast<std::size_t>(version)]);
    db.setSchemaVersion(version + 1);
    tx.commit();
  }
}

}  // namespace pitwall::storage
