//! Knowledge-base versions and refinements.
//!
//! A KB version is the full set of bound values in force (bound name ->
//! value), so reverting is copying a version, never replaying edits. A
//! refinement that changes a bound creates the next version in the same
//! transaction ([`ExperienceStore::apply_refinement`]), and confirming or
//! rejecting it updates both rows together.

use std::collections::BTreeMap;
use std::time::{SystemTime, UNIX_EPOCH};

use crate::experience::{ExecutionId, KbVersionId};

use super::db::{params, Db, Row};
use super::{
    canonical_action, canonical_bound, check_finite, require_text, ExperienceStore, RefinementId,
    RefinementStatus, Result, StoreError,
};

/// One version of the knowledge base.
#[derive(Debug, Clone, PartialEq)]
pub struct KbVersion {
    /// Its id; ids grow with time.
    pub id: KbVersionId,
    /// The version it was derived from.
    pub parent: Option<KbVersionId>,
    /// For a revert, the version it copies.
    pub reverts_to: Option<KbVersionId>,
    /// Creation time, Unix seconds.
    pub created: f64,
    /// Why it exists.
    pub note: String,
    /// `temporary` while the refinement that made it is unconfirmed.
    pub status: RefinementStatus,
    /// Bound name -> value.
    pub bounds: BTreeMap<String, f64>,
}

/// What a refinement changes and why (Algorithms 3 and 4).
#[derive(Debug, Clone, PartialEq)]
pub struct RefinementSpec {
    /// The action whose precondition the bound belongs to.
    pub action: String,
    /// The anomalous attribute, e.g. `(dist_to ?w1 ?w2)`.
    pub attribute: String,
    /// The bound refined, e.g. `(maxdis grp)` (a problem fluent) or a name
    /// the caller gives a domain constant.
    pub bound: String,
    /// The bound's value before; `None` when the refinement introduces it.
    pub old_value: Option<f64>,
    /// The bound's value after.
    pub new_value: f64,
    /// The learned value LV it was derived from.
    pub(crate) learned_value: f64,
    /// Human-readable reason (detector, outlier, nearest neighbour...).
    pub reason: String,
    /// The failed execution that caused it.
    pub execution: Option<ExecutionId>,
    /// The fit behind a noisy estimate (the estimate learner): the
    /// boundary's 95% interval and the readings' estimated standard
    /// deviation; `None` for the other learners.
    pub fit: Option<FitRecord>,
}

/// The fit behind a learned value (schema 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitRecord {
    /// The 95% interval of the fitted boundary.
    pub interval: (f64, f64),
    /// The readings' estimated standard deviation.
    pub noise_sd: f64,
}

/// A stored refinement.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// Its id.
    pub id: RefinementId,
    /// The KB version it created; `None` for one rejected without applying.
    pub kb_version: Option<KbVersionId>,
    /// Its status.
    pub status: RefinementStatus,
    /// What it changes.
    pub spec: RefinementSpec,
}

/// The ids [`ExperienceStore::apply_refinement`] created.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AppliedRefinement {
    /// The refinement.
    pub refinement: RefinementId,
    /// The new (temporary) KB version.
    pub kb_version: KbVersionId,
}

/// Every KB version and refinement, oldest first.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// KB versions.
    pub versions: Vec<KbVersion>,
    /// Refinements.
    pub refinements: Vec<Refinement>,
}

impl ExperienceStore {
    #[cfg(test)]
    /// Stores a KB version holding exactly `bounds`, derived from `parent`.
    /// A version made this way is the user's (or the domain's) knowledge and
    /// counts as confirmed.
    pub(crate) fn create_kb_version(
        &mut self,
        parent: Option<KbVersionId>,
        bounds: &BTreeMap<String, f64>,
        note: &str,
    ) -> Result<KbVersionId> {
        let transaction = self.write_transaction()?;
        let id = create_kb_version_in(&transaction, None, parent, bounds, note)?;
        transaction.commit()?;
        Ok(id)
    }

    /// One KB version.
    pub fn kb_version(&self, id: KbVersionId) -> Result<KbVersion> {
        let found = self.conn.query_opt(
            "SELECT id, parent, reverts_to, created, note, status FROM kb_versions WHERE id = ?1",
            params![id.0],
            kb_version_header,
        )?;
        let mut version = found.ok_or(StoreError::UnknownKbVersion(id))??;
        version.bounds = self.bounds_of(id)?;
        Ok(version)
    }

    /// The newest KB version, whatever its status.
    pub fn latest_kb_version(&self) -> Result<Option<KbVersion>> {
        self.kb_version_where("SELECT MAX(id) FROM kb_versions")
    }

