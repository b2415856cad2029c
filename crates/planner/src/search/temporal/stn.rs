//! The simple temporal network of one search path: its happenings in the
//! order the search applied them, each at least `epsilon` after the one
//! before (VAL's separation; a total order keeps every happening's state
//! exactly the one the search saw), an end within its start's duration
//! bounds, a timed literal at its fixed time. The earliest time of every
//! happening is the longest path from the time origin; the network is
//! inconsistent when the longest paths do not settle (a positive cycle),
//! which Bellman-Ford finds within `n + 1` passes.

/// One happening's constraints on its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Link {
    /// For an end: the index of its start in the path and the bounds on
    /// the duration (`upper` may be infinite).
    pub partner: Option<(usize, f64, f64)>,
    /// For a timed literal: its time.
    pub fixed: Option<f64>,
}

/// How much a time may grow within one pass before it counts as growing
/// (rounding in sums of durations must not look like a cycle).
const SLACK: f64 = 1e-9;

/// The earliest time of every happening of `path`, or `None` when the
/// network is inconsistent or the last happening cannot come `epsilon`
/// before `deadline` (the next timed literal not yet in the path, which
/// happens whether or not the path says so).
#[cfg(test)]
pub(crate) fn earliest(path: &[Link], epsilon: f64, deadline: Option<f64>) -> Option<Vec<f64>> {
    extend(path, &[], epsilon, deadline)
}

/// [`earliest`] for `path` whose first `known.len()` happenings form a
/// consistent network with earliest times `known` (the parent's path):
/// adding constraints only moves earliest times later, so iterating from
/// them reaches the new earliest times, usually in one or two passes. A
/// new cycle must pass through the last happening, the only one with new
/// edges: once the last happening's time grows after the first pass, its
/// upper bound chases itself and the network is inconsistent.
pub(crate) fn extend(
    path: &[Link],
    known: &[f64],
    epsilon: f64,
    deadline: Option<f64>,
) -> Option<Vec<f64>> {
    let n = path.len();
    let mut times = known.to_vec();
    times.resize(n, 0.0);
    let only_last_is_new = !known.is_empty() && known.len() + 1 == n;
    let mut last_after_first_pass = None;
    // Passes over the edges in path order: forward edges settle in one
    // pass; each further pass follows one more backward (upper bound) edge.
    for _ in 0..=n + 2 {
        let mut changed = false;
        for idx in 0..n {
            let mut time = times[idx];
            if idx > 0 {
                time = time.max(times[idx - 1] + epsilon);
            }
            if let Some(fixed) = path[idx].fixed {
                time = time.max(fixed);
            }
            if let Some((start, lower, _)) = path[idx].partner {
                time = time.max(times[start] + lower);
            }
            if time > times[idx] + SLACK {
                times[idx] = time;
                changed = true;
            }
        }
        // Backward edges: an upper bound pulls its start later, a fixed
        // time caps its happening.
        for idx in 0..n {
            if let Some(fixed) = path[idx].fixed {
                if times[idx] > fixed + SLACK {
                    return None;
                }
            }
            if let Some((start, _, upper)) = path[idx].partner {
                let needed = times[idx] - upper;
                if needed > times[start] + SLACK {
                    times[start] = needed;
                    changed = true;
                }
            }
        }
        let last = times.last().copied().unwrap_or(0.0);
        match last_after_first_pass {
            None => last_after_first_pass = Some(last),
            Some(first) if only_last_is_new && last > first + SLACK => return None,
            Some(_) => {}
        }
        if !changed {
            return match deadline {
                Some(deadline) if last > deadline - epsilon + SLACK => None,
                _ => Some(times),
            };
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn free() -> Link {
        Link {
            partner: None,
            fixed: None,
        }
    }

    fn end(start: usize, lower: f64, upper: f64) -> Link {
        Link {
            partner: Some((start, lower, upper)),
            fixed: None,
        }
    }

    #[test]
    fn a_short_action_held_inside_a_long_one() {
        // start A (5), start B (2), end B, end A: the match and the fuse.
        let path = [free(), free(), end(1, 2.0, 2.0), end(0, 5.0, 5.0)];
        let times = earliest(&path, 0.001, None).expect("consistent");
        assert_eq!(times, [0.0, 0.001, 2.001, 5.0]);
    }

    #[test]
    fn an_end_that_must_come_first_but_cannot_is_inconsistent() {
        // start A (1), start B (10), end B, end A: B cannot fit inside A.
        let path = [free(), free(), end(1, 10.0, 10.0), end(0, 1.0, 1.0)];
        assert_eq!(earliest(&path, 0.001, None), None);
    }

    #[test]
    fn an_upper_bound_pulls_its_start_later() {
        // A timed literal at 10, then an action of at most 3 whose end
        // comes after it: the start moves to 7 or later.
        let til = Link {
            partner: None,
            fixed: Some(10.0),
        };
        let path = [free(), til, end(0, 1.0, 3.0)];
        let times = earliest(&path, 0.001, None).expect("consistent");
        assert!((times[0] - 7.001).abs() < 1e-9, "{times:?}");
        assert!((times[2] - 10.001).abs() < 1e-9, "{times:?}");
        // Whatever comes before the literal must fit before it.
        let deadline = [free(), end(0, 20.0, 20.0), til];
        assert_eq!(earliest(&deadline, 0.001, None), None);
        // A literal not yet applied still happens at its time.
        let late = [free(), end(0, 20.0, 20.0)];
        assert_eq!(earliest(&late, 0.001, Some(10.0)), None);
        assert!(earliest(&late, 0.001, Some(30.0)).is_some());
    }
}
