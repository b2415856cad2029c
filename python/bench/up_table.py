"""Measurements, never tests: UP's own test problems through every installed
UP engine in one harness (``tests/harness.py``), as a per-family table of
passed/applicable and time; and a loop of tiny ``plan`` calls in process
against the same calls through a subprocess.

    python python/bench/up_table.py [--timeout S] [--calls N] [--binary PATH]

``--binary`` is the ``pddl-refine`` executable for the subprocess loop
(default: ``target/release/pddl-refine``, skipped when absent)."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

import harness  # noqa: E402
import up_pddl_refine  # noqa: E402,F401  (registers the engine)
from unified_planning.shortcuts import OneshotPlanner, get_environment  # noqa: E402

import pddl_refine  # noqa: E402

# Classical, so every engine of the loop (Fast Downward too) can plan it.
TINY_DOMAIN = """(define (domain line) (:requirements :strips :typing)
  (:types cell)
  (:predicates (at ?c - cell) (next ?a ?b - cell))
  (:action step :parameters (?a ?b - cell)
    :precondition (and (at ?a) (next ?a ?b)) :effect (and (not (at ?a)) (at ?b))))
"""
TINY_PROBLEM = """(define (problem p) (:domain line) (:objects c0 c1 c2 c3 - cell)
  (:init (at c0) (next c0 c1) (next c1 c2) (next c2 c3)) (:goal (at c3)))
"""


def engines() -> list:
    names = ["pddl-refine", "enhsp", "fast-downward"]
    try:
        import up_kairos

        # Kairos registers itself only when asked.
        up_kairos.register()
        names.append("kairos")
    except ImportError:
        pass
    available = set(get_environment().factory.engines)
    return [it for it in names if it in available]


def problem_table(timeout: float) -> str:
    skipped: list = []
    cases = harness.all_cases(skipped)
    names = engines()
    outcomes = []
    for engine in names:
        for case in cases:
            outcomes.append(harness.run(engine, case, timeout=timeout))
    # Ours on every case whatever its kind: what the planner really refuses,
    # and that outside the declared kind it is still never wrong.
    forced = [harness.run("pddl-refine", case, timeout=timeout, force=True) for case in cases]
    wrong = [it for it in outcomes + forced if it.wrong]
    failed = [it for it in outcomes if it.applicable and not it.passed and not it.wrong]
    lines = [harness.table(outcomes, names), ""]
    lines.append(f"timeout {timeout} s per case; wall time of OneshotPlanner.solve (engine start included)")
    attempted = [it for it in forced if it.status is not None]
    lines.append(
        f"pddl-refine forced on all {len(cases)} cases (skip_checks): {sum(it.passed for it in forced)} passed, "
        f"{sum(it.wrong for it in forced)} wrong, {len(attempted)} reached the planner"
        " (the others UP's PDDL writer cannot write: object fluents, int parameters, ICE, scheduling, ...)"
    )
    refusals: dict = {}
    for it in attempted:
        if not it.passed:
            refusals.setdefault(it.status.name, []).append(it.case.name)
    for status, names in sorted(refusals.items()):
        lines.append(f"  forced, {status}: {', '.join(names)}")
    lines.append("not collected (up_test_cases modules that fail to load): " + "; ".join(skipped))
    for it in wrong:
        lines.append(f"WRONG {it.engine} {it.case.name}: {it.detail}")
    for it in failed:
        lines.append(f"failed {it.engine} {it.case.name}: {it.status.name if it.status else '-'} {it.detail[:160]}")
    return "\n".join(lines)


def loop_in_process(calls: int) -> float:
    started = time.perf_counter()
    for _ in range(calls):
        result = pddl_refine.plan(TINY_DOMAIN, TINY_PROBLEM)
        assert result, result
    return time.perf_counter() - started


def loop_subprocess(binary: Path, calls: int) -> float:
    with tempfile.TemporaryDirectory() as folder:
        domain, problem = Path(folder, "d.pddl"), Path(folder, "p.pddl")
        domain.write_text(TINY_DOMAIN)
        problem.write_text(TINY_PROBLEM)
        started = time.perf_counter()
        for _ in range(calls):
            subprocess.run(
                [str(binary), "plan", str(domain), str(problem), "--format", "json"],
                check=True,
                capture_output=True,
            )
        return time.perf_counter() - started


def loop_up(engine: str, calls: int) -> float:
    from unified_planning.io import PDDLReader

    with tempfile.TemporaryDirectory() as folder:
        domain, problem = Path(folder, "d.pddl"), Path(folder, "p.pddl")
        domain.write_text(TINY_DOMAIN)
        problem.write_text(TINY_PROBLEM)
        task = PDDLReader().parse_problem(str(domain), str(problem))
    started = time.perf_counter()
    with OneshotPlanner(name=engine) as planner:
        for _ in range(calls):
            assert planner.solve(task).plan is not None
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--timeout", type=float, default=10.0)
    parser.add_argument("--calls", type=int, default=1000)
    parser.add_argument("--peer-calls", type=int, default=50, help="calls through the subprocess UP engines")
    parser.add_argument("--binary", type=Path, default=HERE.parents[1] / "target" / "release" / "pddl-refine")
    parser.add_argument("--skip-table", action="store_true")
    args = parser.parse_args()
    get_environment().credits_stream = None
    if not args.skip_table:
        print(problem_table(args.timeout))
        print()
    rows = []
    ours = loop_in_process(args.calls)
    rows.append(("pddl_refine.plan, in process", args.calls, ours))
    rows.append(("OneshotPlanner pddl-refine (UP writer + in process)", args.calls, loop_up("pddl-refine", args.calls)))
    if args.binary.exists():
        rows.append((f"`pddl-refine plan` subprocess ({args.binary.name})", args.calls, loop_subprocess(args.binary, args.calls)))
    for engine in ("fast-downward", "enhsp"):
        if engine in engines():
            rows.append((f"OneshotPlanner {engine} (subprocess)", args.peer_calls, loop_up(engine, args.peer_calls)))
    print(f"| tiny `plan` calls | calls | total s | ms per call | x in process |")
    print("|---|---|---|---|---|")
    per_call_ours = ours / args.calls
    for name, calls, seconds in rows:
        per_call = seconds / calls
        print(f"| {name} | {calls} | {seconds:.2f} | {1000 * per_call:.3f} | {per_call / per_call_ours:.1f} |")


if __name__ == "__main__":
    main()
