//! The experience store: executions (the training data), knowledge-base
//! versions, refinements and attribute relationships in one SQLite file,
//! or in one PostgreSQL database a fleet of robots shares (a store argument
//! that is a `postgres://` URL; see `docs/STORE.md`).
//!
//! Durability is the point of this module. The file runs in WAL mode with
//! `synchronous=FULL`, every change is one transaction, and an operation that
//! touches several tables (a refinement and the KB version it creates) is a
//! single transaction, so a crash or kill at any moment loses no committed
//! execution and never leaves a half-applied refinement. Both back ends run
//! the same statements ([`db`]) over the same schema ([`schema`]).
//!
//! ```
//! use adkra::experience::parse_json_line;
//! use adkra::store::{ExperienceStore, ExecutionFilter};
//!
//! let mut store = ExperienceStore::open_in_memory().unwrap();
//! let line = r#"{"action": "grip", "args": ["nao", "cup", "wp2", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp2 wp1)": 18}}"#;
//! store.insert_execution(&parse_json_line(line).unwrap()).unwrap();
//! let training_data = store.training_data("grip").unwrap();
//! assert_eq!(training_data.attributes[0].to_string(), "(dist_to ?2 ?3)");
//! assert_eq!(training_data.rows[0].values, [Some(18.0)]);
//! ```
//!
//! The schema is described in this crate's README.

mod batch;
mod db;
mod deletions;
mod dump;
mod error;
mod executions;
mod jsonl;
mod knowledge;
mod ops;
mod pending;
mod read_only;
mod relationships;
#[cfg(test)]
mod safety_tests;
mod schema;
mod server;
mod server_schema;
#[cfg(test)]
mod server_tests;
mod server_tls;
#[cfg(test)]
mod server_tls_tests;
mod server_url;
#[cfg(test)]
pub(crate) mod test_server;
#[cfg(test)]
mod tests;

use std::fmt;
use std::path::Path;
use std::str::FromStr;
use std::time::Duration;

use rusqlite::Connection;

use db::Db;

pub use deletions::Deletion;
pub use dump::{is_dump, DUMP_HEADER};
pub use error::StoreError;
pub use executions::{
    ActionStats, Attribute, AttributeArg, ExecutionFilter, ExecutionKey, Stats, TrainingData,
    TrainingRow,
};
pub use jsonl::Imported;
pub(crate) use knowledge::canonical_spec as canonical_refinement;
pub use knowledge::{AppliedRefinement, FitRecord, History, KbVersion, Refinement, RefinementSpec};
pub use ops::{StoreOp, StoreSnapshot};
pub use pending::PendingRename;
pub(crate) use relationships::canonical_spec as canonical_relationship;
pub use relationships::{Relationship, RelationshipSpec};
pub use server_url::{is_server_url, redact, ServerUrl};

/// Result of store operations.
pub type Result<T, E = StoreError> = std::result::Result<T, E>;

/// Id of a refinement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RefinementId(pub i64);

/// Id of an attribute relationship.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RelationshipId(pub i64);

impl fmt::Display for RefinementId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl fmt::Display for RelationshipId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The paper's statuses of a refinement (and of the KB version it made).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RefinementStatus {
    /// Applied, waiting for a success that confirms it.
    Temporary,
    /// Validated by a later success.
    Confirmed,
    /// Rejected (the learned value was already in the training data, or a
    /// later failure disproved it).
    Rejected,
}

impl RefinementStatus {
    /// The spelling used in the store and in reports.
    pub fn as_str(self) -> &'static str {
        match self {
            RefinementStatus::Temporary => "temporary",
            RefinementStatus::Confirmed => "confirmed",
            RefinementStatus::Rejected => "rejected",
        }
    }
}

impl fmt::Display for RefinementStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for RefinementStatus {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        [
            RefinementStatus::Temporary,
            RefinementStatus::Confirmed,
            RefinementStatus::Rejected,
        ]
        .into_iter()
        .find(|status| status.as_str() == text)
        .ok_or_else(|| {
            format!("unknown status `{text}`, expected `temporary`, `confirmed` or `rejected`")
        })
    }
}

/// An open experience store. Writes take `&mut self` because each one runs
/// in its own transaction on the single connection.
pub struct ExperienceStore {
    conn: Db,
    /// Savepoints opened so far, to name the next one.
    savepoints: u64,
}

/// How long a write waits for another process (an executor and the CLI on
/// the same file) to finish its transaction before giving up. A `refine`
/// holds the write lock for its whole batch, minutes on a large store, and
/// a writer that gave up sooner would fail where waiting succeeds (the
/// server's advisory lock waits too).
const BUSY_TIMEOUT: Duration = Duration::from_secs(600);

