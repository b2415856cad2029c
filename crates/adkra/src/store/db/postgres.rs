//! The PostgreSQL back end: one blocking connection, its prepared
//! statements, and the values it sends and reads.
//!
//! The store is synchronous (every method runs to completion before the
//! caller goes on), so it uses the blocking `postgres` client; it runs the
//! async `tokio-postgres` on a private runtime, which no caller sees.

use std::cell::RefCell;
use std::collections::HashMap;
use std::error::Error;
use std::time::{Duration, Instant};

use postgres::types::{IsNull, ToSql, Type};

use super::super::server_tls::Connector;
use super::super::{Result, StoreError};
use super::{Row, Value};

/// The key of the advisory lock every write transaction takes first, so
/// writes to one store (one database) run one at a time, as SQLite's
/// write lock makes them on a file: ids numbered `MAX(id) + 1` stay unique
/// and a writer's picture of the store is only stale if someone else
/// committed before it took the lock, which the id checks at commit see
/// (`ConcurrentWrite`). It is "PDRX", the store's SQLite application id.
pub(crate) const STORE_LOCK: i64 = super::super::schema::APPLICATION_ID as i64;

/// An open connection to the server, and what it takes to open it again.
pub(crate) struct Server {
    client: RefCell<postgres::Client>,
    /// Prepared on this connection; a new connection starts without.
    statements: RefCell<HashMap<String, postgres::Statement>>,
    config: postgres::Config,
    /// In the clear or over TLS, as the URL's `sslmode` asks.
    connector: Connector,
    /// The store's URL, redacted, for what is said on stderr.
    name: String,
}

/// How long a client keeps trying to reach a server that is not there (a
/// restart, a failover) before the error reaches the caller, unless the
/// URL's `connect_timeout` (or `PGCONNECT_TIMEOUT`) says otherwise.
const RECONNECT_FOR: Duration = Duration::from_secs(60);

/// Connects again after `cause` (`what` says what happened first), waiting
/// 0.1 s, 0.2 s, 0.4 s ... (at most 5 s) between attempts while the server
/// cannot be reached (refused, starting up, shutting down), for up to the
/// configured `connect_timeout` or [`RECONNECT_FOR`]; says so on stderr.
/// Anything else (a wrong password, a TLS failure) is returned at once.
pub(crate) fn connect_patiently(
    connector: &Connector,
    config: &postgres::Config,
    name: &str,
    what: &str,
    cause: &postgres::Error,
) -> std::result::Result<postgres::Client, postgres::Error> {
    let started = Instant::now();
    let wait_for = config
        .get_connect_timeout()
        .copied()
        .unwrap_or(RECONNECT_FOR);
    let mut delay = Duration::from_millis(100);
    let mut reason = super::super::error::server_message(cause);
    let mut what = what;
    loop {
        eprintln!(
            "experience store {name}: {what} ({reason}); trying again in {:.1} s",
            delay.as_secs_f64()
        );
        std::thread::sleep(delay);
        match connector.connect(config) {
            Ok(client) => return Ok(client),
            Err(err) if connection_lost(&err) && started.elapsed() < wait_for => {
                reason = super::super::error::server_message(&err);
                what = "cannot reach the server yet";
                delay = (delay * 2).min(Duration::from_secs(5));
            }
            Err(err) => return Err(err),
        }
    }
}

impl Server {
    pub(crate) fn new(
        client: postgres::Client,
        config: postgres::Config,
        connector: Connector,
        name: String,
    ) -> Server {
        Server {
            client: RefCell::new(client),
            statements: RefCell::new(HashMap::new()),
            config,
            connector,
            name,
        }
    }

    fn statement(&self, sql: &str) -> std::result::Result<postgres::Statement, postgres::Error> {
        if let Some(statement) = self.statements.borrow().get(sql) {
            return Ok(statement.clone());
        }
        let statement = self.client.borrow_mut().prepare(&numbered(sql))?;
        self.statements
            .borrow_mut()
            .insert(sql.to_owned(), statement.clone());
        Ok(statement)
    }

    /// Runs `operation`; a connection lost before it ran (`retry`: outside
    /// a transaction, where nothing of the caller's is lost with it) is
    /// opened again, with backoff, and the operation run once more.
    /// Inside a transaction the loss is the caller's error: the server has
    /// rolled the transaction back.
    fn run<T>(
        &self,
        retry: bool,
        mut operation: impl FnMut(&Server) -> std::result::Result<T, postgres::Error>,
    ) -> Result<T> {
        match operation(self) {
            Err(err) if retry && connection_lost(&err) => {
                self.reconnect(&err)?;
                Ok(operation(self)?)
            }
            other => Ok(other?),
        }
    }

    /// Opens a new connection, waiting as [`connect_patiently`] does.
    pub(crate) fn reconnect(&self, cause: &postgres::Error) -> Result<()> {
        let client = connect_patiently(
            &self.connector,
            &self.config,
            &self.name,
            "connection lost",
            cause,
        )?;
        *self.client.borrow_mut() = client;
        self.statements.borrow_mut().clear();
        eprintln!("experience store {}: reconnected", self.name);
        Ok(())
    }

