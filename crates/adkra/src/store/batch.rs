//! Write transactions, and batches of them that commit or vanish together.
//!
//! Every write method opens its own transaction. Inside a batch
//! ([`ExperienceStore::begin_batch`]) that transaction becomes a savepoint
//! of the batch's one transaction, so `refine` can let the engine record its
//! KB versions and refinements as usual and still decide at the end, once
//! the refined files are written, whether any of it is kept.

use std::ops::Deref;

use super::db::Db;
use super::{ExperienceStore, Result};

/// A write transaction of its own, or a savepoint inside a batch. Dropped
/// without [`Write::commit`], it is undone: the transaction rolled back,
/// the savepoint rolled back to and released (what rusqlite's own
/// `Transaction` and `Savepoint` do, on either back end).
pub(crate) struct Write<'a> {
    db: &'a Db,
    /// The savepoint's name; `None` for a transaction of its own.
    savepoint: Option<String>,
    finished: bool,
}

impl Write<'_> {
    pub(crate) fn commit(mut self) -> Result<()> {
        self.finished = true;
        match &self.savepoint {
            Some(name) => self.db.batch(&format!("RELEASE {name}")),
            None => {
                let res = self.db.commit();
                if res.is_err() && self.db.in_transaction() {
                    self.db.rollback();
                }
                res
            }
        }
    }
}

impl Drop for Write<'_> {
    fn drop(&mut self) {
        if self.finished {
            return;
        }
        match &self.savepoint {
            Some(name) => {
                let _ = self
                    .db
                    .batch(&format!("ROLLBACK TO {name}; RELEASE {name}"));
            }
            None => self.db.rollback(),
        }
    }
}

impl Deref for Write<'_> {
    type Target = Db;

    fn deref(&self) -> &Db {
        self.db
    }
}

impl ExperienceStore {
    pub(crate) fn write_transaction(&mut self) -> Result<Write<'_>> {
        if self.conn.in_transaction() {
            self.savepoints += 1;
            let name = format!("store_write_{}", self.savepoints);
            self.conn.batch(&format!("SAVEPOINT {name}"))?;
            Ok(Write {
                db: &self.conn,
                savepoint: Some(name),
                finished: false,
            })
        } else {
            self.conn.begin_write()?;
            Ok(Write {
                db: &self.conn,
                savepoint: None,
                finished: false,
            })
        }
    }

    /// Runs `write` in a write transaction and commits it. On a server, a
    /// connection lost before the commit was sent took the transaction with
    /// it (the server rolled it back), so it is run again, whole, on a new
    /// connection; a connection lost during the commit is the caller's
    /// error, its outcome unknown. Inside a batch nothing is retried: the
    /// batch went with the connection.
    pub(crate) fn write<T>(&mut self, mut write: impl FnMut(&Db) -> Result<T>) -> Result<T> {
        const ATTEMPTS: usize = 5;
        let mut attempt = 0;
        loop {
            attempt += 1;
            let retry = attempt < ATTEMPTS && !self.conn.in_transaction();
            let transaction = match self.write_transaction() {
                // Lost while taking the lock, before anything was written.
                Err(err) if retry && Db::lost_connection(&err) => continue,
                other => other?,
            };
            match write(&transaction) {
                // Not retried: a commit lost on the way has an unknown outcome.
                Ok(value) => return transaction.commit().map(|()| value),
                Err(err) if retry && Db::lost_connection(&err) => {}
                Err(err) => return Err(err),
            }
        }
    }

    /// Starts a batch: every write until [`ExperienceStore::commit_batch`]
    /// is one transaction, holding the store's write lock throughout.
    /// Dropping the store (or [`ExperienceStore::rollback_batch`]) before
    /// the commit discards all of it.
    pub fn begin_batch(&mut self) -> Result<()> {
        self.conn.begin_write()
    }

    /// Commits the batch started by [`ExperienceStore::begin_batch`].
    pub fn commit_batch(&mut self) -> Result<()> {
        self.conn.commit()
    }
}
