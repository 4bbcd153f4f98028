#include "storage/postgres_database.hpp"

#include <libpq-fe.h>

#include <poll.h>

#include <charconv>
#include <cstdlib>
#include <cstring>

#include "storage/open_database.hpp"
#include "storage/postgres_placeholders.hpp"

namespace pitwall::storage {

namespace {

// Type OIDs of the parameters we send (pg_type.h is a server header, not in libpq-dev).
constexpr Oid kInt8 = 20;
constexpr Oid kText = 25;
constexpr Oid kFloat8 = 701;
constexpr Oid kBytea = 17;

Failure failureOf(const char* sqlstate) {
  if (!sqlstate) return Failure::Unavailable;  // no answer from the server at all
  const std::string state(sqlstate);
  if (state == "40001" || state == "40P01" || state == "55P03") return Failure::Busy;
  if (state.rfind("23", 0) == 0) return Failure::Constraint;
  if (state.rfind("08", 0) == 0 || state == "57P01" || state == "57P02" || state == "57P03") {
    return Failure::Unavailable;
  }
  return Failure::Other;
}

struct PgFree {
  void operator()(unsigned char* p) const { PQfreemem(p); }
};

class PostgresStatement : public StatementBackend {
 public:
  PostgresStatement(PostgresDatabase& db, std::string_view sql)
      : db_(db), sql_(toPostgresPlaceholders(sql)) {}

  void bindInt(int index, std::int64_t value) override {
    set(index, std::to_string(value), kInt8, 0);
  }
  void bindDouble(int index, double value) override {
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    set(index, std::string(buffer, ec == std::errc() ? end : buffer), kFloat8, 0);
  }
  void bindText(int index, std::string_view text) override {
    set(index, std::string(text), kText, 0);
  }
  void bindBlob(int index, std::string_view bytes) override {
    set(index, std::string(bytes), kBytea, 1);
  }
  void bindNull(int index, NullOf type) override {
    grow(index);
    params_[index - 1].reset();
    types_[index - 1] = type == NullOf::Int      ? kInt8
                        : type == NullOf::Double ? kFloat8
                        : type == NullOf::Text   ? kText
                                                 : 0;  // the server infers it from the SQL
  }

  bool step() override {
    if (!result_) {
      std::vector<const char*> values(params_.size());
      std::vector<int> lengths(params_.size());
      for (std::size_t i = 0; i < params_.size(); ++i) {
        values[i] = params_[i] ? params_[i]->data() : nullptr;
        lengths[i] = params_[i] ? static_cast<int>(params_[i]->size()) : 0;
      }
      result_ = db_.run(sql_, types_, values, lengths, formats_);
      row_ = -1;
    }
    ++row_;
    return row_ < PQntuples(result_.get());
  }
  void reset() override {
    result_.reset();
    params_.clear();
    types_.clear();
    formats_.clear();
  }
  bool isNull(int column) const override { return PQgetisnull(result_.get(), row_, column) != 0; }
  std::int64_t columnInt(int column) const override {
    return std::strtoll(PQgetvalue(result_.get(), row_, column), nullptr, 10);
  }
  double columnDouble(int column) const override {
    return std::strtod(PQgetvalue(result_.get(), row_, column), nullptr);
  }
  std::string columnText(int column) const override {
    const char* value = PQgetvalue(result_.get(), row_, column);
    if (PQftype(result_.get(), column) != kBytea) {
      return std::string(value, static_cast<std::size_t>(PQgetlength(result_.get(), row_, column)));
    }
    std::size_t size = 0;
    const std::unique_ptr<unsigned char, PgFree> bytes(
        PQunescapeBytea(reinterpret_cast<const unsigned char*>(value), &size));
    if (!bytes) throw StorageError(Failure::Other, "postgres: cannot decode bytea in " + sql_);
    return std::string(reinterpret_cast<const char*>(bytes.get()), size);
  }

 private:
  void grow(int index) {
    const auto n = static_cast<std::size_t>(index);
    if (params_.size() < n) {
      params_.resize(n);
      types_.resize(n, 0);
      formats_.resize(n, 0);
    }
  }
  void set(int index, std::string value, Oid type, int format) {
    grow(index);
    params_[index - 1] = std::move(value);
    types_[index - 1] = type;
    formats_[index - 1] = format;
  }

