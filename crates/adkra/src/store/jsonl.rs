//! JSON Lines import and export of executions (the format is in
//! [`crate::experience`]).

use std::io::{BufRead, Write};

use crate::experience::{parse_json_line, to_json_line, Execution};

use super::executions::{insert_keyed_in, ExecutionKey};
use super::{ExecutionFilter, ExperienceStore, Result, StoreError};

/// What an import did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Imported {
    /// Executions stored by this import.
    pub stored: usize,
    /// Lines an earlier import of the same file had stored already.
    pub already_stored: usize,
}

impl ExperienceStore {
    /// Imports every execution in `reader`, one JSON object per line (blank
    /// lines are skipped), in one transaction: a bad line aborts the import
    /// with its line number and nothing is stored. Returns how many
    /// executions were stored; see [`ExperienceStore::import_jsonl_checked`]
    /// for importing the same text again.
    pub fn import_jsonl(&mut self, reader: impl BufRead) -> Result<usize> {
        Ok(self.import_jsonl_checked(reader, |_| Ok(()))?.stored)
    }

    /// [`ExperienceStore::import_jsonl`], refusing the import at the first
    /// execution `check` rejects (with its line number and `check`'s
    /// reason): for a caller that knows the domain the executions are of.
    ///
    /// Each line is stored under a key made of the whole text's digest and
    /// its line number, so importing the same text again stores nothing
    /// twice: a writer that never learned whether its import committed (the
    /// connection lost during the COMMIT, the process killed) imports again.
    pub fn import_jsonl_checked(
        &mut self,
        reader: impl BufRead,
        mut check: impl FnMut(&Execution) -> std::result::Result<(), String>,
    ) -> Result<Imported> {
        let lines = read_lines(reader)?;
        let digest = digest_of(&lines);
        let transaction = self.write_transaction()?;
        let mut res = Imported {
            stored: 0,
            already_stored: 0,
        };
        for (line_idx, line) in lines.iter().enumerate() {
            let line_number = line_idx + 1;
            if line.trim().is_empty() {
                continue;
            }
            let execution = parse_json_line(line).map_err(|err| StoreError::Import {
                line: line_number,
                column: Some(err.column),
                message: err.message,
            })?;
            check(&execution).map_err(|message| StoreError::Import {
                line: line_number,
                column: None,
                message,
            })?;
            let key = ExecutionKey::of_import_line(&digest, line_number);
            let (_, stored) = insert_keyed_in(&transaction, &execution, &key).map_err(|err| {
                match err {
                    // Store failures (disk full, locked) are not the line's fault.
                    StoreError::Sqlite(_) => err,
                    other => StoreError::Import {
                        line: line_number,
                        column: None,
                        message: other.to_string(),
                    },
                }
            })?;
            if stored {
                res.stored += 1;
            } else {
                res.already_stored += 1;
            }
        }
        // Dropping the transaction on any early return above rolls it back.
        transaction.commit()?;
        Ok(res)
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

fn read_lines(reader: impl BufRead) -> Result<Vec<String>> {
    reader
        .lines()
        .enumerate()
        .map(|(line_idx, line)| {
            line.map_err(|source| StoreError::Io {
                context: format!("reading line {}", line_idx + 1),
                source,
            })
        })
        .collect()
}

/// The first 128 bits of the SHA-256 of the lines, each ended by a newline.
fn digest_of(lines: &[String]) -> [u8; 16] {
    use sha2::Digest;
    let mut hasher = sha2::Sha256::new();
    for line in lines {
        hasher.update(line.as_bytes());
        hasher.update(b"\n");
    }
    let full = hasher.finalize();
    let mut res = [0; 16];
    res.copy_from_slice(&full[..16]);
    res
}
