//! Every benchmark domain's first problem grounds; its plan replays and the
//! lifted validator accepts it with the same cost.
//! Skipped with a notice when the benchmark folder is absent.

use crate::support::benchmark_dir;
use pddl_parse::{parse_domain, parse_problem, FileId};
use planner::replay::replay;
use planner::{ground, solve, Config, Status};
use std::time::Duration;

#[test]
fn first_problem_of_every_domain() {
    let Some(dir) = benchmark_dir() else {
        return;
    };
    let mut domains: Vec<_> = std::fs::read_dir(&dir)
        .expect("readable")
        .filter_map(|it| it.ok())
        .map(|it| it.path())
        .filter(|it| it.is_dir())
        .collect();
    domains.sort();
    for path in domains {
        let domain_text = std::fs::read_to_string(path.join("domain.pddl")).expect("domain");
        let problem_text = std::fs::read_to_string(path.join("p01.pddl")).expect("p01");
        let domain = parse_domain(&domain_text, FileId(0)).tree;
        let problem = parse_problem(&problem_text, FileId(1)).tree;
        let task = ground(&domain, &problem).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let config = Config {
            timeout: Some(Duration::from_secs(5)),
            ..Config::default()
        };
        // Timeouts are allowed (debug build); a plan must replay.
        if let Status::Solved { plan, cost } = solve(&domain, &problem, &config).status {
            let (_, replayed) =
                replay(&task, &plan).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(replayed, cost.into_inner(), "{}", path.display());
            let report = planner::validate::validate(&domain, &problem, &plan);
            assert!(report.is_valid(), "{}: {report:?}", path.display());
            let validated = report.cost().unwrap_or(f64::NAN);
            assert!(
                (validated - cost.into_inner()).abs() < 1e-6 * validated.abs().max(1.0),
                "{}: planner cost {cost}, validator {validated}",
                path.display()
            );
        }
    }
}
