#pragma once

#include <vector>

namespace pitwall::storage {

// The schema steps of each engine, append only: a released migration is never edited, a change
// is a new entry in both lists, so schema version N means the same tables on either engine.
const std::vector<const char*>& sqliteMigrations();
const std::vector<const char*>& postgresMigrations();

}  // namespace pitwall::storage
