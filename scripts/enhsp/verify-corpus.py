#!/usr/bin/env python3
"""Verify the optimal costs noted in corpus/ problems with two independent tools.

Every problem file under corpus/ starts with machine-readable comments:

    ; optimal-cost: N        (or)   ; unsolvable
    ; cost-model: ...                (plan length, or the :metric value)
    ; domain-file: REL_PATH          (optional; default: domain.pddl beside it)

For each problem this script runs

  1. ENHSP (the jar inside the PyPI wheel `up-enhsp`, downloaded here with
     `pip download`, never committed) with `-planner opt-blind` and
     `-planner opt-hmax`, both optimal; and
  2. an exhaustive uniform-cost search of its own over the state space, using
     the Unified Planning sequential simulator (`pip install unified-planning`)
     for the semantics, with exact rational arithmetic.

and compares both with the noted cost. Exit status 0 when every tool that ran
agrees with every note, 1 otherwise.

Neither tool reads every construct the corpus uses, so the domain is first
rewritten into an equivalent form when needed (the rewrite is named in the
output):
  * `scale-up`/`scale-down`: ENHSP (up-enhsp 0.1.1) parses them but leaves the
    fluent unchanged, and UP's PDDL reader rejects them. `(scale-up f e)` is
    by definition `f := f * e`, so it becomes `(assign f (* f e))`.
  * `either` parameter types: both parsers reject them. `(either A B)` becomes
    their nearest common supertype when that type has no other subtypes and
    no objects of its own, i.e. when it denotes exactly the same objects.

Usage: scripts/enhsp/verify-corpus.py [--corpus DIR] [--cache DIR]
           [--timeout S] [--no-enhsp] [--no-up] [--markdown]
"""

from __future__ import annotations

import argparse
import glob
import heapq
import itertools
import os
import re
import subprocess
import sys
import tempfile
import zipfile
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Optional

ENHSP_WHEEL = "up-enhsp==0.1.1"
REPO_ROOT = Path(__file__).resolve().parents[2]
UP_STATE_LIMIT = 500_000


# ---------------------------------------------------------------- s-expressions

def tokenize(text: str) -> list[str]:
    text = re.sub(r";[^\n]*", " ", text)
    return re.findall(r"\(|\)|[^\s()]+", text)


def parse_sexpr(text: str):
    tokens = tokenize(text)
    pos = 0

    def read():
        nonlocal pos
        tok = tokens[pos]
        pos += 1
        if tok == "(":
            items = []
            while tokens[pos] != ")":
                items.append(read())
            pos += 1
            return items
        return tok

    return read()


def print_sexpr(node) -> str:
    if isinstance(node, list):
        return "(" + " ".join(print_sexpr(child) for child in node) + ")"
    return node


def typed_list(items: list) -> list[tuple[str, object]]:
    """Pairs (name, type) of a PDDL typed list; untyped names get `object`."""
    result, pending, i = [], [], 0
    while i < len(items):
        if items[i] == "-" and i + 1 < len(items):
            result += [(name, items[i + 1]) for name in pending]
            pending, i = [], i + 2
        else:
            pending.append(items[i])
            i += 1
    return result + [(name, "object") for name in pending]


def section(tree: list, keyword: str) -> list:
    for child in tree:
        if isinstance(child, list) and child and str(child[0]).lower() == keyword:
            return child[1:]
    return []


# ---------------------------------------------------------------- rewrites

def rewrite_scaling(node, applied: set):
    if not isinstance(node, list):
        return node
    node = [rewrite_scaling(child, applied) for child in node]
    if len(node) == 3 and str(node[0]).lower() in ("scale-up", "scale-down"):
        applied.add(node[0].lower())
        op = "*" if node[0].lower() == "scale-up" else "/"
        return ["assign", node[1], [op, node[1], node[2]]]
    return node


def rewrite_either(node, replace_either, applied: set):
    if not isinstance(node, list):
        return node
    if node and str(node[0]).lower() == "either":
        applied.add("either")
        return replace_either(node[1:])
    return [rewrite_either(child, replace_either, applied) for child in node]


