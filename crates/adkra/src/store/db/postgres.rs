//! The PostgreSQL back end: one blocking connection, its prepared
//! statements, and the values it sends and reads.
//!
//! The store is synchronous (every method runs to completion before the
//! caller goes on), so it uses the blocking `postgres` client; it runs the
//! async `tokio-postgres` on a private runtime, which no caller sees.

use std::cell::RefCell;
use std::collections::HashMap;
use std::error::Error;

use postgres::types::{IsNull, ToSql, Type};

use super::super::{Result, StoreError};
use super::{Row, Value};

/// The key of the advisory lock every write transaction takes first, so
/// writes to one store (one database) run one at a time, as SQLite's
/// write lock makes them on a file: ids numbered `MAX(id) + 1` stay unique
/// and a writer's picture of the store is only stale if someone else
/// committed before it took the lock, which the id checks at commit see
/// (`ConcurrentWrite`). It is "PDRX", the store's SQLite application id.
pub(crate) const STORE_LOCK: i64 = super::super::schema::APPLICATION_ID as i64;

/// An open connection to the server.
pub(crate) struct Server {
    client: RefCell<postgres::Client>,
    statements: RefCell<HashMap<String, postgres::Statement>>,
}

impl Server {
    pub(crate) fn new(client: postgres::Client) -> Server {
        Server {
            client: RefCell::new(client),
            statements: RefCell::new(HashMap::new()),
        }
    }

    fn statement(&self, sql: &str) -> Result<postgres::Statement> {
        if let Some(statement) = self.statements.borrow().get(sql) {
            return Ok(statement.clone());
        }
        let statement = self.client.borrow_mut().prepare(&numbered(sql))?;
        self.statements
            .borrow_mut()
            .insert(sql.to_owned(), statement.clone());
        Ok(statement)
    }

    pub(crate) fn execute(&self, sql: &str, params: &[Value]) -> Result<usize> {
        let statement = self.statement(sql)?;
        let params: Vec<&(dyn ToSql + Sync)> = params.iter().map(|it| it as _).collect();
        let n_changed = self.client.borrow_mut().execute(&statement, &params)?;
        Ok(usize::try_from(n_changed).unwrap_or(usize::MAX))
    }

    pub(crate) fn query(&self, sql: &str, params: &[Value]) -> Result<Vec<Row>> {
        let statement = self.statement(sql)?;
        let params: Vec<&(dyn ToSql + Sync)> = params.iter().map(|it| it as _).collect();
        let rows = self.client.borrow_mut().query(&statement, &params)?;
        rows.iter().map(decode_row).collect()
    }

    pub(crate) fn batch(&self, sql: &str) -> Result<()> {
        Ok(self.client.borrow_mut().batch_execute(sql)?)
    }

    /// Waits for the store's write lock; the server releases it when the
    /// transaction ends, however it ends (a killed client included).
    pub(crate) fn lock_store(&self) -> Result<()> {
        self.execute(
            "SELECT pg_advisory_xact_lock(?1)",
            &[Value::Int(STORE_LOCK)],
        )
        .map(|_| ())
    }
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
