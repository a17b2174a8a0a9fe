//! SQLite's versioned migrations: the numbering of PostgreSQL's (`NNNN_*.sql`, embedded,
//! applied in order and recorded in a `schema_version` table), under SQLite's write lock
//! (`BEGIN IMMEDIATE`, so that two processes opening one file at once migrate it once).
//!
//! A database made before the migrations were versioned has no `schema_version` and holds
//! some layout of the first schema (the oldest: `tasks` and `models` only; later ones added
//! `executions`, `telemetry`, `task_results`, `replans`, `tasks.kind` and
//! `tasks.interruptions`). Migration 1 brings every such layout to schema 1: its tables are
//! created when missing, and the columns added to `tasks` since are added here first
//! ([`add_missing_task_columns`]), their older rows keeping the defaults.

use rusqlite::{Connection, TransactionBehavior, params};

use super::{NOW, StoreError};

/// The migrations, in order: (version, SQL). The numbers are PostgreSQL's
/// (`postgres/migrations`): version N is the same schema on both backends.
pub(super) const MIGRATIONS: &[(i32, &str)] = &[(1, include_str!("migrations/0001_schema.sql"))];

/// The newest schema version this build knows.
pub(super) fn latest() -> i32 {
    MIGRATIONS.last().map_or(0, |(v, _)| *v)
}

/// Applies the migrations `conn`'s database has not seen, in one transaction; returns the
/// database's schema version afterwards.
pub(super) fn migrate(conn: &mut Connection) -> Result<i32, StoreError> {
    let tx = conn.transaction_with_behavior(TransactionBehavior::Immediate)?;
    tx.execute_batch(
        "CREATE TABLE IF NOT EXISTS schema_version (
             version INTEGER PRIMARY KEY,
             applied_at TEXT NOT NULL)",
    )?;
    let current: i32 = tx.query_row(
        "SELECT COALESCE(MAX(version), 0) FROM schema_version",
        [],
        |r| r.get(0),
    )?;
    if current > latest() {
        tracing::warn!(
            version = current,
            known = latest(),
            "the database was migrated by a newer cfplan; opening it as schema {}",
            latest()
        );
    }
    for (version, sql) in MIGRATIONS {
        if *version <= current {
            continue;
        }
        if *version == 1 {
            add_missing_task_columns(&tx)?;
        }
        tx.execute_batch(sql)?;
        tx.execute(
            &format!("INSERT INTO schema_version (version, applied_at) VALUES (?1, {NOW})"),
            params![version],
        )?;
        tracing::info!(version, "database migrated");
    }
    tx.commit()?;
    Ok(current.max(latest()))
}

/// The columns of schema 1's `tasks` that a database made before versioned migrations may
/// lack: `kind` (its rows keep `NULL`: readers tell the form from the spec) and
/// `interruptions` (0). Nothing when `tasks` does not exist yet.
fn add_missing_task_columns(conn: &Connection) -> Result<(), StoreError> {
    let has = |column: &str| -> Result<bool, StoreError> {
        conn.prepare("SELECT 1 FROM pragma_table_info('tasks') WHERE name = ?1")?
            .exists(params![column])
    };
    let tasks_exist = conn
        .prepare("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'tasks'")?
        .exists([])?;
    if !tasks_exist {
        return Ok(());
    }
    if !has("kind")? {
        conn.execute_batch("ALTER TABLE tasks ADD COLUMN kind TEXT;")?;
    }
    if !has("interruptions")? {
        conn.execute_batch(
            "ALTER TABLE tasks ADD COLUMN interruptions INTEGER NOT NULL DEFAULT 0;",
        )?;
    }
    Ok(())
}
