//! Executions and their observations: inserting, querying, the training
//! data view and counts.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use crate::experience::{Execution, ExecutionId, GroundAtom, KbVersionId, Outcome};

use super::db::{params, Db};
use super::{canonical_action, ExperienceStore, Result, StoreError};

/// Which executions [`ExperienceStore::executions`] returns; `None` matches all.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ExecutionFilter {
    /// Only this action (matched case-insensitively).
    pub action: Option<String>,
    /// Only this outcome.
    pub outcome: Option<Outcome>,
}

/// One column of the training data: an observed fluent lifted to the
/// action's parameters, so `(dist_to wp2 wp1)` observed for
/// `grip nao cup wp2 wp1 grp` becomes `(dist_to ?2 ?3)`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Attribute {
    /// Fluent name.
    pub name: String,
    /// Fluent arguments.
    pub args: Vec<AttributeArg>,
}

/// An argument of a lifted attribute.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AttributeArg {
    /// The action's parameter at this position, counting from 0. An object
    /// passed for several parameters maps to the first of them.
    Param(usize),
    /// An object that is not an argument of the action (a constant).
    Object(String),
}

impl fmt::Display for Attribute {
    /// `(name ?i obj ...)`, with `?i` the action's i-th parameter from 0.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.name)?;
        for arg in &self.args {
            match arg {
                AttributeArg::Param(param_idx) => write!(f, " ?{param_idx}")?,
                AttributeArg::Object(object) => write!(f, " {object}")?,
            }
        }
        f.write_str(")")
    }
}

impl Attribute {
    /// Lifts a ground fluent observed while running an action with `args`.
    pub fn lift(fluent: &GroundAtom, args: &[String]) -> Attribute {
        let args = fluent
            .args()
            .iter()
            .map(|object| match args.iter().position(|arg| arg == object) {
                Some(param_idx) => AttributeArg::Param(param_idx),
                None => AttributeArg::Object(object.clone()),
            })
            .collect();
        Attribute {
            name: fluent.name().to_owned(),
            args,
        }
    }
}

/// The paper's TD for one action: the successful executions as rows over the
/// union of the attributes any of them observed.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingData {
    /// The action, lower case.
    pub action: String,
    /// Columns, sorted.
    pub attributes: Vec<Attribute>,
    /// One row per successful execution, in insertion order.
    pub rows: Vec<TrainingRow>,
}

/// One successful execution in [`TrainingData`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingRow {
    /// The execution.
    pub execution: ExecutionId,
    /// Value per attribute column; `None` where that execution did not observe it.
    pub values: Vec<Option<f64>>,
}

impl TrainingData {
    /// The column of one attribute, if any execution observed it.
    pub fn column(&self, attribute: &Attribute) -> Option<Vec<Option<f64>>> {
        let column_idx = self.attributes.iter().position(|it| it == attribute)?;
        Some(self.rows.iter().map(|row| row.values[column_idx]).collect())
    }
}

/// Counts of executions per outcome for one action.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ActionStats {
    /// The action.
    pub action: String,
    /// Successful executions (the training data).
    pub succeeded: u64,
    /// Failed executions.
    pub failed: u64,
    /// Executions with unknown result.
    pub failed_unknown: u64,
}

/// What the store holds, in numbers.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Stats {
    /// Per action, sorted by name.
    pub per_action: Vec<ActionStats>,
    /// KB versions.
    pub n_kb_versions: u64,
    /// Refinements (any status).
    pub n_refinements: u64,
    /// Attribute relationships.
    pub n_relationships: u64,
}

/// An execution's idempotency key: chosen by its writer before the first
/// attempt to store it, and stored with it, so an attempt whose outcome the
/// writer never learned (the connection lost during the COMMIT) can be made
/// again and is matched to the row it made, never stored twice.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ExecutionKey(String);

impl ExecutionKey {
    /// A new key, 128 bits from the standard library's randomly seeded
    /// hashers over this process, the time and a counter: unique across
    /// robots and restarts without a dependency for random numbers.
    pub fn random() -> ExecutionKey {
        use std::hash::BuildHasher;
        use std::sync::atomic::{AtomicU64, Ordering};
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |it| it.as_nanos());
        let seed = (
            std::process::id(),
            nanos,
            COUNTER.fetch_add(1, Ordering::Relaxed),
        );
        let high = std::collections::hash_map::RandomState::new().hash_one(seed);
        let low = std::collections::hash_map::RandomState::new().hash_one(seed);
        ExecutionKey(format!("{high:016x}{low:016x}"))
    }

    /// A key the caller keeps (1 to 64 letters, digits, `-` or `_`): a
    /// robot that writes it down before sending can send again after a
    /// restart.
    pub fn new(text: &str) -> Result<ExecutionKey> {
        let valid = (1..=64).contains(&text.len())
            && text
                .bytes()
                .all(|it| it.is_ascii_alphanumeric() || it == b'-' || it == b'_');
        if valid {
            Ok(ExecutionKey(text.to_owned()))
        } else {
            Err(StoreError::InvalidKey(text.to_owned()))
        }
    }

    /// The key of the execution on line `line_number` of an imported file
    /// whose lines up to that one hash to `digest` (see
    /// [`ExperienceStore::import_jsonl_checked`]).
    pub(super) fn of_import_line(digest: &[u8; 16], line_number: usize) -> ExecutionKey {
        let hex: String = digest.iter().map(|it| format!("{it:02x}")).collect();
        ExecutionKey(format!("import-{hex}-{line_number}"))
    }

    /// The key as stored.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for ExecutionKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// How many times a keyed write whose COMMIT outcome was unknown is made
