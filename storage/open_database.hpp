#pragma once

#include <memory>
#include <string>

#include "storage/database.hpp"

namespace pitwall::storage {

// postgresql://… or postgres://… selects PostgreSQL; anything else is an SQLite file path.
bool isPostgresUrl(const std::string& target);

// The URL with its password replaced by ***, for logs and messages; a path as it is.
std::string withoutPassword(const std::string& target);

// A new connection to `target` (see isPostgresUrl).
std::unique_ptr<Database> openDatabase(const std::string& target);

}  // namespace pitwall::storage
