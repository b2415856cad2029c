//! Results of the procedure: failure counts per pass, the paper's Table 1,
//! the targets, `report.json`, the printed table and Figure 18.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use nao_exec::exec::{TaskOutcome, TaskReport};
use pddl_parse::{Domain, Problem};
use serde::Serialize;
use serde_json::{json, Value};

/// One pass over the episodes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PassResult {
    /// Episodes whose plan failed on the robot.
    pub failures: usize,
    /// Episodes for which the knowledge in force had no plan.
    pub unsolvable: usize,
    /// Episodes whose goal was achieved.
    pub achieved: usize,
    /// Episodes where the planner stopped at a limit (time, memory) with no
    /// verdict: neither a failure nor a refusal.
    pub stopped: usize,
    /// Per episode, whether it failed (Figure 18's raw data).
    pub failed: Vec<bool>,
    /// Per episode, whether the knowledge in force had no plan.
    pub refused: Vec<bool>,
    /// Steps dispatched again because of what the robot sensed.
    pub reapproaches: usize,
}

impl PassResult {
    /// Adds one episode.
    pub fn add(&mut self, report: &TaskReport) {
        let failed = report.failures().next().is_some();
        self.failures += usize::from(failed);
        self.unsolvable += usize::from(report.outcome == TaskOutcome::Unsolvable);
        self.achieved += usize::from(report.outcome == TaskOutcome::Achieved);
        self.stopped += usize::from(matches!(report.outcome, TaskOutcome::PlannerStopped(_)));
        self.failed.push(failed);
        self.refused.push(report.outcome == TaskOutcome::Unsolvable);
        self.reapproaches += report.reapproaches;
    }

    /// Failures per block of `size` consecutive episodes (the last block
    /// may be shorter).
    pub(crate) fn per_block(&self, size: usize) -> Vec<usize> {
        self.failed
            .chunks(size.max(1))
            .map(|block| block.iter().filter(|failed| **failed).count())
            .collect()
    }
}

/// One failure of the learning pass: what was blamed and what was wrong,
/// both as function names (`dist_to`, `hwangle`), since the learner names
/// lifted attributes and the robot ground fluents.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FailureObservation {
    /// Functions of the attributes the learner blamed.
    pub found: BTreeSet<String>,
    /// Functions of the true causes.
    pub causes: BTreeSet<String>,
}

/// The failure observations of one task.
pub fn observations(report: &TaskReport) -> Vec<FailureObservation> {
    report
        .failures()
        .map(|record| FailureObservation {
            found: record
                .learning
                .blamed
                .iter()
                .flat_map(|text| functions_in(text))
                .collect(),
            causes: record
                .feedback
                .causes
                .iter()
                .map(|it| it.name().to_owned())
                .collect(),
        })
        .collect()
}

/// The function names an attribute's text reads: `dist_to` in
/// `(dist_to ?a ?b)`, `current_load` and `weight` in `(+ (current_load ?b)
/// (weight ?i))`.
pub(crate) fn functions_in(attribute: &str) -> BTreeSet<String> {
    attribute
        .split('(')
        .skip(1)
        .filter_map(|rest| {
            rest.split(|it: char| it.is_whitespace() || it == ')')
                .next()
        })
        .filter(|name| adkra::experience::is_pddl_name(name))
        .map(str::to_ascii_lowercase)
        .collect()
}

/// The paper's Table 1: per failure observation TP (a true cause was
/// blamed), FN (nothing was blamed), FP (only something else was); then
/// Precision TP/(TP+FP), Accuracy TP/Obs, FNR FN/(TP+FN), TPR TP/(TP+FN).
/// A rate with a zero denominator is `None`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DetectionCounts {
    /// Failure observations.
    pub obs: u64,
    /// Causes found.
    pub(crate) tp: u64,
    /// Causes missed.
    pub(crate) fn_: u64,
    /// Wrong attribute blamed.
    pub(crate) fp: u64,
    /// TP / (TP + FP).
    pub precision: Option<f64>,
    /// TP / Obs.
    pub accuracy: Option<f64>,
    /// FN / (TP + FN).
    pub fnr: Option<f64>,
    /// TP / (TP + FN).
    pub tpr: Option<f64>,
}

