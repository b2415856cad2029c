//! The store's schema, its migrations and the checks that recognise a file
//! as an experience store before anything writes to it.

use std::path::Path;

use rusqlite::{Connection, ErrorCode};

use super::error::StoreError;

/// `PRAGMA application_id` of an experience store ("PDRX" in ASCII), so a
/// SQLite file of another program is recognised and left alone.
pub(crate) const APPLICATION_ID: i32 = 0x5044_5258;

/// Migrations, in order. Migration `i` (0-based) takes the schema from
/// version `i` to `i + 1`; `PRAGMA user_version` holds the version reached.
/// Never edit a released migration: append a new one.
pub(crate) const MIGRATIONS: &[&str] = &[
    // 1: execution experience.
    "CREATE TABLE executions (
        id INTEGER PRIMARY KEY,
        action TEXT NOT NULL,
        args TEXT NOT NULL,          -- JSON array of object names
        outcome TEXT NOT NULL CHECK (outcome IN ('succeeded', 'failed', 'failed-unknown')),
        time REAL
    );
    CREATE INDEX executions_by_action ON executions (action, outcome);
    CREATE TABLE observations (
        execution INTEGER NOT NULL REFERENCES executions (id) ON DELETE CASCADE,
        fluent TEXT NOT NULL,        -- canonical `(name arg ...)`
        value REAL NOT NULL,
        PRIMARY KEY (execution, fluent)
    ) WITHOUT ROWID;",
    // 2: knowledge versions, refinements and attribute relationships.
    "CREATE TABLE kb_versions (
        id INTEGER PRIMARY KEY,
        parent INTEGER REFERENCES kb_versions (id),
        reverts_to INTEGER REFERENCES kb_versions (id),
        created REAL NOT NULL,       -- Unix seconds
        note TEXT NOT NULL,
        status TEXT NOT NULL CHECK (status IN ('temporary', 'confirmed', 'rejected'))
    );
    CREATE TABLE kb_bounds (
        kb_version INTEGER NOT NULL REFERENCES kb_versions (id) ON DELETE CASCADE,
        bound TEXT NOT NULL,
        value REAL NOT NULL,
        PRIMARY KEY (kb_version, bound)
    ) WITHOUT ROWID;
    ALTER TABLE executions ADD COLUMN kb_version INTEGER REFERENCES kb_versions (id);
    CREATE TABLE refinements (
        id INTEGER PRIMARY KEY,
        kb_version INTEGER UNIQUE REFERENCES kb_versions (id),
        action TEXT NOT NULL,
        attribute TEXT NOT NULL,
        bound TEXT NOT NULL,
        old_value REAL,
        new_value REAL NOT NULL,
        learned_value REAL NOT NULL,
        status TEXT NOT NULL CHECK (status IN ('temporary', 'confirmed', 'rejected')),
        reason TEXT NOT NULL,
        execution INTEGER REFERENCES executions (id)
    );
    CREATE TABLE relationships (
        id INTEGER PRIMARY KEY,
        action TEXT NOT NULL,
        master TEXT NOT NULL,
        slave TEXT NOT NULL,
        kind TEXT NOT NULL,
        params TEXT NOT NULL,        -- JSON
        UNIQUE (action, master, slave, kind)
    );",
    // 3: a learned precondition's coefficients are refined together, one KB
    // version each; all but the last hold part of it and name the last.
    "ALTER TABLE kb_versions ADD COLUMN part_of INTEGER REFERENCES kb_versions (id);",
    // 4: deleted executions stay on record (history shows them, and their
    // ids are never given out again); the renames of a refined pair of
    // files commit with the refinements, so a run killed between the two
    // renames is finished by the next one.
    "CREATE TABLE deleted_executions (
        id INTEGER PRIMARY KEY,
        execution INTEGER NOT NULL,  -- the id it had
        deleted REAL NOT NULL,       -- Unix seconds
        record TEXT NOT NULL         -- its JSON line, to import it back
    );
    CREATE TABLE pending_renames (
        temporary TEXT PRIMARY KEY,  -- a complete, synced file
        target TEXT NOT NULL
    );",
    // 5: a refinement fitted to noisy evidence keeps its fit: the boundary's
    // 95% interval and the readings' estimated noise (NULL for the other
    // learners), so `history` shows how sure each learned value is; an
    // execution run as an exploration probe (planned with optimistic
    // knowledge under a risk budget) says so.
    "ALTER TABLE refinements ADD COLUMN interval_lo REAL;
    ALTER TABLE refinements ADD COLUMN interval_hi REAL;
    ALTER TABLE refinements ADD COLUMN noise_sd REAL;
    ALTER TABLE executions ADD COLUMN probe INTEGER NOT NULL DEFAULT 0 CHECK (probe IN (0, 1));",
    // 6: each execution carries an idempotency key, chosen by its writer
    // before the first attempt, so a write retried after a COMMIT whose
    // outcome was unknown finds the row it already made instead of making
    // a second. Executions stored before have none (NULL, which the unique
    // index lets repeat).
    "ALTER TABLE executions ADD COLUMN idempotency_key TEXT;
    CREATE UNIQUE INDEX executions_by_key ON executions (idempotency_key);",
];

/// The schema version this program writes.
pub(crate) const LATEST_VERSION: i64 = MIGRATIONS.len() as i64;

