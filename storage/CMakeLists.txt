# SQLite storage: schema, migrations, stores. Knows nothing of HTTP.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(OpenSSL REQUIRED)
add_library(pitwall_storage STATIC
  sqlite_database.cpp
  migrations.cpp
  content_hash.cpp
  track_store.cpp
  vehicle_store.cpp
  job_store.cpp
  progress_writer.cpp
  deployment_store.cpp
  regress_store.cpp
)
target_include_directories(pitwall_storage PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_storage PUBLIC PkgConfig::SQLITE3 PRIVATE OpenSSL::Crypto)