impl DetectionCounts {
    /// The rates from the three counts (adkra's Table 1 function).
    pub fn from_counts(obs: u64, tp: u64, fn_: u64) -> DetectionCounts {
        DetectionCounts::from_metrics(adkra::metrics::DetectionMetrics::from_counts(obs, tp, fn_))
    }

    /// Table 1 over observations.
    pub fn of(observations: &[FailureObservation]) -> DetectionCounts {
        let converted: Vec<adkra::metrics::FailureObservation> = observations
            .iter()
            .map(|it| adkra::metrics::FailureObservation {
                found: it.found.clone(),
                causes: it.causes.clone(),
            })
            .collect();
        DetectionCounts::from_metrics(adkra::metrics::detection_metrics(&converted))
    }

    fn from_metrics(metrics: adkra::metrics::DetectionMetrics) -> DetectionCounts {
        DetectionCounts {
            obs: metrics.observations,
            tp: metrics.true_positives,
            fn_: metrics.false_negatives,
            fp: metrics.false_positives,
            precision: metrics.precision,
            accuracy: metrics.accuracy,
            fnr: metrics.false_negative_rate,
            tpr: metrics.true_positive_rate,
        }
    }
}

/// Everything one scenario produced.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    /// The scenario.
    pub name: String,
    /// Episodes per pass.
    pub episodes: usize,
    /// Faulty KB, no learning.
    pub without: PassResult,
    /// Faulty KB, learning.
    pub learning: PassResult,
    /// Refined KB.
    pub repeat: PassResult,
    /// The learning pass's failures.
    pub observations: Vec<FailureObservation>,
    /// The paper's (Obs, TP, FN), for the kitchen scenarios.
    pub paper: Option<(u64, u64, u64)>,
    /// Episodes the true robot cannot do at all (no candidate works), so
    /// an `unsolvable` in the repeat pass beyond these is over-caution.
    pub truly_unsolvable: Option<usize>,
    /// Episodes whose truth the planner could not decide within its limits
    /// (counted in neither of the above).
    pub truth_undecided: Option<usize>,
    /// Episodes the true robot can do.
    pub truly_feasible: Option<usize>,
    /// Of those, the ones the refined knowledge refused in the repeat pass:
    /// the price of caution.
    pub over_cautious: Option<usize>,
    /// The refined domain.
    pub refined_domain: Option<Domain>,
    /// The learner's refined problem.
    pub refined_problem: Option<Problem>,
    /// The refined bounds against the robot's truth (kitchen scenarios).
    pub bound_errors: Vec<BoundError>,
    /// The probes exploration took.
    pub probes: Vec<ProbeRecord>,
    /// The learner's bound values after each learning-pass task (in
    /// process only): the bound-error curve's data.
    pub bound_trajectory: Vec<std::collections::BTreeMap<String, f64>>,
    /// The robot's true bound values, by fluent, when known (kitchen).
    pub true_bounds: std::collections::BTreeMap<String, f64>,
    /// The learner's latest fitted boundary interval per bound (in process).
    pub intervals: std::collections::BTreeMap<String, (f64, f64)>,
    /// Over the learning pass's last [`TAIL`] episodes: the ones the true
    /// robot can do, and of those the ones the knowledge then in force
    /// refused (and exploration did not try). A long run's over-caution
    /// where learning has settled; the repeat pass's counts the final
    /// knowledge only.
    pub learning_tail: Option<(usize, usize)>,
    /// The knowledge after each learning-pass task (in process only; a
    /// domain shared while it does not change): what the limit's error
    /// curve is measured on.
    pub knowledge_trajectory: Vec<(std::sync::Arc<Domain>, Problem)>,
    /// The refined knowledge's limit of a pair against the robot's truth
    /// (kitchen scenarios where the angle's limit decides).
    pub limit_error: Option<LimitError>,
    /// [`LimitError::mean_error`] after each learning-pass task.
    pub limit_error_curve: Vec<(f64, f64)>,
}

