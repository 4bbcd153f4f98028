#include <fstream>

#include <gtest/gtest.h>

#include "storage/migrations.hpp"
#include "storage/sqlite_database.hpp"
#include "tests/service/temp_dir.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::TempDir;

TEST(Database, OpensInWalModeWithForeignKeys) {
  TempDir dir;
  SqliteDatabase db(dir.file("a.db"));
  Statement mode = db.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.columnText(0), "wal");
  Statement fk = db.prepare("PRAGMA foreign_keys");
  ASSERT_TRUE(fk.step());
  EXPECT_EQ(fk.columnInt(0), 1);
}

TEST(Database, OpenFailureNamesThePath) {
  try {
    SqliteDatabase db("/nonexistent-dir/for/sure/x.db");
    FAIL() << "opened";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/for/sure/x.db"), std::string::npos);
  }
}

TEST(Database, GarbageFileIsRefusedNotOverwritten) {
  TempDir dir;
  const std::string path = dir.file("junk.db");
  const std::string junk(4096, 'x');
  std::ofstream(path, std::ios::binary) << junk;
  EXPECT_THROW(
      {
        SqliteDatabase db(path);
        migrate(db);
      },
      StorageError);
  std::ifstream in(path, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(after, junk);
}

TEST(Database, BadSqlNamesTheStatement) {
  TempDir dir;
  SqliteDatabase db(dir.file("a.db"));
  try {
    db.prepare("SELEC nonsense");
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("SELEC nonsense"), std::string::npos);
  }
}

TEST(Migrations, SqliteKeepsTheVersionInUserVersion) {
  TempDir dir;
  SqliteDatabase db(dir.file("a.db"));
  migrate(db);
  Statement v = db.prepare("PRAGMA user_version");
  ASSERT_TRUE(v.step());
  EXPECT_EQ(v.columnInt(0), latestSchemaVersion());
}

}  // namespace
}  // namespace pitwall::storage
