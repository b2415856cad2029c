//! Bounded exploration over the estimate learner's fits: optimistic
//! knowledge for a probe, and a planned step's failure risk and
//! information, which the caller weighs against its risk budget
//! ([`crate::learn::explore::ExploreBudget`]). The engine plans nothing
//! and decides nothing here: the caller asks, plans with the optimistic
//! knowledge, prices the plan and, if it runs it, feeds the execution back
//! marked as a probe.

use super::*;

/// Which way [`Adkra::knowledge_at_risk`] moves a bound: out for a probe,
/// in for the knowledge preferred when it has a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Toward {
    Outside,
    Inside,
}

impl Toward {
    /// Whether a move by `outward` (positive: beyond the bound in force)
    /// goes this way. Exact execution leaves a plan at the bound nothing
    /// to fail on (`noisy` false), so nothing is drawn in there: that would
    /// only keep the learning away from the boundary's interval.
    pub(super) fn takes(self, outward: f64, noisy: bool) -> bool {
        match self {
            Toward::Outside => outward > 0.0,
            Toward::Inside => noisy && outward < 0.0,
        }
    }
}

impl Adkra {
    /// Optimistic knowledge for a probe: every fitted bound, and every
    /// piece of a learned limit, moved out to where a plan fails with
    /// probability `risk` (see
    /// [`learn::explore::FittedBound::optimistic_bound`]), where that lies
    /// beyond the bound in force, and never past the input value, where
    /// the fault was. `None` when no bound moves (no fit, exact readings,
    /// or the safe bound is already as far out).
    pub fn probe_knowledge(&self, risk: f64) -> Option<(ast::Domain, ast::Problem)> {
        self.knowledge_at_risk(risk, Toward::Outside)
    }

    /// Knowledge to plan with first, when it has a plan: every fitted
    /// bound, and every piece of a learned limit, moved in to where a plan
    /// fails with probability `risk`, where that lies inside the bound in
    /// force. Among the plans the safe knowledge admits it prefers those
    /// with room for the execution noise (a waypoint well inside the reach
    /// over one at its edge) and refuses nothing the safe knowledge admits,
    /// because the caller falls back to that. Only bounds with execution
    /// noise move. `None` when no bound moves.
    pub fn preferred_knowledge(&self, risk: f64) -> Option<(ast::Domain, ast::Problem)> {
        self.knowledge_at_risk(risk, Toward::Inside)
    }

    fn knowledge_at_risk(&self, risk: f64, toward: Toward) -> Option<(ast::Domain, ast::Problem)> {
        let mut domain = self.domain.clone();
        let mut problem = self.problem.clone();
        let mut moved = false;
        for (target, fit) in &self.fits {
            let Some(current) = apply::bound_value(&self.domain, &self.problem, target) else {
                continue;
            };
            let Some(at_risk) = fit.bound.optimistic_bound(risk) else {
                continue;
            };
            let upper = matches!(fit.bound.kind, BoundKind::Upper { .. });
            let input = apply::bound_value(&self.original_domain, &self.original_problem, target)
                .map(|it| it - fit.handle_offset);
            let at_risk = match input {
                Some(input) if upper => at_risk.min(input),
                Some(input) => at_risk.max(input),
                None => at_risk,
            };
            let shift = at_risk - (current - fit.handle_offset);
            let outward = if upper { shift } else { -shift };
            if toward.takes(outward, fit.bound.execution_sd > 0.0)
                && apply::set_bound(
                    &mut domain,
                    &mut problem,
                    target,
                    at_risk + fit.handle_offset,
                )
                .is_ok()
            {
                moved = true;
            }
        }
        // The pieces of a learned limit, likewise (`boundary.rs`).
        for (target, value) in self.pieces_at_risk(risk, toward) {
            if apply::set_bound(&mut domain, &mut problem, &target, value).is_ok() {
                moved = true;
            }
        }
        moved.then_some((domain, problem))
    }

    /// For a planned step (`execution`: its action and arguments, and the
    /// world's values of the observed fluents as `observed`; the outcome
    /// is ignored): the probability it fails on a fitted bound, and the
    /// largest information its outcome would give about one
    /// ([`learn::explore::FittedBound::information`]). `(0, 0)` for an
    /// action with no fitted bound.
    pub fn probe_risk(&self, execution: &Execution) -> (f64, f64) {
        let Some(table) = self.attributes.action(&execution.action) else {
            return (0.0, 0.0);
        };
        if Grounding::new(table, &execution.args).is_err() {
            return (0.0, 0.0);
        }
        let (mut survives, mut information) = (1.0, 0.0f64);
        for (_, value, fit) in self.fitted_readings(table, execution) {
            survives *= 1.0 - fit.bound.failure_probability(value);
            information = information.max(fit.bound.information(value));
        }
        let (boundary_risk, boundary_information) = self.boundary_risk(table, execution);
        survives *= 1.0 - boundary_risk;
        information = information.max(boundary_information);
        (1.0 - survives, information)
    }

    /// A probe's failure is evidence against every fitted bound of its
    /// action it was planned beyond, whatever the detector made of it (a
    /// reading inside the successes' range is no anomaly, yet the probe
    /// was there because the bound said it might fail): each such bound
    /// counts it and is fitted again, which narrows its interval.
    pub(super) fn probe_failed(
        &mut self,
        action: ActionId,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes[action].clone();
        let Ok(grounding) = Grounding::new(&table, &execution.args) else {
            return Ok(());
        };
        let values = self.values(&table, execution);
        let state = self.execution_state(execution);
        for constraint in &table.constraints {
            let Some(value) = values[constraint.attribute.0] else {
                continue;
            };
            let Some(ground) = constraint.ground_bound(&table.action, &grounding, &state) else {
                continue;
            };
            if !self.fits.contains_key(&ground.target)
                || learn::planner_admits(constraint.kind(), value, ground.bound_value)
            {
                continue;
            }
            let failures = self
                .experience
                .bound_failures
                .entry(ground.target.clone())
                .or_default();
            if failures.last() != Some(&value) {
                failures.push(value);
            }
        }
        self.reestimate(action, execution, events)
    }
}
