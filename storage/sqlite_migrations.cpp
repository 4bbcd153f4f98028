#include "storage/migration_list.hpp"

namespace pitwall::storage {

// Append only: a released migration is never edited, a change is a new entry.
const std::vector<const char*>& sqliteMigrations() {
  static const std::vector<const char*> list = {
      // 1: tracks, vehicles, jobs and their events, results.
      R"sql(
CREATE TABLE tracks (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  format TEXT NOT NULL,
  filename TEXT NOT NULL,
  source BLOB NOT NULL,
  source_sha256 TEXT NOT NULL,
  facts TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE vehicles (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  params TEXT NOT NULL,
  is_default INTEGER NOT NULL DEFAULT 0,
  created_at TEXT NOT NULL
);
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  type TEXT NOT NULL CHECK (type IN ('lto', 'sim')),
  state TEXT NOT NULL CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  track_id INTEGER NOT NULL REFERENCES tracks(id),
  vehicle_id INTEGER NOT NULL REFERENCES vehicles(id),
  lto_job_id INTEGER REFERENCES jobs(id),
  options TEXT NOT NULL,
  idempotency_key TEXT UNIQUE,
  request_sha256 TEXT,
  attempts INTEGER NOT NULL DEFAULT 0,
  max_attempts INTEGER NOT NULL,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  worker_pid INTEGER,
  progress REAL NOT NULL DEFAULT 0,
  error TEXT,
  result TEXT,
  created_at TEXT NOT NULL,
  started_at TEXT,
  finished_at TEXT,
  next_event_seq INTEGER NOT NULL DEFAULT 1
);
CREATE INDEX jobs_by_state ON jobs(state, id);
CREATE INDEX jobs_by_track_vehicle ON jobs(track_id, vehicle_id, id);
CREATE TABLE job_events (
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  seq INTEGER NOT NULL,
  kind TEXT NOT NULL,
  data TEXT NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;
CREATE TABLE job_files (
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  name TEXT NOT NULL,
  content_type TEXT NOT NULL,
  content BLOB NOT NULL,
  sha256 TEXT NOT NULL,
  PRIMARY KEY (job_id, name)
) WITHOUT ROWID;
CREATE TABLE lap_times (
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  lap INTEGER NOT NULL,
  lap_time_s REAL NOT NULL,
  PRIMARY KEY (job_id, lap)
) WITHOUT ROWID;
)sql",
      // 2: race lines pinned as deployed per track and vehicle; append-only, newest wins.
      R"sql(
CREATE TABLE deployments (
  id INTEGER PRIMARY KEY,
  track_id INTEGER NOT NULL REFERENCES tracks(id),
  vehicle_id INTEGER NOT NULL REFERENCES vehicles(id),
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  note TEXT,
  pinned_at TEXT NOT NULL
);
CREATE INDEX deployments_by_track_vehicle ON deployments(track_id, vehicle_id, id);
)sql",
      // 3: nightly regression runs, so each night compares with the nights before.
      R"sql(
CREATE TABLE regress_runs (
  id INTEGER PRIMARY KEY,
  suite TEXT NOT NULL,
  solver_version TEXT NOT NULL,
  passed INTEGER NOT NULL,
  results TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX regress_runs_by_suite ON regress_runs(suite, id);
)sql",
      // 4: the track's drawing (JSON, computed at upload), so GET /v1/tracks/{id} does not
      // rebuild the track; NULL for tracks uploaded before, which are rebuilt on GET.
      R"sql(
ALTER TABLE tracks ADD COLUMN geometry TEXT;
)sql",
      // 5: which node runs (ran) a job, and until when its lease holds (ms since 1970): a
      // running job whose lease passed belongs to a node that died, and any node re-queues it.
      R"sql(
ALTER TABLE jobs ADD COLUMN worker_node TEXT;
ALTER TABLE jobs ADD COLUMN lease_until_ms INTEGER;
)sql",
      // 6: PostgreSQL's notification triggers. One process wakes its own supervisor in memory
      // and SQLite has no notifications, so nothing changes here; the step keeps the versions
      // equal on both engines.
      R"sql(
SELECT 1;
)sql",
      // 7: who uploaded or queued what (the quota key: a token's id, or the client address
      // without tokens), each job's turn in the fair queue (jobs already stored keep their
      // order: their id), how many bytes each upload holds (backfilled here), and the canonical
      // content hash under which an identical track upload finds the stored one (NULL for tracks
      // uploaded before: those are found by the hash of their bytes).
      R"sql(
ALTER TABLE jobs ADD COLUMN client TEXT NOT NULL DEFAULT '';
ALTER TABLE jobs ADD COLUMN turn INTEGER;
UPDATE jobs SET turn = id;
CREATE INDEX jobs_by_turn ON jobs(state, turn, id);
CREATE INDEX jobs_by_client ON jobs(client, state, turn);
ALTER TABLE tracks ADD COLUMN client TEXT NOT NULL DEFAULT '';
ALTER TABLE tracks ADD COLUMN stored_bytes INTEGER NOT NULL DEFAULT 0;
ALTER TABLE tracks ADD COLUMN content_sha256 TEXT;
UPDATE tracks SET stored_bytes = length(CAST(source AS BLOB)) + length(CAST(facts AS BLOB)) +
  COALESCE(length(CAST(geometry AS BLOB)), 0);