/// A learned limit of one attribute against another beside the robot's
/// true one: on an even grid of the master's range, the least slave value
/// the knowledge admits (bounds and every learned piece together) minus
/// the true one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitError {
    /// The limit (`(hwangle nao) against (dist_to ?waypoint1 ?waypoint2)`).
    pub limit: String,
    /// The master's range compared over.
    pub range: (f64, f64),
    /// The mean `|learned - truth|` over the grid points.
    pub mean_error: f64,
    /// The largest.
    pub max_error: f64,
    /// The mean `learned - truth`: positive is cautious for a lower limit.
    pub mean_signed: f64,
    /// Grid points the robot can do at some value but the knowledge
    /// refuses at every value (left out of the means).
    pub refused_distances: usize,
    /// `(master, learned - truth)` per grid point.
    pub points: Vec<(f64, f64)>,
    /// The least-squares line through the learned limit over the grid,
    /// `(c0, c1)` of `slave = c0 + c1 master`: a piecewise limit as one
    /// line, to compare with a line's parameters.
    pub learned_line: (f64, f64),
    /// The same through the true limit.
    pub true_line: (f64, f64),
    /// `c1` learned minus true (slave units per master unit).
    pub slope_error: f64,
    /// The two lines' directions apart in the (master, slave) plane, in
    /// degrees.
    pub angle_error_deg: f64,
    /// Learned minus true at the middle of the range.
    pub offset_error: f64,
}

/// The learning pass's closing episodes [`ScenarioResult::learning_tail`]
/// counts over.
pub const TAIL: usize = 100;

/// One probe: a refused task tried with optimistic knowledge.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeRecord {
    /// The pass (`learning`, `repeat`).
    pub pass: String,
    /// The episode (0-based).
    pub episode: usize,
    /// Its predicted failure probability, charged to the budget.
    pub risk: f64,
    /// Whether it failed.
    pub failed: bool,
}

/// A learned bound beside the value the robot really has.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundError {
    /// The bound (`(maxdis grp)`).
    pub bound: String,
    /// Its value in the refined knowledge.
    pub learned: f64,
    /// The robot's true value.
    pub truth: f64,
    /// `|learned - truth|`.
    pub error: f64,
    /// The 95% interval of the boundary the learner fitted (the estimate
    /// learner; the bound it plans with lies inside it by its execution
    /// room), when it fitted one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interval: Option<(f64, f64)>,
    /// Whether the refined knowledge holds a learned limit (the angle
    /// against the distance) that decides where this bound would: the
    /// bound may be given back to its input value, and what measures the
    /// learning is `limit`'s error.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub limit_holds: bool,
}

/// Whether a learned limit of the kitchen's grip decides where `bound`
/// would: the limit is the angle's least value at each distance (the
/// arm's reach), so it supersedes the angle's lower bound, not its upper.
pub(crate) fn superseded_by_limit(bound: &str) -> bool {
    bound == "(minhwangle nao)"
}

/// Whether a learned problem holds a limit of the grip's angle against
/// the distance: its pieces' coefficients are among the fluents.
pub(crate) fn holds_limit(problem: &Problem) -> bool {
    problem.init.iter().any(|element| match &element.kind {
        pddl_parse::ast::InitKind::Assign(term, _) => {
            term.function.key().starts_with("grip_hwangle_")
        }
        _ => false,
    })
}

impl ScenarioResult {
    /// An empty result.
    pub fn new(name: &str, episodes: usize) -> ScenarioResult {
        ScenarioResult {
            name: name.to_owned(),
            episodes,
            without: PassResult::default(),
            learning: PassResult::default(),
            repeat: PassResult::default(),
            observations: Vec::new(),
            paper: None,
            truly_unsolvable: None,
            truth_undecided: None,
            truly_feasible: None,
            over_cautious: None,
            refined_domain: None,
            refined_problem: None,
            bound_errors: Vec::new(),
            probes: Vec::new(),
            bound_trajectory: Vec::new(),
            true_bounds: std::collections::BTreeMap::new(),
            intervals: std::collections::BTreeMap::new(),
            learning_tail: None,
            knowledge_trajectory: Vec::new(),
            limit_error: None,
            limit_error_curve: Vec::new(),
        }
    }

