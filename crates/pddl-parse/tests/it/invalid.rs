//! Invalid inputs: each file under `tests/data/invalid/` must produce at
//! least one diagnostic; the rendered diagnostics are snapshotted.
//!
//! Convention: `X.domain.pddl` files are skipped on their own; for
//! `X.problem.pddl` the harness parses it as a problem plus `X.domain.pddl`
//! as a domain and runs `check_domain` and `check_problem`; any other file
//! goes through `parse_file` and, if it is a domain, `check_domain`.
use pddl_parse::diagnostic::{render, Plain};
use pddl_parse::{
    check_domain, check_problem, parse_domain, parse_file, parse_problem, Code, Diagnostic,
    PddlFile, SourceMap,
};
use std::path::Path;

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()))
}

/// All diagnostics for one invalid case, or `None` for a skipped file.
fn diagnose(path: &Path) -> Option<(Vec<Diagnostic>, SourceMap)> {
    let name = path.file_name()?.to_str()?.to_owned();
    if name.ends_with(".domain.pddl") {
        return None;
    }
    let mut sources = SourceMap::default();
    let mut diagnostics = Vec::new();
    if let Some(stem) = name.strip_suffix(".problem.pddl") {
        let domain_name = format!("{stem}.domain.pddl");
        let domain_text = read(&path.with_file_name(&domain_name));
        let problem_text = read(path);
        let domain_file = sources.add(&domain_name, domain_text.clone());
        let problem_file = sources.add(&name, problem_text.clone());
        let domain = parse_domain(&domain_text, domain_file);
        let problem = parse_problem(&problem_text, problem_file);
        diagnostics.extend(domain.diagnostics.iter().cloned());
        diagnostics.extend(check_domain(&domain.tree));
        diagnostics.extend(problem.diagnostics.iter().cloned());
        diagnostics.extend(check_problem(&domain.tree, &problem.tree));
    } else {
        let text = read(path);
        let file = sources.add(&name, text.clone());
        let parse = parse_file(&text, file);
        diagnostics.extend(parse.diagnostics.iter().cloned());
        if let Some(PddlFile::Domain(domain)) = &parse.tree {
            diagnostics.extend(check_domain(domain));
        }
    }
    Some((diagnostics, sources))
}

#[test]
fn invalid_inputs_are_diagnosed() {
    insta::glob!("../data/invalid", "*.pddl", |path| {
        let Some((diagnostics, sources)) = diagnose(path) else {
            return;
        };
        assert!(!diagnostics.is_empty(), "{}: no diagnostic", path.display());
        let rendered: Vec<String> = diagnostics
            .iter()
            .map(|it| render(it, &sources, &Plain))
            .collect();
        insta::assert_snapshot!(rendered.join("\n"));
    });
}

/// Each syntax-error case named after a diagnostic code reports that code,
/// so the folder stays one case per kind.
#[test]
fn syntax_error_cases_report_their_code() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/invalid");
    for entry in std::fs::read_dir(&dir).unwrap().flatten() {
        let path = entry.path();
        let Some(name) = path.file_name().and_then(|it| it.to_str()) else {
            continue;
        };
        if name.starts_with("check-") || !name.ends_with(".pddl") {
            continue;
        }
        let Some((diagnostics, _)) = diagnose(&path) else {
            continue;
        };
        let code = name.trim_end_matches(".pddl").trim_end_matches(".problem");
        assert!(
            diagnostics.iter().any(|it| it.code.as_str() == code),
            "{name}: expected a `{code}` diagnostic, got {:?}",
            diagnostics.iter().map(|it| it.code).collect::<Vec<_>>()
        );
    }
}

/// Every code the parser (both levels) can emit.
const PARSE_CODES: &[Code] = &[
    Code::UnclosedList,
    Code::MissingDomainRef,
    Code::UnexpectedCloseParen,
    Code::UnexpectedCharacter,
    Code::NestingTooDeep,
    Code::WrongFileKind,
    Code::ExtraTopLevel,
    Code::ExpectedDefine,
    Code::ExpectedHeader,
    Code::ExpectedName,
    Code::ExpectedTerm,
    Code::ExpectedType,
    Code::ExpectedVariable,
    Code::ExpectedSkeleton,
    Code::ExpectedExpression,
    Code::WrongOperandCount,
    Code::SingleOperand,
    Code::ExpectedFluent,
    Code::ExpectedGoal,
    Code::ExpectedNumber,
    Code::ExpectedAtom,
    Code::ExpectedEffect,
    Code::UnexpectedItem,
    Code::ExpectedSection,
    Code::DuplicateSection,
    Code::MisplacedSection,
    Code::UnknownSection,
    Code::ExpectedRequirement,
    Code::UnexpectedKey,
    Code::ExpectedKey,
    Code::MissingValue,
    Code::DuplicateKey,
    Code::ExpectedInitElement,
    Code::ExpectedMetric,
    Code::DashedTypeName,
    Code::MissingSpace,
];

#[test]
fn every_parse_diagnostic_has_an_invalid_case() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/invalid");
    for code in PARSE_CODES {
        let code = code.as_str();
        let single = dir.join(format!("{code}.pddl"));
        let pair = dir.join(format!("{code}.problem.pddl"));
        assert!(
            single.is_file() || pair.is_file(),
            "no invalid case for `{code}`"
        );
    }
}

/// The parser's codes are exactly [`PARSE_CODES`]: scan its sources for
/// `Code::Variant`, so a new code cannot be added without a case.
#[test]
fn parse_codes_list_is_complete() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![src.join("sexpr.rs")];
    for entry in std::fs::read_dir(src.join("lower")).unwrap().flatten() {
        files.push(entry.path());
    }
    let mut found = std::collections::BTreeSet::new();
    for path in files {
        let text = read(&path);
        for (idx, _) in text.match_indices("Code::") {
            let rest = &text[idx + "Code::".len()..];
            let end = rest
                .find(|ch: char| !ch.is_ascii_alphanumeric())
                .unwrap_or(rest.len());
            let variant = &rest[..end];
            // A variant is its text's words in PascalCase.
            let text = kebab_case(variant);
            let code = Code::ALL.iter().find(|it| it.as_str() == text);
            let code = code
                .unwrap_or_else(|| panic!("{}: `Code::{variant}` is not a code", path.display()));
            found.insert(*code);
        }
    }
    let listed: std::collections::BTreeSet<Code> = PARSE_CODES.iter().copied().collect();
    let missing: Vec<_> = found.difference(&listed).collect();
    assert!(
        missing.is_empty(),
        "codes without an entry in PARSE_CODES: {missing:?}"
    );
    assert!(found.len() >= 25, "scan found only {found:?}");
}

/// `ExpectedInitElement` -> `expected-init-element`.
fn kebab_case(variant: &str) -> String {
    let mut res = String::new();
    for ch in variant.chars() {
        if ch.is_ascii_uppercase() && !res.is_empty() {
            res.push('-');
        }
        res.push(ch.to_ascii_lowercase());
    }
    res
}
