//! Loading the kitchen corpus; recording executions in memory.

use std::path::PathBuf;

use nao_exec::exec::{RecordError, Recorder, StaticKnowledge};
use pddl_parse::{parse_domain, parse_problem, Domain, FileId, Problem};
use planner::trace::{Execution, ExecutionId};

pub fn kitchen_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../corpus/nao-kitchen")
}

pub fn domain_at(path: &str) -> Domain {
    let text = std::fs::read_to_string(kitchen_dir().join(path)).unwrap();
    let parse = parse_domain(&text, FileId(0));
    assert!(!parse.has_errors(), "{path}: {:?}", parse.diagnostics);
    parse.tree
}

pub fn problem_at(path: &str) -> Problem {
    let text = std::fs::read_to_string(kitchen_dir().join(path)).unwrap();
    let parse = parse_problem(&text, FileId(1));
    assert!(!parse.has_errors(), "{path}: {:?}", parse.diagnostics);
    parse.tree
}

/// p01 with `(maxdis grp)` at `maxdis`: wp2 (25 cm) and wp4 (20 cm) both
/// within reach at 27, only wp4 at the true 23.
pub fn kitchen(maxdis: f64) -> StaticKnowledge {
    let mut problem = problem_at("p01.pddl");
    set_init(&mut problem, "maxdis", &["grp"], maxdis);
    StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem,
    }
}

/// Sets the value of an `:init` fluent such as `(maxdis grp)`.
pub fn set_init(problem: &mut Problem, function: &str, args: &[&str], value: f64) {
    use pddl_parse::ast::InitKind;
    for element in &mut problem.init {
        if let InitKind::Assign(term, expr) = &mut element.kind {
            let same_args = term.args.len() == args.len()
                && term
                    .args
                    .iter()
                    .zip(args)
                    .all(|(arg, want)| arg.name().is(want));
            if term.function.is(function) && same_args {
                *expr = pddl_parse::edit::number(value);
                return;
            }
        }
    }
    panic!("no init value for ({function} {args:?})");
}

/// Keeps the executions in memory, numbered from 1 as a new experience
/// store numbers them.
#[derive(Debug, Default)]
pub struct Recorded {
    pub executions: Vec<Execution>,
}

impl Recorder for Recorded {
    fn record(&mut self, execution: &Execution) -> Result<ExecutionId, RecordError> {
        self.executions.push(execution.clone());
        Ok(ExecutionId(self.executions.len() as i64))
    }
}
