#include "protocol/sqlite.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <vector>

namespace aerie::sqlite {
namespace {

namespace fs = std::filesystem;

class SqliteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sqlite_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(SqliteTest, PreparedStatementsReboundPerRow) {
  Database db(dir_ / "t.db", OpenMode::kReadWriteCreate, "test database");
  db.exec("CREATE TABLE t(id INTEGER PRIMARY KEY, name TEXT, data BLOB, n INTEGER);");
  Statement insert = db.prepare("INSERT INTO t(name, data, n) VALUES (?1, ?2, ?3)");
  const std::vector<std::uint8_t> blob{1, 2, 0, 4};
  for (int i = 0; i < 3; ++i) {
    const std::string name = "row" + std::to_string(i);
    insert.bind_static(1, name).bind_blob_static(2, blob);
    if (i == 1) {
      insert.bind_null(3);
    } else {
      insert.bind(3, std::int64_t{10} * i);
    }
    insert.run();
    EXPECT_EQ(db.last_insert_rowid(), i + 1);
    EXPECT_EQ(db.changes(), 1);
  }
  Statement q = db.prepare("SELECT name, data, n FROM t WHERE id >= ?1 ORDER BY id");
  q.bind(1, std::int64_t{2});
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_text(0), "row1");
  EXPECT_EQ(std::vector<std::uint8_t>(q.column_blob(1).begin(), q.column_blob(1).end()), blob);
  EXPECT_TRUE(q.is_null(2));
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_int64(2), 20);
  EXPECT_FALSE(q.step());
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t"), 3);
}

TEST_F(SqliteTest, PragmasReadBack) {
  Database db(dir_ / "wal.db", OpenMode::kReadWriteCreate, "test database");
  EXPECT_EQ(db.query_text("PRAGMA journal_mode=WAL"), "wal");
  db.exec("PRAGMA synchronous=NORMAL");
  EXPECT_EQ(db.query_int("PRAGMA synchronous"), 1);
}

TEST_F(SqliteTest, TransactionsRollBackUnlessCommitted) {
  Database db(dir_ / "tx.db", OpenMode::kReadWriteCreate, "test database");
  db.exec("CREATE TABLE t(x)");
  {
    Transaction t(db);
    db.prepare("INSERT INTO t VALUES (?1)").bind(1, std::int64_t{1}).run();
  }
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t"), 0);
  {
    Transaction t(db);
    db.prepare("INSERT INTO t VALUES (?1)").bind(1, std::int64_t{1}).run();
    t.commit();
  }
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t"), 1);
}

TEST_F(SqliteTest, ErrorsNameTheFileAndTheStatement) {
  const fs::path missing = dir_ / "no" / "such" / "dir.db";
  std::string e = error_of([&] { Database(missing, OpenMode::kReadWriteCreate, "test database"); });
  EXPECT_NE(e.find("test database '" + missing.string() + "': cannot open"), std::string::npos)
      << e;

  const fs::path text = dir_ / "text.db";
  std::ofstream(text) << "this is not an SQLite database, just some text that is long enough";
  Database bad(text, OpenMode::kReadWrite, "test database");
  e = error_of([&] { bad.query_int("SELECT count(*) FROM sqlite_master"); });
  EXPECT_NE(e.find(text.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not a database"), std::string::npos) << e;

  Database db(dir_ / "e.db", OpenMode::kReadWriteCreate, "test database");
  db.exec("CREATE TABLE t(x UNIQUE)");
  Statement s = db.prepare("INSERT INTO t VALUES (?1)");
  s.bind(1, std::int64_t{1}).run();
  e = error_of([&] { s.bind(1, std::int64_t{1}).run(); });
  EXPECT_NE(e.find("INSERT INTO t VALUES (?1)"), std::string::npos) << e;
  EXPECT_NE(e.find("UNIQUE"), std::string::npos) << e;
  s.bind(1, std::int64_t{2}).run();  // usable again after the error
  e = error_of([&] { db.prepare("SELECT nope FROM t"); });
  EXPECT_NE(e.find("no such column"), std::string::npos) << e;
}

TEST_F(SqliteTest, BusyIsReportedAfterTheTimeout) {
  const fs::path f = dir_ / "busy.db";
  Database a(f, OpenMode::kReadWriteCreate, "test database");
  a.exec("CREATE TABLE t(x)");
  Database b(f, OpenMode::kReadWrite, "test database");
  b.busy_timeout(std::chrono::milliseconds(50));
  Transaction t(a);
  try {
    Transaction u(b);
    FAIL() << "the second writer got the lock";
  } catch (const Error& e) {
    EXPECT_TRUE(e.busy()) << e.what();
  }
}

TEST_F(SqliteTest, WalHookAndCheckpoint) {
  const fs::path f = dir_ / "hook.db";
  Database db(f, OpenMode::kReadWriteCreate, "test database");
  ASSERT_EQ(db.query_text("PRAGMA journal_mode=WAL"), "wal");
  db.exec("PRAGMA wal_autocheckpoint=0");
  int last_pages = 0, calls = 0;
  db.on_wal_commit([&](int pages) {
    last_pages = pages;
    ++calls;
  });
  db.exec("CREATE TABLE t(x)");
  db.prepare("INSERT INTO t VALUES (?1)").bind(1, std::int64_t{7}).run();
  EXPECT_EQ(calls, 2);
  EXPECT_GT(last_pages, 0);
  Database other(f, OpenMode::kReadWrite, "test database");
  EXPECT_TRUE(other.checkpoint_passive());
}

}  // namespace
}  // namespace aerie::sqlite
