//! The whole store as JSON Lines, to move it between back ends: a header
//! line, then every row of every table, one object a line. Restoring is
//! one transaction into an empty store, so a store is never merged into or
//! overwritten, and a bad line leaves nothing behind.
//!
//! ```text
//! {"pddl_refine_store":5}
//! {"table":"kb_versions","row":[1,null,null,1700000000.5,"input","confirmed",null]}
//! ```
//!
//! Rows are arrays in the column order of [`TABLES`]; integers are written
//! as integers and numbers as numbers with a fraction (`5.0`), so each value
//! comes back in its own type.

use std::io::{BufRead, Write};

use super::db::{params, Value};
use super::schema::LATEST_VERSION;
use super::{ExperienceStore, Result, StoreError};

/// Each table with its columns and the order its rows are written in,
/// parents before the rows that refer to them. `kb_versions.part_of`
/// names a later version, so it is restored after every version.
const TABLES: &[(&str, &[&str], &str)] = &[
    (
        "kb_versions",
        &[
            "id",
            "parent",
            "reverts_to",
            "created",
            "note",
            "status",
            "part_of",
        ],
        "id",
    ),
    (
        "kb_bounds",
        &["kb_version", "bound", "value"],
        "kb_version, bound",
    ),
    (
        "executions",
        &[
            "id",
            "action",
            "args",
            "outcome",
            "time",
            "kb_version",
            "probe",
        ],
        "id",
    ),
    (
        "observations",
        &["execution", "fluent", "value"],
        "execution, fluent",
    ),
    (
        "refinements",
        &[
            "id",
            "kb_version",
            "action",
            "attribute",
            "bound",
            "old_value",
            "new_value",
            "learned_value",
            "status",
            "reason",
            "execution",
            "interval_lo",
            "interval_hi",
            "noise_sd",
        ],
        "id",
    ),
    (
        "relationships",
        &["id", "action", "master", "slave", "kind", "params"],
        "id",
    ),
    (
        "deleted_executions",
        &["id", "execution", "deleted", "record"],
        "id",
    ),
    ("pending_renames", &["temporary", "target"], "rowid"),
];

/// The key of the header line, which tells a dump from an executions file.
pub const DUMP_HEADER: &str = "pddl_refine_store";

impl ExperienceStore {
    /// Writes every row of every table (see the module's documentation).
    /// Returns how many rows were written.
    pub fn export_all(&self, mut writer: impl Write) -> Result<usize> {
        let write_error = |source| StoreError::Io {
            context: "writing the export".to_owned(),
            source,
        };
        writeln!(
            writer,
            "{}",
            serde_json::json!({ DUMP_HEADER: LATEST_VERSION })
        )
        .map_err(write_error)?;
        let mut n_rows = 0;
        for (table, columns, order) in TABLES {
            let sql = format!(
                "SELECT {} FROM {table} ORDER BY {order}",
                columns.join(", ")
            );
            let rows = self.conn.query(&sql, params![], |row| Ok(row.clone()))?;
            for row in rows {
                let values: Vec<serde_json::Value> = (0..columns.len())
                    .map(|column_idx| to_json(&row.values()[column_idx]))
                    .collect();
                let line = serde_json::json!({ "table": table, "row": values });
                writeln!(writer, "{line}").map_err(write_error)?;
                n_rows += 1;
            }
        }
        writer.flush().map_err(write_error)?;
        Ok(n_rows)
    }

