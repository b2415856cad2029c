//! A sound temporal relaxation of timed literals: a fact that only timed
//! literals change (no action adds or deletes it) holds on fixed windows
//! of time, known before any search. A durative action that needs such a
//! fact at its start, over all or at its end can run only where its
//! interval fits those windows with a duration its bounds allow; a start
//! that fits nowhere can never happen in any plan, so it is removed
//! before the search, and the snap relaxation's dead end at the initial
//! state (the only "unsolvable" the temporal search claims) then also
//! sees the deadline.
//!
//! The windows are closed and epsilon is ignored, so every interval a
//! plan can use is kept: the relaxation only removes starts that no plan
//! has (a shop open for 3 cannot host a purchase of 4).

use crate::task::{Conjunction, Expr, FactId, Operator, Task};

/// A closed interval of time.
type Window = (f64, f64);

/// `task` without the starts (and the ends that only they open) whose
/// interval fits no window of the facts only timed literals change;
/// `None` when every start fits (or there are no timed literals).
pub(crate) fn prune(task: &Task) -> Option<Task> {
    let timeline = Timeline::new(task)?;
    let mut keep = vec![true; task.ops.len()];
    for (idx, op) in task.ops.iter().enumerate() {
        let Some(snap) = op.snap.as_deref().filter(|it| it.start) else {
            continue;
        };
        let ends = task.ops.iter().filter(|end| {
            end.snap
                .as_deref()
                .is_some_and(|it| !it.start && it.running == snap.running)
        });
        let lower = constant(snap.lower.as_ref()).unwrap_or(0.0).max(0.0);
        let upper = constant(snap.upper.as_ref()).unwrap_or(f64::INFINITY);
        let starts = timeline.holds(&op.pre);
        // An `over all` disjunct without a timed fact allows any time.
        let overall: Vec<Window> = if snap.invariant.is_empty() {
            vec![(0.0, f64::INFINITY)]
        } else {
            snap.invariant
                .iter()
                .flat_map(|conj| timeline.holds(conj))
                .collect()
        };
        let fits = ends.into_iter().any(|end| {
            let end_windows = timeline.holds(&end.pre);
            fits(&starts, &overall, &end_windows, lower, upper)
        });
        if !fits {
            keep[idx] = false;
        }
    }
    if keep.iter().all(|it| *it) {
        return None;
    }
    let mut pruned = task.clone();
    let mut idx = 0;
    pruned.ops.retain(|_| {
        idx += 1;
        keep[idx - 1]
    });
    Some(pruned)
}

/// Whether some start time in `starts` and end time in `ends`, both in
/// one window of `overall`, are between `lower` and `upper` apart.
fn fits(starts: &[Window], overall: &[Window], ends: &[Window], lower: f64, upper: f64) -> bool {
    overall.iter().any(|&(c1, c2)| {
        starts.iter().any(|&(a1, a2)| {
            let (s1, s2) = (a1.max(c1).max(0.0), a2.min(c2));
            s1 <= s2
                && ends.iter().any(|&(b1, b2)| {
                    let (e1, e2) = (b1.max(c1), b2.min(c2));
                    e1 <= e2 && e1 - s2 <= upper && e2 - s1 >= lower
                })
        })
    })
}

/// The value of a duration bound that reads no fluent.
fn constant(expr: Option<&Expr>) -> Option<f64> {
    match expr? {
        Expr::Linear(lin) if lin.is_constant() => Some(lin.constant),
        _ => None,
    }
}

/// The windows in which each fact that only timed literals change holds.
struct Timeline {
    /// Per fact: `None` when an action may change it, else the windows in
    /// which it is true and those in which it is false.
    windows: Vec<Option<[Vec<Window>; 2]>>,
}

impl Timeline {
    fn new(task: &Task) -> Option<Timeline> {
        let mut tils: Vec<&Operator> = task.ops.iter().filter(|it| it.at.is_some()).collect();
        if tils.is_empty() {
            return None;
        }
        tils.sort_by(|a, b| a.at.unwrap_or(0.0).total_cmp(&b.at.unwrap_or(0.0)));
        let n = task.n_facts();
        let mut timed = vec![false; n];
        for op in &tils {
            for fact in op.effects.add.iter().chain(&op.effects.del) {
                timed[fact.0 as usize] = true;
            }
        }
        for op in task.ops.iter().filter(|it| it.at.is_none()) {
            let effects =
                std::iter::once(&op.effects).chain(op.cond_effects.iter().map(|it| &it.effects));
            for effects in effects {
                for fact in effects.add.iter().chain(&effects.del) {
                    timed[fact.0 as usize] = false;
                }
            }
        }
        let mut truth = vec![false; n];
        for fact in &task.init_facts {
            truth[fact.0 as usize] = true;
        }
        // Per fact: the time its current value began.
        let mut since = vec![0.0; n];
        let mut windows: Vec<Option<[Vec<Window>; 2]>> = timed
            .iter()
            .map(|&it| it.then(|| [Vec::new(), Vec::new()]))
            .collect();
        for op in &tils {
            let time = op.at.unwrap_or(0.0);
            let mut change = |fact: FactId, value: bool| {
                let f = fact.0 as usize;
                if let Some(lists) = &mut windows[f] {
                    if truth[f] != value {
                        lists[usize::from(!truth[f])].push((since[f], time));
                        truth[f] = value;
                        since[f] = time;
                    }
                }
            };
            // An add of a fact the same set deletes wins.
            for &fact in &op.effects.del {
                if !op.effects.add.contains(&fact) {
                    change(fact, false);
                }
            }
            for &fact in &op.effects.add {
                change(fact, true);
            }
        }
        for (f, lists) in windows.iter_mut().enumerate() {
            if let Some(lists) = lists {
                lists[usize::from(!truth[f])].push((since[f], f64::INFINITY));
            }
        }
        Some(Timeline { windows })
    }

    /// The windows in which every timed fact of `conj` has its value
    /// (all time when it reads none).
    fn holds(&self, conj: &Conjunction) -> Vec<Window> {
        let mut res = vec![(0.0, f64::INFINITY)];
        let literals = conj
            .pos
            .iter()
            .map(|it| (it, 0))
            .chain(conj.neg.iter().map(|it| (it, 1)));
        for (fact, side) in literals {
            if let Some(lists) = &self.windows[fact.0 as usize] {
                res = intersect(&res, &lists[side]);
            }
        }
        res
    }
}

/// The pairwise intersections of two lists of windows.
fn intersect(a: &[Window], b: &[Window]) -> Vec<Window> {
    let mut res = Vec::new();
    for &(a1, a2) in a {
        for &(b1, b2) in b {
            let (lo, hi) = (a1.max(b1), a2.min(b2));
            if lo <= hi {
                res.push((lo, hi));
            }
        }
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_interval_fits_a_window_only_if_long_enough() {
        let all = [(0.0, f64::INFINITY)];
        assert!(!fits(&all, &[(5.0, 8.0)], &all, 4.0, 4.0));
        assert!(fits(&all, &[(5.0, 9.0)], &all, 4.0, 4.0));
        // A start needed before 6 and an end after 20: at most 10 apart.
        assert!(!fits(
            &[(0.0, 6.0)],
            &all,
            &[(20.0, f64::INFINITY)],
            1.0,
            10.0
        ));
        assert!(fits(
            &[(0.0, 6.0)],
            &all,
            &[(20.0, f64::INFINITY)],
            1.0,
            14.0
        ));
    }
}
