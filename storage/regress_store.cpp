#include "storage/regress_store.hpp"

#include "storage/records.hpp"

namespace pitwall::storage {

RegressRun RegressStore::insert(const RegressRun& run) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("INSERT INTO regress_runs (suite, solver_version, passed, results, created_at) "
                  "VALUES (?, ?, ?, ?, ") +
      db_.nowSql() + ") RETURNING id, created_at");
  st.bind(1, run.suite).bind(2, run.solver_version).bind(3, run.passed ? 1 : 0);
  st.bind(4, run.results);
  st.step();
  RegressRun stored = run;
  stored.id = st.columnInt(0);
  stored.created_at = st.columnText(1);
  st.run();
  tx.commit();
  return stored;
}

std::vector<RegressRun> RegressStore::list(const std::string& suite, int limit) {
  Statement st = db_.prepare(
      "SELECT id, suite, solver_version, passed, results, created_at FROM regress_runs "
      "WHERE suite = ? ORDER BY id DESC LIMIT ?");
  st.bind(1, suite).bind(2, limit);
  std::vector<RegressRun> out;
  while (st.step()) {
    out.push_back({st.columnInt(0), st.columnText(1), st.columnText(2), st.columnInt(3) != 0,
                   st.columnText(4), st.columnText(5)});
  }
  return out;
}

}  // namespace pitwall::storage
