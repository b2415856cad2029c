"""The UP engine: registration, solving, statuses, validation."""

import pytest

up = pytest.importorskip("unified_planning")

from unified_planning.engines import PlanGenerationResultStatus as Status  # noqa: E402
from unified_planning.engines import ValidationResultStatus  # noqa: E402
from unified_planning.shortcuts import (  # noqa: E402
    GE,
    LT,
    Always,
    BoolType,
    Fluent,
    InstantaneousAction,
    IntType,
    Not,
    Object,
    OneshotPlanner,
    PlanValidator,
    Problem,
    RealType,
    UserType,
    get_environment,
)

import up_pddl_refine  # noqa: E402

get_environment().credits_stream = None


def counter(goal_value: int, start: int = 0) -> Problem:
    x = Fluent("x", RealType())
    inc = InstantaneousAction("inc")
    inc.add_increase_effect(x, 1)
    problem = Problem("counter")
    problem.add_fluent(x, default_initial_value=start)
    problem.add_action(inc)
    problem.add_goal(GE(x, goal_value))
    return problem


def up_valid(problem, plan) -> bool:
    with PlanValidator(name="sequential_plan_validator") as validator:
        return validator.validate(problem, plan).status == ValidationResultStatus.VALID


def test_registered_under_its_name_once():
    factory = get_environment().factory
    assert factory.engine("pddl-refine") is up_pddl_refine.PddlRefineEngine
    up_pddl_refine.register()
    assert factory.engines.count("pddl-refine") == 1


def test_oneshot_planner_solves_a_numeric_problem():
    problem = counter(4)
    with OneshotPlanner(name="pddl-refine") as planner:
        result = planner.solve(problem)
    assert result.status == Status.SOLVED_SATISFICING
    assert [str(it) for it in result.plan.actions] == ["inc"] * 4
    assert result.engine_name == "pddl-refine"
    assert up_valid(problem, result.plan)


def test_objects_and_parameters_map_back_to_ups():
    location = UserType("Location")
    at = Fluent("at", BoolType(), where=location)
    move = InstantaneousAction("move", a=location, b=location)
    move.add_precondition(at(move.parameter("a")))
    move.add_effect(at(move.parameter("a")), False)
    move.add_effect(at(move.parameter("b")), True)
    problem = Problem("move")
    here, there = Object("here", location), Object("there", location)
    problem.add_objects([here, there])
    problem.add_fluent(at, default_initial_value=False)
    problem.add_action(move)
    problem.set_initial_value(at(here), True)
    problem.add_goal(at(there))
    with OneshotPlanner(name="pddl-refine") as planner:
        result = planner.solve(problem)
    [step] = result.plan.actions
    assert step.action is move
    assert [it.object() for it in step.actual_parameters] == [here, there]


def test_unsolvable_is_proven():
    problem = counter(4)
    problem.add_goal(LT(problem.fluent("x"), 0))
    with OneshotPlanner(name="pddl-refine") as planner:
        result = planner.solve(problem)
    assert result.status == Status.UNSOLVABLE_PROVEN
    assert result.plan is None


def test_timeout_is_reported_as_timeout():
    x = Fluent("x", IntType())
    inc, dec = InstantaneousAction("inc"), InstantaneousAction("dec")
    inc.add_increase_effect(x, 1)
    dec.add_decrease_effect(x, 1)
    problem = Problem("far")
    problem.add_fluent(x, default_initial_value=0)
    problem.add_actions([inc, dec])
    problem.add_goal(GE(x, 10**9))
    with OneshotPlanner(name="pddl-refine", params={"search": "astar", "heuristic": "blind"}) as planner:
        result = planner.solve(problem, timeout=0.5)
    assert result.status == Status.TIMEOUT


def test_trajectory_constraints_are_kept():
    problem = counter(3)
    flag = Fluent("flag", BoolType())
    problem.add_fluent(flag, default_initial_value=False)
    toggle = InstantaneousAction("toggle")
    toggle.add_effect(flag, True)
    problem.add_action(toggle)
    problem.add_trajectory_constraint(Always(Not(flag)))
    with OneshotPlanner(name="pddl-refine") as planner:
        result = planner.solve(problem)
    assert result.status == Status.SOLVED_SATISFICING
    assert "toggle" not in [it.action.name for it in result.plan.actions]