def either_replacer(domain_tree: list, problem_tree: list):
    """Maps an `either` member list to an equivalent single declared type."""
    parent = {name.lower(): str(sup).lower()
              for name, sup in typed_list(section(domain_tree, ":types"))}
    declared_objects = typed_list(section(domain_tree, ":constants")) + \
        typed_list(section(problem_tree, ":objects"))
    types_with_objects = {str(t).lower() for _, t in declared_objects}

    def ancestors(t: str) -> list[str]:
        chain = [t]
        while chain[-1] in parent and parent[chain[-1]] != chain[-1]:
            chain.append(parent[chain[-1]])
        if chain[-1] != "object":
            chain.append("object")
        return chain

    def replace(members: list) -> str:
        members = [m.lower() for m in members]
        common = [t for t in ancestors(members[0]) if all(t in ancestors(m) for m in members)]
        lca = common[0]
        below = [t for t in parent if lca in ancestors(t) and t != lca]
        covered = all(any(m in ancestors(t) for m in members) for t in below)
        if not covered or (lca in types_with_objects and lca not in members):
            raise ValueError(f"cannot rewrite (either {' '.join(members)}) exactly")
        return lca

    return replace


def compatible_domain(domain_path: Path, problem_path: Path, tmpdir: str) -> tuple[Path, list[str]]:
    """The domain rewritten so both ENHSP and UP read it with unchanged meaning."""
    domain_text = domain_path.read_text()
    if not re.search(r"\(\s*(scale-up|scale-down|either)\b", re.sub(r";[^\n]*", "", domain_text), re.I):
        return domain_path, []
    domain_tree = parse_sexpr(domain_text)
    problem_tree = parse_sexpr(problem_path.read_text())
    applied: set = set()
    tree = rewrite_scaling(domain_tree, applied)
    tree = rewrite_either(tree, either_replacer(domain_tree, problem_tree), applied)
    out = Path(tmpdir) / f"{domain_path.parent.name}-{problem_path.stem}-domain.pddl"
    out.write_text(print_sexpr(tree) + "\n")
    return out, sorted(applied)


# ---------------------------------------------------------------- corpus

@dataclass
class Case:
    problem: Path
    domain: Path
    expected: Optional[Fraction]  # None = unsolvable
    has_metric: bool
    results: dict = field(default_factory=dict)
    rewrites: list = field(default_factory=list)


def header_comments(path: Path) -> list[str]:
    lines = []
    for line in path.read_text().splitlines():
        if not line.startswith(";"):
            break
        lines.append(line[1:].strip())
    return lines


def discover(corpus: Path) -> list[Case]:
    cases = []
    for file in sorted(glob.glob(str(corpus / "**" / "*.pddl"), recursive=True)):
        path = Path(file)
        if re.search(r"\(\s*define\s*\(\s*domain\b", re.sub(r";[^\n]*", "", path.read_text()), re.I):
            continue
        expected, domain = "missing", path.parent / "domain.pddl"
        for comment in header_comments(path):
            if m := re.fullmatch(r"optimal-cost:\s*(\S+)", comment):
                expected = Fraction(m.group(1))
            elif comment == "unsolvable":
                expected = None
            elif m := re.fullmatch(r"domain-file:\s*(\S+)", comment):
                domain = (path.parent / m.group(1)).resolve()
        if expected == "missing":
            sys.exit(f"{path}: no `; optimal-cost: N` or `; unsolvable` header")
        has_metric = ":metric" in re.sub(r";[^\n]*", "", path.read_text()).lower()
        cases.append(Case(path, domain, expected, has_metric))
    return cases


# ---------------------------------------------------------------- ENHSP

def fetch_enhsp(cache: Path) -> Path:
    jars = list(cache.glob("**/ENHSP/enhsp.jar"))
    if jars:
        return jars[0]
    cache.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, "-m", "pip", "download", "--no-deps", "-q",
                    ENHSP_WHEEL, "-d", str(cache)], check=True)
    wheel = next(cache.glob("up_enhsp-*.whl"))
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(cache / "unpacked")
    return next(cache.glob("**/ENHSP/enhsp.jar"))


def run_enhsp(jar: Path, domain: Path, problem: Path, planner: str, has_metric: bool,
              timeout: float) -> str:
    try:
        out = subprocess.run(["java", "-jar", str(jar), "-o", str(domain), "-f", str(problem),
                              "-planner", planner], capture_output=True, text=True,
                             timeout=timeout).stdout
    except subprocess.TimeoutExpired:
        return "timeout"
    # "Problem unsolvable": search exhausted; "Unsolvable Problem": the relaxed
    # reachability preprocessing already proved it.
    if "Problem unsolvable" in out or "Unsolvable Problem" in out:
        return "unsolvable"
    key = r"Metric \(Search\):(\S+)" if has_metric else r"Plan-Length:(\d+)"
    if "Problem Solved" in out and (m := re.search(key, out)):
        return format_cost(Fraction(m.group(1)))
    return "error"


