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
