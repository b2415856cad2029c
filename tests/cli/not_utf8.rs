//! Text files other than PDDL (plans, refine configs) that are not UTF-8
//! get a located error too, never an unlocated IO message.

use super::{run, scratch};

#[test]
fn a_plan_that_is_not_utf8_gets_a_located_error() {
    let dir = scratch("not-utf8-plan");
    let plan = dir.join("plan.txt");
    std::fs::write(&plan, b"(inc)\n(in\xffc)\n").unwrap();
    let res = run(&[
        "validate",
        "corpus/counters-lite/domain.pddl",
        "corpus/counters-lite/p01.pddl",
        &plan.display().to_string(),
    ]);
    assert_eq!(res.code, 1, "{}{}", res.stdout, res.stderr);
    assert!(
        res.stderr
            .contains("plan.txt:2:4: not UTF-8: byte 0xff at offset 9"),
        "{}",
        res.stderr
    );
}

#[test]
fn a_refine_config_that_is_not_utf8_gets_a_located_error() {
    let dir = scratch("not-utf8-config");
    let config = dir.join("config.json");
    std::fs::write(&config, b"{\"learner\": \"\xe9\"}").unwrap();
    let store = dir.join("exp.db").display().to_string();
    let empty = dir.join("empty.jsonl");
    std::fs::write(&empty, "").unwrap();
    let created = run(&["experience", "import", &store, &empty.display().to_string()]);
    assert_eq!(created.code, 0, "{}", created.stderr);
    let res = run(&[
        "refine",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p01.pddl",
        "--experience",
        &store,
        "--config",
        &config.display().to_string(),
    ]);
    assert_eq!(res.code, 1, "{}{}", res.stdout, res.stderr);
    assert!(
        res.stderr
            .contains("config.json:1:14: not UTF-8: byte 0xe9"),
        "{}",
        res.stderr
    );
}
