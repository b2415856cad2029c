//! The estimate learner's relationships under noise: a pair's limit as
//! a piecewise-linear function fitted to every reading of the pair
//! ([`learn::boundary`]), written as one local line per piece
//! (`(imply (and (>= master lo) (<= master hi)) (> slave (+ c0 (* c1
//! master))))`), each moved inside by [`learn::LINE_PLAN_SD`] of the
//! planned-versus-read noise across it, and fitted again after every
//! execution that speaks about it: a failure, or a success read near the
//! limit. Exact readings keep the hull-edge lines of `pair.rs`.

use pddl_parse::ast::{self, CompOp};

use super::*;
use crate::learn::boundary::{self, BoundaryData, BoundaryFit};

/// How many readings of the pair a piece wants: with fewer the limit has
/// fewer pieces (at most [`MAX_PIECES`]).
const READINGS_PER_PIECE: usize = 15;

/// The most pieces of a limit.
const MAX_PIECES: usize = 5;

/// How far beyond the readings the end pieces hold, in spans of the
/// master's readings: far enough to be everywhere a task can be.
const END_REACH: f64 = 10.0;

/// A success read within this many spreads of a limit is evidence about
/// it and refits it.
const NEAR: f64 = 3.0;

/// The least probability a new limit must give a failure it is written
/// for, as a line's `explains` does within one spread (about one in six).
const ACCOUNTS: f64 = 0.16;

/// Moves of a piece smaller than this share of its spread are churn.
const CHURN: f64 = 0.05;

/// A piecewise limit of one pair.
#[derive(Debug, Clone)]
pub(super) struct PairBoundary {
    pub(super) action: ActionId,
    pub(super) master: AttributeId,
    pub(super) slave: AttributeId,
    pub(super) lower: bool,
    pub(super) knots: Vec<f64>,
    /// Each piece's `c0` fluent (lifted): what finds it among the learned
    /// preconditions.
    pub(super) pieces: Vec<ast::FluentTerm>,
    /// The latest fit.
    pub(super) fit: BoundaryFit,
    /// The planned-versus-read standard deviations of master and slave.
    pub(super) execution_sd: (f64, f64),
}

impl PairBoundary {
    /// The planned-versus-read spread across piece `idx`, along the slave.
    pub(super) fn spread(&self, idx: usize) -> f64 {
        let (_, c1) = self.fit.line(idx);
        ((c1 * self.execution_sd.0).powi(2) + self.execution_sd.1.powi(2)).sqrt()
    }

    /// The spread of a planned value's outcome about the limit at `x`:
    /// the execution noise and the limit's own uncertainty.
    pub(super) fn outcome_spread(&self, x: f64) -> f64 {
        let idx = self.fit.piece_of(x);
        (self.spread(idx).powi(2) + self.fit.standard_error(x).powi(2)).sqrt()
    }

    /// The probability that a plan at `(x, y)` fails on the limit.
    pub(super) fn failure_probability(&self, x: f64, y: f64) -> f64 {
        let spread = self.outcome_spread(x);
        let beyond = if self.lower {
            self.fit.at(x) - y
        } else {
            y - self.fit.at(x)
        };
        if spread <= 0.0 {
            return if beyond >= 0.0 { 1.0 } else { 0.0 };
        }
        learn::estimate::normal_cdf(beyond / spread)
    }

    /// How much a plan at `(x, y)` would tell about the limit (see
    /// [`learn::explore::FittedBound::information`]).
    pub(super) fn information(&self, x: f64, y: f64) -> f64 {
        let spread = self.outcome_spread(x);
        if spread <= 0.0 {
            return 0.0;
        }
        let z = (y - self.fit.at(x)) / spread;
        let density = (-0.5 * z * z).exp();
        let p = learn::estimate::normal_cdf(z).clamp(1e-12, 1.0 - 1e-12);
        (density * density / (p * (1.0 - p))) * 0.25
    }

    /// Piece `idx` as the planner gets it: the fit moved inside by
    /// [`learn::LINE_PLAN_SD`] of its spread.
    pub(super) fn planned(&self, idx: usize) -> (f64, f64) {
        let (c0, c1) = self.fit.line(idx);
        let shift = learn::LINE_PLAN_SD * self.spread(idx);
        (if self.lower { c0 + shift } else { c0 - shift }, c1)
    }

