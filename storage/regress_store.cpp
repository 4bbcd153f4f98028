#include "storage/regress_store.hpp"

#include "storage/records.hpp"

namespace pitwall::storage {

RegressRun RegressStore::insert(const RegressRun& run) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("INSERT INTO regress_runs (suite, solver_version, passed, results, client, "
                  "stored_bytes, created_at) VALUES (?, ?, ?, ?, ?, ?, ") +
      db_.nowSql() + ") RETURNING id, created_at");
  RegressRun stored = run;
  stored.stored_bytes =
      static_cast<std::int64_t>(run.results.size() + run.suite.size() + run.solver_version.size());
  st.bind(1, run.suite).bind(2, run.solver_version).bind(3, run.passed ? 1 : 0);
  st.bind(4, run.results).bind(5, run.client).bind(6, stored.stored_bytes);
  st.step();
  stored.id = st.columnInt(0);
  stored.created_at = st.columnText(1);
  st.run();
  tx.commit();
  return stored;
}

RegressPage RegressStore::listPage(const std::string& suite, std::optional<std::int64_t> before_id,
                                   int limit, std::int64_t max_page_bytes) {
  // The rows without their results first: sizes decide which results are read.
  Statement st = db_.prepare(
      "SELECT id, suite, solver_version, passed, created_at, client, stored_bytes FROM "
      "regress_runs WHERE suite = ?1 AND (?2 IS NULL OR id < ?2) ORDER BY id DESC LIMIT ?3");
  st.bind(1, suite).bind(2, before_id).bind(3, limit);
  RegressPage page;
  std::vector<RegressRun>& out = page.runs;
  while (st.step()) {
    RegressRun r;
    r.id = st.columnInt(0);
    r.suite = st.columnText(1);
    r.solver_version = st.columnText(2);
    r.passed = st.columnInt(3) != 0;
    r.created_at = st.columnText(4);
    r.client = st.columnText(5);
    r.stored_bytes = st.columnInt(6);
    out.push_back(std::move(r));
  }
  page.more = static_cast<int>(out.size()) == limit;
  std::int64_t page_bytes = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    RegressRun& r = out[i];
    if (r.stored_bytes > max_page_bytes) {
      r.results_omitted = true;
      continue;
    }
    if (page_bytes + r.stored_bytes > max_page_bytes) {
      out.resize(i);  // the next page starts here
      page.more = true;
      break;
    }
    Statement results = db_.prepare("SELECT results FROM regress_runs WHERE id = ?");
    results.bind(1, r.id);
    if (results.step()) r.results = results.columnText(0);
    page_bytes += r.stored_bytes;
  }
  return page;
}

}  // namespace pitwall::storage