/// What the file turned out to be.
pub(crate) enum Identity {
    /// An empty database (new file): ours to initialise.
    Fresh,
    /// An experience store at this schema version.
    Store { version: i64 },
}

/// Recognises the file and brings its schema up to date. Only reads until the
/// file is known to be ours (or empty), so a foreign file is never modified.
/// `journal_mode` is the mode to insist on: `wal` for a file, `memory` for
/// an in-memory database, which has no WAL.
pub(crate) fn prepare(
    conn: &mut Connection,
    path: &Path,
    journal_mode: &str,
) -> Result<(), StoreError> {
    // One read transaction, so the id, version and table list come from the
    // same snapshot even while another process is creating the file.
    let identity = {
        let snapshot = conn
            .transaction()
            .map_err(|source| open_error(path, source))?;
        identify(&snapshot, path)?
    };
    // WAL must be switched on outside a transaction; it persists in the file.
    let mode_set = switch_to_wal(conn).map_err(|source| open_error(path, source))?;
    if !mode_set.eq_ignore_ascii_case(journal_mode) {
        return Err(StoreError::NotAStore {
            path: path.to_owned(),
            reason: format!("cannot switch the journal to WAL mode (it stays `{mode_set}`)"),
        });
    }
    let from_version = match identity {
        Identity::Fresh => 0,
        Identity::Store { version } => version,
    };
    migrate(conn, from_version, LATEST_VERSION)
}

/// Switching the journal mode needs the file to itself for a moment, and
/// SQLite reports a concurrent first open (another process creating the
/// store) as busy at once, without waiting in the busy handler: so retry,
/// as long as the busy timeout would have waited.
fn switch_to_wal(conn: &Connection) -> rusqlite::Result<String> {
    let started = std::time::Instant::now();
    loop {
        match conn.pragma_update_and_check(None, "journal_mode", "WAL", |row| row.get(0)) {
            Err(rusqlite::Error::SqliteFailure(error, _))
                if error.code == rusqlite::ErrorCode::DatabaseBusy
                    && started.elapsed() < super::BUSY_TIMEOUT =>
            {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            other => return other,
        }
    }
}

pub(crate) fn identify(conn: &Connection, path: &Path) -> Result<Identity, StoreError> {
    let application_id: i32 = conn
        .pragma_query_value(None, "application_id", |row| row.get(0))
        .map_err(|source| open_error(path, source))?;
    let version: i64 = conn
        .pragma_query_value(None, "user_version", |row| row.get(0))
        .map_err(|source| open_error(path, source))?;
    let tables = table_names(conn).map_err(|source| open_error(path, source))?;
    if application_id == APPLICATION_ID {
        if version > LATEST_VERSION {
            return Err(StoreError::TooNew {
                path: path.to_owned(),
                found: version,
                supported: LATEST_VERSION,
            });
        }
        return Ok(Identity::Store { version });
    }
    if application_id == 0 && version == 0 && tables.is_empty() {
        return Ok(Identity::Fresh);
    }
    let reason = if application_id != 0 {
        format!("it belongs to another application (application_id {application_id:#x}, expected {APPLICATION_ID:#x})")
    } else {
        format!(
            "it is a SQLite database of another application (tables: {})",
            tables.join(", ")
        )
    };
    Err(StoreError::NotAStore {
        path: path.to_owned(),
        reason,
    })
}

fn table_names(conn: &Connection) -> rusqlite::Result<Vec<String>> {
    let mut statement =
        conn.prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")?;
    let names = statement.query_map([], |row| row.get(0))?;
    names.collect()
}

/// Applies migrations `from_version..to_version`, each in its own
/// transaction together with the version bump, so a crash leaves the file at
/// a whole version.
pub(crate) fn migrate(
    conn: &mut Connection,
    from_version: i64,
    to_version: i64,
) -> Result<(), StoreError> {
    for version in from_version..to_version {
        let migration_idx = version as usize;
        let apply = |conn: &mut Connection| -> rusqlite::Result<()> {
            let transaction =
                conn.transaction_with_behavior(rusqlite::TransactionBehavior::Immediate)?;
            // Another process opening the same new file may have migrated it
            // while this one waited for the write lock.
            let current: i64 =
                transaction.pragma_query_value(None, "user_version", |row| row.get(0))?;
            if current > version {
                return Ok(());
            }
            transaction.execute_batch(MIGRATIONS[migration_idx])?;
            transaction.pragma_update(None, "application_id", APPLICATION_ID)?;
            transaction.pragma_update(None, "user_version", version + 1)?;
            transaction.commit()
        };
        apply(conn).map_err(|source| StoreError::Migration {
            version: version + 1,
            source,
        })?;
    }
    Ok(())
}

/// Maps errors met while opening: a file SQLite cannot read as a database is
/// "not an experience store", anything else a plain open failure.
pub(crate) fn open_error(path: &Path, source: rusqlite::Error) -> StoreError {
    match source.sqlite_error_code() {
        Some(ErrorCode::NotADatabase | ErrorCode::DatabaseCorrupt) => StoreError::NotAStore {
            path: path.to_owned(),
            reason: format!("the file is not a readable SQLite database ({source})"),
        },
        _ => StoreError::Open {
            path: path.to_owned(),
            source,
        },
    }
}
