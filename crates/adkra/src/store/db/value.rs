//! Values and rows as both back ends hand them over.

use super::super::{Result, StoreError};

/// A parameter or a column value. SQLite's storage classes, which are also
/// all the store's PostgreSQL columns hold (`BIGINT`, `DOUBLE PRECISION`,
/// `TEXT`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    Null,
    Int(i64),
    Real(f64),
    Text(String),
}

impl From<i64> for Value {
    fn from(value: i64) -> Value {
        Value::Int(value)
    }
}

impl From<f64> for Value {
    fn from(value: f64) -> Value {
        Value::Real(value)
    }
}

/// Stored as 0 or 1, as rusqlite stores a `bool`.
impl From<bool> for Value {
    fn from(value: bool) -> Value {
        Value::Int(i64::from(value))
    }
}

impl From<&str> for Value {
    fn from(value: &str) -> Value {
        Value::Text(value.to_owned())
    }
}

impl From<String> for Value {
    fn from(value: String) -> Value {
        Value::Text(value)
    }
}

impl From<&String> for Value {
    fn from(value: &String) -> Value {
        Value::Text(value.clone())
    }
}

impl<T: Into<Value>> From<Option<T>> for Value {
    fn from(value: Option<T>) -> Value {
        value.map_or(Value::Null, Into::into)
    }
}

impl rusqlite::ToSql for Value {
    fn to_sql(&self, assign: rusqlite::types::Assign<'_>) -> rusqlite::Result<()> {
        use rusqlite::types::ValueRef;
        match self {
            Value::Null => ValueRef::Null,
            Value::Int(it) => ValueRef::Integer(*it),
            Value::Real(it) => ValueRef::Real(*it),
            Value::Text(it) => ValueRef::Text(it.as_bytes()),
        }
        .to_sql(assign)
    }
}

/// One row of a result.
#[derive(Debug, Clone)]
pub(crate) struct Row(pub(super) Vec<Value>);

impl Row {
    pub(super) fn from_sqlite(row: &rusqlite::Row<'_>, n_columns: usize) -> Result<Row> {
        use rusqlite::types::ValueRef;
        let mut values = Vec::with_capacity(n_columns);
        for column_idx in 0..n_columns {
            values.push(match row.get_ref(column_idx)? {
                ValueRef::Null => Value::Null,
                ValueRef::Integer(it) => Value::Int(it),
                ValueRef::Real(it) => Value::Real(it),
                ValueRef::Text(bytes) => Value::Text(
                    std::str::from_utf8(bytes)
                        .map_err(|err| {
                            StoreError::Sqlite(rusqlite::Error::Utf8Error(column_idx, err))
                        })?
                        .to_owned(),
                ),
                ValueRef::Blob(_) => {
                    return Err(StoreError::InvalidData(format!(
                        "column {column_idx} holds a blob"
                    )))
                }
            });
        }
        Ok(Row(values))
    }

    /// Every column's value, in order.
    pub(crate) fn values(&self) -> &[Value] {
        &self.0
    }

    /// The value of column `column_idx` as a `T`.
    pub(crate) fn get<T: FromValue>(&self, column_idx: usize) -> Result<T> {
        let value = self.0.get(column_idx).unwrap_or(&Value::Null);
        T::from_value(value).ok_or_else(|| {
            StoreError::InvalidData(format!(
                "column {column_idx} holds {value:?}, expected {}",
                T::EXPECTED
            ))
        })
    }
}

/// A column type the store reads.
pub(crate) trait FromValue: Sized {
    /// What a mismatch expected, for the error.
    const EXPECTED: &'static str;
    fn from_value(value: &Value) -> Option<Self>;
}

impl FromValue for i64 {
    const EXPECTED: &'static str = "an integer";
    fn from_value(value: &Value) -> Option<i64> {
        match value {
            Value::Int(it) => Some(*it),
            _ => None,
        }
    }
}

impl FromValue for i32 {
    const EXPECTED: &'static str = "a 32-bit integer";
    fn from_value(value: &Value) -> Option<i32> {
        i64::from_value(value).and_then(|it| i32::try_from(it).ok())
    }
}

/// An integer column read as a number is its value, as rusqlite reads it.
impl FromValue for f64 {
    const EXPECTED: &'static str = "a number";
    fn from_value(value: &Value) -> Option<f64> {
        match value {
            Value::Real(it) => Some(*it),
            Value::Int(it) => Some(*it as f64),
            _ => None,
        }
    }
}

impl FromValue for bool {
    const EXPECTED: &'static str = "0 or 1";
    fn from_value(value: &Value) -> Option<bool> {
        i64::from_value(value).map(|it| it != 0)
    }
}

impl FromValue for String {
    const EXPECTED: &'static str = "text";
    fn from_value(value: &Value) -> Option<String> {
        match value {
            Value::Text(it) => Some(it.clone()),
            _ => None,
        }
    }
}

impl<T: FromValue> FromValue for Option<T> {
    const EXPECTED: &'static str = T::EXPECTED;
    fn from_value(value: &Value) -> Option<Option<T>> {
        match value {
            Value::Null => Some(None),
            other => T::from_value(other).map(Some),
        }
    }
}
