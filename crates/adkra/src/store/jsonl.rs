//! JSON Lines import and export of executions (the format is in
//! [`crate::experience`]).

use std::io::{BufRead, Write};

use crate::experience::{parse_json_line, to_json_line, Execution};

use super::executions::{insert_execution_in, ExecutionKey};
use super::{ExecutionFilter, ExperienceStore, Result, StoreError};

impl ExperienceStore {
    /// Imports every execution in `reader`, one JSON object per line (blank
    /// lines are skipped), in one transaction: a bad line aborts the import
    /// with its line number and nothing is stored. Returns how many
    /// executions were imported.
    pub fn import_jsonl(&mut self, reader: impl BufRead) -> Result<usize> {
        self.import_jsonl_checked(reader, |_| Ok(()))
    }

    /// [`ExperienceStore::import_jsonl`], refusing the import at the first
    /// execution `check` rejects (with its line number and `check`'s
    /// reason): for a caller that knows the domain the executions are of.
    pub fn import_jsonl_checked(
        &mut self,
        reader: impl BufRead,
        mut check: impl FnMut(&Execution) -> std::result::Result<(), String>,
    ) -> Result<usize> {
        let transaction = self.write_transaction()?;
        let mut n_imported = 0;
        for (line_idx, line) in reader.lines().enumerate() {
            let line_number = line_idx + 1;
            let line = line.map_err(|source| StoreError::Io {
                context: format!("reading line {line_number}"),
                source,
            })?;
            if line.trim().is_empty() {
                continue;
            }
            let execution = parse_json_line(&line).map_err(|err| StoreError::Import {
                line: line_number,
                column: Some(err.column),
                message: err.message,
            })?;
            check(&execution).map_err(|message| StoreError::Import {
                line: line_number,
                column: None,
                message,
            })?;
            insert_execution_in(&transaction, execution, Some(&ExecutionKey::random())).map_err(
                |err| match err {
                    // Store failures (disk full, locked) are not the line's fault.
                    StoreError::Sqlite(_) => err,
                    other => StoreError::Import {
                        line: line_number,
                        column: None,
                        message: other.to_string(),
                    },
                },
            )?;
            n_imported += 1;
        }
        // Dropping the transaction on any early return above rolls it back.
        transaction.commit()?;
        Ok(n_imported)
    }

    /// Writes every execution in id order in the canonical JSON Lines form
    /// (see [`to_json_line`]), so exporting an import of an export gives the
    /// same bytes. Returns how many were written.
    pub fn export_jsonl(&self, mut writer: impl Write) -> Result<usize> {
        let executions = self.executions(&ExecutionFilter::default())?;
        let write_error = |source| StoreError::Io {
            context: "writing the export".to_owned(),
            source,
        };
        for execution in &executions {
            writeln!(writer, "{}", to_json_line(execution)).map_err(write_error)?;
        }
        writer.flush().map_err(write_error)?;
        Ok(executions.len())
    }
}
