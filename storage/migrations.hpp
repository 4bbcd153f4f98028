#pragma once

#include "storage/database.hpp"

namespace pitwall::storage {

// The schema version this build writes (SQLite: PRAGMA user_version; PostgreSQL: the
// pitwall_schema table). Both engines have the same number of migrations.
int latestSchemaVersion();

// Applies every migration above the database's version, each in its own write transaction, so
// a crash mid-upgrade leaves the last complete version (PostgreSQL and SQLite both have
// transactional DDL). Nodes starting together take turns. Refuses a database written by a newer
// build (StorageError) instead of guessing at its schema.
void migrate(Database& db);

}  // namespace pitwall::storage
