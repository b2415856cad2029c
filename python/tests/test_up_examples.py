"""UP's own test problems (``get_example_problems()`` and ``up_test_cases``'s
builtin cases): every one inside our declared kind passes (a plan UP's own
validator accepts, or a proof of an unsolvable case), and our validator
agrees with each case's known valid and invalid plans."""

import pytest

pytest.importorskip("unified_planning")

import harness  # noqa: E402
import up_pddl_refine  # noqa: E402
from unified_planning.engines import ValidationResultStatus  # noqa: E402
from unified_planning.shortcuts import PlanValidator  # noqa: E402

CASES = harness.all_cases()
OURS = [it for it in CASES if up_pddl_refine.PddlRefineEngine.supports(it.test.problem.kind)]


def test_our_kind_covers_the_cases_we_plan():
    # Fifty-two cases on unified-planning 1.3.0; fewer would mean the
    # kind or the collection broke, not that the planner got better.
    assert len(OURS) >= 50, [it.name for it in OURS]


@pytest.mark.parametrize("case", OURS, ids=[it.name for it in OURS])
def test_case_inside_our_kind_passes(case):
    outcome = harness.run("pddl-refine", case, timeout=20)
    assert outcome.applicable
    assert outcome.passed, (outcome.status, outcome.detail)


WITH_PLANS = [it for it in OURS if it.test.valid_plans or it.test.invalid_plans]


@pytest.mark.parametrize("case", WITH_PLANS, ids=[it.name for it in WITH_PLANS])
def test_our_validator_agrees_with_the_known_plans(case):
    problem = case.test.problem
    with PlanValidator(name="pddl-refine") as validator:
        for plan in case.test.valid_plans:
            assert validator.validate(problem, plan).status == ValidationResultStatus.VALID
        for plan in case.test.invalid_plans:
            assert validator.validate(problem, plan).status == ValidationResultStatus.INVALID
