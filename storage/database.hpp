#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace pitwall::storage {

// What went wrong, independent of the engine, so callers decide the same way on both backends.
enum class Failure {
  Other,
  Busy,        // a lock held too long (SQLite BUSY/LOCKED, PostgreSQL lock/serialisation): retry
  Constraint,  // a foreign key, unique or check constraint refused the write
  Unavailable  // the database server cannot be reached (connection lost, shutting down)
};

// Any storage failure. `code` is the engine's own (SQLite's extended result code, 0 for
// PostgreSQL, whose SQLSTATE is in the message); the message names the statement.
class StorageError : public std::runtime_error {
 public:
  StorageError(Failure failure, const std::string& message, int code = 0)
      : std::runtime_error(message), failure_(failure), code_(code) {}
  Failure failure() const noexcept { return failure_; }
  int code() const noexcept { return code_; }
  bool isBusy() const noexcept { return failure_ == Failure::Busy; }
  bool isConstraint() const noexcept { return failure_ == Failure::Constraint; }
  bool isUnavailable() const noexcept { return failure_ == Failure::Unavailable; }

 private:
  Failure failure_;
  int code_;
};

enum class Dialect { Sqlite, Postgres };

// What a NULL parameter stands for: PostgreSQL must know a parameter's type where the SQL alone
// does not say (`?1 IS NULL OR id < ?1`); SQLite ignores it.
enum class NullOf { Unknown, Int, Double, Text };

// One prepared statement of one engine. Bind indices are 1-based, column indices 0-based.
class StatementBackend {
 public:
  virtual ~StatementBackend() = default;
  virtual void bindInt(int index, std::int64_t value) = 0;
  virtual void bindDouble(int index, double value) = 0;
  virtual void bindText(int index, std::string_view text) = 0;
  virtual void bindBlob(int index, std::string_view bytes) = 0;
  virtual void bindNull(int index, NullOf type) = 0;
  virtual bool step() = 0;
  virtual void reset() = 0;
  virtual bool isNull(int column) const = 0;
  virtual std::int64_t columnInt(int column) const = 0;
  virtual double columnDouble(int column) const = 0;
  // Text and blob columns alike, byte for byte.
  virtual std::string columnText(int column) const = 0;
};

// A prepared statement (RAII), the same for both engines. SQL uses `?` or `?N` placeholders.
class Statement {
 public:
  explicit Statement(std::unique_ptr<StatementBackend> backend) : backend_(std::move(backend)) {}

  Statement& bind(int index, std::int64_t value) {
    backend_->bindInt(index, value);
    return *this;
  }
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value) {
    backend_->bindDouble(index, value);
    return *this;
  }
  Statement& bind(int index, std::string_view text) {
    backend_->bindText(index, text);
    return *this;
  }
  Statement& bind(int index, const std::string& text) {
    return bind(index, std::string_view(text));
  }
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bindBlob(int index, std::string_view bytes) {
    backend_->bindBlob(index, bytes);
    return *this;
  }
  Statement& bindNull(int index, NullOf type = NullOf::Unknown) {
    backend_->bindNull(index, type);
    return *this;
  }
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    if (value) return bind(index, *value);
    if constexpr (std::is_integral_v<T>) return bindNull(index, NullOf::Int);
    if constexpr (std::is_floating_point_v<T>) return bindNull(index, NullOf::Double);
    return bindNull(index, NullOf::Text);
  }

  // True while a row is available; false when done. Throws StorageError on failure.
  bool step() { return backend_->step(); }
  // Steps to completion, for statements that return no rows.
  void run() {
    while (step()) {
    }
  }
  void reset() { backend_->reset(); }

  bool isNull(int column) const { return backend_->isNull(column); }
  std::int64_t columnInt(int column) const { return backend_->columnInt(column); }
  double columnDouble(int column) const { return backend_->columnDouble(column); }
  std::string columnText(int column) const { return backend_->columnText(column); }
  std::optional<std::string> columnOptionalText(int column) const {
    if (isNull(column)) return std::nullopt;
    return columnText(column);
  }
  std::optional<std::int64_t> columnOptionalInt(int column) const {
    if (isNull(column)) return std::nullopt;
    return columnInt(column);
  }
  std::optional<double> columnOptionalDouble(int column) const {
    if (isNull(column)) return std::nullopt;
    return columnDouble(column);
  }

 private:
  std::unique_ptr<StatementBackend> backend_;
};

// One connection to the store (SQLite file or PostgreSQL server). Use one per thread: a shared
// connection would mix transactions of different requests. The stores write SQL both engines
// accept and ask the connection for the few fragments that differ.
class Database {
 public:
  virtual ~Database() = default;
  Database() = default;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  virtual Dialect dialect() const = 0;
  virtual void execute(std::string_view sql) = 0;  // one or more statements without parameters
  virtual Statement prepare(std::string_view sql) = 0;
  // Rows inserted, updated or deleted by the last statement that ran to completion.
  virtual int changes() const = 0;
  // Where the data is, for messages: the file, or the server without its password.
  virtual const std::string& path() const = 0;

  // A write transaction that holds off other writers of the rows it touches.
  virtual void beginWrite() = 0;
  // Inside a write transaction: waits until no other connection migrates the schema.
  virtual void lockSchema() = 0;
  // Inside a write transaction: waits until no other transaction holds a lock of this name, and
  // holds it until this one ends, so a count and the write it allows are one step
  // (PostgreSQL: an advisory transaction lock; SQLite's write transaction already is one).
  virtual void lockName(const std::string& name) = 0;
  virtual int schemaVersion() = 0;
  virtual void setSchemaVersion(int version) = 0;

  // SQL fragments: the current time as ISO 8601 UTC with milliseconds; the suffix of a SELECT
  // that locks its rows for this transaction; the same skipping rows others hold.
  virtual const char* nowSql() const = 0;
  virtual const char* lockRowsSql() const = 0;
  virtual const char* lockRowsSkipLockedSql() const = 0;
  // Milliseconds since 1970 now, as an integer: lease deadlines compare as numbers.
  virtual const char* epochMsSql() const = 0;
  // Seconds between two ISO 8601 timestamp columns.
  virtual std::string secondsBetweenSql(const std::string& from, const std::string& to) const = 0;
};

// BEGIN ... COMMIT; rolls back in the destructor unless committed, so an exception anywhere
// inside leaves nothing half-written.
class WriteTransaction {
 public:
  explicit WriteTransaction(Database& db);
  ~WriteTransaction();
  WriteTransaction(const WriteTransaction&) = delete;
  WriteTransaction& operator=(const WriteTransaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace pitwall::storage