    /// The bound-error curves: per bound the learner ever moved, `|value -
    /// truth|` after each learning-pass task.
    pub fn bound_error_curves(&self) -> Vec<crate::figure::Series> {
        let Some(first) = self.bound_trajectory.first() else {
            return Vec::new();
        };
        self.true_bounds
            .iter()
            .filter(|(bound, _)| {
                self.bound_trajectory
                    .iter()
                    .any(|it| it.get(*bound) != first.get(*bound))
            })
            .map(|(bound, truth)| {
                // Once a limit of the angle holds, the angle's bound decides
                // nothing it does not (it may be given back to the input's
                // value); the limit's own curve goes on from there.
                let superseded = superseded_by_limit(bound);
                let limit_at = |idx: usize| {
                    superseded
                        && self
                            .knowledge_trajectory
                            .get(idx)
                            .is_some_and(|(_, problem)| holds_limit(problem))
                };
                let points = self
                    .bound_trajectory
                    .iter()
                    .enumerate()
                    .filter(|(idx, _)| !limit_at(*idx))
                    .filter_map(|(idx, values)| {
                        Some(((idx + 1) as f64, (values.get(bound)? - truth).abs()))
                    })
                    .collect();
                let label = if (0..self.bound_trajectory.len()).any(limit_at) {
                    format!("{bound} until a limit holds")
                } else {
                    bound.clone()
                };
                (label, points)
            })
            .chain((!self.limit_error_curve.is_empty()).then(|| {
                (
                    "limit of (hwangle nao) against the distance (mean)".to_owned(),
                    self.limit_error_curve.clone(),
                )
            }))
            .collect()
    }

    /// Records what the true robot can do per episode (`None`: the planner
    /// could not tell) and, from the repeat pass's refusals, over-caution.
    pub fn set_truth(&mut self, feasible: &[Option<bool>]) {
        self.truly_unsolvable = Some(feasible.iter().filter(|it| **it == Some(false)).count());
        self.truth_undecided = Some(feasible.iter().filter(|it| it.is_none()).count());
        self.truly_feasible = Some(feasible.iter().filter(|it| **it == Some(true)).count());
        self.over_cautious = Some(
            feasible
                .iter()
                .zip(&self.repeat.refused)
                .filter(|(truth, refused)| **truth == Some(true) && **refused)
                .count(),
        );
        let start = feasible.len().saturating_sub(TAIL);
        let tail = feasible[start..]
            .iter()
            .zip(self.learning.refused.get(start..).unwrap_or_default())
            .filter(|(truth, _)| **truth == Some(true));
        self.learning_tail = Some((
            tail.clone().count(),
            tail.filter(|(_, refused)| **refused).count(),
        ));
    }

    /// The share of truly feasible episodes the refined knowledge refused.
    pub fn over_caution(&self) -> Option<f64> {
        match (self.over_cautious, self.truly_feasible) {
            (Some(over), Some(feasible)) if feasible > 0 => Some(over as f64 / feasible as f64),
            _ => None,
        }
    }

    /// Table 1 of this run.
    pub fn detection(&self) -> DetectionCounts {
        DetectionCounts::of(&self.observations)
    }

    /// The scenario's object in `report.json`: the keys, then the
    /// repeat pass's refusals (episodes the refined knowledge had no plan
    /// for) beside the episodes the true robot cannot do at all (`null`
    /// when unknown), so over-caution is visible.
    pub fn to_json(&self) -> Value {
        let metrics = self.detection();
        json!({
            "name": self.name,
            "episodes": self.episodes,
            "failures_without": self.without.failures,
            "failures_learning": self.learning.failures,
            "failures_repeat": self.repeat.failures,
            "reapproaches_learning": self.learning.reapproaches,
            "reapproaches_repeat": self.repeat.reapproaches,
            "obs": metrics.obs,
            "tp": metrics.tp,
            "fn": metrics.fn_,
            "fp": metrics.fp,
            "precision": metrics.precision,
            "accuracy": metrics.accuracy,
            "fnr": metrics.fnr,
            "tpr": metrics.tpr,
            "repeat_refused": self.repeat.unsolvable,
            "truly_impossible": self.truly_unsolvable,
            "repeat_stopped": self.repeat.stopped,
            "truth_undecided": self.truth_undecided,
            "truly_feasible": self.truly_feasible,
            "over_cautious": self.over_cautious,
            "over_caution": self.over_caution(),
            "learning_tail": self.learning_tail.map(|(feasible, over_cautious)| json!({
                "episodes": self.episodes.min(TAIL),
                "truly_feasible": feasible,
                "over_cautious": over_cautious,
            })),
            "bounds": self.bound_errors,
            "limit": self.limit_error,
            "probes": self.probes.len(),
            "probe_failures": self.probes.iter().filter(|it| it.failed).count(),
            "probe_risk": self.probes.iter().map(|it| it.risk).sum::<f64>(),
        })
    }
}

