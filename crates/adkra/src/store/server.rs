//! Opening a store on a PostgreSQL server: connecting with the URL's
//! credentials, recognising the database as a store (or an empty one) and
//! bringing its schema up to date, as [`super::schema`] does for a file.

use super::db::postgres::{connect_patiently, connection_lost, Server};
use super::db::Db;
use super::server_schema::{self, Identity};
use super::server_tls::Connector;
use super::server_url::ServerUrl;
use super::{ExperienceStore, Result, StoreError};

/// Whether the store is opened to write or only to read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Access {
    ReadWrite,
    /// Every transaction of the session is read-only: the server refuses a
    /// write, as SQLite refuses one on a file opened `mode=ro`.
    ReadOnly,
}

pub(crate) fn open(url: &ServerUrl, access: Access) -> Result<ExperienceStore> {
    let db = Db::postgres(connect(url)?);
    let identity = server_schema::identify(&db, url)?;
    let from_version = match identity {
        // An older store is migrated even when opened to read, as a file is.
        Identity::Store { version } if version == server_schema::LATEST_VERSION => None,
        Identity::Store { version } => Some(version),
        // Reading never creates a store, on a server as in a file.
        Identity::Fresh if access == Access::ReadOnly => {
            return Err(StoreError::NoStore {
                location: url.redacted(),
            })
        }
        Identity::Fresh => Some(0),
    };
    if let Some(from_version) = from_version {
        server_schema::migrate(&db, url, from_version)?;
    }
    if access == Access::ReadOnly {
        db.batch("SET SESSION CHARACTERISTICS AS TRANSACTION READ ONLY")?;
    }
    Ok(ExperienceStore::on(db))
}

pub(crate) fn connect(url: &ServerUrl) -> Result<Server> {
    let (config, connector) = url.connection().map_err(|message| StoreError::OpenServer {
        url: url.redacted(),
        message,
    })?;
    let name = url.redacted();
    // A server being restarted (refusing connections, or starting up) is
    // waited for, as a lost connection is; a robot started before its
    // store's server should not fail for that.
    let client = connector
        .connect(&config)
        .or_else(|err| match connection_lost(&err) {
            true => connect_patiently(&connector, &config, &name, "cannot reach the server", &err),
            false => Err(err),
        })
        .map_err(|err| StoreError::OpenServer {
            url: url.redacted(),
            message: scrub_and_explain(&err, &config, &connector),
        })?;
    Ok(Server::new(client, config, connector, name))
}

/// [`scrub`], and what the TLS settings tell of the failure.
pub(crate) fn scrub_and_explain(
    err: &postgres::Error,
    config: &postgres::Config,
    connector: &Connector,
) -> String {
    let message = scrub(err, config);
    let host = match config.get_hosts().first() {
        Some(postgres::config::Host::Tcp(host)) => host.clone(),
        Some(postgres::config::Host::Unix(path)) => path.display().to_string(),
        None => "localhost".to_owned(),
    };
    match connector.explain(&message, &host) {
        Some(explanation) => format!("{message} ({explanation})"),
        None => message,
    }
}

/// A client error as text, with the password taken out should the server
/// or the client ever echo it.
fn scrub(err: &postgres::Error, config: &postgres::Config) -> String {
    let mut message = super::error::server_message(err);
    if let Some(password) = config
        .get_password()
        .and_then(|it| std::str::from_utf8(it).ok())
    {
        if !password.is_empty() {
            message = message.replace(password, "***");
        }
    }
    message
}
