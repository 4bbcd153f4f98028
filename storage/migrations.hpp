#pragma once

#include "storage/sqlite_database.hpp"

namespace pitwall::storage {

// The schema version this build writes (PRAGMA user_version).
int latestSchemaVersion();

// Applies every migration above the database's user_version, each in its own write
// transaction, so a crash mid-upgrade leaves the last complete version. Refuses a database
// written by a newer build (StorageError) instead of guessing at its schema.
void migrate(Database& db);

}  // namespace pitwall::storage
