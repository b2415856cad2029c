//! The shared benchmark corpus: every file parses without errors, every
//! comment lands in the tree, and spans nest properly; every task of
//! every collection checks against its domain and prints to a fixpoint.
use pddl_parse::ast::*;
use pddl_parse::{parse_file, FileId, PddlFile, Span};
use std::path::PathBuf;

/// `<workspace>/../shared/benchmarks/numeric`, if present. A worktree
/// elsewhere can point at the folder with `PDDL_BENCHMARKS`.
pub(crate) fn benchmark_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("PDDL_BENCHMARKS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/numeric"),
        PathBuf::from,
    );
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: benchmark folder {} not found", dir.display());
        None
    }
}

/// Every `.pddl` file under `dir`, sorted.
pub(crate) fn pddl_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut res = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(&folder).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|it| it == "pddl") {
                res.push(path);
            }
        }
    }
    res.sort();
    res
}

/// Checks span invariants and counts comments of a parsed file.
pub(crate) struct TreeCheck<'a> {
    text: &'a str,
    pub(crate) n_comments: usize,
    pub(crate) problems: Vec<String>,
}

impl<'a> TreeCheck<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        TreeCheck {
            text,
            n_comments: 0,
            problems: Vec::new(),
        }
    }

    fn span(&mut self, span: Span, parent: Span, what: &str) {
        if span.is_synthetic() {
            self.problems
                .push(format!("{what}: synthetic span in parsed tree"));
            return;
        }
        if span.start > span.end || span.end as usize > self.text.len() {
            self.problems
                .push(format!("{what}: span {span:?} out of range"));
        }
        if span.start < parent.start || span.end > parent.end {
            self.problems
                .push(format!("{what}: span {span:?} outside parent {parent:?}"));
        }
    }

    fn trivia(&mut self, trivia: &Trivia) {
        for comment in trivia.leading.iter().chain(&trivia.trailing) {
            self.n_comments += 1;
            if self.text[comment.span.range()] != comment.text || !comment.text.starts_with(';') {
                self.problems
                    .push(format!("comment text mismatch at {:?}", comment.span));
            }
        }
    }

    fn name(&mut self, name: &Name, parent: Span) {
        self.span(name.span, parent, "name");
        if self.text.get(name.span.range()) != Some(name.text.as_str()) {
            self.problems
                .push(format!("name `{}` does not match its span", name.text));
        }
    }

    fn typed(&mut self, entries: &[TypedName], parent: Span) {
        for entry in entries {
            self.name(&entry.name, parent);
            self.trivia(&entry.trivia);
            match &entry.ty {
                Some(Type::Name(name)) => self.name(name, parent),
                Some(Type::Either(names, span)) => {
                    self.span(*span, parent, "either");
                    for name in names {
                        self.name(name, *span);
                    }
                }
                None => {}
            }
        }
    }

    fn terms(&mut self, terms: &[Term], parent: Span) {
        for term in terms {
            self.name(term.name(), parent);
        }
    }

    fn atom(&mut self, atom: &Atom, parent: Span) {
        self.span(atom.span, parent, "atom");
        self.name(&atom.predicate, atom.span);
        self.terms(&atom.args, atom.span);
    }

    fn fluent(&mut self, fluent: &FluentTerm, parent: Span) {
        self.span(fluent.span, parent, "fluent");
        self.name(&fluent.function, fluent.span);
        self.terms(&fluent.args, fluent.span);
    }

    fn skeleton(&mut self, skeleton: &Skeleton, parent: Span) {
        self.span(skeleton.span, parent, "skeleton");
        self.trivia(&skeleton.trivia);
        self.name(&skeleton.name, skeleton.span);
        self.typed(&skeleton.params, skeleton.span);
    }

    fn expr(&mut self, expr: &NumExpr, parent: Span) {
        self.span(expr.span, parent, "expression");
        match &expr.kind {
            NumExprKind::Number(number) => self.span(number.span, expr.span, "number"),
            NumExprKind::Fluent(fluent) => self.fluent(fluent, expr.span),
            NumExprKind::Op(_, operands) => operands.iter().for_each(|it| self.expr(it, expr.span)),
            NumExprKind::Neg(inner) => self.expr(inner, expr.span),
            NumExprKind::Duration(span)
            | NumExprKind::TimeSharp(span)
            | NumExprKind::TotalTime(span) => self.span(*span, expr.span, "special"),
            NumExprKind::IsViolated(name) => self.name(name, expr.span),
        }
    }

    pub(crate) fn gd(&mut self, gd: &Gd, parent: Span) {
        self.span(gd.span, parent, "goal");
        self.trivia(&gd.trivia);
        let span = gd.span;
        match &gd.kind {
            GdKind::Atom(atom) => self.atom(atom, span),
            GdKind::Not(inner) | GdKind::Preference(None, inner) | GdKind::Timed(_, inner) => {
                self.gd(inner, span)
            }
            GdKind::Preference(Some(name), inner) => {
                self.name(name, span);
                self.gd(inner, span)
            }
            GdKind::And(parts) | GdKind::Or(parts) => parts.iter().for_each(|it| self.gd(it, span)),
            GdKind::Imply(a, b) => {
                self.gd(a, span);
                self.gd(b, span)
            }
            GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
                self.typed(vars, span);
                self.gd(body, span)
            }
            GdKind::Compare(_, a, b) => {
                self.expr(a, span);
                self.expr(b, span)
            }
            GdKind::Modal(_, numbers, goals) => {
                numbers
                    .iter()
                    .for_each(|it| self.span(it.span, span, "number"));
                goals.iter().for_each(|it| self.gd(it, span))
            }
        }
    }

    pub(crate) fn effect(&mut self, effect: &Effect, parent: Span) {
        self.span(effect.span, parent, "effect");
        self.trivia(&effect.trivia);
        let span = effect.span;
        match &effect.kind {
            EffectKind::Add(atom) | EffectKind::Delete(atom) => self.atom(atom, span),
            EffectKind::And(parts) => parts.iter().for_each(|it| self.effect(it, span)),
            EffectKind::Forall(vars, body) => {
                self.typed(vars, span);
                self.effect(body, span)
            }
            EffectKind::When(cond, body) => {
                self.gd(cond, span);
                self.effect(body, span)
            }
            EffectKind::Assign(_, fluent, value) => {
                self.fluent(fluent, span);
                self.expr(value, span)
            }
            EffectKind::AssignObject(fluent, value) => {
                self.fluent(fluent, span);
                self.name(value.name(), span)
            }
            EffectKind::Timed(_, inner) => self.effect(inner, span),
        }
    }

    fn sections(&mut self, sections: &[Section], parent: Span) {
        let mut last_end = 0;
        for section in sections {
            self.span(section.span, parent, "section");
            self.trivia(&section.trivia);
            if section.span.start < last_end {
                self.problems
                    .push(format!("sections out of order at {:?}", section.span));
            }
            last_end = section.span.end;
        }
    }

    pub(crate) fn domain(&mut self, domain: &Domain) {
        let span = domain.span;
        self.trivia(&domain.trivia);
        self.name(&domain.name, span);
        self.sections(&domain.sections, span);
        domain
            .requirements
            .iter()
            .for_each(|it| self.name(it, span));
        self.typed(&domain.types, span);
        self.typed(&domain.constants, span);
        domain
            .predicates
            .iter()
            .for_each(|it| self.skeleton(it, span));
        for function in &domain.functions {
            self.skeleton(&function.skeleton, span);
        }
        if let Some(constraints) = &domain.constraints {
            self.gd(constraints, span);
        }
        let mut last_end = 0;
        for structure in &domain.structures {
            if structure.span().start < last_end {
                self.problems.push("structures out of order".to_owned());
            }
            last_end = structure.span().end;
            match structure {
                Structure::Action(action) => {
                    self.span(action.span, span, "action");
                    self.trivia(&action.trivia);
                    self.name(&action.name, action.span);
                    self.typed(&action.parameters, action.span);
                    if let Some(pre) = &action.precondition {
                        self.gd(pre, action.span);
                    }
                    if let Some(effect) = &action.effect {
                        self.effect(effect, action.span);
                    }
                }
                Structure::Durative(action) => {
                    self.span(action.span, span, "durative action");
                    self.trivia(&action.trivia);
                    self.name(&action.name, action.span);
                    self.typed(&action.parameters, action.span);
                    for gd in action.duration.iter().chain(&action.condition) {
                        self.gd(gd, action.span);
                    }
                    if let Some(effect) = &action.effect {
                        self.effect(effect, action.span);
                    }
                }
                Structure::Derived(derived) => {
                    self.span(derived.span, span, "derived");
                    self.trivia(&derived.trivia);
                    self.skeleton(&derived.head, derived.span);
                    self.gd(&derived.body, derived.span);
                }
            }
        }
    }

    fn init(&mut self, element: &InitElement, parent: Span) {
        self.span(element.span, parent, "init element");
        self.trivia(&element.trivia);
        let span = element.span;
        match &element.kind {
            InitKind::Atom(atom) | InitKind::Not(atom) => self.atom(atom, span),
            InitKind::Assign(fluent, value) => {
                self.fluent(fluent, span);
                self.expr(value, span)
            }
            InitKind::AssignObject(fluent, value) => {
                self.fluent(fluent, span);
                self.name(value, span)
            }
            InitKind::At(number, inner) => {
                self.span(number.span, span, "number");
                self.init(inner, span)
            }
        }
    }

    pub(crate) fn problem(&mut self, problem: &Problem) {
        let span = problem.span;
        self.trivia(&problem.trivia);
        self.name(&problem.name, span);
        self.name(&problem.domain, span);
        self.sections(&problem.sections, span);
        problem
            .requirements
            .iter()
            .for_each(|it| self.name(it, span));
        self.typed(&problem.objects, span);
        problem.init.iter().for_each(|it| self.init(it, span));
        for gd in problem.goal.iter().chain(&problem.constraints) {
            self.gd(gd, span);
        }
        if let Some(metric) = &problem.metric {
            self.span(metric.span, span, "metric");
            self.expr(&metric.expr, metric.span);
        }
    }

    pub(crate) fn file(&mut self, file: &PddlFile) {
        match file {
            PddlFile::Domain(domain) => self.domain(domain),
            PddlFile::Problem(problem) => self.problem(problem),
        }
    }
}

