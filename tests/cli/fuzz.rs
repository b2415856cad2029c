//! Random input through the binary: whatever `experience import` reads and
//! whatever flag values it is given, it answers with an exit code and a
//! message, never a panic (Rust's exit code 101).

use std::path::Path;

use proptest::prelude::*;

use crate::{root, run_in, scratch, Run};

fn assert_no_panic(run: &Run, what: &str) {
    assert_ne!(run.code, 101, "{what}: {}", run.stderr);
    assert!(!run.stderr.contains("panicked"), "{what}: {}", run.stderr);
}

/// A JSON value of any shape, small.
fn json_value() -> impl Strategy<Value = serde_json::Value> {
    let leaf = prop_oneof![
        Just(serde_json::Value::Null),
        any::<bool>().prop_map(serde_json::Value::from),
        any::<i64>().prop_map(serde_json::Value::from),
        any::<f64>().prop_map(serde_json::Value::from),
        "[a-z() ?0-9_-]{0,12}".prop_map(serde_json::Value::from),
    ];
    leaf.prop_recursive(3, 16, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(serde_json::Value::from),
            prop::collection::btree_map("[a-z() 0-9]{0,8}", inner, 0..4)
                .prop_map(|it| serde_json::Value::Object(it.into_iter().collect())),
        ]
    })
}

/// An execution record with each field sometimes right, sometimes not.
fn execution_line() -> impl Strategy<Value = String> {
    let action = prop_oneof![
        Just(serde_json::json!("grip")),
        Just(serde_json::json!("goto")),
        "[a-zA-Z0-9_-]{0,10}".prop_map(serde_json::Value::from),
        json_value(),
    ];
    let args = prop_oneof![
        Just(serde_json::json!(["nao", "redcup", "wp2", "wp1", "grp"])),
        prop::collection::vec("[a-z0-9]{0,6}", 0..7).prop_map(serde_json::Value::from),
        json_value(),
    ];
    let outcome = prop_oneof![
        Just(serde_json::json!("succeeded")),
        Just(serde_json::json!("failed")),
        Just(serde_json::json!("failed-unknown")),
        json_value(),
    ];
    let fluent = prop_oneof![
        Just("(dist_to wp2 wp1)".to_owned()),
        Just("(hwangle nao)".to_owned()),
        "[a-z() ?0-9_-]{0,14}",
    ];
    let number = prop_oneof![
        (-50.0..50.0f64).prop_map(serde_json::Value::from),
        json_value(),
    ];
    let observed = prop::collection::btree_map(fluent, number, 0..3)
        .prop_map(|it| serde_json::Value::Object(it.into_iter().collect()));
    let extra = prop::option::of(("[a-z_]{1,8}", json_value()));
    (action, args, outcome, observed, extra).prop_map(|(action, args, outcome, observed, extra)| {
        let mut object = serde_json::Map::new();
        object.insert("action".into(), action);
        object.insert("args".into(), args);
        object.insert("outcome".into(), outcome);
        object.insert("observed".into(), observed);
        if let Some((key, value)) = extra {
            object.insert(key, value);
        }
        serde_json::Value::Object(object).to_string()
    })
}

/// A line as a file might hold: a record, a truncated or garbled one, or bytes.
fn any_line() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        4 => execution_line().prop_map(String::into_bytes),
        1 => (execution_line(), any::<prop::sample::Index>()).prop_map(|(line, cut)| {
            let bytes = line.into_bytes();
            bytes[..cut.index(bytes.len() + 1)].to_vec()
        }),
        1 => prop::collection::vec(any::<u8>(), 0..40)
            .prop_map(|it| it.into_iter().filter(|b| *b != b'\n').collect()),
        1 => json_value().prop_map(|it| it.to_string().into_bytes()),
    ]
}

fn kitchen_files(dir: &Path) {
    let corpus = root().join("corpus/nao-kitchen");
    std::fs::copy(corpus.join("domain.pddl"), dir.join("domain.pddl")).unwrap();
    std::fs::copy(
        corpus.join("faults/distance.pddl"),
        dir.join("problem.pddl"),
    )
    .unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn import_and_what_follows_never_panic(
        lines in prop::collection::vec(any_line(), 0..6),
        with_domain in any::<bool>(),
    ) {
        let dir = scratch("fuzz-import");
        kitchen_files(&dir);
        let mut text = Vec::new();
        for line in &lines {
            text.extend_from_slice(line);
            text.push(b'\n');
        }
        std::fs::write(dir.join("in.jsonl"), &text).unwrap();
        let mut args = vec!["experience", "import", "exp.db", "in.jsonl"];
        if with_domain {
            args.extend(["--domain", "domain.pddl"]);
        }
        let import = run_in(&dir, &args);
        assert_no_panic(&import, "import");
        if import.code == 0 {
            for args in [
                &["experience", "stats", "exp.db"][..],
                &["experience", "export", "exp.db"],
                &["history", "exp.db"],
                &["refine", "domain.pddl", "problem.pddl", "--experience", "exp.db"],
            ] {
                assert_no_panic(&run_in(&dir, args), &format!("{args:?}"));
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// A flag value: numbers of every kind, words, paths, nothing.
fn flag_value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|it| it.to_string()),
        any::<i64>().prop_map(|it| it.to_string()),
        "-?[0-9]{0,25}(\\.[0-9]{0,3})?(e-?[0-9]{1,3})?",
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just(String::new()),
        "[a-z.-]{0,10}",
        "(sub/)?[a-z.]{0,8}(/)?",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn flag_values_never_panic(
        which in 0..7usize,
        value in flag_value(),
        other in flag_value(),
    ) {
        let dir = scratch("fuzz-flags");
        kitchen_files(&dir);
        let data = root().join("crates/adkra/tests/data/distance.jsonl");
        let import = run_in(&dir, &["experience", "import", "exp.db", data.to_str().unwrap()]);
        prop_assert_eq!(import.code, 0);
        std::fs::write(dir.join("config.json"), &other).unwrap();
        let refine = ["refine", "domain.pddl", "problem.pddl", "--experience", "exp.db"];
        let args: Vec<&str> = match which {
            0 => [&refine[..], &["--out-dir", &value]].concat(),
            1 => [&refine[..], &["--config", "config.json", "--learner", &value]].concat(),
            2 => vec!["experience", "delete", "exp.db", "--id", &value, &other],
            3 => vec!["experience", "export", "exp.db", &value],
            4 => vec!["plan", "domain.pddl", "problem.pddl", "--plan-file", &value, "--timeout", "20"],
            5 => vec!["plan", "domain.pddl", "problem.pddl", "--timeout", &value, "--memory-limit", &other],
            _ => vec!["revert", "exp.db", "--to", &value],
        };
        assert_no_panic(&run_in(&dir, &args), &format!("{args:?}"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
