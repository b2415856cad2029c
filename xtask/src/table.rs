//! The planner benchmark's markdown tables: coverage and time, memory, and
//! plan quality per domain with a total row, then the domains where a peer
//! solves more than ours and why ours did not.
//!
//! Coverage ratios are ours/peer of the solved counts. Medians of time
//! and memory are over each planner's own solved instances; ratios are `median(ours) / median(peer)` over the instances
//! both solved, so a planner that solves only easy tasks does not look
//! fast. Plan lengths and costs are medians over the instances every
//! planner solved, so the columns compare the same tasks.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::bench_planner::{RunRecord, RunStatus};
use crate::val::ValVerdict;

/// The name of our planner's column; every other planner is a peer.
pub const OURS: &str = "ours";

/// All tables as one markdown text.
pub fn render(records: &[RunRecord], planners: &[String]) -> String {
    let domains: Vec<String> = records
        .iter()
        .map(|it| it.domain.clone())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let peers: Vec<&String> = planners.iter().filter(|it| *it != OURS).collect();
    let mut groups: Vec<(String, Vec<&RunRecord>)> = domains
        .iter()
        .map(|domain| {
            (
                domain.clone(),
                records.iter().filter(|it| &it.domain == domain).collect(),
            )
        })
        .collect();
    groups.push(("**total**".to_string(), records.iter().collect()));

    let mut res = String::new();
    res.push_str(&coverage_and_time(&groups, planners, &peers));
    res.push('\n');
    res.push_str(&memory(&groups, planners, &peers));
    res.push('\n');
    res.push_str(&plan_quality(&groups, planners));
    res.push('\n');
    if planners.iter().any(|it| it == OURS) && !peers.is_empty() {
        res.push_str(&cost_ratios(&groups, &peers));
        res.push('\n');
    }
    res.push_str(&grounding(&groups));
    res.push('\n');
    res.push_str(&failures(records, planners));
    res.push('\n');
    res.push_str(&peer_wins(&groups[..groups.len() - 1], &peers));
    res
}

fn coverage_and_time(
    groups: &[(String, Vec<&RunRecord>)],
    planners: &[String],
    peers: &[&String],
) -> String {
    let mut header = vec!["domain".to_string(), "n".to_string()];
    header.extend(planners.iter().map(|it| format!("solved {it}")));
    let ours_runs = planners.iter().any(|it| it == OURS);
    if ours_runs {
        header.extend(peers.iter().map(|it| format!("solved ours/{it}")));
    }
    header.extend(planners.iter().map(|it| format!("time {it}")));
    header.extend(peers.iter().map(|it| format!("time ours/{it}")));
    let mut rows = Vec::new();
    for (name, records) in groups {
        let mut row = vec![name.clone(), n_instances(records).to_string()];
        row.extend(
            planners
                .iter()
                .map(|it| solved(records, it).len().to_string()),
        );
        if ours_runs {
            let n_ours = solved(records, OURS).len();
            row.extend(
                peers
                    .iter()
                    .map(|it| fmt_coverage_ratio(n_ours, solved(records, it).len())),
            );
        }
        row.extend(
            planners
                .iter()
                .map(|it| fmt_opt(median(solved(records, it).iter().map(|it| it.wall_s)), 3)),
        );
        row.extend(
            peers
                .iter()
                .map(|it| fmt_ratio(ratio(records, it, |it| it.wall_s))),
        );
        rows.push(row);
    }
    format!(
        "## Coverage and median time (s)\n\n{}",
        markdown(&header, &rows)
    )
}

fn memory(groups: &[(String, Vec<&RunRecord>)], planners: &[String], peers: &[&String]) -> String {
    let mut header = vec!["domain".to_string()];
    header.extend(planners.iter().map(|it| format!("MiB {it}")));
    header.extend(peers.iter().map(|it| format!("mem ours/{it}")));
    let mut rows = Vec::new();
    for (name, records) in groups {
        let mut row = vec![name.clone()];
        row.extend(planners.iter().map(|it| {
            fmt_opt(
                median(solved(records, it).iter().map(|it| it.peak_rss_mib)),
                1,
            )
        }));
        row.extend(
            peers
                .iter()
                .map(|it| fmt_ratio(ratio(records, it, |it| it.peak_rss_mib))),
        );
        rows.push(row);
    }
    format!(
        "## Median peak memory (MiB)\n\n{}",
        markdown(&header, &rows)
    )
}