    pub(crate) fn execute(&self, sql: &str, params: &[Value], retry: bool) -> Result<usize> {
        let params: Vec<&(dyn ToSql + Sync)> = params.iter().map(|it| it as _).collect();
        let n_changed = self.run(retry, |server| {
            let statement = server.statement(sql)?;
            server.client.borrow_mut().execute(&statement, &params)
        })?;
        Ok(usize::try_from(n_changed).unwrap_or(usize::MAX))
    }

    pub(crate) fn query(&self, sql: &str, params: &[Value], retry: bool) -> Result<Vec<Row>> {
        let params: Vec<&(dyn ToSql + Sync)> = params.iter().map(|it| it as _).collect();
        let rows = self.run(retry, |server| {
            let statement = server.statement(sql)?;
            server.client.borrow_mut().query(&statement, &params)
        })?;
        rows.iter().map(decode_row).collect()
    }

    pub(crate) fn batch(&self, sql: &str, retry: bool) -> Result<()> {
        self.run(retry, |server| {
            server.client.borrow_mut().batch_execute(sql)
        })
    }

    /// Waits for the store's write lock; the server releases it when the
    /// transaction ends, however it ends (a killed client included).
    pub(crate) fn lock_store(&self) -> Result<()> {
        self.execute(
            "SELECT pg_advisory_xact_lock(?1)",
            &[Value::Int(STORE_LOCK)],
            false,
        )
        .map(|_| ())
    }
}

/// Whether `err` means the connection is gone (closed, the server shut
/// down or restarting, the backend terminated), not that a statement failed.
pub(crate) fn connection_lost(err: &postgres::Error) -> bool {
    use postgres::error::SqlState;
    if err.is_closed() {
        return true;
    }
    if let Some(code) = err.code() {
        return [
            SqlState::ADMIN_SHUTDOWN,
            SqlState::CRASH_SHUTDOWN,
            SqlState::CANNOT_CONNECT_NOW,
        ]
        .contains(code);
    }
    let mut source = Error::source(err);
    while let Some(cause) = source {
        if cause.is::<std::io::Error>() {
            return true;
        }
        source = cause.source();
    }
    false
}

/// `?N` placeholders as PostgreSQL's `$N`. The store's statements hold no
/// `?` inside a string literal, so every `?` is a placeholder.
pub(crate) fn numbered(sql: &str) -> String {
    sql.replace('?', "$")
}

fn decode_row(row: &postgres::Row) -> Result<Row> {
    let mut values = Vec::with_capacity(row.len());
    for (column_idx, column) in row.columns().iter().enumerate() {
        let ty = column.type_();
        let value = if *ty == Type::INT8 {
            row.try_get::<_, Option<i64>>(column_idx)?
                .map_or(Value::Null, Value::Int)
        } else if *ty == Type::INT4 {
            row.try_get::<_, Option<i32>>(column_idx)?
                .map_or(Value::Null, |it| Value::Int(i64::from(it)))
        } else if *ty == Type::INT2 {
            row.try_get::<_, Option<i16>>(column_idx)?
                .map_or(Value::Null, |it| Value::Int(i64::from(it)))
        } else if *ty == Type::FLOAT8 {
            row.try_get::<_, Option<f64>>(column_idx)?
                .map_or(Value::Null, Value::Real)
        } else if *ty == Type::FLOAT4 {
            row.try_get::<_, Option<f32>>(column_idx)?
                .map_or(Value::Null, |it| Value::Real(f64::from(it)))
        } else if *ty == Type::BOOL {
            row.try_get::<_, Option<bool>>(column_idx)?
                .map_or(Value::Null, |it| Value::Int(i64::from(it)))
        } else if [Type::TEXT, Type::VARCHAR, Type::NAME, Type::BPCHAR].contains(ty) {
            row.try_get::<_, Option<String>>(column_idx)?
                .map_or(Value::Null, Value::Text)
        } else {
            return Err(StoreError::InvalidData(format!(
                "column `{}` has type {ty}, which the store does not use",
                column.name()
            )));
        };
        values.push(value);
    }
    Ok(Row(values))
}

/// Each value in the type the statement's parameter has, as SQLite would
/// convert it; a value that does not fit is an error, not a truncation.
impl ToSql for Value {
    fn to_sql(
        &self,
        ty: &Type,
        out: &mut bytes::BytesMut,
    ) -> std::result::Result<IsNull, Box<dyn Error + Sync + Send>> {
        match self {
            Value::Null => Ok(IsNull::Yes),
            Value::Int(it) if *ty == Type::INT8 => it.to_sql(ty, out),
            Value::Int(it) if *ty == Type::INT4 => i32::try_from(*it)?.to_sql(ty, out),
            Value::Int(it) if *ty == Type::INT2 => i16::try_from(*it)?.to_sql(ty, out),
            Value::Int(it) if *ty == Type::FLOAT8 => (*it as f64).to_sql(ty, out),
            Value::Int(it) if *ty == Type::BOOL => (*it != 0).to_sql(ty, out),
            Value::Real(it) if *ty == Type::FLOAT8 => it.to_sql(ty, out),
            Value::Text(it) => it.as_str().to_sql(ty, out),
            other => Err(format!("cannot send {other:?} as {ty}").into()),
        }
    }

    fn accepts(_ty: &Type) -> bool {
        true
    }

    postgres::types::to_sql_checked!();
}
