//! JSON Lines import and export of executions (the format is in
//! [`crate::experience`]).

use std::io::{BufRead, Write};

use crate::experience::{parse_json_line, to_json_line, Execution};

use super::db::Db;
use super::executions::{find_keyed_in, insert_keyed_in, ExecutionKey};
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
        Ok(self.import_jsonl_checked(reader, "", |_| Ok(()))?.stored)
    }

    /// [`ExperienceStore::import_jsonl`], refusing the import at the first
    /// execution `check` rejects (with its line number and `check`'s
    /// reason): for a caller that knows the domain the executions are of.
    ///
    /// Each line is stored under a key made of its number and the digest of
    /// `source` (the file's name, for a caller that reads one) with the
    /// text up to and including the line: importing the same file again,
    /// or the same log after lines were appended to it, stores each line
    /// once, while an identical line of another file, or at another line,
    /// is another execution. (Keys made by the first keyed imports, from the
    /// whole text's digest alone, are recognised too.) So a writer that
    /// never learned whether its import committed (the connection lost
    /// during the COMMIT, the process killed) imports again.
    pub fn import_jsonl_checked(
        &mut self,
        reader: impl BufRead,
        source: &str,
        mut check: impl FnMut(&Execution) -> std::result::Result<(), String>,
    ) -> Result<Imported> {
        let lines = read_lines(reader)?;
        let prefix_digests = prefix_digests(source, &lines);
        let whole_digest = whole_file_digest(&lines);
        // Every line is read and checked before the store is touched, so a
        // bad line costs no transaction and a retried one parses nothing.
        let mut executions = Vec::new();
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
            executions.push(KeyedLine {
                line_number,
                key: ExecutionKey::of_import_line(&prefix_digests[line_idx], line_number),
                whole_file_key: ExecutionKey::of_import_line(&whole_digest, line_number),
                execution,
            });
        }
        // A connection lost before the COMMIT was sent is retried; one lost
        // during the COMMIT leaves its outcome unknown, and the keys make
        // importing again safe: what landed is found, not stored twice.
        let (res, unanswered) = self.write_keyed(
            "the outcome of the import's COMMIT is unknown; importing again, each line matched by its key",
            |transaction| store_keyed(transaction, &executions),
        )?;
        // Finding every line the unanswered attempt stored means its COMMIT
        // landed: those lines are this import's, not an earlier one's.
        match unanswered {
            Some(unanswered) if res.stored == 0 => Ok(unanswered),
            _ => Ok(res),
        }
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

/// A line to import, and the keys it may be stored under.
struct KeyedLine {
    line_number: usize,
    key: ExecutionKey,
    /// The key the first keyed imports gave it (the whole file's digest):
    /// a file imported then is found stored, not stored again.
    whole_file_key: ExecutionKey,
    execution: Execution,
}

/// Stores each line's execution under its key, in the caller's transaction.
fn store_keyed(transaction: &Db, lines: &[KeyedLine]) -> Result<Imported> {
    let mut res = Imported {
        stored: 0,
        already_stored: 0,
    };
    for line in lines {
        let line_error = |err: StoreError| match err {
            // Store failures (disk full, locked, the server gone) are not
            // the line's fault.
            StoreError::Sqlite(_) | StoreError::Server(_) => err,
            other => StoreError::Import {
                line: line.line_number,
                column: None,
                message: other.to_string(),
            },
        };
        let stored_before = find_keyed_in(transaction, &line.execution, &line.whole_file_key)
            .map_err(line_error)?
            .is_some();
        let stored = !stored_before
            && insert_keyed_in(transaction, &line.execution, &line.key)
                .map_err(line_error)?
                .1;
        if stored {
            res.stored += 1;
        } else {
            res.already_stored += 1;
        }
    }
    Ok(res)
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

/// For each line, the first 128 bits of the SHA-256 of `source` (its
/// length first, so no name runs into the text) and the lines up to and
/// including it, each ended by a newline.
fn prefix_digests(source: &str, lines: &[String]) -> Vec<[u8; 16]> {
    use sha2::Digest;
    let mut hasher = sha2::Sha256::new();
    hasher.update((source.len() as u64).to_le_bytes());
    hasher.update(source.as_bytes());
    lines
        .iter()
        .map(|line| {
            hasher.update(line.as_bytes());
            hasher.update(b"\n");
            first_128_bits(hasher.clone())
        })
        .collect()
}

/// The digest the first keyed imports keyed every line with: the lines
/// alone, each ended by a newline.
pub(super) fn whole_file_digest(lines: &[String]) -> [u8; 16] {
    use sha2::Digest;
    let mut hasher = sha2::Sha256::new();
    for line in lines {
        hasher.update(line.as_bytes());
        hasher.update(b"\n");
    }
    first_128_bits(hasher)
}

fn first_128_bits(hasher: sha2::Sha256) -> [u8; 16] {
    use sha2::Digest;
    let mut res = [0; 16];
    res.copy_from_slice(&hasher.finalize()[..16]);
    res
}