/// Our grounding cost per domain, over every run that got past grounding
/// (solved or not), so the large unsolved instances are in it too.
fn grounding(groups: &[(String, Vec<&RunRecord>)]) -> String {
    let header: Vec<String> = [
        "domain",
        "grounded",
        "median s",
        "max s",
        "median actions",
        "max actions",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    for (name, records) in groups {
        let ours: Vec<&RunRecord> = records
            .iter()
            .copied()
            .filter(|it| it.planner == OURS && it.grounding_s.is_some())
            .collect();
        let seconds = || ours.iter().filter_map(|it| it.grounding_s);
        let actions = || {
            ours.iter()
                .filter_map(|it| it.ground_actions.map(|n| n as f64))
        };
        rows.push(vec![
            name.clone(),
            ours.len().to_string(),
            fmt_opt(median(seconds()), 3),
            fmt_opt(seconds().reduce(f64::max), 3),
            fmt_opt(median(actions()), 0),
            fmt_opt(actions().reduce(f64::max), 0),
        ]);
    }
    format!(
        "## Our grounding (time and ground actions after pruning)\n\n{}",
        markdown(&header, &rows)
    )
}

fn plan_quality(groups: &[(String, Vec<&RunRecord>)], planners: &[String]) -> String {
    let mut header = vec!["domain".to_string(), "solved by all".to_string()];
    header.extend(planners.iter().map(|it| format!("length {it}")));
    header.extend(planners.iter().map(|it| format!("cost {it}")));
    let mut rows = Vec::new();
    for (name, records) in groups {
        let common = solved_by_all(records, planners);
        let mut row = vec![name.clone(), common.len().to_string()];
        let of = |planner: &String| -> Vec<&RunRecord> {
            records
                .iter()
                .copied()
                .filter(|it| &it.planner == planner && common.contains(&key(it)))
                .collect()
        };
        row.extend(planners.iter().map(|planner| {
            let lengths = of(planner)
                .iter()
                .filter_map(|it| it.plan_length)
                .map(|len| len as f64)
                .collect::<Vec<_>>();
            fmt_opt(median(lengths.into_iter()), 1)
        }));
        row.extend(planners.iter().map(|planner| {
            let costs = of(planner)
                .iter()
                .filter_map(|it| it.cost)
                .collect::<Vec<_>>();
            fmt_opt(median(costs.into_iter()), 1)
        }));
        rows.push(row);
    }
    format!(
        "## Plans: median length and cost on instances every planner solved\n\n{}",
        markdown(&header, &rows)
    )
}

/// Counts of every non-solved verdict per planner, and invalid plans listed.
fn failures(records: &[RunRecord], planners: &[String]) -> String {
    let statuses = [
        RunStatus::Invalid,
        RunStatus::Unchecked,
        RunStatus::Timeout,
        RunStatus::NoPlan,
        RunStatus::Crashed,
    ];
    let mut header = vec!["planner".to_string()];
    header.extend(statuses.iter().map(|it| format!("{it:?}").to_lowercase()));
    // Under load a timeout may have had far less than the limit of CPU;
    // this column makes that visible instead of hiding it in the count.
    header.push("timeout CPU/wall".to_string());
    let rows: Vec<Vec<String>> = planners
        .iter()
        .map(|planner| {
            let mut row = vec![planner.clone()];
            row.extend(statuses.iter().map(|status| {
                records
                    .iter()
                    .filter(|it| &it.planner == planner && it.status == *status)
                    .count()
                    .to_string()
            }));
            let timeouts = records
                .iter()
                .filter(|it| &it.planner == planner && it.status == RunStatus::Timeout);
            row.push(fmt_opt(
                median(timeouts.filter_map(|it| Some(it.cpu_s? / it.wall_s))),
                2,
            ));
            row
        })
        .collect();
    let mut res = format!(
        "## Runs without a valid plan\n\n{}",
        markdown(&header, &rows)
    );
    for record in records.iter().filter(|it| it.status == RunStatus::Invalid) {
        let _ = writeln!(
            res,
            "- invalid plan: {} {}/{}: {}",
            record.planner,
            record.domain,
            record.problem,
            record.message.as_deref().unwrap_or("")
        );
    }
    res.push_str(&val_verdicts(records, planners));
    res
}

/// VAL's verdicts on the plans our validator accepted, per planner, and
/// every plan the two judges disagree on.
fn val_verdicts(records: &[RunRecord], planners: &[String]) -> String {
    let judged: Vec<&RunRecord> = records.iter().filter(|it| it.val.is_some()).collect();
    if judged.is_empty() {
        return String::new();
    }
    let header = [
        "planner",
        "VAL accepts",
        "VAL rejects",
        "VAL cannot read",
        "VAL unjudged",
    ]
    .map(String::from)
    .to_vec();
    let count = |planner: &String, wanted: fn(&ValVerdict) -> bool| {
        judged
            .iter()
            .filter(|it| &it.planner == planner && it.val.as_ref().is_some_and(wanted))
            .count()
            .to_string()
    };
    let rows: Vec<Vec<String>> = planners
        .iter()
        .map(|planner| {
            vec![
                planner.clone(),
                count(planner, |it| matches!(it, ValVerdict::Accepted)),
                count(planner, |it| matches!(it, ValVerdict::Rejected(_))),
                count(planner, |it| matches!(it, ValVerdict::Unreadable)),
                count(planner, |it| matches!(it, ValVerdict::Unjudged(_))),
            ]
        })
        .collect();
    let mut res = format!(
        "\n## VAL on the plans our validator accepts\n\n{}",
        markdown(&header, &rows)
    );
    for record in &judged {
        if let Some(ValVerdict::Rejected(reason) | ValVerdict::Unjudged(reason)) = &record.val {
            let _ = writeln!(
                res,
                "- VAL disagrees or did not judge: {} {}/{}: {reason}",
                record.planner, record.domain, record.problem
            );
        }
    }
    let mut unreadable: Vec<&str> = judged
        .iter()
        .filter(|it| it.val == Some(ValVerdict::Unreadable))
        .map(|it| it.domain.as_str())
        .collect();
    unreadable.sort_unstable();
    unreadable.dedup();
    if !unreadable.is_empty() {
        let _ = writeln!(
            res,
            "- domains VAL's parser refuses: {}",
            unreadable.join(", ")
        );
    }
    res
}

/// Every domain where a peer solves more than ours, with what ours did on
/// the instances only the peer solved.
fn peer_wins(groups: &[(String, Vec<&RunRecord>)], peers: &[&String]) -> String {
    let mut res = String::from("## Domains where a peer solves more than ours\n\n");
    let mut any = false;
    for (name, records) in groups {
        let ours = solved(records, OURS).len();
        for peer in peers {
            let theirs = solved(records, peer).len();
            if theirs <= ours {
                continue;
            }
            any = true;
            let ours_keys: BTreeSet<(String, String)> =
                solved(records, OURS).iter().map(|it| key(it)).collect();
            let reasons: Vec<String> = solved(records, peer)
                .iter()
                .filter(|it| !ours_keys.contains(&key(it)))
                .filter_map(|peer_record| {
                    records
                        .iter()
                        .find(|it| it.planner == OURS && it.problem == peer_record.problem)
                        .map(|it| {
                            let verdict = format!("{:?}", it.status).to_lowercase();
                            match &it.message {
                                Some(message) => format!("{}: {verdict} ({message})", it.problem),
                                None => format!("{}: {verdict}", it.problem),
                            }
                        })
                })
                .collect();
            let _ = writeln!(
                res,
                "- {name}: {peer} {theirs} vs ours {ours}; ours on the others: {}",
                reasons.join("; ")
            );
        }
    }
    if !any {
        res.push_str("none\n");
    }
    res
}

fn key(record: &RunRecord) -> (String, String) {
    // Domain names repeat across sets (`mprime`, `zenotravel`).
    (
        format!("{}/{}", record.set, record.domain),
        record.problem.clone(),
    )
}

fn n_instances(records: &[&RunRecord]) -> usize {
    records
        .iter()
        .map(|it| key(it))
        .collect::<BTreeSet<_>>()
        .len()
}

fn solved<'a>(records: &[&'a RunRecord], planner: &str) -> Vec<&'a RunRecord> {
    records
        .iter()
        .copied()
        .filter(|it| it.planner == planner && it.status == RunStatus::Solved)
        .collect()
}