    /// Restores a dump written by [`ExperienceStore::export_all`] into this
    /// store, which must be empty; all or nothing. Returns how many rows
    /// were restored.
    pub fn import_all(&mut self, reader: impl BufRead) -> Result<usize> {
        let stats = self.stats()?;
        let n_deletions = self.deletions()?.len();
        if !stats.per_action.is_empty()
            || stats.n_kb_versions > 0
            || stats.n_refinements > 0
            || stats.n_relationships > 0
            || n_deletions > 0
        {
            return Err(StoreError::Import {
                line: 1,
                column: None,
                message: "a whole store is restored only into an empty one, and this one holds data; nothing imported".to_owned(),
            });
        }
        let transaction = self.write_transaction()?;
        let mut n_rows = 0;
        let mut part_of = Vec::new();
        let mut header_seen = false;
        for (line_idx, line) in reader.lines().enumerate() {
            let line_number = line_idx + 1;
            let bad = |message: String| StoreError::Import {
                line: line_number,
                column: None,
                message,
            };
            let line = line.map_err(|source| StoreError::Io {
                context: format!("reading line {line_number}"),
                source,
            })?;
            if line.trim().is_empty() {
                continue;
            }
            let object: DumpLine =
                serde_json::from_str(&line).map_err(|err| StoreError::Import {
                    line: line_number,
                    column: Some(err.column()),
                    message: err.to_string(),
                })?;
            if !header_seen {
                let version = object.header;
                match version {
                    Some(version) if version == LATEST_VERSION => header_seen = true,
                    Some(version) => {
                        return Err(bad(format!(
                            "the dump is of schema version {version}; this program restores version {LATEST_VERSION}"
                        )))
                    }
                    None => return Err(bad(format!("expected the header {{\"{DUMP_HEADER}\":{LATEST_VERSION}}}"))),
                }
                continue;
            }
            let (Some(table), Some(row)) = (object.table.as_deref(), object.row.as_ref()) else {
                return Err(bad(
                    "expected {\"table\": NAME, \"row\": [VALUES]}".to_owned()
                ));
            };
            let Some((_, columns, _)) = TABLES.iter().find(|(name, _, _)| *name == table) else {
                return Err(bad(format!("unknown table `{table}`")));
            };
            if row.len() != columns.len() {
                return Err(bad(format!(
                    "a row of `{table}` has {} values, expected {}",
                    row.len(),
                    columns.len()
                )));
            }
            let mut values = row
                .iter()
                .map(|it| {
                    from_json(it.get())
                        .ok_or_else(|| bad(format!("`{}` is not a column value", it.get())))
                })
                .collect::<Result<Vec<_>>>()?;
            if table == "kb_versions" {
                let later = std::mem::replace(&mut values[6], Value::Null);
                if later != Value::Null {
                    part_of.push((values[0].clone(), later));
                }
            }
            let placeholders: Vec<String> =
                (1..=columns.len()).map(|it| format!("?{it}")).collect();
            let sql = format!(
                "INSERT INTO {table} ({}) VALUES ({})",
                columns.join(", "),
                placeholders.join(", ")
            );
            transaction
                .execute(&sql, &values)
                .map_err(|err| bad(err.to_string()))?;
            n_rows += 1;
        }
        if !header_seen {
            return Err(StoreError::Import {
                line: 1,
                column: None,
                message: "the file is empty, not a store dump".to_owned(),
            });
        }
        for (id, whole) in part_of {
            transaction.execute(
                "UPDATE kb_versions SET part_of = ?1 WHERE id = ?2",
                &[whole, id],
            )?;
        }
        transaction.commit()?;
        Ok(n_rows)
    }
}

/// Whether the first non-blank line of `text` is a dump's header.
pub fn is_dump(first_line: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(first_line)
        .ok()
        .is_some_and(|it| it.get(DUMP_HEADER).is_some())
}

fn to_json(value: &Value) -> serde_json::Value {
    match value {
        Value::Null => serde_json::Value::Null,
        Value::Int(it) => (*it).into(),
        // serde_json writes a whole f64 as `5.0`, so it reads back as a number.
        Value::Real(it) => {
            serde_json::Number::from_f64(*it).map_or(serde_json::Value::Null, Into::into)
        }
        Value::Text(it) => it.clone().into(),
    }
}

/// One line of a dump: the header or a row, each value as its text.
#[derive(serde::Deserialize)]
struct DumpLine {
    #[serde(rename = "pddl_refine_store")]
    header: Option<i64>,
    table: Option<String>,
    row: Option<Vec<Box<serde_json::value::RawValue>>>,
}