/// Counts `;` comments in the source the way the lexer sees them.
pub(crate) fn count_comments(text: &str) -> usize {
    pddl_parse::sexpr::parse_sexprs(text, FileId(0))
        .0
        .comments()
        .len()
}

/// How many lists follow `define` (the header and every section).
fn define_children(text: &str) -> usize {
    let (tree, _) = pddl_parse::sexpr::parse_sexprs(text, FileId(0));
    tree.roots()
        .next()
        .map_or(0, |define| define.children().skip(1).count())
}

#[test]
fn benchmark_files_parse_without_errors() {
    let Some(dir) = benchmark_dir() else {
        return;
    };
    let files = pddl_files(&dir);
    assert!(
        files.len() > 100,
        "expected the benchmark files, found {}",
        files.len()
    );
    let mut failures = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let parse = parse_file(&text, FileId(0));
        let name = path.strip_prefix(&dir).unwrap().display().to_string();
        // Warnings are expected: some benchmark files are sloppy in ways
        // every planner accepts (`rover -object`).
        for diagnostic in parse.diagnostics.iter().filter(|it| it.is_error()) {
            failures.push(format!(
                "{name}: [{}] {}",
                diagnostic.code, diagnostic.message
            ));
        }
        let Some(tree) = &parse.tree else {
            failures.push(format!("{name}: not a domain or problem"));
            continue;
        };
        let mut check = TreeCheck::new(&text);
        check.file(tree);
        let n_items = match tree {
            PddlFile::Domain(domain) => domain.sections.len() + domain.structures.len(),
            PddlFile::Problem(problem) => problem.sections.len(),
        };
        let n_define_children = define_children(&text);
        if n_items != n_define_children {
            failures.push(format!(
                "{name}: {n_define_children} lists under define, {n_items} sections and structures"
            ));
        }
        let n_source = count_comments(&text);
        if check.n_comments != n_source {
            failures.push(format!(
                "{name}: {n_source} comments in source, {} in tree",
                check.n_comments
            ));
        }
        failures.extend(check.problems.iter().map(|it| format!("{name}: {it}")));
    }
    assert!(
        failures.is_empty(),
        "{} problems:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// `<workspace>/../shared/benchmarks` (the parent of `PDDL_BENCHMARKS`
/// when that is set), if present.
pub(crate) fn benchmark_root() -> Option<PathBuf> {
    let numeric = std::env::var_os("PDDL_BENCHMARKS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/numeric"),
        PathBuf::from,
    );
    let root = numeric.parent().map(std::path::Path::to_path_buf)?;
    if root.is_dir() {
        Some(root)
    } else {
        eprintln!("skipping: benchmark folder {} not found", root.display());
        None
    }
}

