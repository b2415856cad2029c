//! The engine's picture of its store: the ids it hands out, the stored
//! relationships, the bounds of the versions it made, which version the
//! engine's knowledge and its confirmed knowledge are, the refinements that
//! set each bound, and the writes of the step in progress. Keeping the picture here is what lets the engine decide
//! without reading the store in the middle of Algorithm 1.

use std::collections::BTreeMap;

use super::replay::StoredPath;
use crate::attributes::BoundTarget;
use crate::error::AdkraError;
use crate::experience::KbVersionId;
use crate::store::{
    canonical_bound, canonical_relationship, AppliedRefinement, RefinementId, RefinementSpec,
    RefinementStatus, RelationshipSpec, StoreOp, StoreSnapshot,
};

#[derive(Debug)]
pub(super) struct Ledger {
    next_kb_version: i64,
    next_refinement: i64,
    pub(super) latest_at_start: Option<KbVersionId>,
    relationships: Vec<RelationshipSpec>,
    /// Bounds of each version this engine made, as the store keeps them.
    bounds: BTreeMap<KbVersionId, BTreeMap<String, f64>>,
    /// The version the engine's knowledge is (`None` before the first).
    pub(super) current: Option<KbVersionId>,
    /// The version of the last confirmed knowledge.
    pub(super) confirmed: Option<KbVersionId>,
    /// Stored refinements that set each bound, for rejecting them later.
    refinements_of: BTreeMap<BoundTarget, Vec<RefinementId>>,
    /// What earlier runs over the same inputs stored, for a run that
    /// replays the store: followed instead of written again.
    stored_path: Option<StoredPath>,
    ops: Vec<StoreOp>,
}

impl Ledger {
    pub(super) fn new(snapshot: StoreSnapshot) -> Ledger {
        Ledger {
            next_kb_version: snapshot.next_kb_version.0,
            next_refinement: snapshot.next_refinement.0,
            latest_at_start: snapshot.latest_kb_version,
            relationships: snapshot.relationships,
            bounds: BTreeMap::new(),
            current: None,
            confirmed: None,
            refinements_of: BTreeMap::new(),
            stored_path: snapshot.history.map(StoredPath::new),
            ops: Vec::new(),
        }
    }

    /// The writes decided since the last call.
    pub(super) fn take_ops(&mut self) -> Vec<StoreOp> {
        std::mem::take(&mut self.ops)
    }