def test_kind_outside_ours_is_refused():
    assert not up_pddl_refine.PddlRefineEngine.supports(
        up.model.ProblemKind(["ACTION_BASED", "OBJECT_FLUENTS"])
    )
    assert not up_pddl_refine.PddlRefineEngine.supports(
        up.model.ProblemKind(["ACTION_BASED", "CONTINUOUS_TIME"])
    )
    assert up_pddl_refine.PddlRefineEngine.supports(counter(1).kind)


def test_unknown_parameters_are_refused():
    with pytest.raises(up.exceptions.UPUsageError):
        up_pddl_refine.PddlRefineEngine(depth=3)


def test_plan_validator_judges_plans():
    problem = counter(2)
    with OneshotPlanner(name="pddl-refine") as planner:
        plan = planner.solve(problem).plan
    short = up.plans.SequentialPlan(plan.actions[:1])
    with PlanValidator(name="pddl-refine") as validator:
        assert validator.validate(problem, plan).status == ValidationResultStatus.VALID
        assert validator.validate(problem, short).status == ValidationResultStatus.INVALID


def constrained(add):
    """`counter(2)` with two flags to set, and `add(problem, x, a, b)`."""
    from unified_planning.shortcuts import BoolType as Bool

    problem = counter(2)
    x = problem.fluent("x")
    a, b = Fluent("a", Bool()), Fluent("b", Bool())
    for flag in (a, b):
        problem.add_fluent(flag, default_initial_value=False)
        action = InstantaneousAction(f"set{flag.name}")
        action.add_effect(flag, True)
        problem.add_action(action)
    add(problem, x, a, b)
    return problem


def names(result):
    return [it.action.name for it in result.plan.actions]


def test_pddl3_constraints_and_invariants_shape_the_plan():
    from unified_planning.shortcuts import LE, AtMostOnce, Sometime, SometimeAfter, SometimeBefore

    def solve(add):
        with OneshotPlanner(name="pddl-refine") as planner:
            return planner.solve(constrained(add))

    assert "seta" in names(solve(lambda p, x, a, b: p.add_trajectory_constraint(Sometime(a))))
    before = names(solve(lambda p, x, a, b: (
        p.add_trajectory_constraint(Sometime(b)), p.add_trajectory_constraint(SometimeBefore(b, a)))))
    assert before.index("seta") < before.index("setb")
    after = names(solve(lambda p, x, a, b: (
        p.add_trajectory_constraint(Sometime(a)), p.add_trajectory_constraint(SometimeAfter(a, b)))))
    assert after.index("seta") < after.index("setb")
    assert names(solve(lambda p, x, a, b: p.add_trajectory_constraint(AtMostOnce(a)))).count("seta") <= 1
    invariant = constrained(lambda p, x, a, b: p.add_state_invariant(LE(x, 5)))
    with OneshotPlanner(name="pddl-refine") as planner:
        result = planner.solve(invariant)
    assert up_valid(invariant, result.plan)
    # An invariant the goal must break: no plan, and proved so.
    assert solve(lambda p, x, a, b: p.add_state_invariant(LE(x, 1))).status == Status.UNSOLVABLE_PROVEN


def test_fluent_action_costs_and_final_value_metrics_are_planned():
    from unified_planning.model.metrics import MinimizeActionCosts, MinimizeExpressionOnFinalState

    for metric in (
        lambda p, x: MinimizeActionCosts({p.action("inc"): x, p.action("seta"): 1, p.action("setb"): 1}),
        lambda p, x: MinimizeExpressionOnFinalState(x),
    ):
        problem = constrained(lambda p, x, a, b: p.add_quality_metric(metric(p, x)))
        with OneshotPlanner(name="pddl-refine") as planner:
            result = planner.solve(problem)
        assert result.status == Status.SOLVED_SATISFICING
        assert up_valid(problem, result.plan)
