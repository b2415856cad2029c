//! Write transactions, and batches of them that commit or vanish together.
//!
//! Every write method opens its own transaction. Inside a batch
//! ([`ExperienceStore::begin_batch`]) that transaction becomes a savepoint
//! of the batch's one transaction, so `refine` can let the engine record its
//! KB versions and refinements as usual and still decide at the end, once
//! the refined files are written, whether any of it is kept.

use std::ops::Deref;

use rusqlite::{Connection, Savepoint, Transaction, TransactionBehavior};

use super::{ExperienceStore, Result};

/// A write transaction of its own, or a savepoint inside a batch.
pub(crate) enum Write<'a> {
    Transaction(Transaction<'a>),
    Savepoint(Savepoint<'a>),
}

impl Write<'_> {
    pub(crate) fn commit(self) -> rusqlite::Result<()> {
        match self {
            Write::Transaction(it) => it.commit(),
            Write::Savepoint(it) => it.commit(),
        }
    }
}

impl Deref for Write<'_> {
    type Target = Connection;

    fn deref(&self) -> &Connection {
        match self {
            Write::Transaction(it) => it,
            Write::Savepoint(it) => it,
        }
    }
}

impl ExperienceStore {
    pub(crate) fn write_transaction(&mut self) -> Result<Write<'_>> {
        if self.conn.is_autocommit() {
            // IMMEDIATE takes the write lock up front, so two processes
            // never deadlock upgrading read locks.
            Ok(Write::Transaction(self.conn.transaction_with_behavior(
                TransactionBehavior::Immediate,
            )?))
        } else {
            Ok(Write::Savepoint(self.conn.savepoint()?))
        }
    }

    /// Starts a batch: every write until [`ExperienceStore::commit_batch`]
    /// is one transaction, holding the store's write lock throughout.
    /// Dropping the store (or [`ExperienceStore::rollback_batch`]) before
    /// the commit discards all of it.
    pub fn begin_batch(&mut self) -> Result<()> {
        self.conn.execute_batch("BEGIN IMMEDIATE")?;
        Ok(())
    }

    /// Commits the batch started by [`ExperienceStore::begin_batch`].
    pub fn commit_batch(&mut self) -> Result<()> {
        self.conn.execute_batch("COMMIT")?;
        Ok(())
    }
}
