-- cfplan schema 1 on SQLite: the tables of PostgreSQL's 0001_schema.sql, without the queue's
-- lease columns (one process owns the file). Times are RFC 3339 text, UTC.
-- Written with IF NOT EXISTS: a database made before versioned migrations already holds
-- some of these tables (the columns added since are added by the code before this runs).
CREATE TABLE IF NOT EXISTS tasks (
    id TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    spec TEXT NOT NULL,                          -- the task JSON as posted
    status TEXT NOT NULL,                        -- queued|running|succeeded|failed|cancelled
    progress REAL NOT NULL DEFAULT 0,
    error TEXT,                                  -- problem+json when failed
    summary TEXT,                                -- summary JSON when succeeded
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL,
    kind TEXT,                                   -- planning | explicit-path (NULL: older rows)
    interruptions INTEGER NOT NULL DEFAULT 0     -- runs cut short (the process died)
);
CREATE INDEX IF NOT EXISTS tasks_status ON tasks (status);

CREATE TABLE IF NOT EXISTS models (
    id TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    spec TEXT NOT NULL,
    created_at TEXT NOT NULL
);

CREATE TABLE IF NOT EXISTS executions (
    id TEXT PRIMARY KEY,
    task_id TEXT NOT NULL,
    status TEXT NOT NULL,                        -- running|succeeded|failed|abandoned
    error TEXT,
    summary TEXT,
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL
);

CREATE TABLE IF NOT EXISTS telemetry (
    execution_id TEXT NOT NULL,
    tick INTEGER NOT NULL,
    record TEXT NOT NULL,
    PRIMARY KEY (execution_id, tick)
);

CREATE TABLE IF NOT EXISTS task_results (
    task_id TEXT PRIMARY KEY,
    path TEXT NOT NULL,                          -- task::PathDocument JSON
    graph TEXT NOT NULL,
    graph_dot TEXT NOT NULL
);

CREATE TABLE IF NOT EXISTS replans (
    execution_id TEXT NOT NULL,
    seq INTEGER NOT NULL,
    task_id TEXT NOT NULL,
    t REAL NOT NULL,
    reason TEXT NOT NULL,
    from_cf TEXT NOT NULL,
    created_at TEXT NOT NULL,
    PRIMARY KEY (execution_id, seq)
);