    /// Piece `idx` moved out to where a plan on it fails with probability
    /// `risk` (`risk` < 0.5 stays inside the fitted limit).
    pub(super) fn optimistic(&self, idx: usize, risk: f64) -> Option<(f64, f64)> {
        if !(risk > 0.0 && risk < 1.0) {
            return None;
        }
        let (c0, c1) = self.fit.line(idx);
        let middle = (self.knots[idx] + self.knots[idx + 1]) / 2.0;
        let spread = self.outcome_spread(middle);
        if spread <= 0.0 {
            return None;
        }
        let offset = spread * learn::explore::inverse_normal_cdf(risk);
        Some((if self.lower { c0 - offset } else { c0 + offset }, c1))
    }

    /// Piece `idx`'s interval of the master.
    pub(super) fn range(&self, idx: usize) -> (f64, f64) {
        let span = self.knots[self.knots.len() - 1] - self.knots[0];
        let lo = if idx == 0 {
            self.knots[0] - END_REACH * span
        } else {
            self.knots[idx]
        };
        let hi = if idx + 1 == self.knots.len() - 1 {
            self.knots[idx + 1] + END_REACH * span
        } else {
            self.knots[idx + 1]
        };
        (line::round(lo), line::round(hi))
    }
}

/// A limit fitted and not yet written ([`Adkra::fit_limit`]).
struct FittedLimit {
    /// The index of the pair's limit it refits, if it has one.
    existing: Option<usize>,
    /// The master's and the slave's names.
    names: (String, String),
    state: PairBoundary,
}

/// One end of a pair, for [`Adkra::refine_boundary`].
#[derive(Debug, Clone)]
pub(super) struct BoundaryPair {
    pub(super) master: (AttributeIdx, AttributeId),
    pub(super) slave: (AttributeIdx, AttributeId),
}

impl Adkra {
    /// Whether pairs of `table` are learned as piecewise limits: the
    /// estimate learner with noisy readings of either attribute.
    pub(super) fn noisy_pair(&self, table: &ActionAttributes, pair: &BoundaryPair) -> bool {
        if self.config.learner != LearnerKind::Estimate {
            return false;
        }
        [pair.master.0, pair.slave.0].iter().any(|idx| {
            let name = &table.attribute_names[idx.0];
            self.noisy_attribute(name)
        })
    }

    /// Fits the pair's limit to every reading of it and writes (or
    /// updates) its pieces; `lower` is the side a new limit takes. Returns
    /// whether the knowledge changed.
    pub(super) fn refine_boundary(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        pair: &BoundaryPair,
        lower: Option<bool>,
        events: &mut Vec<Event>,
    ) -> Result<bool, AdkraError> {
        let Some(fitted) = self.fit_limit(table, pair, lower) else {
            return Ok(false);
        };
        self.adopt_limit(table, execution, pair, fitted, events)
    }