    #[cfg(test)]
    /// The newest confirmed KB version: what Algorithm 4 reverts to.
    pub(crate) fn confirmed_kb_version(&self) -> Result<Option<KbVersion>> {
        self.kb_version_where("SELECT MAX(id) FROM kb_versions WHERE status = 'confirmed'")
    }

    fn kb_version_where(&self, id_query: &str) -> Result<Option<KbVersion>> {
        let id: Option<i64> = self.conn.query_row(id_query, params![], |row| row.get(0))?;
        id.map(|id| self.kb_version(KbVersionId(id))).transpose()
    }

    #[cfg(test)]
    /// Records a refinement that changes no KB version (for one rejected
    /// outright because its learned value is already in the training data).
    pub(crate) fn record_refinement(
        &mut self,
        spec: &RefinementSpec,
        status: RefinementStatus,
    ) -> Result<RefinementId> {
        let transaction = self.write_transaction()?;
        let id = record_refinement_in(&transaction, None, spec, status)?;
        transaction.commit()?;
        Ok(id)
    }

    #[cfg(test)]
    /// Applies a refinement to `parent`: creates a temporary KB version equal
    /// to `parent` with `spec.bound` set to `spec.new_value`, and the
    /// refinement pointing at it, both in one transaction. `spec.old_value`
    /// must be what `parent` holds for the bound (`None`: it has none).
    pub(crate) fn apply_refinement(
        &mut self,
        parent: KbVersionId,
        spec: &RefinementSpec,
        note: &str,
    ) -> Result<AppliedRefinement> {
        // The one-refinement case of `apply_refinements`: same checks, same
        // single transaction.
        let mut applied = self.apply_refinements(parent, std::slice::from_ref(spec), note)?;
        Ok(applied.remove(0))
    }

    #[cfg(test)]
    /// Applies several refinements in one transaction (a learned
    /// precondition introduces its coefficients together): each makes its
    /// own temporary KB version, derived from the previous one, so either all
    /// are stored or none. Each spec's `old_value` is checked as in
    /// [`ExperienceStore::apply_refinement`], against the version before it.
    /// With several, each version's note ends in `(part i of n)` and all
    /// but the last name it as the version they are part of: only the last
    /// holds the whole learned precondition, and
    /// [`ExperienceStore::revert_to`] refuses the others.
    pub(crate) fn apply_refinements(
        &mut self,
        parent: KbVersionId,
        specs: &[RefinementSpec],
        note: &str,
    ) -> Result<Vec<AppliedRefinement>> {
        let transaction = self.write_transaction()?;
        let res = apply_refinements_in(&transaction, parent, specs, note, None)?;
        transaction.commit()?;
        Ok(res)
    }

    #[cfg(test)]
    /// Confirms or rejects a refinement; the KB version it created takes the
    /// same status in the same transaction.
    pub(crate) fn set_refinement_status(
        &mut self,
        id: RefinementId,
        status: RefinementStatus,
    ) -> Result<()> {
        let transaction = self.write_transaction()?;
        set_refinement_status_in(&transaction, id, status)?;
        transaction.commit()?;
        Ok(())
    }

    /// One refinement.
    pub fn refinement(&self, id: RefinementId) -> Result<Refinement> {
        let found = self.conn.query_opt(
            &format!("{REFINEMENT_COLUMNS} WHERE id = ?1"),
            params![id.0],
            refinement_row,
        )?;
        found.ok_or(StoreError::UnknownRefinement(id))?
    }

    /// Every refinement, oldest first.
    pub fn refinements(&self) -> Result<Vec<Refinement>> {
        let rows = self.conn.query(
            &format!("{REFINEMENT_COLUMNS} ORDER BY id"),
            params![],
            refinement_row,
        )?;
        rows.into_iter().collect()
    }

    /// Every KB version, oldest first.
    pub fn kb_versions(&self) -> Result<Vec<KbVersion>> {
        let headers = self
            .conn
            .query(
                "SELECT id, parent, reverts_to, created, note, status FROM kb_versions ORDER BY id",
                params![],
                kb_version_header,
            )?
            .into_iter()
            .collect::<Result<Vec<_>>>()?;
        headers
            .into_iter()
            .map(|mut version| {
                version.bounds = self.bounds_of(version.id)?;
                Ok(version)
            })
            .collect()
    }

    /// KB versions and refinements with their statuses.
    pub fn history(&self) -> Result<History> {
        Ok(History {
            versions: self.kb_versions()?,
            refinements: self.refinements()?,
        })
    }

