//! What `refine` learns by kind of bound (`corpus/refine-kinds`): a line
//! (crane), an init fluent (warehouse) and a number in the domain (drone),
//! each from exact and from noisy readings. The refined files are
//! snapshotted, so a learner change that moves any of them shows here.

use std::path::Path;

use crate::{root, run_in, scratch};

/// Refines `domain` over its `readings` experience (`exact` or `noisy`)
/// in a scratch folder: the refined domain and problem.
fn refine(domain: &str, readings: &str) -> (String, String) {
    let corpus = root().join("corpus/refine-kinds");
    let from = corpus.join(domain);
    let dir = scratch(&format!("refine-kinds-{domain}-{readings}"));
    for file in ["domain.pddl", "p01.pddl"] {
        std::fs::copy(from.join(file), dir.join(file)).unwrap();
    }
    let jsonl = from.join(format!("{readings}.jsonl"));
    let import = run_in(
        &dir,
        &["experience", "import", "exp.db", jsonl.to_str().unwrap()],
    );
    assert_eq!(import.code, 0, "{}", import.stderr);
    let config = corpus.join("noisy-config.json");
    let mut args = vec![
        "refine",
        "domain.pddl",
        "p01.pddl",
        "--experience",
        "exp.db",
        "--out-dir",
        "out",
    ];
    if readings == "noisy" {
        args.extend(["--config", config.to_str().unwrap()]);
    }
    let run = run_in(&dir, &args);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let read = |path: &Path| std::fs::read_to_string(path).unwrap();
    (
        read(&dir.join("out/domain.pddl")),
        read(&dir.join("out/p01.pddl")),
    )
}

/// The number after `prefix` in `text`.
fn number_after(text: &str, prefix: &str) -> f64 {
    let start = text
        .find(prefix)
        .unwrap_or_else(|| panic!("{prefix} in {text}"))
        + prefix.len();
    let rest = &text[start..];
    let end = rest
        .find(|it: char| !(it.is_ascii_digit() || it == '.' || it == '-'))
        .unwrap_or(rest.len());
    rest[..end].parse().unwrap()
}

#[test]
fn the_crane_learns_its_mass_against_its_reach() {
    for readings in ["exact", "noisy"] {
        let (domain, problem) = refine("crane", readings);
        // The capacity shrinks with the reach: a line of the mass against
        // it, one piece per interval with noise.
        assert!(domain.contains("(reach ?c)))"), "{domain}");
        assert!(problem.contains("(lift_mass_"), "{problem}");
        insta::assert_snapshot!(format!("crane-{readings}-domain"), domain);
        insta::assert_snapshot!(format!("crane-{readings}-problem"), problem);
    }
}

/// Refines `name` from both kinds of readings: the number after `prefix`
/// in its refined domain (`in_domain`) or problem lies in `truth`, and the
/// refined files are as snapshotted.
fn learns_number(name: &str, in_domain: bool, prefix: &str, truth: std::ops::RangeInclusive<f64>) {
    for readings in ["exact", "noisy"] {
        let (domain, problem) = refine(name, readings);
        let text = if in_domain { &domain } else { &problem };
        let learned = number_after(text, prefix);
        assert!(truth.contains(&learned), "{text}");
        insta::assert_snapshot!(format!("{name}-{readings}-domain"), domain);
        insta::assert_snapshot!(format!("{name}-{readings}-problem"), problem);
    }
}

/// The truth is 40; the input says 50.
#[test]
fn the_warehouse_learns_its_payload() {
    learns_number("warehouse", false, "(= (max-payload r1) ", 39.0..=40.5);
}

/// The truth is 100; the input's literal says 120.
#[test]
fn the_drone_learns_the_literal_of_its_domain() {
    learns_number("drone", true, "(<= (altitude ?d) ", 98.0..=100.5);
}
