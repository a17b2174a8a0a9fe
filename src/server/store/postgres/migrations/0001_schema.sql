-- cfplan schema 1: the tables of the SQLite backend, plus the queue's lease columns.
-- Times are timestamptz, read back as RFC 3339 text by cfplan_ts (SQLite's format).
CREATE FUNCTION cfplan_ts(t timestamptz) RETURNS text
    LANGUAGE sql IMMUTABLE STRICT
    AS $$ SELECT to_char(t AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"') $$;

CREATE TABLE tasks (
    seq BIGSERIAL NOT NULL UNIQUE,               -- creation order
    id TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    spec TEXT NOT NULL,                          -- the task JSON as posted
    kind TEXT,                                   -- planning | explicit-path
    status TEXT NOT NULL,                        -- queued|running|succeeded|failed|cancelled
    progress DOUBLE PRECISION NOT NULL DEFAULT 0,
    error TEXT,                                  -- problem+json when failed
    summary TEXT,                                -- summary JSON when succeeded
    created_at TIMESTAMPTZ NOT NULL DEFAULT now(),
    updated_at TIMESTAMPTZ NOT NULL DEFAULT now(),
    interruptions INTEGER NOT NULL DEFAULT 0,    -- runs cut short (lease expired)
    attempts INTEGER NOT NULL DEFAULT 0,         -- claims
    worker TEXT,                                 -- the replica holding the lease
    lease_until TIMESTAMPTZ,
    heartbeat_at TIMESTAMPTZ
);
CREATE INDEX tasks_claimable ON tasks (seq) WHERE status IN ('queued', 'running');

CREATE TABLE task_results (
    task_id TEXT PRIMARY KEY REFERENCES tasks (id) ON DELETE CASCADE,
    path TEXT NOT NULL,                          -- task::PathDocument JSON
    graph TEXT NOT NULL,
    graph_dot TEXT NOT NULL
);

CREATE TABLE models (
    seq BIGSERIAL NOT NULL UNIQUE,
    id TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    spec TEXT NOT NULL,
    created_at TIMESTAMPTZ NOT NULL DEFAULT now()
);

CREATE TABLE executions (
    seq BIGSERIAL NOT NULL UNIQUE,
    id TEXT PRIMARY KEY,
    task_id TEXT NOT NULL,
    status TEXT NOT NULL,                        -- running|succeeded|failed|abandoned
    error TEXT,
    summary TEXT,
    created_at TIMESTAMPTZ NOT NULL DEFAULT now(),
    updated_at TIMESTAMPTZ NOT NULL DEFAULT now()
);

CREATE TABLE telemetry (
    execution_id TEXT NOT NULL,
    tick BIGINT NOT NULL,
    record TEXT NOT NULL,
    PRIMARY KEY (execution_id, tick)
);

CREATE TABLE replans (
    execution_id TEXT NOT NULL,
    seq INTEGER NOT NULL,
    task_id TEXT NOT NULL,
    t DOUBLE PRECISION NOT NULL,
    reason TEXT NOT NULL,
    from_cf TEXT NOT NULL,
    created_at TIMESTAMPTZ NOT NULL DEFAULT now(),
    PRIMARY KEY (execution_id, seq)
);