CREATE UNIQUE INDEX tracks_by_content ON tracks(content_sha256);
CREATE INDEX tracks_by_source ON tracks(source_sha256);
CREATE INDEX tracks_by_client ON tracks(client);
ALTER TABLE vehicles ADD COLUMN client TEXT NOT NULL DEFAULT '';
ALTER TABLE vehicles ADD COLUMN stored_bytes INTEGER NOT NULL DEFAULT 0;
UPDATE vehicles SET stored_bytes = length(CAST(params AS BLOB));
CREATE INDEX vehicles_by_client ON vehicles(client);
ALTER TABLE regress_runs ADD COLUMN client TEXT NOT NULL DEFAULT '';
ALTER TABLE regress_runs ADD COLUMN stored_bytes INTEGER NOT NULL DEFAULT 0;
UPDATE regress_runs SET stored_bytes = length(CAST(results AS BLOB));
CREATE INDEX regress_runs_by_client ON regress_runs(client);
)sql",
      // 8: parameter sweeps. A sweep job fans out into part jobs (parent_job_id), each a chain
      // of points that any worker claims; every point's result and race line is a row of
      // sweep_points. The type CHECK grows by the two types: SQLite cannot alter a CHECK, and
      // widening one leaves every row valid, so the table's stored SQL is edited in place (the
      // procedure of SQLite's ALTER TABLE documentation, section 7); RESET makes this
      // connection re-read it, the CREATE TABLE below bumps the schema cookie for the others.
      R"sql(
PRAGMA writable_schema=ON;
UPDATE sqlite_schema SET sql = replace(sql, 'CHECK (type IN (''lto'', ''sim''))',
  'CHECK (type IN (''lto'', ''sim'', ''sweep'', ''sweep_part''))')
  WHERE type = 'table' AND name = 'jobs';
PRAGMA writable_schema=RESET;
ALTER TABLE jobs ADD COLUMN parent_job_id INTEGER REFERENCES jobs(id);
CREATE INDEX jobs_by_parent ON jobs(parent_job_id, state, id);
CREATE TABLE sweep_points (
  sweep_job_id INTEGER NOT NULL REFERENCES jobs(id),
  point INTEGER NOT NULL,
  part_job_id INTEGER NOT NULL REFERENCES jobs(id),
  state TEXT NOT NULL CHECK (state IN ('solved', 'failed')),
  lap_time_s REAL,
  summary TEXT NOT NULL,
  race_line TEXT,
  PRIMARY KEY (sweep_job_id, point)
) WITHOUT ROWID;
)sql",
      // 9: identification. A log (a driven lap in the simulator's format, docs/identify.md) is
      // an upload like a track; an identify job reads one (log_id) and stores the car it found
      // as a new vehicle (output_vehicle_id), which names the vehicle it was identified from,
      // the log and the job. The type CHECK widens as in step 8.
      R"sql(
PRAGMA writable_schema=ON;
UPDATE sqlite_schema SET sql = replace(sql,
  'CHECK (type IN (''lto'', ''sim'', ''sweep'', ''sweep_part''))',
  'CHECK (type IN (''lto'', ''sim'', ''sweep'', ''sweep_part'', ''identify''))')
  WHERE type = 'table' AND name = 'jobs';
PRAGMA writable_schema=RESET;
CREATE TABLE logs (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  filename TEXT NOT NULL,
  source BLOB NOT NULL,
  source_sha256 TEXT NOT NULL,
  facts TEXT NOT NULL,
  client TEXT NOT NULL DEFAULT '',
  stored_bytes INTEGER NOT NULL DEFAULT 0,
  created_at TEXT NOT NULL
);
CREATE INDEX logs_by_client ON logs(client);
ALTER TABLE jobs ADD COLUMN log_id INTEGER REFERENCES logs(id);
ALTER TABLE jobs ADD COLUMN output_vehicle_id INTEGER REFERENCES vehicles(id);
ALTER TABLE vehicles ADD COLUMN parent_vehicle_id INTEGER REFERENCES vehicles(id);
ALTER TABLE vehicles ADD COLUMN log_id INTEGER REFERENCES logs(id);
ALTER TABLE vehicles ADD COLUMN job_id INTEGER REFERENCES jobs(id);
)sql",
      // 10: lap-time-versus-energy frontiers, a sweep of the energy budget with a type of its
      // own (stored like a sweep: sweep_part jobs, sweep_points). The CHECK is widened in place
      // as in 8; the index (jobs by type, for ?type= and the metrics) bumps the schema cookie.
      R"sql(
PRAGMA writable_schema=ON;
UPDATE sqlite_schema SET sql = replace(sql,
  'CHECK (type IN (''lto'', ''sim'', ''sweep'', ''sweep_part'', ''identify''))',
  'CHECK (type IN (''lto'', ''sim'', ''sweep'', ''sweep_part'', ''identify'', ''frontier''))')
  WHERE type = 'table' AND name = 'jobs';
PRAGMA writable_schema=RESET;
CREATE INDEX jobs_by_type ON jobs(type, state, id);
)sql",
  };
  return list;
}

}  // namespace pitwall::storage
