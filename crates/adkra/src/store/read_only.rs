//! Opening a store only to read it (`stats`, `export`, `history`): on a
//! read-only file or directory, and without leaving `-wal` or `-shm` files
//! behind.
//!
//! A WAL database normally needs its `-shm` index even to be read, and a
//! read-only connection that creates `-wal`/`-shm` cannot remove them when
//! it closes. So when neither exists (no connection has the store open, and
//! the last one checkpointed everything into the main file), the file is
//! opened `immutable`: SQLite reads it like a plain file and creates
//! nothing. When they exist, another connection is live (or died), and the
//! committed data may be in the WAL: then it is opened read-only the normal
//! way, through the existing index.

use std::path::{Path, PathBuf};

use rusqlite::{Connection, OpenFlags};

use super::schema::{self, Identity, LATEST_VERSION};
use super::{ExperienceStore, Result, StoreError, BUSY_TIMEOUT};

impl ExperienceStore {
    /// Opens an existing store for reading; writes through it fail. A store
    /// at an older schema (or an empty file) is opened with
    /// [`ExperienceStore::open`] instead, which migrates it.
    pub fn open_read_only(path: impl AsRef<Path>) -> Result<ExperienceStore> {
        let path = path.as_ref();
        if let Some(url) = super::ServerUrl::from_store_arg(path) {
            return super::server::open(&url, super::server::Access::ReadOnly);
        }
        if path.is_dir() {
            return Err(StoreError::NotAStore {
                path: path.to_owned(),
                reason: "it is a directory".to_owned(),
            });
        }
        let in_use = [sibling(path, "-wal"), sibling(path, "-shm")]
            .iter()
            .any(|it| it.exists());
        let mut uri = format!("file:{}?mode=ro", uri_path(path));
        if !in_use {
            uri.push_str("&immutable=1");
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_ONLY
            | OpenFlags::SQLITE_OPEN_URI
            | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let mut conn = Connection::open_with_flags(&uri, flags)
            .map_err(|source| schema::open_error(path, source))?;
        conn.busy_timeout(BUSY_TIMEOUT)
            .map_err(|source| schema::open_error(path, source))?;
        let identity = {
            let snapshot = conn
                .transaction()
                .map_err(|source| schema::open_error(path, source))?;
            schema::identify(&snapshot, path)?
        };
        match identity {
            Identity::Store { version } if version == LATEST_VERSION => {
                Ok(ExperienceStore::on(super::db::Db::sqlite(conn)))
            }
            Identity::Fresh | Identity::Store { .. } => {
                drop(conn);
                ExperienceStore::open(path)
            }
        }
    }
}

fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(suffix);
    PathBuf::from(name)
}

/// The path as a URI path: everything but unreserved characters and `/`
/// percent-encoded, so `?`, `#` and `%` in a file name stay part of it.
fn uri_path(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
    let mut res = String::new();
    for byte in absolute.as_os_str().as_encoded_bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                res.push(char::from(*byte))
            }
            _ => res.push_str(&format!("%{byte:02X}")),
        }
    }
    res
}