/// again (each on a new connection, after the reconnect's own backoff).
const UNKNOWN_OUTCOME_ATTEMPTS: usize = 5;

impl ExperienceStore {
    /// Stores one execution in its own transaction and returns its id (the
    /// record's own id when it has one), under a new idempotency key.
    pub fn insert_execution(&mut self, execution: &Execution) -> Result<ExecutionId> {
        self.insert_execution_once(execution, &ExecutionKey::random())
    }

    /// Stores one execution under `key`, once: an execution already stored
    /// under it is returned, not stored again (a key naming a different
    /// execution is [`StoreError::KeyReused`]). On a server, a COMMIT
    /// whose outcome is unknown (the connection lost while it was sent) is
    /// followed by the same keyed write on a new connection, which finds
    /// the row if the COMMIT landed and stores it if not. Inside a batch
    /// nothing is retried: the batch went with the connection.
    pub fn insert_execution_once(
        &mut self,
        execution: &Execution,
        key: &ExecutionKey,
    ) -> Result<ExecutionId> {
        let unknown = format!(
            "the outcome of storing the execution with key {key} is unknown; writing it again, matched by its key"
        );
        let ((id, _), _) = self.write_keyed(&unknown, |transaction| {
            insert_keyed_in(transaction, execution, key)
        })?;
        Ok(id)
    }

    /// Runs the keyed `write` in its own transaction (see
    /// [`ExperienceStore::write`]); when the COMMIT's outcome is unknown it
    /// says `unknown` on stderr and makes the write again on a new
    /// connection, where the keys find whatever landed. Returns the value
    /// and, if an earlier attempt's COMMIT went unanswered, what that
    /// attempt computed. Inside a batch nothing is retried: the batch went
    /// with the connection.
    pub(super) fn write_keyed<T: Clone>(
        &mut self,
        unknown: &str,
        mut write: impl FnMut(&Db) -> Result<T>,
    ) -> Result<(T, Option<T>)> {
        let in_batch = self.conn.in_transaction();
        let mut attempt = 0;
        let mut unanswered = None;
        loop {
            attempt += 1;
            let mut made = None;
            let outcome = self.write(|transaction| {
                let value = write(transaction)?;
                made = Some(value.clone());
                Ok(value)
            });
            match outcome {
                Err(err)
                    if !in_batch
                        && attempt < UNKNOWN_OUTCOME_ATTEMPTS
                        && Db::lost_connection(&err) =>
                {
                    eprintln!("{err}: {unknown}");
                    unanswered = made.or(unanswered);
                }
                other => return other.map(|value| (value, unanswered)),
            }
        }
    }

    /// Executions matching `filter`, in id order, with their observations.
    pub fn executions(&self, filter: &ExecutionFilter) -> Result<Vec<Execution>> {
        self.query_executions(filter, None)
    }

    /// One execution by id.
    pub fn execution(&self, id: ExecutionId) -> Result<Execution> {
        let mut found = self.query_executions(&ExecutionFilter::default(), Some(id))?;
        found.pop().ok_or(StoreError::UnknownExecution(id))
    }

    /// The executions stored after `after` (all of them for `None`), in id
    /// order: what a fleet's engine has not seen yet. Ids only grow (each
    /// is one more than the largest, chosen under the store's write lock),
    /// so nothing committed before the newest id read is ever skipped.
    pub fn executions_after(&self, after: Option<ExecutionId>) -> Result<Vec<Execution>> {
        self.query_executions_from(&ExecutionFilter::default(), None, after)
    }

    fn query_executions(
        &self,
        filter: &ExecutionFilter,
        only_id: Option<ExecutionId>,
    ) -> Result<Vec<Execution>> {
        self.query_executions_from(filter, only_id, None)
    }

    fn query_executions_from(
        &self,
        filter: &ExecutionFilter,
        only_id: Option<ExecutionId>,
        after: Option<ExecutionId>,
    ) -> Result<Vec<Execution>> {
        query_executions_in(&self.conn, filter, only_id, after)
    }

