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
    # Fifty-six cases on unified-planning 1.3.0, four of them temporal;
    # fewer would mean the kind or the collection broke, not that the
    # planner got better.
    assert len(OURS) >= 56, [it.name for it in OURS]
    temporal = sorted(it.name for it in OURS if it.test.problem.kind.has_continuous_time())
    assert temporal == ["basic_tils", "matchcellar", "matchcellar_static_duration", "robot_with_static_fluents_duration"]


@pytest.mark.parametrize("case", OURS, ids=[it.name for it in OURS])
def test_case_inside_our_kind_passes(case):
    outcome = harness.run("pddl-refine", case, timeout=20)
    assert outcome.applicable
    assert outcome.passed, (outcome.status, outcome.detail)
    # UP's own validators judge every plan inside our kind, temporal ones too.
    assert outcome.judge == "up" or outcome.status.name == "UNSOLVABLE_PROVEN", outcome.detail


WITH_PLANS = [it for it in OURS if it.test.valid_plans or it.test.invalid_plans]


@pytest.mark.parametrize("case", WITH_PLANS, ids=[it.name for it in WITH_PLANS])
def test_our_validator_agrees_with_the_known_plans(case):
    problem = case.test.problem
    with PlanValidator(name="pddl-refine") as validator:
        for plan in case.test.valid_plans:
            assert validator.validate(problem, plan).status == ValidationResultStatus.VALID
        for plan in case.test.invalid_plans:
            assert validator.validate(problem, plan).status == ValidationResultStatus.INVALID


def test_our_validator_gives_no_verdict_where_it_cannot_evaluate():
    # Continuous change (`#t`): the validator cannot replay it, so UP hears
    # UNKNOWN, never INVALID, for the case's known valid plan.
    [case] = [it for it in CASES if it.name == "robot_continuous"]
    with PlanValidator(name="pddl-refine") as validator:
        validator.skip_checks = True
        result = validator.validate(case.test.problem, case.test.valid_plans[0])
    assert result.status == ValidationResultStatus.UNKNOWN, result.log_messages
