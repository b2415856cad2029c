//! The schema on a PostgreSQL server: the same migrations as a file's
//! ([`super::schema::MIGRATIONS`]), put in PostgreSQL's words, and the table
//! that stands for SQLite's `application_id` and `user_version` header.

use super::db::{params, Db};
use super::schema::{APPLICATION_ID, MIGRATIONS};
use super::server_url::ServerUrl;
use super::{Result, StoreError};

pub(crate) use super::schema::LATEST_VERSION;

/// What the database (its current schema) turned out to be.
pub(crate) enum Identity {
    /// No tables at all: ours to initialise.
    Fresh,
    /// An experience store at this schema version.
    Store { version: i64 },
}

/// The header table: one row, created with the first migration.
const IDENTITY_TABLE: &str = "store_identity";

/// Migration `version_idx` in PostgreSQL's types. SQLite's `INTEGER` is 64
/// bits and its `REAL` a double; PostgreSQL's are 32 bits and a single, so
/// they become `BIGINT` and `DOUBLE PRECISION`. `WITHOUT ROWID` is SQLite's
/// storage choice and has no meaning there; `pending_renames` keeps the
/// order of its rows in a `rowid` column of its own, as SQLite keeps it in
/// its implicit one.
pub(crate) fn migration(version_idx: usize) -> String {
    MIGRATIONS[version_idx]
        .replace("INTEGER", "BIGINT")
        .replace(" REAL", " DOUBLE PRECISION")
        .replace(") WITHOUT ROWID;", ");")
        .replace(
            "CREATE TABLE pending_renames (",
            "CREATE TABLE pending_renames (\n        rowid BIGSERIAL,",
        )
}

fn tables(db: &Db) -> Result<Vec<String>> {
    db.query(
        "SELECT tablename::text FROM pg_catalog.pg_tables WHERE schemaname = current_schema() ORDER BY tablename",
        params![],
        |row| row.get(0),
    )
}

fn not_a_store(url: &ServerUrl, reason: String) -> StoreError {
    StoreError::NotAStore {
        path: url.redacted().into(),
        reason,
    }
}

/// Reads only: a database of another program is never modified.
pub(crate) fn identify(db: &Db, url: &ServerUrl) -> Result<Identity> {
    let tables = tables(db)?;
    if tables.is_empty() {
        return Ok(Identity::Fresh);
    }
    if !tables.iter().any(|it| it == IDENTITY_TABLE) {
        return Err(not_a_store(
            url,
            format!(
                "it is a PostgreSQL database of another application (tables: {})",
                tables.join(", ")
            ),
        ));
    }
    let (application_id, version) = header(db)?;
    if application_id != i64::from(APPLICATION_ID) {
        return Err(not_a_store(
            url,
            format!("it belongs to another application (application_id {application_id:#x}, expected {APPLICATION_ID:#x})"),
        ));
    }
    if version > LATEST_VERSION {
        return Err(StoreError::TooNew {
            path: url.redacted().into(),
            found: version,
            supported: LATEST_VERSION,
        });
    }
    Ok(Identity::Store { version })
}

fn header(db: &Db) -> Result<(i64, i64)> {
    db.query_row(
        "SELECT application_id, version FROM store_identity",
        params![],
        |row| Ok((row.get(0)?, row.get(1)?)),
    )
}

/// The schema version of the open store.
pub(crate) fn version(db: &Db) -> Result<i64> {
    Ok(header(db)?.1)
}

/// The store is still one this program reads.
pub(crate) fn check(db: &Db) -> Result<()> {
    let (application_id, version) = header(db)?;
    if application_id == i64::from(APPLICATION_ID) && version == LATEST_VERSION {
        Ok(())
    } else {
        Err(StoreError::Damaged(vec![format!(
            "store_identity says application {application_id:#x}, schema version {version}"
        )]))
    }
}

/// Applies migrations `from_version..LATEST_VERSION`, each in its own
/// transaction with the version bump and under the store's write lock, so
/// two robots opening a new database at once migrate it once.
pub(crate) fn migrate(db: &Db, url: &ServerUrl, from_version: i64) -> Result<()> {
    for version in from_version..LATEST_VERSION {
        let apply = || -> Result<()> {
            db.begin_write()?;
            let has_header = tables(db)?.iter().any(|it| it == IDENTITY_TABLE);
            let current = if has_header { version_in(db)? } else { 0 };
            if current > version {
                return db.commit();
            }
            if current == 0 && !has_header && !tables(db)?.is_empty() {
                // Someone else's tables appeared while this one waited.
                return Err(not_a_store(
                    url,
                    "tables of another application appeared while it was being created".to_owned(),
                ));
            }
            db.batch(&migration(version as usize))?;
            if has_header {
                db.execute(
                    "UPDATE store_identity SET version = ?1",
                    params![version + 1],
                )?;
            } else {
                db.batch(
                    "CREATE TABLE store_identity (application_id BIGINT NOT NULL, version BIGINT NOT NULL)",
                )?;
                db.execute(
                    "INSERT INTO store_identity (application_id, version) VALUES (?1, ?2)",
                    params![i64::from(APPLICATION_ID), version + 1],
                )?;
            }
            db.commit()
        };
        if let Err(err) = apply() {
            if db.in_transaction() {
                db.rollback();
            }
            return Err(match err {
                StoreError::NotAStore { .. } => err,
                other => StoreError::ServerMigration {
                    version: version + 1,
                    message: other.to_string(),
                },
            });
        }
    }
    Ok(())
}

fn version_in(db: &Db) -> Result<i64> {
    version(db)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_migration_speaks_postgresql_types() {
        for version_idx in 0..MIGRATIONS.len() {
            let text = migration(version_idx);
            for sqlite_only in ["INTEGER", " REAL", "WITHOUT ROWID"] {
                assert!(!text.contains(sqlite_only), "{sqlite_only} in {text}");
            }
        }
        assert!(migration(3).contains("rowid BIGSERIAL"));
    }
}