fn solved_by_all(records: &[&RunRecord], planners: &[String]) -> BTreeSet<(String, String)> {
    let mut res: Option<BTreeSet<(String, String)>> = None;
    for planner in planners {
        let keys: BTreeSet<_> = solved(records, planner).iter().map(|it| key(it)).collect();
        res = Some(match res {
            None => keys,
            Some(prev) => prev.intersection(&keys).cloned().collect(),
        });
    }
    res.unwrap_or_default()
}

/// `median(ours) / median(peer)` of `measure` over the instances both
/// solved, with how many those are.
fn ratio(
    records: &[&RunRecord],
    peer: &str,
    measure: impl Fn(&RunRecord) -> f64,
) -> Option<(f64, usize)> {
    let ours = solved(records, OURS);
    let theirs = solved(records, peer);
    let common: BTreeSet<_> = ours
        .iter()
        .map(|it| key(it))
        .filter(|k| theirs.iter().any(|it| &key(it) == k))
        .collect();
    let pick = |list: &[&RunRecord]| {
        median(
            list.iter()
                .filter(|it| common.contains(&key(it)))
                .map(|it| measure(it)),
        )
    };
    let (ours_median, peer_median) = (pick(&ours)?, pick(&theirs)?);
    (peer_median > 0.0).then(|| (ours_median / peer_median, common.len()))
}

