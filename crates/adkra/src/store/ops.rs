//! What the engine decided to write, and the one transaction that writes it.
//!
//! The engine ([`crate::Adkra`]) does no IO: each step hands back the
//! store operations it implies, and the caller commits them here together,
//! so a step is stored whole or not at all. The engine numbers the KB
//! versions and refinements it creates itself, from the [`StoreSnapshot`] it
//! started from, because later steps refer to them (a confirmation names
//! the refinement it confirms); a number found taken at commit means
//! another process wrote meanwhile, and the commit fails without writing.

use std::collections::{BTreeMap, BTreeSet};

use crate::experience::{GroundAtom, KbVersionId};

use super::db::params;
use super::knowledge::{
    apply_refinements_in, create_kb_version_in, record_refinement_in, revert_to_in,
    set_refinement_status_in,
};
use super::relationships::add_relationship_in;
use super::{
    AppliedRefinement, ExperienceStore, RefinementId, RefinementSpec, RefinementStatus,
    RelationshipSpec, Result, StoreError,
};

/// One write the engine decided on.
#[derive(Debug, Clone, PartialEq)]
pub enum StoreOp {
    /// A relationship between attributes; one stored already is kept.
    AddRelationship(RelationshipSpec),
    /// A confirmed KB version holding exactly `bounds`
    /// ([`ExperienceStore::create_kb_version`]).
    CreateKbVersion {
        /// Its id.
        id: KbVersionId,
        /// The version it derives from.
        parent: Option<KbVersionId>,
        /// Bound name -> value.
        bounds: BTreeMap<String, f64>,
        /// Why it exists.
        note: String,
    },
    /// A refinement that changes no KB version
    /// ([`ExperienceStore::record_refinement`]).
    RecordRefinement {
        /// Its id.
        id: RefinementId,
        /// What it would have changed.
        spec: RefinementSpec,
        /// Its status.
        status: RefinementStatus,
    },
    /// Refinements each making a temporary KB version
    /// ([`ExperienceStore::apply_refinements`]).
    ApplyRefinements {
        /// The version the first one refines.
        parent: KbVersionId,
        /// The ids of each refinement and its version, with what it changes.
        parts: Vec<(AppliedRefinement, RefinementSpec)>,
        /// Why.
        note: String,
    },
    /// A refinement confirmed or rejected, with the version it made
    /// ([`ExperienceStore::set_refinement_status`]).
    SetRefinementStatus {
        /// The refinement.
        id: RefinementId,
        /// Its new status.
        status: RefinementStatus,
    },
    /// A confirmed copy of `target` ([`ExperienceStore::revert_to`]).
    RevertTo {
        /// The copy's id.
        id: KbVersionId,
        /// The version copied.
        target: KbVersionId,
    },
}

/// What the engine needs to know of a store when it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct StoreSnapshot {
    /// The functions of every fluent some stored execution observed.
    pub observed: BTreeSet<String>,
    /// Every stored relationship, in id order, as the store keeps it.
    pub relationships: Vec<RelationshipSpec>,
    /// The newest KB version.
    pub latest_kb_version: Option<KbVersionId>,
    /// The id the next KB version gets.
    pub(crate) next_kb_version: KbVersionId,
    /// The id the next refinement gets.
    pub(crate) next_refinement: RefinementId,
    /// Every stored version and refinement, for a run that replays the
    /// store from its inputs ([`ExperienceStore::replay_snapshot`]).
    pub(crate) history: Option<super::History>,
}

impl ExperienceStore {
    /// The store as the engine starts from it. Ids continue after the
    /// largest taken, as SQLite numbers rows.
    pub fn snapshot(&self) -> Result<StoreSnapshot> {
        let fluents = self.conn.query(
            "SELECT DISTINCT fluent FROM observations ORDER BY fluent",
            params![],
            |row| row.get::<String>(0),
        )?;
        let mut observed = BTreeSet::new();
        for fluent in fluents {
            let key: GroundAtom = fluent.parse().map_err(|err| {
                StoreError::InvalidData(format!("observed fluent `{fluent}`: {err}"))
            })?;
            observed.insert(key.name().to_owned());
        }
        let max_id = |table: &str| -> Result<i64> {
            let max: Option<i64> =
                self.conn
                    .query_row(&format!("SELECT MAX(id) FROM {table}"), params![], |row| {
                        row.get(0)
                    })?;
            Ok(max.unwrap_or(0))
        };
        let latest = max_id("kb_versions")?;
        Ok(StoreSnapshot {
            observed,
            relationships: self
                .relationships(None)?
                .into_iter()
                .map(|it| it.spec)
                .collect(),
            latest_kb_version: (latest > 0).then_some(KbVersionId(latest)),
            next_kb_version: KbVersionId(latest + 1),
            next_refinement: RefinementId(max_id("refinements")? + 1),
            history: None,
        })
    }

    /// The snapshot of a run that replays every stored execution from
    /// the input knowledge (an offline `refine`): with the stored history,
    /// so what an earlier run over the same inputs stored is followed, not
    /// stored again, and only what changed is written.
    pub fn replay_snapshot(&self) -> Result<StoreSnapshot> {
        Ok(StoreSnapshot {
            history: Some(self.history()?),
            ..self.snapshot()?
        })
    }

    /// Writes `ops` in order, in one transaction (a savepoint inside a
    /// batch): all of them or, on any error, none. On a server, a
    /// connection lost before the commit is retried whole
    /// ([`ExperienceStore::write`]).
    pub fn commit(&mut self, ops: &[StoreOp]) -> Result<()> {
        if ops.is_empty() {
            return Ok(());
        }
        self.write(|transaction| {
            for op in ops {
                match op {
                    StoreOp::AddRelationship(spec) => {
                        match add_relationship_in(transaction, spec) {
                            Ok(_) | Err(StoreError::DuplicateRelationship { .. }) => {}
                            Err(err) => return Err(err),
                        }
                    }
                    StoreOp::CreateKbVersion {
                        id,
                        parent,
                        bounds,
                        note,
                    } => {
                        create_kb_version_in(transaction, Some(*id), *parent, bounds, note)?;
                    }
                    StoreOp::RecordRefinement { id, spec, status } => {
                        record_refinement_in(transaction, Some(*id), spec, *status)?;
                    }
                    StoreOp::ApplyRefinements {
                        parent,
                        parts,
                        note,
                    } => {
                        let (ids, specs): (Vec<AppliedRefinement>, Vec<RefinementSpec>) =
                            parts.iter().cloned().unzip();
                        apply_refinements_in(transaction, *parent, &specs, note, Some(&ids))?;
                    }
                    StoreOp::SetRefinementStatus { id, status } => {
                        set_refinement_status_in(transaction, *id, *status)?;
                    }
                    StoreOp::RevertTo { id, target } => {
                        revert_to_in(transaction, Some(*id), *target)?;
                    }
                }
            }
            Ok(())
        })
    }
}
