#include <fstream>

#include <gtest/gtest.h>

#include "storage/migrations.hpp"
#include "storage/sqlite_database.hpp"
#include "storage/track_store.hpp"
#include "tests/service/temp_dir.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::TempDir;

TEST(Database, OpensInWalModeWithForeignKeys) {
  TempDir dir;
  Database db(dir.file("a.db"));
  Statement mode = db.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.columnText(0), "wal");
  Statement fk = db.prepare("PRAGMA foreign_keys");
  ASSERT_TRUE(fk.step());
  EXPECT_EQ(fk.columnInt(0), 1);
}

TEST(Database, OpenFailureNamesThePath) {
  try {
    Database db("/nonexistent-dir/for/sure/x.db");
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
        Database db(path);
        migrate(db);
      },
      StorageError);
  std::ifstream in(path, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(after, junk);
}

TEST(Database, BadSqlNamesTheStatement) {
  TempDir dir;
  Database db(dir.file("a.db"));
  try {
    db.prepare("SELEC nonsense");
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("SELEC nonsense"), std::string::npos);
  }
}

TEST(Migrations, FreshDatabaseReachesLatestAndReRunIsANoOp) {
  TempDir dir;
  Database db(dir.file("a.db"));
  migrate(db);
  migrate(db);
  Statement v = db.prepare("PRAGMA user_version");
  ASSERT_TRUE(v.step());
  EXPECT_EQ(v.columnInt(0), latestSchemaVersion());
}

TEST(Migrations, NewerSchemaIsRefused) {
  TempDir dir;
  Database db(dir.file("a.db"));
  migrate(db);
  db.execute("PRAGMA user_version=" + std::to_string(latestSchemaVersion() + 1));
  try {
    migrate(db);
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos);
  }
}

TEST(WriteTransaction, RollsBackWhenNotCommitted) {
  TempDir dir;
  Database db(dir.file("a.db"));
  migrate(db);
  try {
    WriteTransaction tx(db);
    db.execute(
        "INSERT INTO tracks (name, format, filename, source, source_sha256, facts, created_at) "
        "VALUES ('t', 'f', 'x', 'b', 'h', '{}', 'now')");
    throw std::runtime_error("failure between two writes");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(TrackStore(db).list(std::nullopt, 10).empty());
}

TEST(TrackStore, KeepsTheUploadedBytesVerbatim) {
  TempDir dir;
  Database db(dir.file("a.db"));
  migrate(db);
  TrackRecord t;
  t.name = "binary";
  t.format = "tum_csv";
  t.filename = "x.csv";
  t.source = std::string("a\0b\r\n\xff", 6);
  t.source_sha256 = "h";
  t.facts = "{}";
  const TrackRecord stored = TrackStore(db).insert(t);
  EXPECT_EQ(TrackStore(db).find(stored.id)->source, t.source);
  EXPECT_FALSE(TrackStore(db).find(stored.id + 1));
}

TEST(TrackStore, ListPagesNewestFirst) {
  TempDir dir;
  Database db(dir.file("a.db"));
  migrate(db);
  TrackStore store(db);
  for (int i = 0; i < 5; ++i) {
    TrackRecord t;
    t.name = "t" + std::to_string(i);
    t.format = "f";
    t.filename = "x";
    t.source = "s";
    t.source_sha256 = "h";
    t.facts = "{}";
    store.insert(t);
  }
  const auto first = store.list(std::nullopt, 2);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].name, "t4");
  const auto second = store.list(first.back().id, 10);
  ASSERT_EQ(second.size(), 3u);
  EXPECT_EQ(second[0].name, "t2");
  EXPECT_TRUE(second[0].source.empty());  // lists leave the bytes out
}

}  // namespace
}  // namespace pitwall::storage
