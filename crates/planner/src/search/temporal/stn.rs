//! The simple temporal network of one search path: each happening at
//! least `epsilon` after its predecessors (`order`: the earlier
//! happenings it interferes with, or the one before it in a total order;
//! VAL's separation), an end within its start's duration bounds, a timed
//! literal at its fixed time. The earliest time of every happening is the
//! longest path from the time origin; the network is inconsistent when
//! the longest paths do not settle (a positive cycle), which Bellman-Ford
//! finds within `n + 1` passes.

/// One happening's constraints on its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Link<'a> {
    /// The indices of the happenings it must follow by `epsilon`, all
    /// earlier in the path.
    pub preds: &'a [u32],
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
/// network is inconsistent.
#[cfg(test)]
pub(crate) fn earliest(path: &[Link<'_>], epsilon: f64) -> Option<Vec<f64>> {
    extend(path, &[], epsilon)
}

/// [`earliest`] for `path` whose first `known.len()` happenings form a
/// consistent network with earliest times `known` (the parent's path):
/// adding constraints only moves earliest times later, so iterating from
/// them reaches the new earliest times, usually in one or two passes. A
/// new cycle must pass through the last happening, the only one with new
/// edges: once the last happening's time grows after the first pass, its
/// upper bound chases itself and the network is inconsistent.
pub(crate) fn extend(path: &[Link<'_>], known: &[f64], epsilon: f64) -> Option<Vec<f64>> {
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
            for &pred in path[idx].preds {
                time = time.max(times[pred as usize] + epsilon);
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
            return Some(times);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Path indices, for predecessor lists.
    const IDX: [u32; 16] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];

    fn after(preds: &'static [u32]) -> Link<'static> {
        Link {
            preds,
            partner: None,
            fixed: None,
        }
    }

    fn end(preds: &'static [u32], start: usize, lower: f64, upper: f64) -> Link<'static> {
        Link {
            partner: Some((start, lower, upper)),
            ..after(preds)
        }
    }

    /// `links` in a total order: each after the one before.
    fn chain(links: &[Link<'static>]) -> Vec<Link<'static>> {
        links
            .iter()
            .enumerate()
            .map(|(idx, link)| Link {
                preds: if idx == 0 { &[] } else { &IDX[idx - 1..idx] },
                ..*link
            })
            .collect()
    }

    #[test]
    fn a_short_action_held_inside_a_long_one() {
        // start A (5), start B (2), end B, end A: the match and the fuse.
        let path = chain(&[
            after(&[]),
            after(&[]),
            end(&[], 1, 2.0, 2.0),
            end(&[], 0, 5.0, 5.0),
        ]);
        let times = earliest(&path, 0.001).expect("consistent");
        assert_eq!(times, [0.0, 0.001, 2.001, 5.0]);
    }

    #[test]
    fn an_end_that_must_come_first_but_cannot_is_inconsistent() {
        // start A (1), start B (10), end B, end A: B cannot fit inside A.
        let path = chain(&[
            after(&[]),
            after(&[]),
            end(&[], 1, 10.0, 10.0),
            end(&[], 0, 1.0, 1.0),
        ]);
        assert_eq!(earliest(&path, 0.001), None);
    }

    #[test]
    fn unrelated_happenings_need_not_fit_inside_a_fixed_action() {
        // start A (3), then three actions of 1 one after the other, then
        // end A: in a total order they must fit inside A, and cannot.
        let mut links = vec![after(&[])];
        for idx in 0..3 {
            let start = 1 + 2 * idx;
            links.push(after(if idx == 0 {
                &[]
            } else {
                &IDX[start - 1..start]
            }));
            links.push(end(&IDX[start..=start], start, 1.0, 1.0));
        }
        links.push(end(&IDX[0..1], 0, 3.0, 3.0));
        assert_eq!(earliest(&chain(&links), 0.001), None);
        // Ordered only after what they interfere with (each after the one
        // before), they run alongside A from its start and end after it.
        let times = earliest(&links, 0.001).expect("consistent");
        assert_eq!(times[1], 0.0);
        assert_eq!(times[7], 3.0);
        assert!((times[6] - 3.002).abs() < 1e-9, "{times:?}");
    }

    #[test]
    fn an_upper_bound_pulls_its_start_later() {
        // A timed literal at 10, then an action of at most 3 whose end
        // comes after it: the start moves to 7 or later.
        let til = Link {
            fixed: Some(10.0),
            ..after(&[])
        };
        let path = chain(&[after(&[]), til, end(&[], 0, 1.0, 3.0)]);
        let times = earliest(&path, 0.001).expect("consistent");
        assert!((times[0] - 7.001).abs() < 1e-9, "{times:?}");
        assert!((times[2] - 10.001).abs() < 1e-9, "{times:?}");
        // Whatever comes before the literal must fit before it.
        let deadline = chain(&[after(&[]), end(&[], 0, 20.0, 20.0), til]);
        assert_eq!(earliest(&deadline, 0.001), None);
    }
}