    /// The pair's limit fitted to every reading of it, not yet written:
    /// `None` when the readings are too few, or a new limit (of side
    /// `lower`; without a side no new one) is not significant.
    fn fit_limit(
        &self,
        table: &ActionAttributes,
        pair: &BoundaryPair,
        lower: Option<bool>,
    ) -> Option<FittedLimit> {
        let (master, slave) = (pair.master, pair.slave);
        let td = self.td_rows(table);
        let successes: Vec<(f64, f64)> = td
            .rows
            .iter()
            .filter_map(|row| Some((row[master.0 .0]?, row[slave.0 .0]?)))
            .collect();
        let failures = self.pair_evidence(table, pair);
        if successes.len() < 3 || failures.is_empty() {
            return None;
        }
        let existing = self.limit_of(table.id, pair);
        let names = (
            table.attribute_names[master.0 .0].clone(),
            table.attribute_names[slave.0 .0].clone(),
        );
        let sd = |name: &str| self.config.margin_of(name) / 2.0;
        let execution_sd = (sd(&names.0), sd(&names.1));
        let floor_of = |slope: f64| {
            let floor = |name: &str| self.sensor_noise_of(name) / 2.0;
            ((slope * floor(&names.0)).powi(2) + floor(&names.1).powi(2)).sqrt()
        };
        let (lower, knots, start, slope) = match existing {
            Some(idx) => {
                let it = &self.boundaries[idx];
                let slope = (it.fit.values[it.fit.values.len() - 1] - it.fit.values[0])
                    / (it.knots[it.knots.len() - 1] - it.knots[0]);
                (it.lower, it.knots.clone(), it.fit.values.clone(), slope)
            }
            None => {
                let lower = lower?;
                let xs = successes.iter().map(|it| it.0);
                let (lo, hi) = (
                    xs.clone().fold(f64::INFINITY, f64::min),
                    xs.fold(f64::NEG_INFINITY, f64::max),
                );
                if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
                    return None;
                }
                let n = successes.len() + failures.len();
                let pieces = (n / READINGS_PER_PIECE).clamp(1, MAX_PIECES);
                let knots = boundary::even_knots(lo, hi, pieces);
                let start = self.start_values(&knots, &successes, lower);
                let slope = (start[start.len() - 1] - start[0]) / (hi - lo);
                (lower, knots, start, slope)
            }
        };
        let fit = boundary::fit_boundary(&BoundaryData {
            successes: &successes,
            failures: &failures,
            lower,
            knots: &knots,
            floor: floor_of(slope),
            start: &start,
        })?;
        if existing.is_none() && fit.support < learn::estimate::SIGNIFICANT_SUPPORT {
            return None;
        }
        Some(FittedLimit {
            existing,
            names,
            state: PairBoundary {
                action: table.id,
                master: master.1,
                slave: slave.1,
                lower,
                knots,
                pieces: Vec::new(),
                fit,
                execution_sd,
            },
        })
    }

    /// Writes a fitted limit: a new one's pieces, or an existing one's
    /// moves. Returns whether the knowledge changed.
    fn adopt_limit(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        pair: &BoundaryPair,
        fitted: FittedLimit,
        events: &mut Vec<Event>,
    ) -> Result<bool, AdkraError> {
        let FittedLimit {
            existing,
            names,
            mut state,
        } = fitted;
        let grounding = Grounding::new(table, &execution.args)?;
        let present = existing.is_some_and(|idx| {
            let pieces = &self.boundaries[idx].pieces;
            !pieces.is_empty()
                && pieces.iter().all(|c0| {
                    self.knowledge
                        .learned
                        .iter()
                        .any(|it| it.precondition.c0 == *c0)
                })
        });
        let changed = if present {
            let idx = existing.expect("present");
            state.pieces = self.boundaries[idx].pieces.clone();
            self.update_pieces(table, execution, &grounding, &state, &names, events)?
        } else {
            self.create_pieces(
                table, execution, &grounding, pair, &mut state, &names, events,
            )?
        };
        match existing {
            Some(idx) => self.boundaries[idx] = state,
            None => self.boundaries.push(state),
        }
        Ok(changed)
    }

    /// The index of the pair's limit, if it has one.
    fn limit_of(&self, action: ActionId, pair: &BoundaryPair) -> Option<usize> {
        self.boundaries.iter().position(|it| {
            it.action == action && it.master == pair.master.1 && it.slave == pair.slave.1
        })
    }

    /// Rule "contradicted bound" (the estimate learner, noisy readings): a
    /// failure read inside a bound the learner placed on an attribute,
    /// which neither a detector nor a limit accounts for, says the
    /// attribute's limit is not one value: it moves with another
    /// attribute. The limit of the bound's attribute against its master is
    /// fitted on the bound's side, and written if it accounts for the
    /// failure (where it is then blamed, `blame_refitted_limits`). In the
    /// noisy angle experiment the arm's reach rises 2.5 deg/cm past 19 cm,
    /// and grips read up to 5 deg inside the learned `minhwangle` there
    /// failed before any collective anomaly had made a limit (15 of the
    /// learning passes' 116 failures over seeds 1-40 were found on
    /// nothing). Returns the pair whose limit it wrote.
    pub(super) fn limit_contradicted_bound(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<Option<(AttributeId, AttributeId)>, AdkraError> {
        let values = self.values(table, execution);
        let graph = self.graph(table)?;
        for (slave, lower) in self.contradicted_bounds(table, execution, &values) {
            for master in (0..table.attribute_names.len()).map(AttributeIdx) {
                if master == slave
                    || values[master.0].is_none()
                    || graph.orient(master, slave) != (master, slave)
                {
                    continue;
                }
                let pair = BoundaryPair {
                    master: (
                        master,
                        self.attribute_ids.intern(&table.attribute_names[master.0]),
                    ),
                    slave: (
                        slave,
                        self.attribute_ids.intern(&table.attribute_names[slave.0]),
                    ),
                };
                if !self.noisy_pair(table, &pair) || self.limit_of(table.id, &pair).is_some() {
                    continue;
                }
                let Some(fitted) = self.fit_limit(table, &pair, Some(lower)) else {
                    continue;
                };
                let (Some(x), Some(y)) = (values[master.0], values[slave.0]) else {
                    continue;
                };
                // Past the limit's spread the failure is not its doing,
                // and nothing grounds writing it now.
                if fitted.state.failure_probability(x, y) < ACCOUNTS {
                    continue;
                }
                if self.adopt_limit(table, execution, &pair, fitted, events)? {
                    return Ok(Some((pair.master.1, pair.slave.1)));
                }
            }
        }
        Ok(None)
    }

    /// The attributes whose learned (noisy) bound the failed `execution`
    /// was read inside, with the bound's side (`true`: a lower bound).
    fn contradicted_bounds(
        &self,
        table: &ActionAttributes,
        execution: &Execution,
        values: &[Option<f64>],
    ) -> Vec<(AttributeIdx, bool)> {
        let Ok(grounding) = Grounding::new(table, &execution.args) else {
            return Vec::new();
        };
        let state = self.execution_state(execution);
        let line_targets = self.learned_init_targets();
        let mut res = Vec::new();
        for constraint in &table.constraints {
            let lower = match constraint.kind() {
                BoundKind::Lower { .. } => true,
                BoundKind::Upper { .. } => false,
                BoundKind::Equal => continue,
            };
            let name = &table.attribute_names[constraint.attribute.0];
            let noisy = self.noisy_attribute(name);
            let (Some(value), Some(ground)) = (
                values[constraint.attribute.0],
                constraint.ground_bound(&table.action, &grounding, &state),
            ) else {
                continue;
            };
            if noisy
                && self.knowledge.bounds.contains_key(&ground.target)
                && !line_targets.contains(&ground.target)
                && learn::planner_admits(constraint.kind(), value, ground.bound_value)
                && !res.contains(&(constraint.attribute, lower))
            {
                res.push((constraint.attribute, lower));
            }
        }
        res
    }

    /// The limit's value at each knot to start from: just beyond the
    /// successes' readings near the knot on the limit's side.
    fn start_values(&self, knots: &[f64], successes: &[(f64, f64)], lower: bool) -> Vec<f64> {
        let step = (knots[knots.len() - 1] - knots[0]) / (knots.len() - 1) as f64;
        knots
            .iter()
            .map(|knot| {
                let near = successes
                    .iter()
                    .filter(|it| (it.0 - knot).abs() <= step)
                    .map(|it| it.1);
                if lower {
                    near.fold(f64::INFINITY, f64::min)
                } else {
                    near.fold(f64::NEG_INFINITY, f64::max)
                }
            })
            .map(|it| if it.is_finite() { it } else { 0.0 })
            .collect()
    }

    /// The failures of the action that speak about the pair: both values
    /// read, and no bound of the input knowledge excludes them (their
    /// cause is known). A bound the learner moved does not explain a
    /// failure away here: it may have moved for failures that are the
    /// relationship's (in the group fault `maxdis`, fitted before any
    /// limit was, held every failure beyond 22.5 cm, and the limit, seeing
    /// none of them, stayed flat where the arm's reach bends up).
    fn pair_evidence(&self, table: &ActionAttributes, pair: &BoundaryPair) -> Vec<(f64, f64)> {
        let learned_targets = self.learned_init_targets();
        let mut res = Vec::new();
        for failure in self.experience.failures_of(table.id) {
            let values = self.values(table, failure);
            let (Some(x), Some(y)) = (values[pair.master.0 .0], values[pair.slave.0 .0]) else {
                continue;
            };
            let Ok(grounding) = Grounding::new(table, &failure.args) else {
                continue;
            };
            let state = self.execution_state(failure);
            let explained = table.constraints.iter().any(|constraint| {
                if constraint.kind() == BoundKind::Equal {
                    return false;
                }
                let (Some(value), Some(ground)) = (
                    values[constraint.attribute.0],
                    constraint.ground_bound(&table.action, &grounding, &state),
                ) else {
                    return false;
                };
                !learned_targets.contains(&ground.target)
                    && !self.knowledge.bounds.contains_key(&ground.target)
                    && !learn::planner_admits(constraint.kind(), value, ground.bound_value)
            });
            if !explained {
                res.push((x, y));
            }
        }
        res
    }

    /// The values a piece sets, by target.
    fn piece_values(
        &self,
        state: &PairBoundary,
        idx: usize,
        precondition: &NewPrecondition,
        grounding: &Grounding,
    ) -> Option<Vec<(BoundTarget, f64)>> {
        let (c0, c1) = state.planned(idx);
        let (lo, hi) = state.range(idx);
        let key =
            |term: &ast::FluentTerm| grounding.ground_fluent(term).map(BoundTarget::InitFluent);
        let mut res = vec![
            (key(&precondition.c0)?, line::round(c0)),
            (key(&precondition.c1)?, line::round(c1)),
        ];
        if let Some((lo_term, hi_term)) = &precondition.range {
            res.push((key(lo_term)?, lo));
            res.push((key(hi_term)?, hi));
        }
        Some(res)
    }

    /// A report of one value a boundary sets.
    #[allow(clippy::too_many_arguments)]
    fn boundary_report(
        &self,
        table: &ActionAttributes,
        execution: &Execution,
        names: &(String, String),
        state: &PairBoundary,
        idx: usize,
        target: &BoundTarget,
        old: Option<f64>,
        new: f64,
        reason: &str,
    ) -> RefinementReport {
        let slave_value = self
            .values(table, execution)
            .get(
                table
                    .attribute_names
                    .iter()
                    .position(|it| *it == names.1)
                    .unwrap_or(0),
            )
            .copied()
            .flatten()
            .unwrap_or(f64::NAN);
        let (c0, c1) = state.planned(idx);
        let (lo, hi) = state.range(idx);
        let op = if state.lower { CompOp::Gt } else { CompOp::Lt };
        let middle = (state.knots[idx] + state.knots[idx + 1]) / 2.0;
        let estimate = learn::Estimate {
            value: state.fit.at(middle),
            sd: state.fit.sd,
            interval: state.fit.interval(middle),
            support: state.fit.support,
            other_causes: f64::NAN,
        };
        RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: names.1.clone(),
            value: slave_value,
            kind: AnomalyKind::Collective,
            constraint: format!(
                "{} {} {} + {} * {} where {lo} <= {} <= {hi}",
                names.1,
                op.symbol(),
                line::round(c0),
                line::round(c1),
                names.0,
                names.0
            ),
            bound: target.store_name(),
            old_value: old,
            new_value: new,
            learned_value: new,
            status: RefinementStatus::Temporary,
            reason: format!(
                "{reason}: piece {} of {} of the limit of {} against {}, {:.3} at {} = {middle:.3} (95% interval {:.3} to {:.3}, reading noise sd {:.3})",
                idx + 1,
                state.fit.pieces(),
                names.1,
                names.0,
                estimate.value,
                names.0,
                estimate.interval.0,
                estimate.interval.1,
                estimate.sd,
            ),
            refinement: None,
            estimate: target_is_c0(target).then(|| Box::new(estimate)),
        }
    }

    /// A new limit: its pieces join the knowledge as temporary refinements.
    #[allow(clippy::too_many_arguments)]
    fn create_pieces(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        grounding: &Grounding,
        pair: &BoundaryPair,
        state: &mut PairBoundary,
        names: &(String, String),
        events: &mut Vec<Event>,
    ) -> Result<bool, AdkraError> {
        let mut learned_pieces = Vec::new();
        let mut reports = Vec::new();
        let mut all_targets = Vec::new();
        let mut report_pieces = Vec::new();
        for idx in 0..state.fit.pieces() {
            let stem = format!("p{}", idx + 1);
            let precondition = self.new_precondition(
                table,
                grounding,
                pair.master.0,
                pair.slave.0,
                state.lower,
                true,
                Some(&stem),
            );
            let Some(values) = self.piece_values(state, idx, &precondition, grounding) else {
                return Ok(false);
            };
            state.pieces.push(precondition.c0.clone());
            for (target, value) in &values {
                let report = self.boundary_report(
                    table,
                    execution,
                    names,
                    state,
                    idx,
                    target,
                    None,
                    *value,
                    "estimate learner, learned relationship",
                );
                reports.push(report);
                report_pieces.push(idx);
                all_targets.push(target.clone());
            }
            learned_pieces.push((
                Learned {
                    precondition,
                    master: pair.master.1,
                    slave: pair.slave.1,
                },
                values,
            ));
        }
        let execution_id = execution.id;
        let mut ids = Vec::new();
        if let Some(ledger) = &mut self.ledger {
            let specs: Vec<RefinementSpec> =
                reports.iter().map(|it| spec_of(it, execution_id)).collect();
            let applied = ledger.apply_refinements(
                &specs,
                &format!(
                    "learned relationship {} / {} of {} ({} pieces)",
                    names.1,
                    names.0,
                    table.action,
                    state.fit.pieces()
                ),
            )?;
            for (report, applied) in reports.iter_mut().zip(&applied) {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
            }
            for (learned, _) in &learned_pieces {
                let key = |term: &ast::FluentTerm| {
                    grounding
                        .ground_fluent(term)
                        .map_or_else(String::new, |it| it.to_string())
                };
                ledger.add_relationship(&RelationshipSpec {
                    action: table.action.clone(),
                    master: names.0.clone(),
                    slave: names.1.clone(),
                    kind: "linear".into(),
                    params: serde_json::json!({
                        "c0": key(&learned.precondition.c0),
                        "c1": key(&learned.precondition.c1),
                    }),
                })?;
            }
        }
        for (learned, values) in learned_pieces {
            for (target, value) in values {
                self.knowledge.bounds.insert(target, value);
            }
            self.knowledge.learned.push(learned);
        }
        self.rebuild()?;
        self.push_boundary_pending(table, state, &all_targets, &ids, &reports, &report_pieces);
        for report in reports {
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        Ok(true)
    }

    /// A refitted limit: the pieces whose planned line moved take their new
    /// coefficients as temporary refinements.
    fn update_pieces(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        grounding: &Grounding,
        state: &PairBoundary,
        names: &(String, String),
        events: &mut Vec<Event>,
    ) -> Result<bool, AdkraError> {
        let mut reports = Vec::new();
        let mut targets = Vec::new();
        let mut updates = Vec::new();
        let mut report_pieces = Vec::new();
        for (idx, c0_term) in state.pieces.iter().enumerate() {
            let Some(precondition) = self
                .knowledge
                .learned
                .iter()
                .find(|it| it.precondition.c0 == *c0_term)
                .map(|it| it.precondition.clone())
            else {
                continue;
            };
            let Some(values) = self.piece_values(state, idx, &precondition, grounding) else {
                continue;
            };
            let tolerance = CHURN * state.spread(idx).max(1e-9);
            let middle = (state.knots[idx] + state.knots[idx + 1]) / 2.0;
            let old_at = |values: &[(BoundTarget, f64)], knowledge: &Knowledge| {
                let c0 = knowledge.bounds.get(&values[0].0).copied()?;
                let c1 = knowledge.bounds.get(&values[1].0).copied()?;
                Some(c0 + c1 * middle)
            };
            let new_at = values[0].1 + values[1].1 * middle;
            let moved = old_at(&values, &self.knowledge)
                .is_none_or(|old| (old - new_at).abs() > tolerance)
                || self
                    .knowledge
                    .bounds
                    .get(&values[1].0)
                    .is_none_or(|old| (old - values[1].1).abs() > 1e-3);
            if !moved {
                continue;
            }
            for (target, value) in values.iter().take(2) {
                let old = self.knowledge.bounds.get(target).copied();
                if old == Some(*value) {
                    continue;
                }
                reports.push(self.boundary_report(
                    table,
                    execution,
                    names,
                    state,
                    idx,
                    target,
                    old,
                    *value,
                    "estimate learner, refit after execution",
                ));
                report_pieces.push(idx);
                targets.push(target.clone());
                updates.push((target.clone(), *value));
            }
        }
        if updates.is_empty() {
            return Ok(false);
        }
        for target in &targets {
            self.supersede_pending(target, events);
        }
        let execution_id = execution.id;
        let mut ids = Vec::new();
        if let Some(ledger) = &mut self.ledger {
            let specs: Vec<RefinementSpec> =
                reports.iter().map(|it| spec_of(it, execution_id)).collect();
            let applied = ledger.apply_refinements(
                &specs,
                &format!(
                    "refit the limit of {} against {} of {}",
                    names.1, names.0, table.action
                ),
            )?;
            for (report, applied) in reports.iter_mut().zip(&applied) {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
            }
        }
        for (target, value) in updates {
            self.knowledge.bounds.insert(target, value);
        }
        self.rebuild()?;
        self.push_boundary_pending(table, state, &targets, &ids, &reports, &report_pieces);
        for report in reports {
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        Ok(true)
    }

    /// One pending refinement per piece of a limit that changed (the
    /// piece's precondition goes with it into the confirmed knowledge): a
    /// success read on the piece's interval beyond it by more than its move
    /// and two spreads rejects it. `pieces[k]` is the piece of `reports[k]`
    /// (and of `targets[k]`, `ids[k]` when there is a store).
    fn push_boundary_pending(
        &mut self,
        table: &ActionAttributes,
        state: &PairBoundary,
        targets: &[BoundTarget],
        ids: &[RefinementId],
        reports: &[RefinementReport],
        pieces: &[usize],
    ) {
        for idx in 0..state.fit.pieces() {
            let members: Vec<usize> = (0..reports.len()).filter(|k| pieces[*k] == idx).collect();
            let Some(first) = members.first() else {
                continue;
            };
            let learned = state.pieces.get(idx).and_then(|c0| {
                self.knowledge
                    .learned
                    .iter()
                    .find(|it| it.precondition.c0 == *c0)
                    .cloned()
            });
            let (c0, c1) = state.planned(idx);
            self.pending.push(Pending {
                action: table.id,
                report: reports[*first].clone(),
                refinement_ids: members
                    .iter()
                    .filter_map(|k| ids.get(*k).copied())
                    .collect(),
                attribute: state.slave,
                targets: members.iter().map(|k| targets[*k].clone()).collect(),
                learned,
                check: PendingCheck::Line {
                    master: state.master,
                    fit: LineFit {
                        lower: state.lower,
                        c0,
                        c1,
                        range: Some(state.range(idx)),
                    },
                    slack: learn::LINE_PLAN_SD * state.spread(idx) + 2.0 * state.fit.sd,
                },
            });
        }
    }

    /// After an execution of `action`, the estimate learner's limits of its
    /// pairs that it speaks about are fitted again: a failure read where a
    /// limit accounts for it, or a success read near one. `skip` is a pair
    /// already refitted in this step.
    pub(super) fn refit_boundaries(
        &mut self,
        action: ActionId,
        execution: &Execution,
        skip: Option<(AttributeId, AttributeId)>,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes[action].clone();
        let values = self.values(&table, execution);
        let candidates: Vec<(BoundaryPair, f64, f64, bool)> = self
            .boundaries
            .iter()
            .filter(|it| it.action == action && Some((it.master, it.slave)) != skip)
            .filter_map(|it| {
                let idx_of = |id: AttributeId| {
                    table
                        .attribute_names
                        .iter()
                        .position(|name| name == self.attribute_ids.name(id))
                        .map(AttributeIdx)
                };
                let (master, slave) = (idx_of(it.master)?, idx_of(it.slave)?);
                let (x, y) = (values[master.0]?, values[slave.0]?);
                let piece = it.fit.piece_of(x);
                let (c0, c1) = it.planned(piece);
                let near = (y - (c0 + c1 * x)).abs() <= NEAR * it.outcome_spread(x).max(it.fit.sd);
                Some((
                    BoundaryPair {
                        master: (master, it.master),
                        slave: (slave, it.slave),
                    },
                    x,
                    y,
                    near,
                ))
            })
            .collect();
        for (pair, _, _, near) in candidates {
            if execution.outcome == Outcome::Succeeded && !near {
                continue;
            }
            self.refine_boundary(&table, execution, &pair, None, events)?;
        }
        Ok(())
    }

    /// A failure that a learned limit, fitted again with it, accounts for
    /// is reported as found on the pair, as the detection reports one the
    /// limit accounted for before (`on_failure`): the detection weighs the
    /// limit as it stood, and where its readings are few a limit can lie
    /// wrong by more than its spread until the failure itself moves it
    /// (noisy angle experiment, seed 11: a grip read at 19.4 cm, -11.8
    /// deg, 2.5 deg inside an end piece the few readings there had left
    /// flat, where the arm's reach rises 2.5 deg/cm; fitted again with it
    /// the piece rose and the reading lay within its spread).
    pub(super) fn blame_refitted_limits(
        &self,
        action: ActionId,
        execution: &Execution,
        events: &mut [Event],
    ) {
        if let Some(line) = self.explaining_limit(&self.attributes[action], execution) {
            blame_pair(events, execution, self.pair_anomaly(&line));
        }
    }

    /// The limits' share of a planned step's risk: the probability it
    /// fails on one, and the most its outcome would tell about one.
    pub(super) fn boundary_risk(
        &self,
        table: &ActionAttributes,
        execution: &Execution,
    ) -> (f64, f64) {
        let values = self.values(table, execution);
        let (mut survives, mut information) = (1.0, 0.0f64);
        for it in self.boundaries.iter().filter(|it| it.action == table.id) {
            let idx_of = |id: AttributeId| {
                table
                    .attribute_names
                    .iter()
                    .position(|name| name == self.attribute_ids.name(id))
            };
            let (Some(master), Some(slave)) = (idx_of(it.master), idx_of(it.slave)) else {
                continue;
            };
            let (Some(x), Some(y)) = (values[master], values[slave]) else {
                continue;
            };
            survives *= 1.0 - it.failure_probability(x, y);
            information = information.max(it.information(x, y));
        }
        (1.0 - survives, information)
    }

    /// The coefficients of every limit's pieces where a plan fails with
    /// probability `risk`, where they lie `toward` the outside (a probe) or
    /// the inside (preferred knowledge) of the planned ones: `(target,
    /// value)` pairs for [`Adkra::probe_knowledge`] and
    /// [`Adkra::preferred_knowledge`].
    pub(super) fn pieces_at_risk(
        &self,
        risk: f64,
        toward: super::explore::Toward,
    ) -> Vec<(BoundTarget, f64)> {
        let mut res = Vec::new();
        for it in &self.boundaries {
            for (idx, c0_term) in it.pieces.iter().enumerate() {
                let Some(learned) = self
                    .knowledge
                    .learned
                    .iter()
                    .find(|learned| learned.precondition.c0 == *c0_term)
                else {
                    continue;
                };
                let Some((c0, _)) = it.optimistic(idx, risk) else {
                    continue;
                };
                let (planned, _) = it.planned(idx);
                let outward = if it.lower { planned - c0 } else { c0 - planned };
                if !toward.takes(outward, it.spread(idx) > 0.0) {
                    continue;
                }
                // The coefficients are ground per the action's arguments;
                // the kitchen's take the robot's, as their bound fluents.
                for (target, value) in &self.knowledge.bounds {
                    if let BoundTarget::InitFluent(key) = target {
                        if key.name() == learned.precondition.c0.function.key() {
                            let moved = value + (c0 - planned);
                            res.push((target.clone(), moved));
                        }
                    }
                }
            }
        }
        res
    }
}

/// Whether `target` is a piece's `c0` (the report that carries the
/// piece's fit).
fn target_is_c0(target: &BoundTarget) -> bool {
    match target {
        BoundTarget::InitFluent(key) => key.name().ends_with("_c0"),
        BoundTarget::DomainNumber { .. } => false,
    }
}

/// Adds the collective anomaly `pair` to the detection reported for the
/// failed `execution`, unless that pair is reported already.
fn blame_pair(events: &mut [Event], execution: &Execution, pair: AnomalyReport) {
    let Some(anomalies) = super::success::reported_anomalies(events, execution) else {
        return;
    };
    let partner = pair.partner.as_ref().map(|(name, _)| name);
    let reported = anomalies.iter().any(|it| {
        it.attribute == pair.attribute && it.partner.as_ref().map(|(name, _)| name) == partner
    });
    if !reported {
        anomalies.push(pair);
    }
}
