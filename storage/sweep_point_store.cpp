#include "storage/sweep_point_store.hpp"

#include "storage/job_store.hpp"

namespace pitwall::storage {

namespace {

constexpr const char* kPointColumns =
    "sweep_job_id, point, part_job_id, state, lap_time_s, summary";

SweepPointRecord readPoint(const Statement& st) {
  SweepPointRecord p;
  p.sweep_job_id = st.columnInt(0);
  p.point = static_cast<int>(st.columnInt(1));
  p.part_job_id = st.columnInt(2);
  p.state = st.columnText(3);
  p.lap_time_s = st.columnOptionalDouble(4);
  p.summary = st.columnText(5);
  return p;
}

}  // namespace

bool SweepPointStore::store(const SweepPointRecord& point, int part_attempt,
                            const std::string& race_line, int total) {
  WriteTransaction tx(db_);
  {
    // Locks the part's row (PostgreSQL) so a requeue cannot pass between the check and the write.
    Statement st = db_.prepare(std::string("SELECT id FROM jobs WHERE id = ? AND state = "
                                           "'running' AND attempts = ?") +
                               db_.lockRowsSql());
    st.bind(1, point.part_job_id).bind(2, part_attempt);
    if (!st.step()) return false;
  }
  Statement ins = db_.prepare(
      "INSERT INTO sweep_points (sweep_job_id, point, part_job_id, state, lap_time_s, summary, "
      "race_line) VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (sweep_job_id, point) DO UPDATE SET "
      "part_job_id = excluded.part_job_id, state = excluded.state, lap_time_s = "
      "excluded.lap_time_s, summary = excluded.summary, race_line = excluded.race_line");
  ins.bind(1, point.sweep_job_id).bind(2, point.point).bind(3, point.part_job_id);
  ins.bind(4, point.state).bind(5, point.lap_time_s).bind(6, point.summary);
  if (race_line.empty()) {
    ins.bindNull(7, NullOf::Text);
  } else {
    ins.bind(7, race_line);
  }
  ins.run();
  Statement count = db_.prepare("SELECT count(*) FROM sweep_points WHERE sweep_job_id = ?");
  count.bind(1, point.sweep_job_id);
  count.step();
  const std::int64_t stored = count.columnInt(0);
  count.reset();
  const double progress = total > 0 ? static_cast<double>(stored) / total : 1.0;
  Statement sweep =
      db_.prepare("UPDATE jobs SET progress = ? WHERE id = ? AND state IN ('queued', 'running')");
  sweep.bind(1, progress).bind(2, point.sweep_job_id);
  sweep.run();
  if (db_.changes() > 0) {
    // The point's summary is the event: a watcher plots it without asking for the table.
    JobStore(db_).appendEvent(
        point.sweep_job_id, "point",
        "{\"point\":" + std::to_string(point.point) + ",\"stored\":" + std::to_string(stored) +
            ",\"total\":" + std::to_string(total) + ",\"progress\":" + std::to_string(progress) +
            ",\"summary\":" + point.summary + "}");
  }
  tx.commit();
  return true;
}

std::vector<SweepPointRecord> SweepPointStore::list(std::int64_t sweep_job_id) {
  Statement st = db_.prepare(std::string("SELECT ") + kPointColumns +
                             " FROM sweep_points WHERE sweep_job_id = ? ORDER BY point");
  st.bind(1, sweep_job_id);
  std::vector<SweepPointRecord> out;
  while (st.step()) out.push_back(readPoint(st));
  return out;
}

std::optional<SweepPointRecord> SweepPointStore::find(std::int64_t sweep_job_id, int point) {
  Statement st = db_.prepare(std::string("SELECT ") + kPointColumns +
                             " FROM sweep_points WHERE sweep_job_id = ? AND point = ?");
  st.bind(1, sweep_job_id).bind(2, point);
  if (!st.step()) return std::nullopt;
  return readPoint(st);
}

std::optional<std::string> SweepPointStore::raceLine(std::int64_t sweep_job_id, int point) {
  Statement st =
      db_.prepare("SELECT race_line FROM sweep_points WHERE sweep_job_id = ? AND point = ?");
  st.bind(1, sweep_job_id).bind(2, point);
  if (!st.step()) return std::nullopt;
  return st.columnOptionalText(0);
}

}  // namespace pitwall::storage
