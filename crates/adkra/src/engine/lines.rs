//! The learned lines of an action as they stand, grounded for one
//! execution: what tells the estimate learner that a failure near a
//! bound is the relationship's, not the bound's.

use super::*;

/// A learned line grounded for one execution, with that execution's
/// values of its master and slave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct GroundLine {
    pub(super) fit: LineFit,
    pub(super) master: f64,
    pub(super) slave: f64,
    /// The planned-versus-read standard deviation across the line, along
    /// the slave: `sqrt((c1 sd_master)^2 + sd_slave^2)`; for a piece of a
    /// fitted limit, with the limit's own standard error at the master
    /// value added, as planning weighs a step's risk on it
    /// (`PairBoundary::outcome_spread`): where a limit's readings are few
    /// it is known no better than that, and a failure read that close to
    /// it may be its doing.
    pub(super) spread: f64,
    /// The tightest bound of the slave on the line's other side (for a
    /// lower line, its least upper bound), as it stands.
    pub(super) room: Option<f64>,
    /// The pair.
    pub(super) master_id: AttributeId,
    pub(super) slave_id: AttributeId,
    /// Whether either attribute is read with noise.
    pub(super) noisy: bool,
}

impl GroundLine {
    /// Whether the line accounts for a failure at its values: they lie on
    /// its excluded side, or within one spread of it on the other (a plan
    /// there fails about one time in six for the line's reason), and the
    /// line leaves the slave room at that master value. Where the line's
    /// limit lies beyond the slave's other bound by more than the spread it
    /// says nothing succeeds there, which is a limit of the master, not the
    /// relationship's: in
    /// the group fault the failures beyond the arm's reach at the best
    /// angle are the distance's (seed 5: counted for the line they gave
    /// `maxdis` back to 25 cm, and three grips beyond 23 cm failed).
    pub(super) fn explains(&self) -> bool {
        if self
            .fit
            .range
            .is_some_and(|(lo, hi)| self.master < lo || self.master > hi)
        {
            return false;
        }
        let limit = self.fit.at(self.master);
        if self.fit.lower {
            self.slave < limit + self.spread && self.room.is_none_or(|it| limit - self.spread < it)
        } else {
            self.slave > limit - self.spread && self.room.is_none_or(|it| limit + self.spread > it)
        }
    }
}

impl Adkra {
    /// The learned lines of `table`'s action, grounded for `execution`
    /// (those whose coefficients or values do not ground are left out).
    pub(super) fn ground_lines(
        &self,
        table: &ActionAttributes,
        execution: &Execution,
    ) -> Vec<GroundLine> {
        let Ok(grounding) = Grounding::new(table, &execution.args) else {
            return Vec::new();
        };
        let state = self.execution_state(execution);
        let value_of = |term: &ast::FluentTerm| {
            let key = grounding.ground_fluent(term)?;
            self.knowledge
                .bounds
                .get(&BoundTarget::InitFluent(key))
                .copied()
        };
        let sd = |id: AttributeId| self.config.margin_of(self.attribute_ids.name(id)) / 2.0;
        self.knowledge
            .learned
            .iter()
            .filter(|it| it.precondition.action == table.action)
            .filter_map(|learned| {
                let precondition = &learned.precondition;
                let c0 = value_of(&precondition.c0)?;
                let c1 = value_of(&precondition.c1)?;
                let range = match &precondition.range {
                    Some((lo, hi)) => Some((value_of(lo)?, value_of(hi)?)),
                    None => None,
                };
                let master = grounding.eval(&state, &precondition.master)?;
                let slave = grounding.eval(&state, &precondition.slave)?;
                let lower = matches!(precondition.op, ast::CompOp::Gt | ast::CompOp::Ge);
                let slave_idx = table
                    .attribute_names
                    .iter()
                    .position(|it| it == self.attribute_ids.name(learned.slave))?;
                let room = table
                    .constraints
                    .iter()
                    .filter(|it| it.attribute.0 == slave_idx)
                    .filter(|it| match it.kind() {
                        BoundKind::Upper { .. } => lower,
                        BoundKind::Lower { .. } => !lower,
                        BoundKind::Equal => false,
                    })
                    .filter_map(|it| it.ground_bound(&table.action, &grounding, &state))
                    .map(|it| it.bound_value)
                    .reduce(|a, b| if lower { a.min(b) } else { a.max(b) });
                Some(GroundLine {
                    fit: LineFit {
                        lower,
                        c0,
                        c1,
                        range,
                    },
                    master,
                    slave,
                    spread: self.boundary_of(&precondition.c0).map_or_else(
                        || ((c1 * sd(learned.master)).powi(2) + sd(learned.slave).powi(2)).sqrt(),
                        |it| it.outcome_spread(master),
                    ),
                    room,
                    master_id: learned.master,
                    slave_id: learned.slave,
                    noisy: [learned.master, learned.slave].iter().any(|id| {
                        let name = self.attribute_ids.name(*id);
                        self.noisy_attribute(name)
                    }),
                })
            })
            .collect()
    }

    /// The noisy learned line (a piece of a fitted limit) that accounts
    /// for the failed `execution`, if one does.
    pub(super) fn explaining_limit(
        &self,
        table: &ActionAttributes,
        execution: &Execution,
    ) -> Option<GroundLine> {
        self.ground_lines(table, execution)
            .into_iter()
            .find(|it| it.explains() && it.noisy)
    }

    /// The collective anomaly on `line`'s pair, as a detection reports it.
    pub(super) fn pair_anomaly(&self, line: &GroundLine) -> AnomalyReport {
        AnomalyReport {
            attribute: self.attribute_ids.name(line.master_id).to_owned(),
            value: line.master,
            partner: Some((
                self.attribute_ids.name(line.slave_id).to_owned(),
                line.slave,
            )),
            score: 0.0,
            kind: AnomalyKind::Collective,
        }
    }

    /// The fitted limit a learned line is a piece of.
    fn boundary_of(&self, c0: &ast::FluentTerm) -> Option<&boundary::PairBoundary> {
        self.boundaries.iter().find(|it| it.pieces.contains(c0))
    }
}