    /// Makes a new version equal to `target` (parent: the latest version).
    /// Going back is a decision about what is true, so the copy is confirmed.
    pub fn revert_to(&mut self, target: KbVersionId) -> Result<KbVersionId> {
        let transaction = self.write_transaction()?;
        let id = revert_to_in(&transaction, None, target)?;
        transaction.commit()?;
        Ok(id)
    }

    fn bounds_of(&self, id: KbVersionId) -> Result<BTreeMap<String, f64>> {
        read_bounds(&self.conn, id)
    }
}

const REFINEMENT_COLUMNS: &str =
    "SELECT id, kb_version, action, attribute, bound, old_value, new_value, \
     learned_value, status, reason, execution, interval_lo, interval_hi, noise_sd FROM refinements";

fn refinement_row(row: &Row) -> Result<Result<Refinement>> {
    let id = RefinementId(row.get(0)?);
    let status: String = row.get(8)?;
    let spec = RefinementSpec {
        action: row.get(2)?,
        attribute: row.get(3)?,
        bound: row.get(4)?,
        old_value: row.get(5)?,
        new_value: row.get(6)?,
        learned_value: row.get(7)?,
        reason: row.get(9)?,
        execution: row.get::<Option<i64>>(10)?.map(ExecutionId),
        fit: match (
            row.get::<Option<f64>>(11)?,
            row.get::<Option<f64>>(12)?,
            row.get::<Option<f64>>(13)?,
        ) {
            (Some(lo), Some(hi), Some(noise_sd)) => Some(FitRecord {
                interval: (lo, hi),
                noise_sd,
            }),
            _ => None,
        },
    };
    let kb_version = row.get::<Option<i64>>(1)?.map(KbVersionId);
    Ok(status
        .parse()
        .map_err(|err| StoreError::InvalidData(format!("refinement {id}: {err}")))
        .map(|status| Refinement {
            id,
            kb_version,
            status,
            spec,
        }))
}

fn kb_version_header(row: &Row) -> Result<Result<KbVersion>> {
    let id = KbVersionId(row.get(0)?);
    let status: String = row.get(5)?;
    let parent = row.get::<Option<i64>>(1)?.map(KbVersionId);
    let reverts_to = row.get::<Option<i64>>(2)?.map(KbVersionId);
    let created = row.get(3)?;
    let note = row.get(4)?;
    Ok(status
        .parse()
        .map_err(|err| StoreError::InvalidData(format!("KB version {id}: {err}")))
        .map(|status| KbVersion {
            id,
            parent,
            reverts_to,
            created,
            note,
            status,
            bounds: BTreeMap::new(),
        }))
}

/// The writes behind the methods above, each on an open transaction, so
/// [`ExperienceStore::commit`](super::ExperienceStore::commit) can run several
/// as one. An `id` given is the row id the writer chose ahead (the engine
/// numbers its versions and refinements itself); `None` lets SQLite choose.
pub(super) fn create_kb_version_in(
    transaction: &Db,
    id: Option<KbVersionId>,
    parent: Option<KbVersionId>,
    bounds: &BTreeMap<String, f64>,
    note: &str,
) -> Result<KbVersionId> {
    if let Some(parent) = parent {
        require_kb_version(transaction, parent)?;
    }
    let bounds = canonical_bounds(bounds)?;
    insert_kb_version(
        transaction,
        id,
        parent,
        None,
        note,
        RefinementStatus::Confirmed,
        &bounds,
    )
}

pub(super) fn record_refinement_in(
    transaction: &Db,
    id: Option<RefinementId>,
    spec: &RefinementSpec,
    status: RefinementStatus,
) -> Result<RefinementId> {
    let spec = canonical_spec(spec)?;
    insert_refinement(transaction, id, &spec, None, status)
}

