//! `pddl-refine attributes DOMAIN PROBLEM`: per action, each attribute, its
//! comparison, its bound and the bound's current value.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;

use adkra::attributes::{expr_text, DomainAttributes, Handle, ObservedFunctions};
use pddl_parse::ast;

use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

/// Flags of `attributes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file (its init holds the bound values).
    pub problem: PathBuf,
    /// Function names the executor observes (comma-separated); decides which
    /// side of a comparison between two fluents is the attribute.
    #[arg(long, value_delimiter = ',')]
    pub observed: Vec<String>,
    /// Take the observed functions from this experience store as well.
    #[arg(long, value_name = "EXP.db")]
    pub experience: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let mut loaded = Loaded::default();
    let Ok((domain, problem)) = loaded.checked_pair(&args.domain, &args.problem)? else {
        return Ok(ExitCode::from(exit::INPUT));
    };
    let mut observed = ObservedFunctions(
        args.observed
            .iter()
            .map(|it| it.to_ascii_lowercase())
            .collect(),
    );
    if let Some(path) = &args.experience {
        let store = super::refine::open_existing(path)?;
        let executions = store
            .executions(&adkra::store::ExecutionFilter::default())
            .map_err(|err| CliError::Message {
                message: err.to_string(),
                code: exit::INPUT,
            })?;
        for execution in &executions {
            observed.extend_from_keys(execution.observed.keys());
        }
    }
    let table = DomainAttributes::extract(&domain, &observed);
    let mut rows = vec![[
        "action".to_owned(),
        "attribute".to_owned(),
        "op".to_owned(),
        "bound".to_owned(),
        "value".to_owned(),
    ]];
    for action in &table.actions {
        for constraint in &action.constraints {
            rows.push([
                action.action.clone(),
                action.attribute_names[constraint.attribute.0].clone(),
                constraint.op.symbol().to_owned(),
                expr_text(&constraint.bound),
                current_value(&problem, constraint.handle.as_ref().map(|it| &it.1)),
            ]);
        }
    }
    print_stdout(&render_table(&rows))?;
    Ok(ExitCode::SUCCESS)
}

/// The init values of the bound's handle fluent (every grounding), or the number.
fn current_value(problem: &ast::Problem, handle: Option<&Handle>) -> String {
    match handle {
        None => "-".to_owned(),
        Some(Handle::Number(number)) => number.lexeme.clone(),
        Some(Handle::Fluent(fluent)) => {
            let values: BTreeSet<String> = problem
                .init
                .iter()
                .filter_map(|element| match &element.kind {
                    ast::InitKind::Assign(ground, expr)
                        if ground.function.is(&fluent.function.text) =>
                    {
                        let key = adkra::apply::fluent_key(ground)?;
                        let value = match &expr.kind {
                            ast::NumExprKind::Number(number) => number.lexeme.clone(),
                            _ => "?".to_owned(),
                        };
                        Some(format!("{key} = {value}"))
                    }
                    _ => None,
                })
                .collect();
            if values.is_empty() {
                "(not in init)".to_owned()
            } else {
                values.into_iter().collect::<Vec<_>>().join(", ")
            }
        }
    }
}

fn render_table(rows: &[[String; 5]]) -> String {
    let mut widths = [0; 5];
    for row in rows {
        for (idx, cell) in row.iter().enumerate() {
            widths[idx] = widths[idx].max(cell.chars().count());
        }
    }
    let mut res = String::new();
    for row in rows {
        let mut line = String::new();
        for (idx, cell) in row.iter().enumerate() {
            if idx + 1 == row.len() {
                line.push_str(cell);
            } else {
                line.push_str(&format!("{cell:<width$}  ", width = widths[idx]));
            }
        }
        res.push_str(line.trim_end());
        res.push('\n');
    }
    res
}
