//! An offline `refine` replays the whole store from its input files, so
//! every earlier run over the same inputs already stored what this run
//! derives again, in the same order. Writing it again would leave the
//! earlier run's temporary refinements beside copies that later experience
//! confirms, judged by no one. The ledger follows the stored rows instead:
//! while each version and refinement this run makes is one an earlier run
//! stored (same parent, same content, later than the last one followed),
//! the stored row is this run's, and only status changes are written. At
//! the first difference (new experience, a deleted execution, another
//! learner) the run leaves the stored path for good and its rows from
//! there on are new, derived from the last stored version it followed: a
//! branch in the store's tree, never an edit of what an earlier run found.

use std::collections::BTreeMap;

use crate::experience::KbVersionId;
use crate::store::{
    canonical_refinement, History, KbVersion, Refinement, RefinementId, RefinementSpec,
    RefinementStatus,
};

#[derive(Debug)]
pub(super) struct StoredPath {
    versions: BTreeMap<KbVersionId, KbVersion>,
    /// Oldest first.
    refinements: Vec<Refinement>,
    /// Each version a refinement made -> that refinement (the others are
    /// inputs and reverts).
    made_by: BTreeMap<KbVersionId, RefinementId>,
    on_path: bool,
    last_version: Option<KbVersionId>,
    last_refinement: Option<RefinementId>,
    /// The stored status of every refinement followed, as this run's
    /// writes leave it.
    statuses: BTreeMap<RefinementId, RefinementStatus>,
}

impl StoredPath {
    pub(super) fn new(history: History) -> StoredPath {
        let made_by = history
            .refinements
            .iter()
            .filter_map(|it| Some((it.kb_version?, it.id)))
            .collect();
        StoredPath {
            versions: history.versions.into_iter().map(|it| (it.id, it)).collect(),
            refinements: history.refinements,
            made_by,
            on_path: true,
            last_version: None,
            last_refinement: None,
            statuses: BTreeMap::new(),
        }
    }

    /// A stored input version with these `bounds` and `note`, derived from
    /// `parent` (`None`: the run's first version, derived from anything).
    pub(super) fn input_version(
        &mut self,
        parent: Option<KbVersionId>,
        bounds: &BTreeMap<String, f64>,
        note: &str,
    ) -> Option<&KbVersion> {
        let found = self
            .candidate_versions()
            .filter(|it| {
                it.reverts_to.is_none()
                    && !self.made_by.contains_key(&it.id)
                    && it.status == RefinementStatus::Confirmed
                    && it.note == note
                    && &it.bounds == bounds
                    && parent.is_none_or(|parent| it.parent == Some(parent))
            })
            // The newest: the run a user last made over these inputs.
            .map(|it| it.id)
            .last();
        self.follow_version(found)
    }

    /// The stored copy of `target` made as a revert after the last version
    /// followed.
    pub(super) fn revert(&mut self, target: KbVersionId) -> Option<&KbVersion> {
        let found = self
            .candidate_versions()
            .find(|it| it.reverts_to == Some(target))
            .map(|it| it.id);
        self.follow_version(found)
    }

    /// The stored refinements and versions that apply `specs` one after
    /// another from `parent`, all of them or none.
    pub(super) fn applied(
        &mut self,
        parent: KbVersionId,
        specs: &[RefinementSpec],
    ) -> Option<Vec<(RefinementId, KbVersionId)>> {
        if !self.on_path {
            return None;
        }
        let mut previous = parent;
        let mut after = self.last_refinement;
        let mut res = Vec::new();
        for spec in specs {
            let spec = canonical_refinement(spec).ok()?;
            let found = self.refinements.iter().find(|it| {
                after.is_none_or(|after| it.id > after)
                    && it.spec == spec
                    && it.kb_version.is_some_and(|version| {
                        self.version(version)
                            .is_some_and(|it| it.parent == Some(previous))
                    })
            });
            let Some(found) = found else {
                self.on_path = false;
                return None;
            };
            let version = found.kb_version?;
            res.push((found.id, version));
            after = Some(found.id);
            previous = version;
        }
        for (refinement, version) in &res {
            self.follow_refinement(*refinement);
            self.last_version = Some(*version);
        }
        Some(res)
    }

    /// The stored refinement recorded without a version, with this `spec`
    /// and `status`, after the last one followed.
    pub(super) fn recorded(
        &mut self,
        spec: &RefinementSpec,
        status: RefinementStatus,
    ) -> Option<RefinementId> {
        if !self.on_path {
            return None;
        }
        let spec = canonical_refinement(spec).ok()?;
        let after = self.last_refinement;
        let found = self
            .refinements
            .iter()
            .find(|it| {
                after.is_none_or(|after| it.id > after)
                    && it.kb_version.is_none()
                    && it.status == status
                    && it.spec == spec
            })
            .map(|it| it.id);
        match found {
            Some(id) => {
                self.follow_refinement(id);
                Some(id)
            }
            None => {
                self.on_path = false;
                None
            }
        }
    }

    /// Whether setting `id` to `status` changes what the store holds (a
    /// refinement this run made itself always does).
    pub(super) fn changes_status(&mut self, id: RefinementId, status: RefinementStatus) -> bool {
        match self.statuses.get_mut(&id) {
            Some(stored) if *stored == status => false,
            Some(stored) => {
                *stored = status;
                true
            }
            None => true,
        }
    }

    fn follow_refinement(&mut self, id: RefinementId) {
        if let Some(stored) = self.refinements.iter().find(|it| it.id == id) {
            self.statuses.insert(id, stored.status);
        }
        self.last_refinement = Some(id);
    }

    fn follow_version(&mut self, found: Option<KbVersionId>) -> Option<&KbVersion> {
        let Some(id) = found.filter(|_| self.on_path) else {
            self.on_path = false;
            return None;
        };
        self.last_version = Some(id);
        self.version(id)
    }

    fn candidate_versions(&self) -> impl Iterator<Item = &KbVersion> + '_ {
        let after = self.last_version;
        self.versions
            .values()
            .filter(move |it| self.on_path && after.is_none_or(|after| it.id > after))
    }

    fn version(&self, id: KbVersionId) -> Option<&KbVersion> {
        self.versions.get(&id)
    }
}
