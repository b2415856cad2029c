//! The engine's picture of its store: the ids it hands out, the stored
//! relationships, the bounds of the versions it made, and the writes of the
//! step in progress. Keeping the picture here is what lets the engine decide
//! without reading the store in the middle of Algorithm 1.

use std::collections::BTreeMap;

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

    pub(super) fn create_kb_version(
        &mut self,
        parent: Option<KbVersionId>,
        bounds: &BTreeMap<String, f64>,
        note: &str,
    ) -> Result<KbVersionId, AdkraError> {
        let id = self.kb_version_id();
        self.bounds.insert(id, canonical(bounds)?);
        self.ops.push(StoreOp::CreateKbVersion {
            id,
            parent,
            bounds: bounds.clone(),
            note: note.to_owned(),
        });
        Ok(id)
    }

    pub(super) fn record_refinement(
        &mut self,
        spec: &RefinementSpec,
        status: RefinementStatus,
    ) -> RefinementId {
        let id = self.refinement_id();
        self.ops.push(StoreOp::RecordRefinement {
            id,
            spec: spec.clone(),
            status,
        });
        id
    }

    /// Each spec makes its own temporary version, derived from the one
    /// before (as [`crate::store::ExperienceStore::apply_refinements`]).
    pub(super) fn apply_refinements(
        &mut self,
        parent: KbVersionId,
        specs: &[RefinementSpec],
        note: &str,
    ) -> Result<Vec<AppliedRefinement>, AdkraError> {
        let mut bounds = self.bounds.get(&parent).cloned().unwrap_or_default();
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
        let applied = parts.iter().map(|(it, _)| *it).collect();
        self.ops.push(StoreOp::ApplyRefinements {
            parent,
            parts,
            note: note.to_owned(),
        });
        Ok(applied)
    }

    pub(super) fn set_status(&mut self, id: RefinementId, status: RefinementStatus) {
        self.ops.push(StoreOp::SetRefinementStatus { id, status });
    }

    /// A confirmed copy of `target`.
    pub(super) fn revert_to(&mut self, target: KbVersionId) -> KbVersionId {
        let id = self.kb_version_id();
        if let Some(bounds) = self.bounds.get(&target).cloned() {
            self.bounds.insert(id, bounds);
        }
        self.ops.push(StoreOp::RevertTo { id, target });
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
