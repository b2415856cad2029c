//! Renames that must happen together with a committed batch: `refine`
//! writes its refined domain and problem as complete temporary files, then
//! commits the refinements together with the renames still to do, then
//! renames. A run killed between the commit and the last rename leaves the
//! renames here, and the next run finishes them ([`ExperienceStore::pending_renames`]).

use std::path::PathBuf;

use super::db::params;
use super::{ExperienceStore, Result, StoreError};

/// A complete temporary file and the path it is to be renamed to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PendingRename {
    /// The temporary file.
    pub temporary: PathBuf,
    /// Where it goes.
    pub target: PathBuf,
}

impl ExperienceStore {
    /// Records renames to be done once the current batch commits.
    pub fn add_pending_renames(&mut self, renames: &[PendingRename]) -> Result<()> {
        let transaction = self.write_transaction()?;
        for rename in renames {
            let (temporary, target) = (path_text(&rename.temporary)?, path_text(&rename.target)?);
            if transaction.is_postgres() {
                // SQLite's REPLACE deletes and inserts, so the rename goes
                // last in the order; the same on the server.
                transaction.execute(
                    "DELETE FROM pending_renames WHERE temporary = ?1",
                    params![&temporary],
                )?;
                transaction.execute(
                    "INSERT INTO pending_renames (temporary, target) VALUES (?1, ?2)",
                    params![temporary, target],
                )?;
            } else {
                transaction.execute(
                    "INSERT OR REPLACE INTO pending_renames (temporary, target) VALUES (?1, ?2)",
                    params![temporary, target],
                )?;
            }
        }
        transaction.commit()?;
        Ok(())
    }

    /// Renames recorded and not yet marked done, in the order recorded.
    pub fn pending_renames(&self) -> Result<Vec<PendingRename>> {
        self.conn.query(
            "SELECT temporary, target FROM pending_renames ORDER BY rowid",
            params![],
            |row| {
                Ok(PendingRename {
                    temporary: PathBuf::from(row.get::<String>(0)?),
                    target: PathBuf::from(row.get::<String>(1)?),
                })
            },
        )
    }

    /// Marks every pending rename done.
    pub fn clear_pending_renames(&mut self) -> Result<()> {
        let transaction = self.write_transaction()?;
        transaction.execute("DELETE FROM pending_renames", params![])?;
        transaction.commit()?;
        Ok(())
    }
}

fn path_text(path: &std::path::Path) -> Result<String> {
    path.to_str()
        .map(str::to_owned)
        .ok_or_else(|| StoreError::InvalidData(format!("{} is not valid UTF-8", path.display())))
}
