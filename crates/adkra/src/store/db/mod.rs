//! The one SQL interface the store's modules write through, over either back
//! end: an embedded SQLite file or a PostgreSQL server.
//!
//! Statements are written once, in the dialect both accept, with `?N`
//! placeholders; the PostgreSQL side renumbers them `$N`. Every value goes
//! in as a parameter, never spliced into the text. Rows come back as
//! [`Value`]s, so the modules never see either client's row type.

pub(crate) mod postgres;
mod value;

use std::cell::Cell;

use super::{Result, StoreError};

pub(crate) use value::{Row, Value};

/// Builds a parameter list, like `rusqlite::params!`.
macro_rules! params {
    () => { &[] as &[$crate::store::db::Value] };
    ($($param:expr),+ $(,)?) => { &[$($crate::store::db::Value::from($param)),+] as &[$crate::store::db::Value] };
}
pub(crate) use params;

/// Which server the store lives on.
pub(crate) enum Backend {
    Sqlite(rusqlite::Connection),
    Postgres(Box<postgres::Server>),
}

/// An open connection and whether a transaction is open on it.
pub(crate) struct Db {
    pub(crate) backend: Backend,
    /// Only PostgreSQL needs this: SQLite says itself (`is_autocommit`).
    server_in_transaction: Cell<bool>,
}

impl Db {
    pub(crate) fn sqlite(conn: rusqlite::Connection) -> Db {
        Db {
            backend: Backend::Sqlite(conn),
            server_in_transaction: Cell::new(false),
        }
    }

    pub(crate) fn postgres(server: postgres::Server) -> Db {
        Db {
            backend: Backend::Postgres(Box::new(server)),
            server_in_transaction: Cell::new(false),
        }
    }

    /// The SQLite connection (tests that look at the file itself).
    #[cfg(test)]
    pub(crate) fn sqlite_conn(&self) -> &rusqlite::Connection {
        match &self.backend {
            Backend::Sqlite(conn) => conn,
            Backend::Postgres(_) => panic!("not a SQLite store"),
        }
    }

    pub(crate) fn is_postgres(&self) -> bool {
        matches!(self.backend, Backend::Postgres(_))
    }

    /// Runs one statement; returns the number of rows it changed.
    pub(crate) fn execute(&self, sql: &str, params: &[Value]) -> Result<usize> {
        match &self.backend {
            Backend::Sqlite(conn) => Ok(conn
                .prepare_cached(sql)?
                .execute(rusqlite::params_from_iter(params))?),
            Backend::Postgres(server) => server.execute(sql, params, !self.in_transaction()),
        }
    }

    /// Every row of a query, each through `map`.
    pub(crate) fn query<T>(
        &self,
        sql: &str,
        params: &[Value],
        map: impl FnMut(&Row) -> Result<T>,
    ) -> Result<Vec<T>> {
        let rows = match &self.backend {
            Backend::Sqlite(conn) => {
                let mut statement = conn.prepare_cached(sql)?;
                let n_columns = statement.column_count();
                let mut rows = statement.query(rusqlite::params_from_iter(params))?;
                let mut res = Vec::new();
                while let Some(row) = rows.next()? {
                    res.push(Row::from_sqlite(row, n_columns)?);
                }
                res
            }
            Backend::Postgres(server) => server.query(sql, params, !self.in_transaction())?,
        };
        rows.iter().map(map).collect()
    }

    /// The first row of a query, `None` when there is none.
    pub(crate) fn query_opt<T>(
        &self,
        sql: &str,
        params: &[Value],
        map: impl FnOnce(&Row) -> Result<T>,
    ) -> Result<Option<T>> {
        let first = self
            .query(sql, params, |row| Ok(row.clone()))?
            .into_iter()
            .next();
        first.map(|row| map(&row)).transpose()
    }

    /// The first row of a query that always has one (an aggregate).
    pub(crate) fn query_row<T>(
        &self,
        sql: &str,
        params: &[Value],
        map: impl FnOnce(&Row) -> Result<T>,
    ) -> Result<T> {
        self.query_opt(sql, params, map)?
            .ok_or_else(|| match &self.backend {
                Backend::Sqlite(_) => StoreError::Sqlite(rusqlite::Error::QueryReturnedNoRows),
                Backend::Postgres(_) => {
                    StoreError::InvalidData(format!("no row from `{}`", sql.trim()))
                }
            })
    }

    /// Several statements without parameters (schema changes).
    pub(crate) fn batch(&self, sql: &str) -> Result<()> {
        match &self.backend {
            Backend::Sqlite(conn) => Ok(conn.execute_batch(sql)?),
            Backend::Postgres(server) => server.batch(sql, !self.in_transaction()),
        }
    }

    pub(crate) fn in_transaction(&self) -> bool {
        match &self.backend {
            Backend::Sqlite(conn) => !conn.is_autocommit(),
            Backend::Postgres(_) => self.server_in_transaction.get(),
        }
    }

    /// Starts a write transaction holding the store's write lock:
    /// `BEGIN IMMEDIATE` on SQLite takes the file's write lock up front, so
    /// two processes never deadlock upgrading read locks; on PostgreSQL the
    /// store's advisory lock ([`postgres::STORE_LOCK`]) does the same.
    pub(crate) fn begin_write(&self) -> Result<()> {
        match &self.backend {
            Backend::Sqlite(conn) => Ok(conn.execute_batch("BEGIN IMMEDIATE")?),
            Backend::Postgres(server) => {
                // Nothing is lost if the connection went before BEGIN: retried.
                server.batch("BEGIN", true)?;
                self.server_in_transaction.set(true);
                if let Err(err) = server.lock_store() {
                    self.rollback();
                    return Err(err);
                }
                Ok(())
            }
        }
    }

    pub(crate) fn commit(&self) -> Result<()> {
        match &self.backend {
            // SQLite keeps a transaction whose COMMIT failed open; the
            // caller's rollback ends it.
            Backend::Sqlite(conn) => Ok(conn.execute_batch("COMMIT")?),
            // A failed COMMIT ends the transaction on PostgreSQL (rolled
            // back or, when the connection went, with an outcome unknown:
            // never sent again).
            Backend::Postgres(server) => {
                self.server_in_transaction.set(false);
                server.batch("COMMIT", false)
            }
        }
    }

    /// Ends the open transaction, discarding it. Errors are ignored: a
    /// connection lost mid-transaction has rolled back on the server already.
    pub(crate) fn rollback(&self) {
        match &self.backend {
            Backend::Sqlite(conn) => {
                let _ = conn.execute_batch("ROLLBACK");
            }
            Backend::Postgres(server) => {
                self.server_in_transaction.set(false);
                let _ = server.batch("ROLLBACK", false);
            }
        }
    }

    /// Whether `err` is a lost connection to the server (during a
    /// transaction, one the server has rolled back).
    pub(crate) fn lost_connection(err: &StoreError) -> bool {
        matches!(err, StoreError::Server(err) if postgres::connection_lost(err))
    }
}