    /// The training data of `action`: its successful executions as rows of
    /// lifted attribute values.
    pub fn training_data(&self, action: &str) -> Result<TrainingData> {
        let action = canonical_action(action)?;
        let filter = ExecutionFilter {
            action: Some(action.clone()),
            outcome: Some(Outcome::Succeeded),
        };
        let executions = self.executions(&filter)?;
        let lifted: Vec<(ExecutionId, BTreeMap<Attribute, f64>)> = executions
            .iter()
            .map(|execution| {
                let values = execution
                    .observed
                    .iter()
                    .map(|(fluent, value)| (Attribute::lift(fluent, &execution.args), *value))
                    .collect();
                (execution.id.unwrap_or(ExecutionId(0)), values)
            })
            .collect();
        let attributes: Vec<Attribute> = lifted
            .iter()
            .flat_map(|(_, values)| values.keys().cloned())
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let rows = lifted
            .into_iter()
            .map(|(execution, values)| TrainingRow {
                execution,
                values: attributes
                    .iter()
                    .map(|attribute| values.get(attribute).copied())
                    .collect(),
            })
            .collect();
        Ok(TrainingData {
            action,
            attributes,
            rows,
        })
    }

    /// Execution counts per action and outcome, and the sizes of the other tables.
    pub fn stats(&self) -> Result<Stats> {
        let mut per_action: BTreeMap<String, ActionStats> = BTreeMap::new();
        let rows = self.conn.query(
            "SELECT action, outcome, COUNT(*) FROM executions GROUP BY action, outcome",
            params![],
            |row| {
                Ok((
                    row.get::<String>(0)?,
                    row.get::<String>(1)?,
                    count_of(row.get(2)?),
                ))
            },
        )?;
        for (action, outcome, count) in rows {
            let entry = per_action
                .entry(action.clone())
                .or_insert_with(|| ActionStats {
                    action,
                    ..ActionStats::default()
                });
            match outcome.parse().map_err(StoreError::InvalidData)? {
                Outcome::Succeeded => entry.succeeded = count,
                Outcome::Failed => entry.failed = count,
                Outcome::FailedUnknown => entry.failed_unknown = count,
            }
        }
        let count = |table: &str| -> Result<u64> {
            let count: i64 = self.conn.query_row(
                &format!("SELECT COUNT(*) FROM {table}"),
                params![],
                |row| row.get(0),
            )?;
            Ok(count_of(count))
        };
        Ok(Stats {
            per_action: per_action.into_values().collect(),
            n_kb_versions: count("kb_versions")?,
            n_refinements: count("refinements")?,
            n_relationships: count("relationships")?,
        })
    }
}

/// SQLite counts are `i64` and never negative.
fn count_of(count: i64) -> u64 {
    u64::try_from(count).unwrap_or(0)
}

/// Inserts inside a caller's transaction (so an import is all or nothing).
/// Stores `execution` under `key` unless an execution is stored under it
/// already, which is then returned if it is the same one; the flag says
/// whether this call stored it.
pub(super) fn insert_keyed_in(
    transaction: &Db,
    execution: &Execution,
    key: &ExecutionKey,
) -> Result<(ExecutionId, bool)> {
    match find_keyed_in(transaction, execution, key)? {
        Some(stored) => Ok((stored, false)),
        None => insert_execution_in(transaction, execution.clone(), Some(key)).map(|it| (it, true)),
    }
}

/// The execution stored under `key`, if any; a key naming a different
/// execution is [`StoreError::KeyReused`].
pub(super) fn find_keyed_in(
    transaction: &Db,
    execution: &Execution,
    key: &ExecutionKey,
) -> Result<Option<ExecutionId>> {
    let stored: Option<i64> = transaction.query_opt(
        "SELECT id FROM executions WHERE idempotency_key = ?1",
        params![key.as_str()],
        |row| row.get(0),
    )?;
    let Some(stored) = stored.map(ExecutionId) else {
        return Ok(None);
    };
    let given = execution.clone().validated()?;
    let found = query_executions_in(transaction, &ExecutionFilter::default(), Some(stored), None)?;
    let same = found.first().is_some_and(|it| {
        given.id.is_none_or(|id| id == stored)
            && *it
                == Execution {
                    id: Some(stored),
                    ..given.clone()
                }
    });
    if same {
        Ok(Some(stored))
    } else {
        Err(StoreError::KeyReused {
            key: key.to_string(),
            id: stored,
        })
    }
}