/// One of the targets, evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Target {
    /// What is asked.
    pub name: String,
    /// Whether this run meets it; `None` when the run cannot tell (the
    /// target is for the other noise setting).
    pub met: Option<bool>,
    /// The numbers behind the verdict.
    pub detail: String,
}

/// The targets for a set of kitchen results run with or without
/// sensor noise.
pub fn kitchen_targets(results: &[ScenarioResult], noise: bool) -> Vec<Target> {
    let mut res = Vec::new();
    let all_four = results.len() == 4;
    let summary = |pick: &dyn Fn(&ScenarioResult) -> String| {
        results
            .iter()
            .map(|it| format!("{} {}", it.name, pick(it)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let rate =
        |value: Option<f64>| value.map_or("n/a".to_owned(), |it| format!("{:.1}%", 100.0 * it));
    let at_least = |value: Option<f64>, bar: f64| value.is_some_and(|it| it >= bar);
    let (repeat_bar, precision_bar, tpr_bar, label) = if noise {
        (3, 0.90, None, "with NAO sensor noise")
    } else {
        (0, 0.98, Some(0.98), "noise-free")
    };
    // The targets are over all four scenarios; a run of fewer cannot tell,
    // though its numbers are still shown.
    let verdict = |each_meets: &dyn Fn(&ScenarioResult) -> bool| {
        all_four.then(|| results.iter().all(each_meets))
    };
    let scope = if all_four {
        "in all four scenarios".to_owned()
    } else {
        format!(
            "in all four scenarios (this run has {} of 4: use --scenario all)",
            results.len()
        )
    };
    res.push(Target {
        name: format!("{label}: repeat-pass failures <= {repeat_bar}/100 {scope}"),
        // Per 100 tasks of the pass: a long run's few failures are a low
        // rate, not a count over the bar.
        met: verdict(&|it| 100 * it.repeat.failures <= repeat_bar * it.episodes),
        detail: summary(&|it| format!("{}/{}", it.repeat.failures, it.episodes)),
    });
    res.push(Target {
        name: format!(
            "{label}: precision >= {:.0}% {scope}",
            100.0 * precision_bar
        ),
        met: verdict(&|it| at_least(it.detection().precision, precision_bar)),
        detail: summary(&|it| rate(it.detection().precision)),
    });
    if let Some(bar) = tpr_bar {
        res.push(Target {
            name: format!("{label}: TPR >= {:.0}% {scope}", 100.0 * bar),
            met: verdict(&|it| at_least(it.detection().tpr, bar)),
            detail: summary(&|it| rate(it.detection().tpr)),
        });
    }
    res
}

/// `report.json`: the issue's `scenarios` array, then the targets and the
/// run's settings.
pub fn report_json(results: &[ScenarioResult], targets: &[Target], settings: Value) -> Value {
    json!({
        "scenarios": results.iter().map(ScenarioResult::to_json).collect::<Vec<_>>(),
        "targets": targets,
        "settings": settings,
    })
}

/// The printed summary: failures per pass, then Table 1 beside the
/// paper's, then the targets.
pub fn summary_table(results: &[ScenarioResult], targets: &[Target]) -> String {
    let mut res = String::new();
    let percent =
        |value: Option<f64>| value.map_or("-".to_owned(), |it| format!("{:.1}%", 100.0 * it));
    // One token per column header: "without learning repeat" read as
    // one column.
    let _ = writeln!(
        res,
        "failures per pass: without ADKRA, with ADKRA (learning), repeat with the refined KB"
    );
    let _ = writeln!(
        res,
        "{:<22} {:>8}  {:>13}  {:>10}  {:>10}   repeat-refused (truly impossible; over-caution)",
        "scenario", "episodes", "without-ADKRA", "learning", "repeat"
    );
    for it in results {
        let truly = it
            .truly_unsolvable
            .map_or("?".to_owned(), |it| it.to_string());
        // Limits the planner hit are shown where they happened, so an
        // episode that is neither failed nor refused is accounted for.
        let undecided = it.truth_undecided.unwrap_or(0);
        let stopped = if it.repeat.stopped > 0 || undecided > 0 {
            format!(
                "; planner stopped on {}, truth undecided on {undecided}",
                it.repeat.stopped
            )
        } else {
            String::new()
        };
        let caution = match (it.over_cautious, it.truly_feasible) {
            (Some(over), Some(feasible)) => format!("{over} of {feasible} feasible"),
            _ => "?".to_owned(),
        };
        let _ = writeln!(
            res,
            "{:<22} {:>8}  {:>13}  {:>10}  {:>10}   {:>14} ({truly}; {caution}){stopped}",
            it.name,
            it.episodes,
            it.without.failures,
            it.learning.failures,
            it.repeat.failures,
            it.repeat.unsolvable
        );
    }
    let walked: Vec<String> = results
        .iter()
        .filter(|it| {
            it.without.reapproaches + it.learning.reapproaches + it.repeat.reapproaches > 0
        })
        .map(|it| {
            format!(
                "{} {}/{}/{}",
                it.name, it.without.reapproaches, it.learning.reapproaches, it.repeat.reapproaches
            )
        })
        .collect();
    if !walked.is_empty() {
        let _ = writeln!(
            res,
            "walks repeated because the reading on arrival forbade the grip (without/learning/repeat): {}",
            walked.join(", ")
        );
    }
    res.push('\n');
    let _ = writeln!(
        res,
        "{:<22} {:>5} {:>4} {:>4} {:>4} {:>8} {:>8} {:>8} {:>8}",
        "Table 1", "Obs", "TP", "FN", "FP", "Preci.", "Accu.", "FNR", "TPR"
    );
    for it in results {
        let row = |label: &str, counts: DetectionCounts| {
            format!(
                "{:<22} {:>5} {:>4} {:>4} {:>4} {:>8} {:>8} {:>8} {:>8}\n",
                label,
                counts.obs,
                counts.tp,
                counts.fn_,
                counts.fp,
                percent(counts.precision),
                percent(counts.accuracy),
                percent(counts.fnr),
                percent(counts.tpr)
            )
        };
        res.push_str(&row(&it.name, it.detection()));
        if let Some((obs, tp, fn_)) = it.paper {
            res.push_str(&row("  paper", DetectionCounts::from_counts(obs, tp, fn_)));
        }
    }
    if !targets.is_empty() {
        res.push('\n');
        for target in targets {
            let verdict = match target.met {
                Some(true) => "met",
                Some(false) => "NOT MET",
                None => "n/a",
            };
            let _ = writeln!(res, "[{verdict:^7}] {}: {}", target.name, target.detail);
        }
    }
    res
}

/// Episodes per point of Figure 18.
pub const FIGURE_BLOCK: usize = 10;

/// Figure 18 for one scenario: failures per [`FIGURE_BLOCK`] tasks in each
/// pass, as (series name, points), each point at the block's last task.
pub fn failure_curves(result: &ScenarioResult) -> Vec<crate::figure::Series> {
    [
        ("without ADKRA", &result.without),
        ("with ADKRA (learning)", &result.learning),
        ("repeat (refined KB)", &result.repeat),
    ]
    .into_iter()
    .map(|(name, pass)| {
        let mut end = 0;
        let points = pass
            .failed
            .chunks(FIGURE_BLOCK)
            .zip(pass.per_block(FIGURE_BLOCK))
            .map(|(block, failures)| {
                end += block.len();
                (end as f64, failures as f64)
            })
            .collect();
        (name.to_owned(), points)
    })
    .collect()
}