/// A value from its JSON text: numbers through the standard library's
/// exact parser, an integer only when written without a fraction or
/// exponent.
fn from_json(text: &str) -> Option<Value> {
    match serde_json::from_str::<serde_json::Value>(text).ok()? {
        serde_json::Value::Null => Some(Value::Null),
        serde_json::Value::Number(_) => {
            if text.contains(['.', 'e', 'E']) {
                text.parse().ok().map(Value::Real)
            } else {
                text.parse().ok().map(Value::Int)
            }
        }
        serde_json::Value::String(it) => Some(Value::Text(it)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::super::test_server::{self, Backend};
    use super::super::{PendingRename, RefinementSpec, RelationshipSpec};
    use super::*;
    use crate::experience::{parse_json_line, ExecutionId};

    fn open(backend: Backend) -> ExperienceStore {
        match backend {
            Backend::Sqlite => ExperienceStore::open_in_memory().unwrap(),
            Backend::Postgres => ExperienceStore::open(test_server::fresh_database()).unwrap(),
        }
    }

    fn spec(bound: &str, old_value: Option<f64>, new_value: f64) -> RefinementSpec {
        RefinementSpec {
            action: "grip".into(),
            attribute: "(dist_to ?2 ?3)".into(),
            bound: bound.into(),
            old_value,
            new_value,
            learned_value: new_value + 0.25,
            reason: "test".into(),
            execution: Some(ExecutionId(2)),
            fit: None,
        }
    }

    /// A store with rows in every table.
    fn filled(backend: Backend) -> ExperienceStore {
        let mut store = open(backend);
        let input = store
            .create_kb_version(
                None,
                &BTreeMap::from([("(maxdis grp)".to_owned(), 27.0)]),
                "input",
            )
            .unwrap();
        for (outcome, distance, probe) in [
            ("succeeded", 18.0, "false"),
            ("failed", 26.5, "true"),
            ("succeeded", 3.0, "false"),
        ] {
            let line = format!(
                r#"{{"action": "grip", "args": ["nao", "cup", "wp2", "wp1", "grp"], "outcome": "{outcome}", "observed": {{"(dist_to wp2 wp1)": {distance}, "(hwangle nao)": -5}}, "time": 1700000000.5, "kb_version": 1, "probe": {probe}}}"#
            );
            store
                .insert_execution(&parse_json_line(&line).unwrap())
                .unwrap();
        }
        let applied = store
            .apply_refinements(
                input,
                &[spec("(a1 grp)", None, 1.5), spec("(a0 grp)", None, -2.0)],
                "line",
            )
            .unwrap();
        let mut fitted = spec("(maxdis grp)", Some(27.0), 24.0);
        fitted.fit = Some(super::super::FitRecord {
            interval: (23.5, 24.5),
            noise_sd: 0.3,
        });
        store
            .apply_refinement(applied[1].kb_version, &fitted, "fit")
            .unwrap();
        store
            .add_relationship(&RelationshipSpec {
                action: "grip".into(),
                master: "(dist_to ?2 ?3)".into(),
                slave: "(hwangle ?0)".into(),
                kind: "inverse".into(),
                params: serde_json::json!({"k": 2.5}),
            })
            .unwrap();
        // Numbers serde_json's own float parser reads one unit in the last
        // place off; the dump must bring each back exactly.
        let awkward = (0..200).map(|it| {
            let value = 1_798_124_429.0 + f64::from(it) * 0.001_123_7;
            (format!("(v{it} grp)"), value)
        });
        store
            .create_kb_version(Some(input), &awkward.collect(), "awkward numbers")
            .unwrap();
        store.delete_executions(&[ExecutionId(3)]).unwrap();
        store
            .add_pending_renames(&[PendingRename {
                temporary: ".b.tmp".into(),
                target: "b".into(),
            }])
            .unwrap();
        store
    }

    fn dump(store: &ExperienceStore) -> String {
        let mut out = Vec::new();
        store.export_all(&mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn round_trip(from: Backend, to: Backend) {
        let original = filled(from);
        let text = dump(&original);
        assert!(is_dump(text.lines().next().unwrap()));
        let mut copy = open(to);
        let n_rows = copy.import_all(text.as_bytes()).unwrap();
        assert_eq!(n_rows, text.lines().count() - 1);
        assert_eq!(dump(&copy), text, "{from:?} -> {to:?}");
        assert_eq!(copy.history().unwrap(), original.history().unwrap());
        assert_eq!(copy.deletions().unwrap(), original.deletions().unwrap());
        assert_eq!(
            copy.pending_renames().unwrap(),
            original.pending_renames().unwrap()
        );
        assert_eq!(copy.snapshot().unwrap(), original.snapshot().unwrap());
        copy.check_integrity().unwrap();
        for table in [
            "kb_versions",
            "kb_bounds",
            "executions",
            "observations",
            "refinements",
            "relationships",
            "deleted_executions",
            "pending_renames",
        ] {
            assert!(
                text.contains(&format!("\"table\":\"{table}\"")),
                "no row of {table}"
            );
        }
        // Restoring again, into the copy that now holds it, is refused.
        let err = copy.import_all(text.as_bytes()).unwrap_err();
        assert!(err.to_string().contains("only into an empty one"), "{err}");
    }

    #[test]
    fn a_dump_restores_every_table_on_sqlite() {
        round_trip(Backend::Sqlite, Backend::Sqlite);
    }

    #[test]
    fn a_dump_moves_a_store_between_back_ends() {
        if test_server::server_url().is_none() {
            return;
        }
        round_trip(Backend::Sqlite, Backend::Postgres);
        round_trip(Backend::Postgres, Backend::Sqlite);
    }

    #[test]
    fn a_bad_dump_line_restores_nothing() {
        let text = dump(&filled(Backend::Sqlite));
        let broken = text.replacen("\"table\":\"refinements\"", "\"table\":\"nonsense\"", 1);
        let mut copy = open(Backend::Sqlite);
        let err = copy.import_all(broken.as_bytes()).unwrap_err();
        assert!(
            err.to_string().contains("unknown table `nonsense`"),
            "{err}"
        );
        assert_eq!(copy.stats().unwrap(), super::super::Stats::default());
        assert!(copy.kb_versions().unwrap().is_empty());
    }
}
