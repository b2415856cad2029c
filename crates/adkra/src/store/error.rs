use std::path::PathBuf;

use crate::experience::{ExecutionError, ExecutionId, KbVersionId};

use super::{RefinementId, RelationshipId};

/// Everything that can go wrong with an experience store.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The file exists but is not an experience store (another program's
    /// SQLite file, a corrupt file, not SQLite at all). It was not modified.
    #[error("not an experience store: {}: {reason}", path.display())]
    NotAStore {
        /// The file.
        path: PathBuf,
        /// What it looks like instead.
        reason: String,
    },
    /// The file could not be opened or created.
    #[error("cannot open experience store {}: {source}", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// What SQLite said.
        source: rusqlite::Error,
    },
    /// The server could not be reached, or refused the connection. The
    /// URL is shown with its password redacted.
    #[error("cannot open experience store {url}: {message}")]
    OpenServer {
        /// The URL, redacted.
        url: String,
        /// What the client or the server said.
        message: String,
    },
    /// A store opened to read is not there: the server's database has no
    /// tables (a file that is missing the CLI reports itself).
    #[error("no experience store in {location}: the database has no tables")]
    NoStore {
        /// The URL, redacted.
        location: String,
    },
    /// The store was written by a newer program.
    #[error(
        "experience store {} has schema version {found}, newer than the {supported} this program knows; upgrade pddl-refine",
        path.display()
    )]
    TooNew {
        /// The file.
        path: PathBuf,
        /// The schema version in the file.
        found: i64,
        /// The newest schema version this program knows.
        supported: i64,
    },
    /// A schema migration failed; the store stays at the previous version.
    #[error("migrating the experience store to schema version {version} failed: {source}")]
    Migration {
        /// The version the migration would have reached.
        version: i64,
        /// What SQLite said.
        source: rusqlite::Error,
    },
    /// A schema migration on a server failed; the store stays at the
    /// previous version.
    #[error("migrating the experience store to schema version {version} failed: {message}")]
    ServerMigration {
        /// The version the migration would have reached.
        version: i64,
        /// What went wrong.
        message: String,
    },
    /// A query or update on a server failed.
    #[error("experience store: {}", server_message(.0))]
    Server(#[from] postgres::Error),
    /// A query or update failed.
    #[error("experience store: {0}")]
    Sqlite(#[from] rusqlite::Error),
    /// An execution record is invalid.
    #[error("invalid execution: {0}")]
    InvalidExecution(#[from] ExecutionError),
    /// An execution id that is already taken.
    #[error("execution {0} already exists")]
    DuplicateExecution(ExecutionId),
    /// An execution names a KB version the store does not have.
    #[error("execution refers to KB version {0}, which this store does not have")]
    ExecutionKbVersionMissing(KbVersionId),
    /// No such KB version.
    #[error("no KB version {0} in the experience store")]
    UnknownKbVersion(KbVersionId),
    /// A revert to a KB version that holds only part of a learned
    /// precondition (its coefficients are refined one version each).
    #[error(
        "KB version {version} holds only part of a learned precondition: revert to KB version {whole}, which holds all of it, or to one before"
    )]
    PartialKbVersion {
        /// The version asked for.
        version: KbVersionId,
        /// The version completing it.
        whole: KbVersionId,
    },
    /// A row the writer numbered ahead exists already: another process
    /// wrote to the store since the writer read it. Nothing was written.
    #[error(
        "{what} {id} exists already: another process wrote to the experience store since this one read it; nothing was written, start again from the store"
    )]
    ConcurrentWrite {
        /// What the row is ("KB version", "refinement").
        what: String,
        /// Its id.
        id: i64,
    },
    /// No such refinement.
    #[error("no refinement {0} in the experience store")]
    UnknownRefinement(RefinementId),
    /// No such execution.
    #[error("no execution {0} in the experience store")]
    UnknownExecution(ExecutionId),
    /// An execution a refinement was learned from cannot be deleted.
    #[error(
        "execution {execution} cannot be deleted: refinement {refinement} was learned from it"
    )]
    ExecutionInUse {
        /// The execution.
        execution: ExecutionId,
        /// The first refinement naming it.
        refinement: RefinementId,
    },
    /// No such relationship.
    #[error("no relationship {0} in the experience store")]
    UnknownRelationship(RelationshipId),
    /// The same (action, master, slave, kind) relationship is stored already.
    #[error(
        "relationship `{kind}` from `{master}` to `{slave}` of action `{action}` already exists"
    )]
    DuplicateRelationship {
        /// Action name.
        action: String,
        /// Master attribute.
        master: String,
        /// Slave attribute.
        slave: String,
        /// Kind.
        kind: String,
    },
    /// A refinement's old value is not what the KB version it refines holds.
    #[error(
        "refinement of `{bound}` expects old value {}, but KB version {kb_version} has {}",
        describe(*expected), describe(*found)
    )]
    BoundMismatch {
        /// The bound.
        bound: String,
        /// The refined version.
        kb_version: KbVersionId,
        /// The refinement's old value.
        expected: Option<f64>,
        /// The version's value.
        found: Option<f64>,
    },
    /// A bound, attribute or action name that cannot be stored.
    #[error("invalid {what}: {reason}")]
    InvalidName {
        /// What the name is of ("bound", "attribute").
        what: String,
        /// Why.
        reason: String,
    },
    /// A value that must be a finite number is not.
    #[error("{what} is {value}, expected a finite number")]
    NonFinite {
        /// What the value is.
        what: String,
        /// The value.
        value: f64,
    },
    /// A JSON Lines import failed at this line; nothing was imported.
    #[error("line {line}{}: {message}", column.map(|it| format!(", column {it}")).unwrap_or_default())]
    Import {
        /// 1-based line number.
        line: usize,
        /// 1-based column, when known.
        column: Option<usize>,
        /// What was wrong and what was expected.
        message: String,
    },
    /// Reading the import or writing the export failed.
    #[error("{context}: {source}")]
    Io {
        /// What was being done.
        context: String,
        /// The IO error.
        source: std::io::Error,
    },
    /// A row does not decode (written by something else, or damaged).
    #[error("experience store holds invalid data: {0}")]
    InvalidData(String),
    /// `PRAGMA integrity_check` or `foreign_key_check` found problems.
    #[error("experience store is damaged: {}", .0.join("; "))]
    Damaged(Vec<String>),
}

/// The server's own words (`ERROR: ...` with its detail and hint), or the
/// client's with its cause: the client's `Display` alone says "db error".
pub(crate) fn server_message(err: &postgres::Error) -> String {
    if let Some(db) = err.as_db_error() {
        let mut res = format!("{}: {}", db.severity(), db.message());
        if let Some(detail) = db.detail() {
            res.push_str(&format!(" ({detail})"));
        }
        if let Some(hint) = db.hint() {
            res.push_str(&format!("; hint: {hint}"));
        }
        return res;
    }
    let mut res = err.to_string();
    let mut source = std::error::Error::source(err);
    while let Some(cause) = source {
        res.push_str(&format!(": {cause}"));
        source = cause.source();
    }
    res
}

fn describe(value: Option<f64>) -> String {
    value.map_or_else(|| "none (a new bound)".to_owned(), |it| it.to_string())
}
