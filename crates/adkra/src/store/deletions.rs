//! Deleting executions, on record: each deleted execution is kept as its
//! JSON line with the time it went, so `history` can say what was removed
//! and the line can be imported back.

use std::time::{SystemTime, UNIX_EPOCH};

use crate::experience::{to_json_line, ExecutionId};

use super::db::params;
use super::knowledge::next_id;
use super::{ExperienceStore, Result, StoreError};

/// One deleted execution.
#[derive(Debug, Clone, PartialEq)]
pub struct Deletion {
    /// The id the execution had.
    pub execution: ExecutionId,
    /// When it was deleted, Unix seconds.
    pub deleted: f64,
    /// The execution as a JSON line.
    pub record: String,
}

impl ExperienceStore {
    /// Deletes executions by id, all or none. An execution that a
    /// refinement was learned from is refused: deleting it would leave the
    /// refinement without its reason.
    pub fn delete_executions(&mut self, ids: &[ExecutionId]) -> Result<Vec<Deletion>> {
        let mut records = Vec::new();
        for &id in ids {
            records.push((id, to_json_line(&self.execution(id)?)));
        }
        let transaction = self.write_transaction()?;
        // A clock before 1970 is a misconfigured machine, not a reason to fail.
        let deleted = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0.0, |it| it.as_secs_f64());
        let mut res = Vec::new();
        for (id, record) in records {
            let refinement: Option<i64> = transaction.query_opt(
                "SELECT id FROM refinements WHERE execution = ?1 ORDER BY id LIMIT 1",
                params![id.0],
                |row| row.get(0),
            )?;
            if let Some(refinement) = refinement {
                return Err(StoreError::ExecutionInUse {
                    execution: id,
                    refinement: super::RefinementId(refinement),
                });
            }
            // Already deleted when an id is given twice.
            if transaction.execute("DELETE FROM executions WHERE id = ?1", params![id.0])? == 0 {
                continue;
            }
            let deletion_id = next_id(&transaction, "deleted_executions")?;
            transaction.execute(
                "INSERT INTO deleted_executions (id, execution, deleted, record) VALUES (?1, ?2, ?3, ?4)",
                params![deletion_id, id.0, deleted, &record],
            )?;
            res.push(Deletion {
                execution: id,
                deleted,
                record,
            });
        }
        transaction.commit()?;
        Ok(res)
    }

    /// Every deleted execution, oldest deletion first.
    pub fn deletions(&self) -> Result<Vec<Deletion>> {
        self.conn.query(
            "SELECT execution, deleted, record FROM deleted_executions ORDER BY id",
            params![],
            |row| {
                Ok(Deletion {
                    execution: ExecutionId(row.get(0)?),
                    deleted: row.get(1)?,
                    record: row.get(2)?,
                })
            },
        )
    }
}
