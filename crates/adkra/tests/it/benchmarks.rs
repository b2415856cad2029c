//! The same pipeline on benchmark domains with a bound perturbed here: the
//! files say one value, the "real" world another; experience is generated
//! from the real one. The benchmark files stay outside the repository, so
//! these tests compare the refined text with the input line by line instead
//! of snapshotting it.

use adkra::apply::Change;
use adkra::{Config, LearnerKind};

use crate::{run, workspace};

fn benchmark(domain: &str, problem: &str) -> Option<(String, String)> {
    let root = workspace()
        .join("../shared/benchmarks/numeric")
        .join(domain);
    if !root.is_dir() {
        eprintln!("skipping: benchmark {} not found", root.display());
        return None;
    }
    Some((
        std::fs::read_to_string(root.join("domain.pddl")).unwrap(),
        std::fs::read_to_string(root.join(problem)).unwrap(),
    ))
}

/// A small deterministic generator (an LCG), so the data is fixed.
struct Numbers(u64);

impl Numbers {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) % n
    }
}

fn jsonl_line(action: &str, args: &[&str], ok: bool, fluent: &str, value: u64) -> String {
    format!(
        r#"{{"action": "{action}", "args": {}, "outcome": "{}", "observed": {{"{fluent}": {value}}}}}"#,
        serde_json::to_string(args).unwrap(),
        if ok { "succeeded" } else { "failed" }
    ) + "\n"
}

/// The lines that differ (same line count expected).
fn changed_lines(before: &str, after: &str) -> Vec<(String, String)> {
    assert_eq!(before.lines().count(), after.lines().count());
    before
        .lines()
        .zip(after.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (a.trim().to_owned(), b.trim().to_owned()))
        .collect()
}

fn final_value(changes: &[Change]) -> Option<f64> {
    changes.iter().find_map(|it| match it {
        Change::Bound(change) => Some(change.new),
        Change::Precondition(_) => None,
    })
}

/// counters: `(<= (+ (value ?c) 1) (max_int))` with `max_int` 8 in the file;
/// we pretend the real maximum is 6. The attribute is a compound expression
/// and the bound a problem fluent.
#[test]
fn counters_max_int_is_refined() {
    let Some((domain, problem)) = benchmark("counters", "p01.pddl") else {
        return;
    };
    let mut numbers = Numbers(7);
    let mut jsonl = String::new();
    for idx in 0..60 {
        let counter = ["c0", "c1", "c2", "c3"][numbers.below(4) as usize];
        // The KB admits value + 1 <= 8; the real limit is value + 1 <= 6.
        let value = if idx < 5 {
            numbers.below(6)
        } else {
            numbers.below(8)
        };
        let ok = value < 6;
        jsonl.push_str(&jsonl_line(
            "increment",
            &[counter],
            ok,
            &format!("(value {counter})"),
            value,
        ));
    }
    for (learner, range) in [
        (LearnerKind::Paper, 6.0..8.0),
        (LearnerKind::Safe, 6.0..6.5),
        (LearnerKind::VersionSpace, 6.0..7.0),
        // The default: noise-free, inside the gap as the version space.
        (LearnerKind::Estimate, 6.0..7.0),
    ] {
        let config = Config {
            learner,
            ..Config::default()
        };
        let run = run(&domain, &problem, &jsonl, config);
        let max_int = final_value(&run.engine.changes()).expect("max_int refined");
        assert!(range.contains(&max_int), "{learner:?}: {max_int}");
        assert_eq!(run.domain, domain);
        assert_eq!(
            changed_lines(&problem, &run.problem),
            [(
                "(= (max_int) 8)".to_owned(),
                format!("(= (max_int) {})", pddl_parse::ast::format_number(max_int))
            )]
        );
    }
}

/// farmland: `move-slow` needs `(>= (x ?f1) 1)`, a number in the domain; we
/// pretend moving slowly needs at least 3 workers.
#[test]
fn farmland_domain_constant_is_refined() {
    let Some((domain, problem)) = benchmark("farmland", "p01.pddl") else {
        return;
    };
    let mut numbers = Numbers(11);
    let mut jsonl = String::new();
    for idx in 0..60 {
        let (from, to) = if numbers.below(2) == 0 {
            ("farm0", "farm1")
        } else {
            ("farm1", "farm0")
        };
        let workers = if idx < 5 {
            3 + numbers.below(8)
        } else {
            1 + numbers.below(10)
        };
        let ok = workers >= 3;
        jsonl.push_str(&jsonl_line(
            "move-slow",
            &[from, to],
            ok,
            &format!("(x {from})"),
            workers,
        ));
    }
    for (learner, range) in [
        (LearnerKind::Paper, 1.5..=3.0),
        (LearnerKind::Safe, 3.0..=3.0),
        (LearnerKind::VersionSpace, 2.0..=3.0),
        (LearnerKind::Estimate, 2.0..=3.0),
    ] {
        let config = Config {
            learner,
            ..Config::default()
        };
        let run = run(&domain, &problem, &jsonl, config);
        let minimum = final_value(&run.engine.changes()).expect("constant refined");
        assert!(range.contains(&minimum), "{learner:?}: {minimum}");
        assert_eq!(run.problem, problem);
        let changed = changed_lines(&domain, &run.domain);
        assert_eq!(changed.len(), 1, "{changed:?}");
        assert_eq!(
            changed[0].1,
            changed[0].0.replace(
                "(>= (x ?f1) 1)",
                &format!("(>= (x ?f1) {})", pddl_parse::ast::format_number(minimum))
            )
        );
    }
}
