"""The unified-planning engine over ``pddl_refine``: UP's problem goes through
UP's own PDDL writer into the planner in process (no files, no subprocess),
and the plan found comes back through UP's PDDL plan reader, mapped to UP's
objects by the writer's renaming."""

from __future__ import annotations

from typing import IO, Callable, List, Optional, Tuple, Union

import unified_planning as up
from unified_planning.engines import (
    Credits,
    Engine,
    LogLevel,
    LogMessage,
    PlanGenerationResult,
    PlanGenerationResultStatus,
    ValidationResult,
    ValidationResultStatus,
)
from unified_planning.engines.mixins import OneshotPlannerMixin, PlanValidatorMixin
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import ProblemKind

import pddl_refine

from .kind import SUPPORTED_KIND

NAME = "pddl-refine"

CREDITS = Credits(
    "pddl-refine",
    "the pddl-refine authors",
    "",
    "https://github.com/",
    "MIT OR Apache-2.0",
    "An in-process numeric heuristic-search planner (PDDL 2.1 numeric and durative actions, "
    "derived predicates, PDDL 3 trajectory constraints) with its own independent validator.",
    "Every plan it returns has been accepted by its lifted validator under exact "
    "(rational) comparisons, as UP's own validator judges; 'unsolvable' is returned only "
    "when the search space was exhausted.",
)

# How the module's statuses read in UP. `unsolvable` is the exhausted
# search space (a proof); every other way of ending without a plan says
# nothing about whether one exists.
STATUSES = {
    "unsolvable": PlanGenerationResultStatus.UNSOLVABLE_PROVEN,
    "timeout": PlanGenerationResultStatus.TIMEOUT,
    "memory-limit": PlanGenerationResultStatus.MEMOUT,
    "unsupported": PlanGenerationResultStatus.UNSUPPORTED_PROBLEM,
    "internal-error": PlanGenerationResultStatus.INTERNAL_ERROR,
}


class PddlRefineEngine(Engine, OneshotPlannerMixin, PlanValidatorMixin):
    """``OneshotPlanner(name="pddl-refine")`` and ``PlanValidator(name="pddl-refine")``.

    Parameters (``params=`` of UP's operation modes): ``search``,
    ``heuristic``, ``helpful``, ``weight``, ``memory_limit`` as
    ``pddl_refine.plan`` takes them."""

    def __init__(self, **options):
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        PlanValidatorMixin.__init__(self)
        unknown = set(options) - {"search", "heuristic", "helpful", "weight", "memory_limit"}
        if unknown:
            raise up.exceptions.UPUsageError(
                f"pddl-refine takes no parameter {', '.join(sorted(unknown))}"
            )
        self._options = options

    @property
    def name(self) -> str:
        return NAME

    @staticmethod
    def supported_kind() -> ProblemKind:
        return SUPPORTED_KIND.clone()

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= SUPPORTED_KIND

    @staticmethod
    def supports_plan(plan_kind: "up.plans.PlanKind") -> bool:
        return plan_kind in (
            up.plans.PlanKind.SEQUENTIAL_PLAN,
            up.plans.PlanKind.TIME_TRIGGERED_PLAN,
        )

    @staticmethod
    def get_credits(**kwargs) -> Optional[Credits]:
        return CREDITS

    def _pddl(self, problem: "up.model.AbstractProblem") -> Tuple[PDDLWriter, str, str]:
        assert isinstance(problem, up.model.Problem)
        # Boolean assignments from fluents become conditional effects, which
        # we plan with; requirements are written so the checker sees them.
        writer = PDDLWriter(problem, needs_requirements=True, rewrite_bool_assignments=True)
        return writer, writer.get_domain(), writer.get_problem()

    def _solve(
        self,
        problem: "up.model.AbstractProblem",
        heuristic: Optional[Callable[["up.model.state.State"], Optional[float]]] = None,
        timeout: Optional[float] = None,
        output_stream: Optional[Union[Tuple[IO[str], IO[str]], IO[str]]] = None,
    ) -> PlanGenerationResult:
        if heuristic is not None:
            self._warn("pddl-refine plans with its own heuristics; the custom heuristic is ignored")
        writer, domain, problem_text = self._pddl(problem)
        logs: List[LogMessage] = []
        try:
            result = pddl_refine.plan(domain, problem_text, timeout=timeout, **self._options)
        except pddl_refine.PddlError as error:
            # UP wrote PDDL our checker refuses: ours or the writer's fault,
            # never the problem's, and never a claim about its plans.
            logs.append(LogMessage(LogLevel.ERROR, str(error)))
            return PlanGenerationResult(
                PlanGenerationResultStatus.INTERNAL_ERROR, None, self.name, log_messages=logs
            )
        logs.extend(LogMessage(LogLevel.WARNING, str(it)) for it in result.diagnostics)
        metrics = {
            key: str(value) for key, value in (result.statistics or {}).items()
        }
        metrics["engine_internal_time"] = str(result.json.get("time", ""))
        if not result:
            logs.append(LogMessage(LogLevel.INFO, f"{result.status}: {result.reason}"))
            return PlanGenerationResult(
                STATUSES.get(result.status, PlanGenerationResultStatus.INTERNAL_ERROR),
                None,
                self.name,
                metrics=metrics,
                log_messages=logs,
            )
        logs.extend(LogMessage(LogLevel.WARNING, it) for it in result.warnings)
        return PlanGenerationResult(
            PlanGenerationResultStatus.SOLVED_SATISFICING,
            _up_plan(problem, result, writer),
            self.name,
            metrics=metrics,
            log_messages=logs,
        )

    def _validate(
        self, problem: "up.model.AbstractProblem", plan: "up.plans.Plan"
    ) -> ValidationResult:
        writer, domain, problem_text = self._pddl(problem)
        try:
            verdict = pddl_refine.validate(
                domain, problem_text, writer.get_plan(plan), strict=True
            )
        except pddl_refine.PddlError as error:
            return ValidationResult(
                ValidationResultStatus.UNKNOWN,
                self.name,
                [LogMessage(LogLevel.ERROR, str(error))],
            )
        status = ValidationResultStatus.VALID if verdict.valid else ValidationResultStatus.INVALID
        return ValidationResult(
            status, self.name, [LogMessage(LogLevel.INFO, verdict.verdict)]
        )

    def _warn(self, text: str) -> None:
        import warnings

        warnings.warn(text, stacklevel=3)


def _up_plan(problem: "up.model.Problem", found: pddl_refine.Plan, writer: PDDLWriter) -> "up.plans.Plan":
    """The plan in UP's objects, through the writer's renaming. A sequential
    plan is built directly (UP's PDDL reader builds its whole grammar on
    every construction, most of a tiny call's time); a temporal one, which
    only a forced run outside our kind gives, goes through the reader."""
    if any(it.time is not None for it in found.actions):
        reader = PDDLReader(problem.environment)
        return reader.parse_plan_string(problem, found.to_ipc(), writer.get_item_named)
    objects = problem.environment.expression_manager.ObjectExp
    steps = [
        up.plans.ActionInstance(
            writer.get_item_named(step.name),
            tuple(objects(writer.get_item_named(arg)) for arg in step.arguments),
        )
        for step in found.actions
    ]
    return up.plans.SequentialPlan(steps, problem.environment)