/// `ids`, when given, holds the (refinement, KB version) ids of each spec.
pub(super) fn apply_refinements_in(
    transaction: &Db,
    parent: KbVersionId,
    specs: &[RefinementSpec],
    note: &str,
    ids: Option<&[AppliedRefinement]>,
) -> Result<Vec<AppliedRefinement>> {
    require_kb_version(transaction, parent)?;
    let specs = specs
        .iter()
        .map(canonical_spec)
        .collect::<Result<Vec<_>>>()?;
    let mut bounds = read_bounds(transaction, parent)?;
    let mut previous = parent;
    let mut res = Vec::new();
    let n_specs = specs.len();
    for (idx, spec) in specs.iter().enumerate() {
        let found = bounds.get(&spec.bound).copied();
        if found != spec.old_value {
            return Err(StoreError::BoundMismatch {
                bound: spec.bound.clone(),
                kb_version: previous,
                expected: spec.old_value,
                found,
            });
        }
        bounds.insert(spec.bound.clone(), spec.new_value);
        let part_note = if n_specs > 1 {
            format!("{note} (part {} of {n_specs})", idx + 1)
        } else {
            note.to_owned()
        };
        let chosen = ids.and_then(|it| it.get(idx));
        let kb_version = insert_kb_version(
            transaction,
            chosen.map(|it| it.kb_version),
            Some(previous),
            None,
            &part_note,
            RefinementStatus::Temporary,
            &bounds,
        )?;
        let refinement = insert_refinement(
            transaction,
            chosen.map(|it| it.refinement),
            spec,
            Some(kb_version),
            RefinementStatus::Temporary,
        )?;
        res.push(AppliedRefinement {
            refinement,
            kb_version,
        });
        previous = kb_version;
    }
    for part in res.iter().rev().skip(1) {
        transaction.execute(
            "UPDATE kb_versions SET part_of = ?1 WHERE id = ?2",
            params![previous.0, part.kb_version.0],
        )?;
    }
    Ok(res)
}

pub(super) fn set_refinement_status_in(
    transaction: &Db,
    id: RefinementId,
    status: RefinementStatus,
) -> Result<()> {
    let kb_version: Option<Option<i64>> = transaction.query_opt(
        "SELECT kb_version FROM refinements WHERE id = ?1",
        params![id.0],
        |row| row.get(0),
    )?;
    let kb_version = kb_version.ok_or(StoreError::UnknownRefinement(id))?;
    transaction.execute(
        "UPDATE refinements SET status = ?1 WHERE id = ?2",
        params![status.as_str(), id.0],
    )?;
    if let Some(kb_version) = kb_version {
        transaction.execute(
            "UPDATE kb_versions SET status = ?1 WHERE id = ?2",
            params![status.as_str(), kb_version],
        )?;
    }
    Ok(())
}

pub(super) fn revert_to_in(
    transaction: &Db,
    id: Option<KbVersionId>,
    target: KbVersionId,
) -> Result<KbVersionId> {
    require_kb_version(transaction, target)?;
    let whole: Option<i64> = transaction.query_row(
        "SELECT part_of FROM kb_versions WHERE id = ?1",
        params![target.0],
        |row| row.get(0),
    )?;
    if let Some(whole) = whole {
        return Err(StoreError::PartialKbVersion {
            version: target,
            whole: KbVersionId(whole),
        });
    }
    let bounds = read_bounds(transaction, target)?;
    let latest: Option<i64> =
        transaction.query_row("SELECT MAX(id) FROM kb_versions", params![], |row| {
            row.get(0)
        })?;
    insert_kb_version(
        transaction,
        id,
        latest.map(KbVersionId),
        Some(target),
        &format!("revert to KB version {target}"),
        RefinementStatus::Confirmed,
        &bounds,
    )
}

fn require_kb_version(transaction: &Db, id: KbVersionId) -> Result<()> {
    let found: Option<i64> = transaction.query_opt(
        "SELECT id FROM kb_versions WHERE id = ?1",
        params![id.0],
        |row| row.get(0),
    )?;
    found.map(|_| ()).ok_or(StoreError::UnknownKbVersion(id))
}

fn read_bounds(conn: &Db, id: KbVersionId) -> Result<BTreeMap<String, f64>> {
    let rows = conn.query(
        "SELECT bound, value FROM kb_bounds WHERE kb_version = ?1",
        params![id.0],
        |row| Ok((row.get::<String>(0)?, row.get::<f64>(1)?)),
    )?;
    Ok(rows.into_iter().collect())
}

/// A row id chosen ahead is only free when nobody else wrote since the
/// writer read the store; finding it taken means the writer's picture of the
/// store is stale, and writing anyway would mix two histories.
fn require_free(transaction: &Db, table: &str, what: &str, id: i64) -> Result<()> {
    let taken: Option<i64> = transaction.query_opt(
        &format!("SELECT id FROM {table} WHERE id = ?1"),
        params![id],
        |row| row.get(0),
    )?;
    match taken {
        Some(_) => Err(StoreError::ConcurrentWrite {
            what: what.to_owned(),
            id,
        }),
        None => Ok(()),
    }
}