/// Whether a benchmark file is a domain: `domain.pddl`, or
/// `domain-<problem file name>` for a problem with a domain of its own.
pub(crate) fn is_domain_file(path: &std::path::Path) -> bool {
    path.file_name()
        .and_then(|it| it.to_str())
        .is_some_and(|it| it.starts_with("domain"))
}

/// The domain of a benchmark problem, by the layout `SOURCES.md` describes.
pub(crate) fn domain_of(problem: &std::path::Path) -> PathBuf {
    let own = problem.with_file_name(format!(
        "domain-{}",
        problem.file_name().unwrap().to_string_lossy()
    ));
    if own.is_file() {
        own
    } else {
        problem.with_file_name("domain.pddl")
    }
}

/// The diagnostics of `text`'s parse or check that are errors, rendered
/// with their place so a failure can be read without a debugger.
fn errors_in(
    diagnostics: &[pddl_parse::Diagnostic],
    sources: &pddl_parse::SourceMap,
) -> Vec<String> {
    diagnostics
        .iter()
        .filter(|it| it.is_error())
        .map(|it| pddl_parse::diagnostic::render(it, sources, &pddl_parse::diagnostic::Plain))
        .collect()
}

/// One benchmark task file: parse and check without errors, and the
/// canonical print is a fixpoint.
fn sweep_file(root: &std::path::Path, path: &std::path::Path) -> Vec<String> {
    use pddl_parse::{check_domain, check_problem, parse_domain, parse_problem};
    use pddl_parse::{print_domain, print_problem};
    let mut sources = pddl_parse::SourceMap::default();
    let read = |path: &std::path::Path| std::fs::read_to_string(path).unwrap_or_default();
    let label = |path: &std::path::Path| {
        path.strip_prefix(root)
            .unwrap_or(path)
            .display()
            .to_string()
    };
    let domain_path = if is_domain_file(path) {
        path.to_path_buf()
    } else {
        domain_of(path)
    };
    let domain_text = read(&domain_path);
    let domain_file = sources.add(label(&domain_path), domain_text.clone());
    let domain = parse_domain(&domain_text, domain_file);
    let mut diagnostics = Vec::new();
    let (printed, reprinted) = if is_domain_file(path) {
        diagnostics.extend(domain.diagnostics.iter().cloned());
        diagnostics.extend(check_domain(&domain.tree));
        let printed = print_domain(&domain.tree);
        let reprinted = print_domain(&parse_domain(&printed, FileId(99)).tree);
        (printed, reprinted)
    } else {
        let text = read(path);
        let file = sources.add(label(path), text.clone());
        let problem = parse_problem(&text, file);
        diagnostics.extend(problem.diagnostics.iter().cloned());
        diagnostics.extend(check_problem(&domain.tree, &problem.tree));
        let printed = print_problem(&problem.tree);
        let reprinted = print_problem(&parse_problem(&printed, FileId(99)).tree);
        (printed, reprinted)
    };
    let mut res = errors_in(&diagnostics, &sources);
    if printed != reprinted {
        res.push(format!("{}: the printer is not a fixpoint", label(path)));
    }
    res
}

/// Every task under `shared/benchmarks` (numeric, classical, temporal):
/// parses and checks against its domain without an error, and prints back
/// to a fixpoint. These are the files peers read, sloppy ones included.
#[test]
fn every_benchmark_task_parses_checks_and_prints_to_a_fixpoint() {
    let Some(root) = benchmark_root() else {
        return;
    };
    let mut n_files = 0;
    let mut failures = Vec::new();
    for collection in ["numeric", "classical", "temporal"] {
        let dir = root.join(collection);
        if !dir.is_dir() {
            eprintln!("skipping: benchmark folder {} not found", dir.display());
            continue;
        }
        for path in pddl_files(&dir) {
            n_files += 1;
            failures.extend(sweep_file(&root, &path));
        }
    }
    eprintln!("swept {n_files} benchmark files");
    assert!(
        failures.is_empty(),
        "{} problems:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