pub(super) fn insert_execution_in(
    transaction: &Db,
    execution: Execution,
    key: Option<&ExecutionKey>,
) -> Result<ExecutionId> {
    let execution = execution.validated()?;
    if let Some(id) = execution.id {
        let taken: Option<i64> = transaction.query_opt(
            "SELECT id FROM executions WHERE id = ?1",
            params![id.0],
            |row| row.get(0),
        )?;
        if taken.is_some() {
            return Err(StoreError::DuplicateExecution(id));
        }
    }
    if let Some(kb_version) = execution.kb_version {
        let known: Option<i64> = transaction.query_opt(
            "SELECT id FROM kb_versions WHERE id = ?1",
            params![kb_version.0],
            |row| row.get(0),
        )?;
        if known.is_none() {
            return Err(StoreError::ExecutionKbVersionMissing(kb_version));
        }
    }
    // A deleted execution's id stays its own: history names it, and a
    // new execution under it would read as the deleted one. The id is
    // chosen here, not left to SQLite's rowid, as PostgreSQL has none; it is
    // the one SQLite would choose (1 in an empty store).
    let id = match execution.id {
        Some(id) => id.0,
        None => transaction.query_row(
            // The largest of the two maxima: each an index lookup on
            // executions, where a MAX over the union scanned every id
            // (importing 100,000 executions had not ended after 3 minutes).
            "SELECT COALESCE(MAX(taken), 0) + 1 FROM \
             (SELECT MAX(id) AS taken FROM executions UNION ALL SELECT MAX(execution) FROM deleted_executions) AS maxima",
            params![],
            |row| row.get::<i64>(0),
        )?,
    };
    // Serialising a list of strings cannot fail.
    let args_json = serde_json::to_string(&execution.args).unwrap_or_default();
    transaction.execute(
        "INSERT INTO executions (id, action, args, outcome, time, kb_version, probe, idempotency_key) \
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
        params![
            id,
            execution.action,
            args_json,
            execution.outcome.as_str(),
            execution.time,
            execution.kb_version.map(|id| id.0),
            execution.probe,
            key.map(ExecutionKey::as_str),
        ],
    )?;
    let id = ExecutionId(id);
    for (fluent, value) in &execution.observed {
        transaction.execute(
            "INSERT INTO observations (execution, fluent, value) VALUES (?1, ?2, ?3)",
            params![id.0, fluent.to_string(), *value],
        )?;
    }
    Ok(id)
}

fn query_executions_in(
    conn: &Db,
    filter: &ExecutionFilter,
    only_id: Option<ExecutionId>,
    after: Option<ExecutionId>,
) -> Result<Vec<Execution>> {
    let action = filter.action.as_deref().map(str::to_ascii_lowercase);
    let outcome = filter.outcome.map(Outcome::as_str);
    // The casts tell PostgreSQL each parameter's type where it first
    // meets it; to SQLite they change nothing.
    let rows = conn.query(
            "SELECT id, action, args, outcome, time, kb_version, probe FROM executions
             WHERE (CAST(?1 AS TEXT) IS NULL OR action = ?1) AND (CAST(?2 AS TEXT) IS NULL OR outcome = ?2)
               AND (CAST(?3 AS BIGINT) IS NULL OR id = ?3)
               AND (CAST(?4 AS BIGINT) IS NULL OR id > ?4)
             ORDER BY id",
            params![action, outcome, only_id.map(|id| id.0), after.map(|id| id.0)],
            |row| {
                Ok((
                    row.get::<i64>(0)?,
                    row.get::<String>(1)?,
                    row.get::<String>(2)?,
                    row.get::<String>(3)?,
                    row.get::<Option<f64>>(4)?,
                    row.get::<Option<i64>>(5)?,
                    row.get::<bool>(6)?,
                ))
            },
        )?;
    let mut res = Vec::new();
    for row in rows {
        let (id, action, args_json, outcome, time, kb_version, probe) = row;
        let args: Vec<String> = serde_json::from_str(&args_json).map_err(|err| {
            StoreError::InvalidData(format!(
                "arguments of execution {id} are not a JSON list of names: {err}"
            ))
        })?;
        let outcome = outcome
            .parse()
            .map_err(|err| StoreError::InvalidData(format!("execution {id}: {err}")))?;
        res.push(Execution {
            id: Some(ExecutionId(id)),
            action,
            args,
            outcome,
            observed: observations_in(conn, ExecutionId(id))?,
            time,
            kb_version: kb_version.map(KbVersionId),
            probe,
        });
    }
    Ok(res)
}

fn observations_in(conn: &Db, id: ExecutionId) -> Result<BTreeMap<GroundAtom, f64>> {
    let rows = conn.query(
        "SELECT fluent, value FROM observations WHERE execution = ?1",
        params![id.0],
        |row| Ok((row.get::<String>(0)?, row.get::<f64>(1)?)),
    )?;
    let mut res = BTreeMap::new();
    for (fluent, value) in rows {
        let key = fluent
            .parse()
            .map_err(|err| StoreError::InvalidData(format!("execution {id}: {err}")))?;
        res.insert(key, value);
    }
    Ok(res)
}