    /// Stored relationships of `action`, in the store's order.
    pub(super) fn relationships_of<'a>(
        &'a self,
        action: &'a str,
    ) -> impl Iterator<Item = &'a RelationshipSpec> + 'a {
        self.relationships
            .iter()
            .filter(move |it| it.action.eq_ignore_ascii_case(action))
    }

    /// Stores a relationship unless the same one is stored already.
    pub(super) fn add_relationship(&mut self, spec: &RelationshipSpec) -> Result<(), AdkraError> {
        let spec = canonical_relationship(spec)?;
        let same = |it: &&RelationshipSpec| {
            (&it.action, &it.master, &it.slave, &it.kind)
                == (&spec.action, &spec.master, &spec.slave, &spec.kind)
        };
        if self.relationships.iter().any(|it| same(&it)) {
            return Ok(());
        }
        self.relationships.push(spec.clone());
        self.ops.push(StoreOp::AddRelationship(spec));
        Ok(())
    }

    /// A new version with `bounds`, derived from the current one (the
    /// store's latest at start for the first), which becomes current; and
    /// confirmed too when `confirmed`.
    pub(super) fn create_kb_version(
        &mut self,
        bounds: &BTreeMap<String, f64>,
        note: &str,
        confirmed: bool,
    ) -> Result<KbVersionId, AdkraError> {
        let canonical_bounds = canonical(bounds)?;
        let stored = self.stored_path.as_mut().and_then(|path| {
            path.input_version(self.current, &canonical_bounds, note)
                .map(|it| it.id)
        });
        if let Some(id) = stored {
            self.bounds.insert(id, canonical_bounds);
            self.current = Some(id);
            if confirmed {
                self.confirmed = Some(id);
            }
            return Ok(id);
        }
        let id = self.kb_version_id();
        self.bounds.insert(id, canonical_bounds);
        self.ops.push(StoreOp::CreateKbVersion {
            id,
            parent: self.current.or(self.latest_at_start),
            bounds: bounds.clone(),
            note: note.to_owned(),
        });
        self.current = Some(id);
        if confirmed {
            self.confirmed = Some(id);
        }
        Ok(id)
    }

    /// The current version becomes the confirmed one.
    pub(super) fn confirm_current(&mut self) {
        self.confirmed = self.current;
    }

    /// Whether the current version is the confirmed one.
    pub(super) fn at_confirmed(&self) -> bool {
        self.current == self.confirmed
    }

    pub(super) fn record_refinement(
        &mut self,
        spec: &RefinementSpec,
        status: RefinementStatus,
    ) -> RefinementId {
        let stored = self
            .stored_path
            .as_mut()
            .and_then(|path| path.recorded(spec, status));
        if let Some(id) = stored {
            return id;
        }
        let id = self.refinement_id();
        self.ops.push(StoreOp::RecordRefinement {
            id,
            spec: spec.clone(),
            status,
        });
        id
    }

    /// Each spec makes its own temporary version, derived from the one
    /// before (as [`crate::store::ExperienceStore::apply_refinements`]),
    /// starting from the current one; the last becomes current. Nothing
    /// before the first version exists.
    pub(super) fn apply_refinements(
        &mut self,
        specs: &[RefinementSpec],
        note: &str,
    ) -> Result<Vec<AppliedRefinement>, AdkraError> {
        let Some(parent) = self.current else {
            return Ok(Vec::new());
        };
        let mut bounds = self.bounds.get(&parent).cloned().unwrap_or_default();
        let stored = self
            .stored_path
            .as_mut()
            .and_then(|path| path.applied(parent, specs));
        if let Some(stored) = stored {
            let mut applied = Vec::new();
            for ((refinement, kb_version), spec) in stored.into_iter().zip(specs) {
                bounds.insert(canonical_bound(&spec.bound)?, spec.new_value);
                self.bounds.insert(kb_version, bounds.clone());
                self.current = Some(kb_version);
                applied.push(AppliedRefinement {
                    kb_version,
                    refinement,
                });
            }
            return Ok(applied);
        }
        let mut parts = Vec::new();
        for spec in specs {
            bounds.insert(canonical_bound(&spec.bound)?, spec.new_value);
            let applied = AppliedRefinement {
                kb_version: self.kb_version_id(),
                refinement: self.refinement_id(),
            };
            self.bounds.insert(applied.kb_version, bounds.clone());
            parts.push((applied, spec.clone()));
        }
        let applied: Vec<AppliedRefinement> = parts.iter().map(|(it, _)| *it).collect();
        if let Some(last) = applied.last() {
            self.current = Some(last.kb_version);
        }
        self.ops.push(StoreOp::ApplyRefinements {
            parent,
            parts,
            note: note.to_owned(),
        });
        Ok(applied)
    }

    pub(super) fn set_status(&mut self, id: RefinementId, status: RefinementStatus) {
        let changes = self
            .stored_path
            .as_mut()
            .is_none_or(|path| path.changes_status(id, status));
        if !changes {
            return;
        }
        self.ops.push(StoreOp::SetRefinementStatus { id, status });
    }

    /// Remembers that refinement `id` set `target`.
    pub(super) fn track(&mut self, target: &BoundTarget, id: RefinementId) {
        self.refinements_of
            .entry(target.clone())
            .or_default()
            .push(id);
    }

    /// Rejects every refinement that set `target`; returns them.
    pub(super) fn reject_refinements_of(&mut self, target: &BoundTarget) -> Vec<RefinementId> {
        let ids = self.refinements_of.remove(target).unwrap_or_default();
        for id in &ids {
            self.set_status(*id, RefinementStatus::Rejected);
        }
        ids
    }

    /// A confirmed copy of `target`, which becomes current.
    pub(super) fn revert_to(&mut self, target: KbVersionId) -> KbVersionId {
        let stored = self
            .stored_path
            .as_mut()
            .and_then(|path| path.revert(target).map(|it| it.id));
        if let Some(id) = stored {
            if let Some(bounds) = self.bounds.get(&target).cloned() {
                self.bounds.insert(id, bounds);
            }
            self.current = Some(id);
            self.confirmed = Some(id);
            return id;
        }
        let id = self.kb_version_id();
        if let Some(bounds) = self.bounds.get(&target).cloned() {
            self.bounds.insert(id, bounds);
        }
        self.ops.push(StoreOp::RevertTo { id, target });
        self.current = Some(id);
        self.confirmed = Some(id);
        id
    }

    /// The bounds of a version this engine made.
    pub(super) fn bounds_of(&self, version: KbVersionId) -> Option<&BTreeMap<String, f64>> {
        self.bounds.get(&version)
    }

    fn kb_version_id(&mut self) -> KbVersionId {
        self.next_kb_version += 1;
        KbVersionId(self.next_kb_version - 1)
    }

    fn refinement_id(&mut self) -> RefinementId {
        self.next_refinement += 1;
        RefinementId(self.next_refinement - 1)
    }
}

fn canonical(bounds: &BTreeMap<String, f64>) -> Result<BTreeMap<String, f64>, AdkraError> {
    bounds
        .iter()
        .map(|(name, value)| Ok((canonical_bound(name)?, *value)))
        .collect()
}
