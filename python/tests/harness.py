"""One harness for every UP engine over UP's own test problems: the example
problems of ``unified_planning.test.examples`` and the builtin cases of
``up_test_cases`` (the latter's ``report.py`` needs its folder on
``sys.path`` and dies on the PDDL-file cases, whose ``pddl_files`` folders
the unified-planning 1.3.0 wheel does not ship: "Detected 0 domains").

A case passes when the engine returns a plan UP's own validator accepts,
or proves an unsolvable case unsolvable; it is wrong when the engine
returns an invalid plan or claims a solvable case unsolvable. A case is
applicable when the engine declares its kind supported."""

from __future__ import annotations

import importlib
import os
import pkgutil
import sys
import time
from dataclasses import dataclass
from typing import Dict, Iterator, List, Optional, Tuple

import unified_planning as up
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.engines import ValidationResultStatus
from unified_planning.shortcuts import OneshotPlanner, PlanValidator, get_environment

get_environment().credits_stream = None
get_environment().error_used_name = False


@dataclass
class Case:
    name: str
    family: str
    test: "up.test.TestCase"


@dataclass
class Outcome:
    case: Case
    engine: str
    applicable: bool
    status: Optional[Status] = None
    passed: bool = False
    wrong: bool = False
    seconds: float = 0.0
    detail: str = ""


def example_cases() -> Iterator[Case]:
    """``get_example_problems()``, each under the submodule it comes from."""
    from unified_planning.test import examples

    for module_name in ("minimals", "realistic", "testing_variants", "hierarchical", "scheduling", "processes"):
        module = importlib.import_module(f"unified_planning.test.examples.{module_name}")
        for name, test in module.get_example_problems().items():
            yield Case(name, f"examples/{module_name}", test)


def builtin_cases(skipped: Optional[List[str]] = None) -> Iterator[Case]:
    """``up_test_cases.builtin``: every module with ``get_test_cases``, under
    its folder (classical, numeric, temporal, ...); a module whose PDDL files
    are missing is listed in ``skipped`` with the reason."""
    import up_test_cases

    folder = os.path.dirname(up_test_cases.__file__)
    if folder not in sys.path:
        # Its modules import `utils` as a top-level module.
        sys.path.insert(0, folder)
    builtin = importlib.import_module("builtin")
    # A package whose own `get_test_cases` worked already has its modules'.
    covered: List[str] = []
    for info in pkgutil.walk_packages(builtin.__path__, "builtin."):
        if any(info.name.startswith(prefix + ".") for prefix in covered):
            continue
        try:
            module = importlib.import_module(info.name)
        except Exception as error:  # a case module that does not import
            if skipped is not None:
                skipped.append(f"{info.name}: {error}")
            continue
        if info.ispkg and not hasattr(module, "get_test_cases"):
            continue
        get = getattr(module, "get_test_cases", None)
        if get is None:
            continue
        try:
            tests = get()
        except Exception as error:  # missing PDDL files, API drift
            if skipped is not None:
                skipped.append(f"{info.name}: {error}")
            continue
        if info.ispkg:
            covered.append(info.name)
        family = "builtin/" + info.name.split(".")[1]
        for name, test in tests.items():
            yield Case(f"{info.name}:{name}", family, test)


def all_cases(skipped: Optional[List[str]] = None) -> List[Case]:
    return list(example_cases()) + list(builtin_cases(skipped))


def _validator_for(plan: "up.plans.Plan") -> str:
    if plan.kind == up.plans.PlanKind.TIME_TRIGGERED_PLAN:
        return "up_time_triggered_validator"
    return "sequential_plan_validator"


def up_accepts(problem, plan) -> Tuple[Optional[bool], str]:
    """UP's own validator on the plan: ``None`` when it cannot judge it."""
    try:
        with PlanValidator(name=_validator_for(plan)) as validator:
            if not validator.supports(problem.kind):
                return None, "UP's validator does not support the kind"
            result = validator.validate(problem, plan)
    except Exception as error:  # UP's validator refusing is no verdict
        return None, f"UP's validator failed: {error}"
    return result.status == ValidationResultStatus.VALID, str(result.reason or "")


def run(engine: str, case: Case, timeout: float = 10.0, force: bool = False) -> Outcome:
    """Solves ``case`` with ``engine``; ``force`` runs it even outside the
    declared kind (to find what the engine really refuses)."""
    problem = case.test.problem
    factory = get_environment().factory
    engine_class = factory.engine(engine)
    applicable = isinstance(problem, up.model.Problem) and engine_class.supports(problem.kind)
    outcome = Outcome(case, engine, applicable)
    if not (applicable or force) or not isinstance(problem, up.model.Problem):
        return outcome
    started = time.perf_counter()
    try:
        with OneshotPlanner(name=engine) as planner:
            planner.skip_checks = force
            result = planner.solve(problem, timeout=timeout)
    except Exception as error:
        outcome.seconds = time.perf_counter() - started
        outcome.detail = f"raised {type(error).__name__}: {error}"[:300]
        return outcome
    outcome.seconds = time.perf_counter() - started
    outcome.status = result.status
    if result.plan is not None:
        accepted, why = up_accepts(problem, result.plan)
        if accepted is None:
            outcome.detail = why
        elif accepted:
            outcome.passed = True
        else:
            outcome.wrong = True
            outcome.detail = f"invalid plan: {why}"
    elif result.status == Status.UNSOLVABLE_PROVEN:
        if case.test.solvable:
            outcome.wrong = True
            outcome.detail = "claimed unsolvable, but the case is solvable"
        else:
            outcome.passed = True
    else:
        logs = "; ".join(str(it.message) for it in result.log_messages or [])[:300]
        outcome.detail = f"{result.status.name}: {logs}"
    return outcome


def table(outcomes: List[Outcome], engines: List[str]) -> str:
    """Markdown: per family, passed/applicable (and wrong answers) and the
    time per engine."""
    families = sorted({it.case.family for it in outcomes})
    header = "| family | cases | " + " | ".join(f"{e} passed/applicable | {e} s" for e in engines) + " |"
    rule = "|---|---|" + "---|---|" * len(engines)
    rows = [header, rule]
    totals: Dict[str, List[float]] = {e: [0, 0, 0, 0.0] for e in engines}
    for family in families:
        cells = [family, str(len({it.case.name for it in outcomes if it.case.family == family}))]
        for engine in engines:
            mine = [it for it in outcomes if it.case.family == family and it.engine == engine]
            applicable = [it for it in mine if it.applicable]
            passed = sum(it.passed for it in applicable)
            wrong = sum(it.wrong for it in applicable)
            seconds = sum(it.seconds for it in applicable)
            total = totals[engine]
            total[0] += passed
            total[1] += len(applicable)
            total[2] += wrong
            total[3] += seconds
            cells.append(f"{passed}/{len(applicable)}" + (f" ({wrong} wrong)" if wrong else ""))
            cells.append(f"{seconds:.2f}")
        rows.append("| " + " | ".join(cells) + " |")
    cells = ["all", str(len({it.case.name for it in outcomes}))]
    for engine in engines:
        passed, applicable, wrong, seconds = totals[engine]
        cells.append(f"{int(passed)}/{int(applicable)}" + (f" ({int(wrong)} wrong)" if wrong else ""))
        cells.append(f"{seconds:.2f}")
    rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)