# ---------------------------------------------------------------- UP search

def up_search(domain: Path, problem: Path) -> str:
    """Uniform-cost search to exhaustion or the first goal; exact arithmetic."""
    import warnings
    warnings.filterwarnings("ignore")
    import unified_planning.shortcuts as ups
    from unified_planning.engines.sequential_simulator import (
        UPSequentialSimulator, evaluate_quality_metric)
    from unified_planning.io import PDDLReader

    env = ups.get_environment()
    env.credits_stream = None
    env.error_used_name = False  # the linear domain has an action and a fluent `heat`
    task = PDDLReader(env).parse_problem(str(domain), str(problem))
    sim = UPSequentialSimulator(task, error_on_failed_checks=False)
    metric = task.quality_metrics[0] if task.quality_metrics else None
    fluents = list(task.initial_values.keys())

    def key(state):
        return tuple(state.get_value(f).constant_value() for f in fluents)

    start = sim.get_initial_state()
    best = {key(start): Fraction(0)}
    tie = itertools.count()
    queue = [(Fraction(0), next(tie), start)]
    while queue:
        cost, _, state = heapq.heappop(queue)
        if best.get(key(state), cost) < cost:
            continue
        if sim.is_goal(state):
            return format_cost(cost)
        for action, params in sim.get_applicable_actions(state):
            succ = sim.apply(state, action, params)
            if succ is None:
                continue
            step = (Fraction(evaluate_quality_metric(sim, metric, 0, state, action, params, succ))
                    if metric is not None else Fraction(1))
            k = key(succ)
            if k not in best or cost + step < best[k]:
                best[k] = cost + step
                if len(best) > UP_STATE_LIMIT:
                    return "limit"
                heapq.heappush(queue, (cost + step, next(tie), succ))
    return "unsolvable"


# ---------------------------------------------------------------- report

def format_cost(value: Fraction) -> str:
    return str(value.numerator) if value.denominator == 1 else str(float(value))


def expected_text(case: Case) -> str:
    return "unsolvable" if case.expected is None else format_cost(case.expected)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", type=Path, default=REPO_ROOT / "corpus")
    ap.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "pddl-refine-enhsp")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--no-enhsp", action="store_true")
    ap.add_argument("--no-up", action="store_true")
    ap.add_argument("--markdown", action="store_true", help="print a markdown table")
    args = ap.parse_args()

    cases = discover(args.corpus)
    jar = None if args.no_enhsp else fetch_enhsp(args.cache)
    tools = ([] if args.no_enhsp else ["opt-blind", "opt-hmax"]) + ([] if args.no_up else ["up-ucs"])
    failures = 0
    with tempfile.TemporaryDirectory() as tmpdir:
        for case in cases:
            domain, case.rewrites = compatible_domain(case.domain, case.problem, tmpdir)
            for tool in tools:
                try:
                    if tool == "up-ucs":
                        case.results[tool] = up_search(domain, case.problem)
                    else:
                        case.results[tool] = run_enhsp(jar, domain, case.problem, tool,
                                                       case.has_metric, args.timeout)
                except Exception as err:  # a tool crash is a reported result, not a stop
                    case.results[tool] = f"error: {type(err).__name__}"
            ok = all(r == expected_text(case) for r in case.results.values())
            failures += not ok
            rel = case.problem.relative_to(args.corpus)
            if not args.markdown:
                print(f"{'ok  ' if ok else 'FAIL'} {rel}: expected {expected_text(case)}; "
                      + ", ".join(f"{t} {r}" for t, r in case.results.items())
                      + (f" [rewritten: {', '.join(case.rewrites)}]" if case.rewrites else ""),
                      flush=True)
    if args.markdown:
        print("| problem | noted | " + " | ".join(tools) + " | rewrite |")
        print("|---|---|" + "---|" * len(tools) + "---|")
        for case in cases:
            print(f"| {case.problem.relative_to(args.corpus)} | {expected_text(case)} | "
                  + " | ".join(case.results[t] for t in tools)
                  + f" | {', '.join(case.rewrites) or '-'} |")
    print(f"{len(cases) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
