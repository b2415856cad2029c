use crate::{benchmarks, run, scratch};
use std::path::PathBuf;

/// The plan output without its `; Time` line, which varies run to run.
fn without_time_line(stdout: &str) -> String {
    let stable: Vec<&str> = stdout
        .lines()
        .filter(|it| !it.starts_with("; Time "))
        .collect();
    stable.join("\n")
}

#[test]
fn a_durative_domain_plans_with_real_times_as_rosplan_reads_them() {
    let dir = "crates/planner/tests/data/rosplan-turtlebot";
    let domain = format!("{dir}/domain.pddl");
    let problem = format!("{dir}/initial_state_problem.pddl");
    let res = run(&["plan", &domain, &problem, "--epsilon", "0.01"]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    insta::assert_snapshot!(without_time_line(&res.stdout));
    assert!(
        res.stdout.ends_with("\n\n"),
        "ROSPlan stops at the blank line"
    );
    let ipc = run(&["plan", &domain, &problem, "--format", "ipc"]);
    assert!(
        ipc.stdout
            .starts_with("0.000: (undock kenny wp0) [2.000]\n2.001: (localise kenny) [1.000]\n"),
        "{}",
        ipc.stdout
    );
}

#[test]
fn popf_output_is_what_rosplan_parses() {
    let res = run(&[
        "plan",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p02.pddl",
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    insta::assert_snapshot!(without_time_line(&res.stdout), @r"
    ; Plan found
    0.000: (goto nao wp0 wp4)  [0.001]
    0.001: (grip nao redcup wp4 wp1 grp)  [0.001]
    ");
    assert!(res.stdout.lines().nth(1).unwrap().starts_with("; Time "));
    assert!(
        res.stdout.ends_with("\n\n"),
        "ROSPlan stops at the blank line"
    );
}

#[test]
fn a_task_that_needs_concurrency_plans_with_overlapping_actions() {
    let res = run(&["plan", "corpus/fuse/domain.pddl", "corpus/fuse/p01.pddl"]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    // The mending (0.001 to 5.001) runs inside the burning (0 to 8).
    insta::assert_snapshot!(without_time_line(&res.stdout), @r"
    ; Plan found
    0.000: (light-match m1)  [8.000]
    0.001: (mend-fuse f1 m1)  [5.000]
    ");
}

#[test]
fn enhsp_spelling_writes_the_plan_file_and_it_validates() {
    let dir = scratch("plan-enhsp");
    let plan_file = dir.join("plan.txt");
    let res = run(&[
        "-o",
        "corpus/nao-kitchen/domain.pddl",
        "-f",
        "corpus/nao-kitchen/p01.pddl",
        "-planner",
        "sat-hmrph",
        "-sp",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let validated = run(&[
        "validate",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p01.pddl",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(validated.code, 0, "{}", validated.stdout);
    assert_eq!(validated.stdout, "valid, cost 2 (exact comparisons)\n");
}

#[test]
fn unsolvable_problem_says_so_with_its_own_exit_code() {
    let res = run(&["plan", "corpus/jugs/domain.pddl", "corpus/jugs/p02.pddl"]);
    assert_eq!(res.code, 3, "{}{}", res.stdout, res.stderr);
    assert_eq!(
        res.stdout,
        "; No plan found\n; reason: proved unsolvable\n\n"
    );
}

#[test]
fn a_deadline_too_early_is_proved_unsolvable_and_a_later_one_plans() {
    // The shop closes 3 after it opens; buying takes 4 (corpus/shop).
    let res = run(&["plan", "corpus/shop/domain.pddl", "corpus/shop/p02.pddl"]);
    assert_eq!(res.code, 3, "{}{}", res.stdout, res.stderr);
    assert_eq!(
        res.stdout,
        "; No plan found\n; reason: proved unsolvable\n\n"
    );
    // Open for 4.01: the purchase fits, and the plan validates.
    let dir = scratch("plan-deadline");
    let plan_file = dir.join("plan.txt");
    let res = run(&[
        "plan",
        "corpus/shop/domain.pddl",
        "corpus/shop/p03.pddl",
        "--plan-file",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    // Epsilon after the opening at 5, ending epsilon before the closing.
    insta::assert_snapshot!(without_time_line(&res.stdout), @r"
    ; Plan found
    5.001: (buy)  [4.000]
    ");
    let validated = run(&[
        "validate",
        "corpus/shop/domain.pddl",
        "corpus/shop/p03.pddl",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(validated.code, 0, "{}", validated.stdout);
}

#[test]
fn validate_reports_the_failing_step_and_condition() {
    let dir = scratch("validate-bad");
    let plan_file = dir.join("bad.plan");
    std::fs::write(
        &plan_file,
        "0.000: (goto nao wp0 wp2)  [0.001]\n0.001: (grip nao redcup wp2 wp1 grp)  [0.001]\n",
    )
    .unwrap();
    let res = run(&[
        "validate",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p02.pddl",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 1);
    insta::assert_snapshot!(res.stdout);
}

#[test]
fn bad_flags_are_usage_errors() {
    let res = run(&[
        "plan",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p01.pddl",
        "--timeout",
        "-3",
    ]);
    assert_eq!(res.code, 2, "{}", res.stderr);
}

#[test]
fn every_plan_printed_on_a_few_benchmarks_validates() {
    let Some(dir) = benchmarks() else { return };
    let scratch_dir = scratch("plan-bench");
    for domain in ["counters", "sailing", "rover"] {
        let domain_file = dir.join(domain).join("domain.pddl");
        let problem_file = dir.join(domain).join("p01.pddl");
        let plan_file = scratch_dir.join(format!("{domain}.plan"));
        let res = run(&[
            "plan",
            domain_file.to_str().unwrap(),
            problem_file.to_str().unwrap(),
            "--timeout",
            "30",
            "--plan-file",
            plan_file.to_str().unwrap(),
        ]);
        assert_eq!(res.code, 0, "{domain}: {}", res.stderr);
        let validated = run(&[
            "validate",
            domain_file.to_str().unwrap(),
            problem_file.to_str().unwrap(),
            plan_file.to_str().unwrap(),
        ]);
        assert_eq!(validated.code, 0, "{domain}: {}", validated.stdout);
    }
}

#[test]
fn every_helpful_mode_and_tie_breaking_plans_validly_and_stays_complete() {
    let dir = scratch("plan-modes");
    for helpful in ["off", "prune", "dual-queue"] {
        for tie_breaking in ["lifo", "fifo"] {
            let plan_file = dir.join(format!("{helpful}-{tie_breaking}.plan"));
            let flags = ["--helpful", helpful, "--tie-breaking", tie_breaking];
            let mut solve = vec!["plan", "corpus/jugs/domain.pddl", "corpus/jugs/p03.pddl"];
            solve.extend(flags);
            solve.extend(["--plan-file", plan_file.to_str().unwrap()]);
            let res = run(&solve);
            assert_eq!(res.code, 0, "{helpful} {tie_breaking}: {}", res.stderr);
            let validated = run(&[
                "validate",
                "corpus/jugs/domain.pddl",
                "corpus/jugs/p03.pddl",
                plan_file.to_str().unwrap(),
            ]);
            assert_eq!(
                validated.code, 0,
                "{helpful} {tie_breaking}: {}",
                validated.stdout
            );

            // Pruning falls back to every successor, so exhausting the
            // space still proves unsolvability.
            let mut prove = vec!["plan", "corpus/jugs/domain.pddl", "corpus/jugs/p02.pddl"];
            prove.extend(flags);
            let res = run(&prove);
            assert_eq!(res.code, 3, "{helpful} {tie_breaking}: {}", res.stdout);
        }
    }
}

/// Writes `domain` and a problem reaching `(>= (x) 3)` into a scratch folder.
fn counter_task(name: &str, domain: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    let domain_file = dir.join("domain.pddl");
    let problem_file = dir.join("p.pddl");
    std::fs::write(&domain_file, domain).unwrap();
    std::fs::write(
        &problem_file,
        "(define (problem p) (:domain d) (:init (= (x) 0)) (:goal (>= (x) 3)))\n",
    )
    .unwrap();
    (domain_file, problem_file)
}

#[test]
fn a_construct_outside_the_fragment_is_unsupported_with_its_line() {
    let (domain, problem) = counter_task(
        "plan-process",
        "(define (domain d)\n  (:requirements :time :numeric-fluents)\n  (:functions (x))\n  \
         (:process grow :parameters ()\n    \
         :precondition (< (x) 10) :effect (increase (x) (* #t 1))))\n",
    );
    let res = run(&["plan", domain.to_str().unwrap(), problem.to_str().unwrap()]);
    assert_eq!(res.code, 6, "{}", res.stderr);
    assert_eq!(
        res.stdout,
        "; No plan found\n; reason: the planner does not support :process\n\n"
    );
    assert!(
        res.stderr
            .contains("error[cannot-plan]: the planner does not support :process")
            && res.stderr.contains("domain.pddl:4:3"),
        "{}",
        res.stderr
    );
    // No counts of a grounding that never finished.
    assert!(
        res.stderr.contains("; grounding stopped after") && !res.stderr.contains("ground actions"),
        "{}",
        res.stderr
    );
}

#[test]
fn assigning_a_fluent_twice_is_an_input_error() {
    let (domain, problem) = counter_task(
        "plan-twice",
        "(define (domain d)\n  (:requirements :numeric-fluents)\n  (:functions (x))\n  \
         (:action inc :parameters () :precondition (< (x) 10)\n    \
         :effect (and (increase (x) 1) (assign (x) 4))))\n",
    );
    let res = run(&["plan", domain.to_str().unwrap(), problem.to_str().unwrap()]);
    assert_eq!(res.code, 1, "{}", res.stderr);
    assert!(
        res.stderr
            .contains("error[conflicting-effects]: action `inc` writes `(x)` twice"),
        "{}",
        res.stderr
    );
    assert!(res.stderr.contains("domain.pddl:5:43"), "{}", res.stderr);
    let check = run(&["check", domain.to_str().unwrap(), problem.to_str().unwrap()]);
    assert_eq!(check.code, 1, "{}", check.stderr);
}

/// `flags -> exit code, then the last stderr line` for each flag set, on
/// a small task.
fn verdicts(flag_sets: &[&[&str]]) -> String {
    let mut res = String::new();
    for flags in flag_sets {
        let mut args = vec!["plan", "corpus/jugs/domain.pddl", "corpus/jugs/p03.pddl"];
        args.extend(*flags);
        let run = run(&args);
        let last_line = run.stderr.lines().last().unwrap_or("");
        let label = if flags.is_empty() {
            "(no flags)".to_owned()
        } else {
            flags.join(" ")
        };
        res.push_str(&format!("{label} -> {}: {last_line}\n", run.code));
    }
    res
}

#[test]
fn a_flag_the_engine_does_not_use_is_a_usage_error() {
    let res = verdicts(&[
        &["--search", "astar", "--novelty"],
        &["--search", "astar", "--helpful", "prune"],
        &["--weight", "3"],
        &["--search", "gbfs", "--weight", "3"],
        &["--search", "lazy-gbfs", "--alternation"],
        &["--search", "wastar", "--novelty"],
        &["--search", "auto", "--heuristic", "hadd"],
        &["--preset", "opt-hmax", "--helpful", "off"],
        &["--preset", "sat-hadd", "--search", "auto"],
        &["--heuristic", "blind", "--helpful", "prune"],
        &[
            "--search",
            "wastar",
            "--heuristic",
            "blind",
            "--helpful",
            "dual-queue",
        ],
        &["--heuristic", "hmax", "--alternation"],
        &["--heuristic", "blind", "--alternation"],
    ]);
    insta::assert_snapshot!(res, @r"
    --search astar --novelty -> 2: error: the argument '--novelty' cannot be used with '--search astar'; only gbfs uses it
    --search astar --helpful prune -> 2: error: the argument '--helpful' cannot be used with '--search astar'; gbfs, lazy-gbfs and wastar use it
    --weight 3 -> 2: error: the argument '--weight' cannot be used with '--search auto' (the default); only wastar uses it
    --search gbfs --weight 3 -> 2: error: the argument '--weight' cannot be used with '--search gbfs'; only wastar uses it
    --search lazy-gbfs --alternation -> 2: error: the argument '--alternation' cannot be used with '--search lazy-gbfs'; only gbfs uses it
    --search wastar --novelty -> 2: error: the argument '--novelty' cannot be used with '--search wastar'; only gbfs uses it
    --search auto --heuristic hadd -> 2: error: the argument '--heuristic' cannot be used with '--search auto'; gbfs, lazy-gbfs, wastar and astar use it
    --preset opt-hmax --helpful off -> 2: error: the argument '--helpful' cannot be used with '--search astar' (what '--preset opt-hmax' runs); gbfs, lazy-gbfs and wastar use it
    --preset sat-hadd --search auto -> 2: error: the argument '--preset' cannot be used with '--search auto'; gbfs, lazy-gbfs, wastar and astar use it
    --heuristic blind --helpful prune -> 2: error: the argument '--helpful' cannot be used with '--heuristic blind'; blind computes no helpful actions
    --search wastar --heuristic blind --helpful dual-queue -> 2: error: the argument '--helpful' cannot be used with '--heuristic blind'; blind computes no helpful actions
    --heuristic hmax --alternation -> 2: error: the argument '--alternation' cannot be used with '--heuristic hmax'; only hadd and hmrp give two values to alternate between
    --heuristic blind --alternation -> 2: error: the argument '--alternation' cannot be used with '--heuristic blind'; only hadd and hmrp give two values to alternate between
    ");
}

#[test]
fn every_flag_an_engine_uses_is_accepted() {
    let res = verdicts(&[
        &[],
        &["--search", "auto", "--tie-breaking", "fifo"],
        &["--heuristic", "hadd"],
        &["--novelty"],
        &[
            "--search",
            "gbfs",
            "--heuristic",
            "hadd",
            "--helpful",
            "dual-queue",
            "--alternation",
            "--novelty",
            "--tie-breaking",
            "fifo",
        ],
        &[
            "--search",
            "lazy-gbfs",
            "--heuristic",
            "hadd",
            "--helpful",
            "prune",
        ],
        &["--search", "lazy-gbfs", "--helpful", "dual-queue"],
        &["--search", "lazy-gbfs", "--helpful", "off"],
        &["--search", "wastar"],
        &[
            "--search",
            "wastar",
            "--weight",
            "3",
            "--heuristic",
            "hadd",
            "--helpful",
            "dual-queue",
        ],
        &[
            "--search",
            "astar",
            "--heuristic",
            "hmax",
            "--tie-breaking",
            "fifo",
        ],
        &["--preset", "opt-hmax"],
        &[
            "--preset", "sat-hmrp", "--search", "wastar", "--weight", "1",
        ],
        &["--heuristic", "blind", "--helpful", "off"],
        &["--heuristic", "hmrp", "--alternation"],
    ]);
    insta::assert_snapshot!(res, @r"
    (no flags) -> 0: ; plan length 7, cost 7
    --search auto --tie-breaking fifo -> 0: ; plan length 7, cost 7
    --heuristic hadd -> 0: ; plan length 7, cost 7
    --novelty -> 0: ; plan length 7, cost 7
    --search gbfs --heuristic hadd --helpful dual-queue --alternation --novelty --tie-breaking fifo -> 0: ; plan length 7, cost 7
    --search lazy-gbfs --heuristic hadd --helpful prune -> 0: ; plan length 11, cost 11
    --search lazy-gbfs --helpful dual-queue -> 0: ; plan length 7, cost 7
    --search lazy-gbfs --helpful off -> 0: ; plan length 7, cost 7
    --search wastar -> 0: ; plan length 7, cost 7
    --search wastar --weight 3 --heuristic hadd --helpful dual-queue -> 0: ; plan length 7, cost 7
    --search astar --heuristic hmax --tie-breaking fifo -> 0: ; plan length 7, cost 7
    --preset opt-hmax -> 0: ; plan length 7, cost 7
    --preset sat-hmrp --search wastar --weight 1 -> 0: ; plan length 7, cost 7
    --heuristic blind --helpful off -> 0: ; plan length 7, cost 7
    --heuristic hmrp --alternation -> 0: ; plan length 7, cost 7
    ");
}

#[test]
fn json_output_is_one_object_with_status_cost_and_steps() {
    let res = run(&[
        "plan",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p02.pddl",
        "--format",
        "json",
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    insta::assert_snapshot!(res.stdout, @r#"{"status":"solved","cost":2,"steps":[{"action":"goto","args":["nao","wp0","wp4"]},{"action":"grip","args":["nao","redcup","wp4","wp1","grp"]}]}"#);
    assert!(res.stdout.ends_with("}\n"), "{:?}", res.stdout);
    assert_eq!(res.stdout.lines().count(), 1);

    // A temporal plan's steps carry their start times and durations.
    let dir = "crates/planner/tests/data/rosplan-turtlebot";
    let res = run(&[
        "plan",
        &format!("{dir}/domain.pddl"),
        &format!("{dir}/initial_state_problem.pddl"),
        "--format",
        "json",
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let value: serde_json::Value = serde_json::from_str(&res.stdout).unwrap();
    assert_eq!(value["status"], "solved");
    assert!(value["cost"].is_number(), "{value}");
    assert_eq!(
        value["steps"][0],
        serde_json::json!({"action": "undock", "args": ["kenny", "wp0"], "time": 0, "duration": 2})
    );
    assert_eq!(value["steps"][1]["time"], 2.001, "{value}");
}

#[test]
fn json_output_without_a_plan_is_an_object_with_the_same_exit_code() {
    let res = run(&[
        "plan",
        "corpus/jugs/domain.pddl",
        "corpus/jugs/p02.pddl",
        "--format",
        "json",
    ]);
    assert_eq!(res.code, 3, "{}", res.stderr);
    assert_eq!(
        res.stdout,
        "{\"status\":\"unsolvable\",\"reason\":\"proved unsolvable\"}\n"
    );
    let (domain, problem) = counter_task(
        "plan-json-process",
        "(define (domain d)\n  (:requirements :time :numeric-fluents)\n  (:functions (x))\n  \
         (:process grow :parameters ()\n    \
         :precondition (< (x) 10) :effect (increase (x) (* #t 1))))\n",
    );
    let (domain, problem) = (domain.to_str().unwrap(), problem.to_str().unwrap());
    let res = run(&["plan", domain, problem, "--format", "json"]);
    assert_eq!(res.code, 6, "{}", res.stderr);
    let value: serde_json::Value = serde_json::from_str(&res.stdout).unwrap();
    assert_eq!(value["status"], "unsupported", "{value}");
    let broken = std::path::Path::new(problem).with_file_name("broken.pddl");
    std::fs::write(&broken, "(define (problem p) (:domain d) (:init (= (x) 0))").unwrap();
    let res = run(&["plan", domain, broken.to_str().unwrap(), "--format", "json"]);
    assert_eq!(res.code, 1, "{}", res.stderr);
    let value: serde_json::Value = serde_json::from_str(&res.stdout).unwrap();
    assert_eq!(value["status"], "input-error", "{value}");
}

/// The `; anytime: ...` lines of stderr without their times.
fn anytime_reports(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter(|it| it.starts_with("; anytime: "))
        .map(|it| {
            let (head, rest) = it.split_once(" after ").unwrap_or((it, ""));
            let rest = rest.split_once(" s, ").map_or(rest, |it| it.1);
            format!("{head}, {rest}")
        })
        .collect()
}

#[test]
fn anytime_reports_each_better_plan_and_prints_only_the_best() {
    // The shortest plan drives the direct road (cost 5); the cheapest takes
    // the detour (cost 3). The first plan is the greedy one; the restarts on
    // the metric's costs find the detour and then prove it optimal.
    let dir = scratch("plan-anytime");
    let plan_file = dir.join("plan.txt");
    let res = run(&[
        "plan",
        "corpus/costs/domain.pddl",
        "corpus/costs/p01.pddl",
        "--anytime",
        "--timeout",
        "60",
        "--plan-file",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    insta::assert_snapshot!(anytime_reports(&res.stderr).join("\n"), @r"
    ; anytime: plan 1, length 1, cost 5
    ; anytime: plan 2, length 3, cost 3
    ");
    // One plan block on stdout, as ROSPlan reads it.
    insta::assert_snapshot!(without_time_line(&res.stdout), @r"
    ; Plan found
    0.000: (drive t1 a b)  [0.001]
    0.001: (drive t1 b c)  [0.001]
    0.002: (drive t1 c d)  [0.001]
    ");
    assert_eq!(res.stdout.matches("; Plan found").count(), 1);
    let written = std::fs::read_to_string(&plan_file).expect("plan file");
    assert_eq!(without_time_line(&written), without_time_line(&res.stdout));
}

#[test]
fn anytime_on_a_concurrent_task_prints_one_valid_plan() {
    let dir = scratch("plan-anytime-fuse");
    let plan_file = dir.join("plan.txt");
    let res = run(&[
        "plan",
        "corpus/fuse/domain.pddl",
        "corpus/fuse/p01.pddl",
        "--anytime",
        "--timeout",
        "60",
        "--format",
        "ipc",
        "--plan-file",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    // The first plan is already as short as the match allows: no second.
    insta::assert_snapshot!(anytime_reports(&res.stderr).join("\n"), @"; anytime: plan 1, length 2, cost 2");
    insta::assert_snapshot!(res.stdout, @r"
    0.000: (light-match m1) [8.000]
    0.001: (mend-fuse f1 m1) [5.000]
    ");
    let validated = run(&[
        "validate",
        "corpus/fuse/domain.pddl",
        "corpus/fuse/p01.pddl",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(validated.code, 0, "{}", validated.stdout);
}
