use crate::{run, run_in, scratch};

const MESSY: &str = "(define (domain tiny)\n(:requirements :strips)\n  (:predicates (p) (q))\n(:action a :parameters () :precondition (p) :effect (q)))\n";

#[test]
fn prints_canonical_layout_and_is_a_fixpoint() {
    let dir = scratch("fmt-print");
    std::fs::write(dir.join("tiny.pddl"), MESSY).unwrap();
    let first = run_in(&dir, &["fmt", "tiny.pddl"]);
    assert_eq!(first.code, 0, "{}", first.stderr);
    insta::assert_snapshot!(first.stdout);
    std::fs::write(dir.join("again.pddl"), &first.stdout).unwrap();
    let second = run_in(&dir, &["fmt", "again.pddl"]);
    assert_eq!(second.stdout, first.stdout);
}

#[test]
fn check_lists_files_that_would_change_and_write_rewrites_them() {
    let dir = scratch("fmt-write");
    std::fs::write(dir.join("tiny.pddl"), MESSY).unwrap();
    let check = run_in(&dir, &["fmt", "--check", "tiny.pddl"]);
    assert_eq!(check.code, 1);
    assert_eq!(check.stdout, "tiny.pddl\n");
    assert_eq!(
        std::fs::read_to_string(dir.join("tiny.pddl")).unwrap(),
        MESSY
    );

    let write = run_in(&dir, &["fmt", "--write", "tiny.pddl"]);
    assert_eq!(write.code, 0, "{}", write.stderr);
    let check_again = run_in(&dir, &["fmt", "--check", "tiny.pddl"]);
    assert_eq!(check_again.code, 0, "{}", check_again.stdout);
}

#[test]
fn a_file_with_errors_is_never_rewritten() {
    let dir = scratch("fmt-broken");
    let broken = "(define (domain broken) (:action a :parameters (";
    std::fs::write(dir.join("broken.pddl"), broken).unwrap();
    let res = run_in(&dir, &["fmt", "--write", "broken.pddl"]);
    assert_eq!(res.code, 1);
    assert_eq!(
        std::fs::read_to_string(dir.join("broken.pddl")).unwrap(),
        broken
    );
}

#[test]
fn every_corpus_file_is_already_canonical_or_formats_to_a_fixpoint() {
    let dir = scratch("fmt-corpus");
    for entry in glob_pddl(&crate::root().join("corpus")) {
        let printed = run(&["fmt", entry.to_str().unwrap()]);
        assert_eq!(printed.code, 0, "{}: {}", entry.display(), printed.stderr);
        let copy = dir.join("copy.pddl");
        std::fs::write(&copy, &printed.stdout).unwrap();
        let again = run(&["fmt", copy.to_str().unwrap()]);
        assert_eq!(
            again.stdout,
            printed.stdout,
            "{} is not a fixpoint",
            entry.display()
        );
    }
}

/// What we ship is what `fmt` prints: a newcomer's first `fmt --check`
/// runs on the corpus.
#[test]
fn every_corpus_file_passes_fmt_check() {
    let files = glob_pddl(&crate::root().join("corpus"));
    assert!(files.len() > 40, "{files:?}");
    let mut args = vec!["fmt", "--check"];
    args.extend(files.iter().map(|it| it.to_str().unwrap()));
    let res = run(&args);
    assert_eq!(res.code, 0, "would change:\n{}{}", res.stdout, res.stderr);
    assert_eq!(res.stdout, "");
}

fn glob_pddl(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut res = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|ext| ext == "pddl") {
                res.push(path);
            }
        }
    }
    res.sort();
    res
}