impl ExperienceStore {
    /// Opens the store at `path`, creating it if the file does not exist and
    /// migrating an older schema. A file that is not an experience store is
    /// refused with [`StoreError::NotAStore`] and left untouched. A
    /// `postgres://` URL opens (and creates) the store in that database.
    pub fn open(path: impl AsRef<Path>) -> Result<ExperienceStore> {
        let path = path.as_ref();
        if let Some(url) = ServerUrl::from_store_arg(path) {
            return server::open(&url, server::Access::ReadWrite);
        }
        if path.is_dir() {
            return Err(StoreError::NotAStore {
                path: path.to_owned(),
                reason: "it is a directory".to_owned(),
            });
        }
        let conn = Connection::open(path).map_err(|source| schema::open_error(path, source))?;
        Self::prepare(conn, path, "wal")
    }

    /// A store that lives in memory only (for tests and dry runs); SQLite has
    /// no WAL for it, everything else is the same.
    pub fn open_in_memory() -> Result<ExperienceStore> {
        let path = Path::new(":memory:");
        let conn =
            Connection::open_in_memory().map_err(|source| schema::open_error(path, source))?;
        Self::prepare(conn, path, "memory")
    }

    fn prepare(mut conn: Connection, path: &Path, journal_mode: &str) -> Result<ExperienceStore> {
        let configure = |conn: &Connection| -> rusqlite::Result<()> {
            conn.busy_timeout(BUSY_TIMEOUT)?;
            conn.pragma_update(None, "foreign_keys", true)?;
            // FULL makes each commit survive power loss too, not only a
            // killed process; executions arrive one per action, so the extra
            // fsync is cheap.
            conn.pragma_update(None, "synchronous", "FULL")
        };
        configure(&conn).map_err(|source| schema::open_error(path, source))?;
        schema::prepare(&mut conn, path, journal_mode)?;
        Ok(ExperienceStore::on(Db::sqlite(conn)))
    }

    fn on(conn: Db) -> ExperienceStore {
        ExperienceStore {
            conn,
            savepoints: 0,
        }
    }

    /// Runs SQLite's `integrity_check` and `foreign_key_check`. A server
    /// checks both itself on every write (its foreign keys are always on),
    /// so there it is the identity check of opening, done again.
    pub fn check_integrity(&self) -> Result<()> {
        let conn = match &self.conn.backend {
            db::Backend::Sqlite(conn) => conn,
            db::Backend::Postgres(_) => return server_schema::check(&self.conn),
        };
        let mut problems: Vec<String> = {
            let mut statement = conn.prepare("PRAGMA integrity_check")?;
            let rows = statement.query_map([], |row| row.get::<_, String>(0))?;
            rows.collect::<rusqlite::Result<Vec<_>>>()?
        };
        problems.retain(|line| line != "ok");
        let mut statement = conn.prepare("PRAGMA foreign_key_check")?;
        let dangling = statement.query_map([], |row| {
            Ok(format!(
                "row {} of table {} refers to a missing row of {}",
                row.get::<_, Option<i64>>(1)?
                    .map_or_else(|| "?".to_owned(), |it| it.to_string()),
                row.get::<_, String>(0)?,
                row.get::<_, String>(2)?
            ))
        })?;
        problems.extend(dangling.collect::<rusqlite::Result<Vec<_>>>()?);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(StoreError::Damaged(problems))
        }
    }

    #[cfg(test)]
    /// The schema version of the open file.
    pub(crate) fn schema_version(&self) -> Result<i64> {
        match &self.conn.backend {
            db::Backend::Sqlite(conn) => {
                Ok(conn.pragma_query_value(None, "user_version", |row| row.get(0))?)
            }
            db::Backend::Postgres(_) => server_schema::version(&self.conn),
        }
    }
}

/// Bound names that parse as a ground fluent are kept in canonical form, so
/// `(maxdis GRP)` and `(maxdis grp)` are the same bound; other names (for a
/// domain constant, say `grip/precondition-2`) are kept as given, trimmed.
pub(crate) fn canonical_bound(name: &str) -> Result<String> {
    let trimmed = require_text("bound", name)?;
    if trimmed.starts_with('(') {
        trimmed
            .parse::<crate::experience::GroundAtom>()
            .map(|key| key.to_string())
            .map_err(|err| StoreError::InvalidName {
                what: "bound".to_owned(),
                reason: err.to_string(),
            })
    } else {
        Ok(trimmed)
    }
}

/// A free-form name (attribute expression, relationship kind), trimmed and
/// not empty.
fn require_text(what: &str, text: &str) -> Result<String> {
    let trimmed = text.trim();
    if trimmed.is_empty() {
        Err(StoreError::InvalidName {
            what: what.to_owned(),
            reason: "it is empty".to_owned(),
        })
    } else {
        Ok(trimmed.to_owned())
    }
}

/// Action names are PDDL names, compared in lower case like everywhere else.
fn canonical_action(action: &str) -> Result<String> {
    if crate::experience::is_pddl_name(action) {
        Ok(action.to_ascii_lowercase())
    } else {
        Err(StoreError::InvalidName {
            what: "action".to_owned(),
            reason: format!(
                "`{action}` is not a PDDL name (a letter, then letters, digits, `-` or `_`)"
            ),
        })
    }
}

fn check_finite(what: impl fmt::Display, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(StoreError::NonFinite {
            what: what.to_string(),
            value,
        })
    }
}