  PostgresDatabase& db_;
  std::string sql_;
  std::vector<std::optional<std::string>> params_;
  std::vector<Oid> types_;
  std::vector<int> formats_;
  PgResult result_;
  int row_ = -1;
};

void ignoreNotice(void*, const char*) {}

}  // namespace

void PgResultFree::operator()(pg_result* result) const {
  PQclear(result);
}

void PostgresDatabase::ConnFree::operator()(pg_conn* conn) const {
  PQfinish(conn);
}

PostgresDatabase::PostgresDatabase(const std::string& url, int lock_timeout_ms)
    : display_(withoutPassword(url)), lock_timeout_ms_(lock_timeout_ms) {
  // The URL comes last so that its own connect_timeout wins over ours.
  const char* keys[] = {"connect_timeout", "application_name", "dbname", nullptr};
  const char* values[] = {"5", "pitwall", url.c_str(), nullptr};
  conn_.reset(PQconnectdbParams(keys, values, 1));
  if (!conn_) throw StorageError(Failure::Other, "postgres: out of memory connecting");
  if (PQstatus(conn_.get()) != CONNECTION_OK) {
    throw StorageError(Failure::Unavailable, "postgres: cannot connect to " + display_ + ": " +
                                                 PQerrorMessage(conn_.get()));
  }
  configureSession();
}

void PostgresDatabase::configureSession() {
  PQsetNoticeProcessor(conn_.get(), &ignoreNotice, nullptr);
  execute("SET lock_timeout = " + std::to_string(lock_timeout_ms_));
}

PostgresDatabase::~PostgresDatabase() = default;

// An idle connection has nothing to read unless the server sent something on its own: a notice,
// or, when it shut down or restarted, its FATAL message and then the end of the stream. libpq
// only notices the second on the next query, which would then fail although the server is
// back. So read what is waiting (the socket is non-blocking; this never waits) until the
// stream is empty or ended, and the status says which.
void PostgresDatabase::readWhatTheServerSentWhileIdle() {
  for (int reads = 0; reads < 8 && PQstatus(conn_.get()) == CONNECTION_OK; ++reads) {
    pollfd fd{PQsocket(conn_.get()), POLLIN, 0};
    if (fd.fd < 0 || ::poll(&fd, 1, 0) <= 0) return;
    if (PQconsumeInput(conn_.get()) == 0) return;  // the stream ended: the status is now bad
  }
}

void PostgresDatabase::ensureConnected() {
  if (!in_transaction_) readWhatTheServerSentWhileIdle();
  if (PQstatus(conn_.get()) == CONNECTION_OK) return;
  // A transaction open when the connection broke is gone with it (the server rolled it back):
  // its remaining statements must fail, not run on a new connection outside any transaction.
  if (in_transaction_) {
    throw StorageError(Failure::Unavailable,
                       "postgres: connection to " + display_ + " lost inside a transaction");
  }
  PQreset(conn_.get());
  if (PQstatus(conn_.get()) != CONNECTION_OK) {
    throw StorageError(Failure::Unavailable,
                       "postgres: cannot reach " + display_ + ": " + PQerrorMessage(conn_.get()));
  }
  configureSession();  // a new session: SET values are gone
}

PgResult PostgresDatabase::check(PgResult result, const std::string& sql) {
  const ExecStatusType status = result ? PQresultStatus(result.get()) : PGRES_FATAL_ERROR;
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) {
    changes_ = std::atoi(PQcmdTuples(result.get()));
    return result;
  }
  const char* sqlstate = result ? PQresultErrorField(result.get(), PG_DIAG_SQLSTATE) : nullptr;
  Failure failure = failureOf(sqlstate);
  if (PQstatus(conn_.get()) != CONNECTION_OK) failure = Failure::Unavailable;
  // The primary message only: the DETAIL of a constraint error quotes the row's values (an
  // Idempotency-Key, say), which must not reach the log.
  const char* primary =
      result ? PQresultErrorField(result.get(), PG_DIAG_MESSAGE_PRIMARY) : nullptr;
  std::string message = primary ? primary : PQerrorMessage(conn_.get());
  while (!message.empty() && message.back() == '\n') message.pop_back();
  throw StorageError(failure, "postgres: " + message + " [" + (sqlstate ? sqlstate : "no state") +
                                  "] in: " + sql.substr(0, 120));
}

void PostgresDatabase::execute(std::string_view sql) {
  const std::string text(sql);
  const bool ends_transaction = text == "COMMIT" || text == "ROLLBACK";
  if (text == "ROLLBACK" && PQstatus(conn_.get()) != CONNECTION_OK) {
    in_transaction_ = false;  // nothing to roll back: the server did it when the link broke
    return;
  }
  ensureConnected();
  if (ends_transaction) in_transaction_ = false;
  check(PgResult(PQexec(conn_.get(), text.c_str())), text);
}

Statement PostgresDatabase::prepare(std::string_view sql) {
  return Statement(std::make_unique<PostgresStatement>(*this, sql));
}

PgResult PostgresDatabase::run(const std::string& sql, const std::vector<unsigned int>& types,
                               const std::vector<const char*>& values,
                               const std::vector<int>& lengths, const std::vector<int>& formats) {
  ensureConnected();
  return check(
      PgResult(PQexecParams(conn_.get(), sql.c_str(), static_cast<int>(values.size()), types.data(),
                            values.data(), lengths.data(), formats.data(), 0)),
      sql);
}

void PostgresDatabase::beginWrite() {
  execute("BEGIN");
  in_transaction_ = true;
}

void PostgresDatabase::lockSchema() {
  // Nodes starting together must not run the same migration twice; any fixed key will do.
  execute("SELECT pg_advisory_xact_lock(7101965)");
}

void PostgresDatabase::lockName(const std::string& name) {
  // The two-key form: its keys never meet the schema lock's single key.
  Statement st = prepare("SELECT pg_advisory_xact_lock(28, hashtext(?))");
  st.bind(1, name);
  st.run();
}

int PostgresDatabase::schemaVersion() {
  Statement exists = prepare("SELECT to_regclass('pitwall_schema') IS NOT NULL");
  exists.step();
  if (exists.columnText(0) != "t") return 0;
  Statement st = prepare("SELECT coalesce(max(version), 0) FROM pitwall_schema");
  st.step();
  return static_cast<int>(st.columnInt(0));
}

void PostgresDatabase::setSchemaVersion(int version) {
  execute(
      "CREATE TABLE IF NOT EXISTS pitwall_schema (version INTEGER NOT NULL); DELETE FROM "
      "pitwall_schema; INSERT INTO pitwall_schema VALUES (" +
      std::to_string(version) + ")");
}

const char* PostgresDatabase::nowSql() const {
  return "to_char(clock_timestamp() AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')";
}

const char* PostgresDatabase::epochMsSql() const {
  return "CAST(EXTRACT(EPOCH FROM clock_timestamp()) * 1000 AS BIGINT)";
}

std::string PostgresDatabase::secondsBetweenSql(const std::string& from,
                                                const std::string& to) const {
  return "EXTRACT(EPOCH FROM (CAST(" + to + " AS timestamptz) - CAST(" + from +
         " AS timestamptz)))";
}

}  // namespace pitwall::storage