/// Per peer, the median over the instances both solved of ours/peer of
/// each instance's cost (the makespan on temporal tasks with a
/// `total-time` metric), and how many instances: unlike the medians of
/// the plan table, this compares each task with itself.
fn cost_ratios(groups: &[(String, Vec<&RunRecord>)], peers: &[&String]) -> String {
    let mut header = vec!["domain".to_string()];
    header.extend(peers.iter().map(|it| format!("cost ours/{it}")));
    let mut rows = Vec::new();
    for (name, records) in groups {
        let mut row = vec![name.clone()];
        let ours = solved(records, OURS);
        for peer in peers {
            let theirs = solved(records, peer);
            let ratios: Vec<f64> = ours
                .iter()
                .filter_map(|mine| {
                    let other = theirs.iter().find(|it| key(it) == key(mine))?;
                    let (mine, other) = (mine.cost?, other.cost?);
                    (other > 0.0).then(|| mine / other)
                })
                .collect();
            let n = ratios.len();
            row.push(
                median(ratios.into_iter())
                    .map_or_else(|| "-".to_string(), |it| format!("{it:.3} ({n})")),
            );
        }
        rows.push(row);
    }
    format!(
        "## Cost: median of ours/peer per instance, over the instances both solved\n\n{}",
        markdown(&header, &rows)
    )
}

/// The median (mean of the middle two for even counts); `None` when empty.
pub fn median(values: impl Iterator<Item = f64>) -> Option<f64> {
    let mut values: Vec<f64> = values.filter(|it| it.is_finite()).collect();
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    Some(if values.len() % 2 == 1 {
        values[mid]
    } else {
        (values[mid - 1] + values[mid]) / 2.0
    })
}

fn fmt_opt(value: Option<f64>, decimals: usize) -> String {
    value.map_or_else(|| "-".to_string(), |it| format!("{it:.decimals$}"))
}

/// Coverage of ours over a peer's (`-` when the peer solved none).
fn fmt_coverage_ratio(ours: usize, peer: usize) -> String {
    if peer == 0 {
        "-".to_string()
    } else {
        format!("{:.2}", ours as f64 / peer as f64)
    }
}

fn fmt_ratio(value: Option<(f64, usize)>) -> String {
    value.map_or_else(|| "-".to_string(), |(it, n)| format!("{it:.3} ({n})"))
}

/// A markdown table; numbers are right-aligned by the renderer of choice.
pub fn markdown(header: &[String], rows: &[Vec<String>]) -> String {
    let mut res = String::new();
    let _ = writeln!(res, "| {} |", header.join(" | "));
    let _ = writeln!(
        res,
        "|{}|",
        header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    );
    for row in rows {
        let _ = writeln!(res, "| {} |", row.join(" | "));
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(
        domain: &str,
        problem: &str,
        planner: &str,
        status: RunStatus,
        wall_s: f64,
    ) -> RunRecord {
        RunRecord {
            status,
            wall_s,
            peak_rss_mib: wall_s * 10.0,
            exit_code: Some(0),
            plan_length: Some(3),
            cost: Some(3.0),
            ..RunRecord::new(domain, problem, planner)
        }
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median([3.0, 1.0, 2.0].into_iter()), Some(2.0));
        assert_eq!(median([4.0, 1.0, 2.0, 3.0].into_iter()), Some(2.5));
        assert_eq!(median(std::iter::empty()), None);
    }

    #[test]
    fn ratio_uses_only_commonly_solved_instances() {
        let records = [
            record("d", "p1", OURS, RunStatus::Solved, 1.0),
            record("d", "p1", "enhsp", RunStatus::Solved, 4.0),
            record("d", "p2", OURS, RunStatus::Solved, 100.0),
            record("d", "p2", "enhsp", RunStatus::Timeout, 10.0),
        ];
        let refs: Vec<&RunRecord> = records.iter().collect();
        assert_eq!(ratio(&refs, "enhsp", |it| it.wall_s), Some((0.25, 1)));
    }

    #[test]
    fn a_domain_where_the_peer_solves_more_is_listed_with_our_verdict() {
        let mut timeout = record("d", "p1", OURS, RunStatus::Timeout, 10.0);
        timeout.message = None;
        let records = vec![timeout, record("d", "p1", "lpg", RunStatus::Solved, 0.1)];
        let text = render(&records, &[OURS.to_string(), "lpg".to_string()]);
        assert!(
            text.contains("- d: lpg 1 vs ours 0; ours on the others: p1: timeout"),
            "{text}"
        );
        assert!(text.contains("| **total** | 1 | 0 | 1 |"), "{text}");
    }
}
