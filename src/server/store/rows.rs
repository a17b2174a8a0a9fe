//! The one mapping of a database row to the store's row types ([`TaskRow`], [`ModelRow`],
//! [`ExecutionRow`], [`ReplanRow`]), for both backends: a backend selects a type's columns
//! in the order listed here ([`select`], in its dialect) and reads the row through
//! [`Columns`], which both drivers' rows implement.

use super::{ExecutionRow, ModelRow, ReplanRow, TaskRow, parse_status};

/// A row of either driver, read by column index.
pub(super) trait Columns {
    /// The driver's error (a column missing or of another type).
    type Error;
    /// Column `i` as text.
    fn text(&self, i: usize) -> Result<String, Self::Error>;
    /// Column `i` as text or NULL.
    fn text_opt(&self, i: usize) -> Result<Option<String>, Self::Error>;
    /// Column `i` as a double.
    fn real(&self, i: usize) -> Result<f64, Self::Error>;
}

impl Columns for rusqlite::Row<'_> {
    type Error = rusqlite::Error;
    fn text(&self, i: usize) -> Result<String, Self::Error> {
        self.get(i)
    }
    fn text_opt(&self, i: usize) -> Result<Option<String>, Self::Error> {
        self.get(i)
    }
    fn real(&self, i: usize) -> Result<f64, Self::Error> {
        self.get(i)
    }
}

impl Columns for tokio_postgres::Row {
    type Error = tokio_postgres::Error;
    fn text(&self, i: usize) -> Result<String, Self::Error> {
        self.try_get(i)
    }
    fn text_opt(&self, i: usize) -> Result<Option<String>, Self::Error> {
        self.try_get(i)
    }
    fn real(&self, i: usize) -> Result<f64, Self::Error> {
        self.try_get(i)
    }
}

/// A column of a select list.
#[derive(Debug, Clone, Copy)]
pub(super) enum Column {
    /// Read as stored.
    Plain(&'static str),
    /// A time, read as RFC 3339 text in UTC: SQLite stores that text, PostgreSQL a
    /// `timestamptz` that its `cfplan_ts` function formats the same way.
    Time(&'static str),
}

use Column::{Plain, Time};

/// The backend a select list is written for.
#[derive(Debug, Clone, Copy)]
pub(super) enum Dialect {
    /// SQLite.
    Sqlite,
    /// PostgreSQL.
    Postgres,
}

/// The select list of `columns` in `dialect`.
pub(super) fn select(columns: &[Column], dialect: Dialect) -> String {
    columns
        .iter()
        .map(|c| match (c, dialect) {
            (Plain(name), _) | (Time(name), Dialect::Sqlite) => (*name).to_owned(),
            (Time(name), Dialect::Postgres) => format!("cfplan_ts({name})"),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The columns of `tasks` that make a [`TaskRow`], in [`task`]'s order.
pub(super) const TASK: &[Column] = &[
    Plain("id"),
    Plain("name"),
    Plain("spec"),
    Plain("status"),
    Plain("progress"),
    Plain("error"),
    Plain("summary"),
    Time("created_at"),
    Time("updated_at"),
    Plain("kind"),
];

/// A [`TaskRow`] from the columns [`TASK`].
pub(super) fn task<R: Columns>(r: &R) -> Result<TaskRow, R::Error> {
    Ok(TaskRow {
        id: r.text(0)?,
        name: r.text(1)?,
        spec: r.text(2)?,
        status: parse_status(&r.text(3)?),
        progress: r.real(4)?,
        error: r.text_opt(5)?,
        summary: r.text_opt(6)?,
        created_at: r.text(7)?,
        updated_at: r.text(8)?,
        kind: r.text_opt(9)?,
    })
}

/// The columns of `models` that make a [`ModelRow`], in [`model`]'s order.
pub(super) const MODEL: &[Column] = &[
    Plain("id"),
    Plain("name"),
    Plain("spec"),
    Time("created_at"),
];

/// A [`ModelRow`] from the columns [`MODEL`].
pub(super) fn model<R: Columns>(r: &R) -> Result<ModelRow, R::Error> {
    Ok(ModelRow {
        id: r.text(0)?,
        name: r.text(1)?,
        spec: r.text(2)?,
        created_at: r.text(3)?,
    })
}

/// The columns of `executions` that make an [`ExecutionRow`], in [`execution`]'s order.
pub(super) const EXECUTION: &[Column] = &[
    Plain("id"),
    Plain("task_id"),
    Plain("status"),
    Plain("error"),
    Plain("summary"),
    Time("created_at"),
    Time("updated_at"),
];

/// An [`ExecutionRow`] from the columns [`EXECUTION`].
pub(super) fn execution<R: Columns>(r: &R) -> Result<ExecutionRow, R::Error> {
    Ok(ExecutionRow {
        id: r.text(0)?,
        task_id: r.text(1)?,
        status: r.text(2)?,
        error: r.text_opt(3)?,
        summary: r.text_opt(4)?,
        created_at: r.text(5)?,
        updated_at: r.text(6)?,
    })
}

/// The columns of `replans` that make a [`ReplanRow`], in [`replan`]'s order.
pub(super) const REPLAN: &[Column] = &[
    Plain("task_id"),
    Plain("t"),
    Plain("reason"),
    Plain("from_cf"),
    Time("created_at"),
];

/// A [`ReplanRow`] from the columns [`REPLAN`].
pub(super) fn replan<R: Columns>(r: &R) -> Result<ReplanRow, R::Error> {
    Ok(ReplanRow {
        task_id: r.text(0)?,
        t: r.real(1)?,
        reason: r.text(2)?,
        from_cf: r.text(3)?,
        created_at: r.text(4)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_select_list_formats_times_for_postgres_only() {
        assert_eq!(select(MODEL, Dialect::Sqlite), "id, name, spec, created_at");
        assert_eq!(
            select(MODEL, Dialect::Postgres),
            "id, name, spec, cfplan_ts(created_at)"
        );
    }
}