fn insert_kb_version(
    transaction: &Db,
    id: Option<KbVersionId>,
    parent: Option<KbVersionId>,
    reverts_to: Option<KbVersionId>,
    note: &str,
    status: RefinementStatus,
    bounds: &BTreeMap<String, f64>,
) -> Result<KbVersionId> {
    // A clock before 1970 is a misconfigured machine, not a reason to fail.
    let created = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |it| it.as_secs_f64());
    let id = match id {
        Some(id) => {
            require_free(transaction, "kb_versions", "KB version", id.0)?;
            id
        }
        None => KbVersionId(next_id(transaction, "kb_versions")?),
    };
    transaction.execute(
        "INSERT INTO kb_versions (id, parent, reverts_to, created, note, status) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
        params![id.0, parent.map(|it| it.0), reverts_to.map(|it| it.0), created, note, status.as_str()],
    )?;
    for (bound, value) in bounds {
        transaction.execute(
            "INSERT INTO kb_bounds (kb_version, bound, value) VALUES (?1, ?2, ?3)",
            params![id.0, bound, *value],
        )?;
    }
    Ok(id)
}

fn insert_refinement(
    transaction: &Db,
    id: Option<RefinementId>,
    spec: &RefinementSpec,
    kb_version: Option<KbVersionId>,
    status: RefinementStatus,
) -> Result<RefinementId> {
    if let Some(execution) = spec.execution {
        let found: Option<i64> = transaction.query_opt(
            "SELECT id FROM executions WHERE id = ?1",
            params![execution.0],
            |row| row.get(0),
        )?;
        found.ok_or(StoreError::UnknownExecution(execution))?;
    }
    let id = match id {
        Some(id) => {
            require_free(transaction, "refinements", "refinement", id.0)?;
            id
        }
        None => RefinementId(next_id(transaction, "refinements")?),
    };
    transaction.execute(
        "INSERT INTO refinements (id, kb_version, action, attribute, bound, old_value, new_value, learned_value, \
         status, reason, execution, interval_lo, interval_hi, noise_sd) \
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)",
        params![
            id.0,
            kb_version.map(|it| it.0),
            &spec.action,
            &spec.attribute,
            &spec.bound,
            spec.old_value,
            spec.new_value,
            spec.learned_value,
            status.as_str(),
            &spec.reason,
            spec.execution.map(|it| it.0),
            spec.fit.map(|it| it.interval.0),
            spec.fit.map(|it| it.interval.1),
            spec.fit.map(|it| it.noise_sd),
        ],
    )?;
    Ok(id)
}

/// The id SQLite would give a row inserted without one (one more than the
/// largest), chosen here because PostgreSQL has no rowid. Unique because
/// writers hold the store's write lock.
pub(super) fn next_id(transaction: &Db, table: &str) -> Result<i64> {
    transaction.query_row(
        &format!("SELECT COALESCE(MAX(id), 0) + 1 FROM {table}"),
        params![],
        |row| row.get(0),
    )
}

fn canonical_bounds(bounds: &BTreeMap<String, f64>) -> Result<BTreeMap<String, f64>> {
    let mut res = BTreeMap::new();
    for (bound, value) in bounds {
        let name = canonical_bound(bound)?;
        check_finite(format_args!("value of bound `{name}`"), *value)?;
        if res.insert(name.clone(), *value).is_some() {
            return Err(StoreError::InvalidName {
                what: "bound".to_owned(),
                reason: format!(
                    "`{name}` is given twice (bounds match case- and space-insensitively)"
                ),
            });
        }
    }
    Ok(res)
}

pub(crate) fn canonical_spec(spec: &RefinementSpec) -> Result<RefinementSpec> {
    let bound = canonical_bound(&spec.bound)?;
    if let Some(old_value) = spec.old_value {
        check_finite(format_args!("old value of `{bound}`"), old_value)?;
    }
    check_finite(format_args!("new value of `{bound}`"), spec.new_value)?;
    check_finite(
        format_args!("learned value for `{bound}`"),
        spec.learned_value,
    )?;
    if let Some(fit) = spec.fit {
        check_finite(format_args!("interval of `{bound}`"), fit.interval.0)?;
        check_finite(format_args!("interval of `{bound}`"), fit.interval.1)?;
        check_finite(format_args!("noise of `{bound}`"), fit.noise_sd)?;
    }
    Ok(RefinementSpec {
        action: canonical_action(&spec.action)?,
        attribute: require_text("attribute", &spec.attribute)?,
        bound,
        old_value: spec.old_value,
        new_value: spec.new_value,
        learned_value: spec.learned_value,
        reason: spec.reason.clone(),
        execution: spec.execution,
        fit: spec.fit,
    })
}
