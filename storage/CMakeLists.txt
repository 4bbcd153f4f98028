# Storage: one interface (database.hpp), two engines (SQLite file, PostgreSQL server), schema,
# migrations, stores. Knows nothing of HTTP.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
find_package(OpenSSL REQUIRED)
add_library(pitwall_storage STATIC
  write_transaction.cpp
  sqlite_database.cpp
  postgres_placeholders.cpp
  postgres_database.cpp
  postgres_listener.cpp
  open_database.cpp
  sqlite_migrations.cpp
  postgres_migrations.cpp
  migrations.cpp
  content_hash.cpp
  track_store.cpp
  vehicle_store.cpp
  log_store.cpp
  job_store.cpp
  progress_writer.cpp
  sweep_point_store.cpp
  deployment_store.cpp
  regress_store.cpp
  client_usage.cpp
  utf8_prefix.cpp
)
target_include_directories(pitwall_storage PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_storage PUBLIC PkgConfig::SQLITE3 PRIVATE PkgConfig::LIBPQ
  OpenSSL::Crypto)
