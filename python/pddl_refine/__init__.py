"""PDDL parsing and checking, numeric planning, plan validation and ADKRA
refinement, in process (the Rust crates of pddl-refine behind a CPython
extension; no subprocess).

Every result mirrors the JSON the ``pddl-refine`` binary prints for the same
request (``plan --format json``, ``validate --format json``, ``check --format
json``, ``refine --json``); the raw object is kept as ``.json`` on each result.

Domain, problem and plan arguments are PDDL text (``str`` or ``bytes``) or a
path (``pathlib.Path`` or any ``os.PathLike``); a ``str`` is always text, so a
file name must come as a ``Path``.

>>> import pddl_refine
>>> result = pddl_refine.plan(DOMAIN_TEXT, PROBLEM_TEXT, timeout=10)  # doctest: +SKIP
>>> for action in result.actions:  # doctest: +SKIP
...     print(action.name, *action.arguments)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _native

__all__ = [
    "Action",
    "Diagnostic",
    "ExperienceStore",
    "NoPlan",
    "Plan",
    "PddlError",
    "Refinement",
    "RefineError",
    "Verdict",
    "check",
    "parse",
    "plan",
    "refine",
    "validate",
]

Source = Union[str, bytes, "os.PathLike[str]"]


@dataclass(frozen=True)
class Diagnostic:
    """One diagnostic, as ``check --format json`` writes it: where the primary
    span starts and ends (1-based line and column, in characters)."""

    severity: str
    code: str
    message: str
    file: Optional[str] = None
    line: Optional[int] = None
    column: Optional[int] = None
    end_line: Optional[int] = None
    end_column: Optional[int] = None
    label: str = ""
    help: Optional[str] = None
    notes: Tuple[str, ...] = ()

    @staticmethod
    def from_json(value: Mapping[str, Any]) -> "Diagnostic":
        return Diagnostic(
            severity=value["severity"],
            code=value["code"],
            message=value["message"],
            file=value.get("file"),
            line=value.get("line"),
            column=value.get("column"),
            end_line=value.get("end_line"),
            end_column=value.get("end_column"),
            label=value.get("label") or "",
            help=value.get("help"),
            notes=tuple(value.get("notes") or ()),
        )

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def __str__(self) -> str:
        place = f"{self.file}:{self.line}:{self.column}: " if self.file else ""
        return f"{place}{self.severity}[{self.code}]: {self.message}"


class PddlError(Exception):
    """The input is wrong: the errors ``pddl-refine check`` reports (or a plan
    text that cannot be read). ``diagnostics`` lists them, errors and
    warnings, with file, line and column."""

    def __init__(self, message: str, diagnostics: Sequence[Diagnostic]):
        errors = [it for it in diagnostics if it.is_error]
        details = "\n".join(str(it) for it in errors)
        super().__init__(f"{message}\n{details}" if details else message)
        self.reason = message
        self.diagnostics: List[Diagnostic] = list(diagnostics)

    @property
    def errors(self) -> List[Diagnostic]:
        return [it for it in self.diagnostics if it.is_error]


class RefineError(Exception):
    """ADKRA could not run over this store (no executions, none that fit the
    domain, a failed action with no success to compare with, a bad
    configuration...)."""


@dataclass(frozen=True)
class Action:
    """One step of a plan: ``time`` and ``duration`` are set on the steps of a
    temporal plan (durative actions), ``None`` otherwise."""

    name: str
    arguments: Tuple[str, ...]
    time: Optional[float] = None
    duration: Optional[float] = None

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.arguments)) + ")"


@dataclass(frozen=True)
class Plan:
    """A plan the planner found and its own independent validator accepted
    (``warnings`` says when the validator could not judge it)."""

    actions: Tuple[Action, ...]
    cost: float
    warnings: Tuple[str, ...] = ()
    diagnostics: Tuple[Diagnostic, ...] = ()
    statistics: Mapping[str, Any] = field(default_factory=dict)
    json: Mapping[str, Any] = field(default_factory=dict, repr=False)

    status = "solved"

    def __bool__(self) -> bool:
        return True

    def __len__(self) -> int:
        return len(self.actions)

    def to_ipc(self) -> str:
        """One ``(action args)`` per line as VAL reads it; a temporal plan as
        ``t: (action args) [d]``."""
        lines = []
        for action in self.actions:
            if action.time is not None and action.duration is not None:
                lines.append(f"{action.time:.3f}: {action} [{action.duration:.3f}]")
            else:
                lines.append(str(action))
        return "".join(line + "\n" for line in lines)

    def to_json(self) -> str:
        """The plan as ``plan --format json`` writes it (``validate`` reads it)."""
        steps = []
        for action in self.actions:
            step: Dict[str, Any] = {"action": action.name, "args": list(action.arguments)}
            if action.time is not None:
                step["time"] = action.time
            if action.duration is not None:
                step["duration"] = action.duration
            steps.append(step)
        return json.dumps({"status": "solved", "cost": self.cost, "steps": steps})


@dataclass(frozen=True)
class NoPlan:
    """No plan: ``status`` is ``unsolvable`` (proved: the search space was
    exhausted), ``timeout``, ``memory-limit``, ``unsupported`` (a construct
    the planner cannot plan with) or ``internal-error`` (the plan found failed
    our own validation: a planner bug, the plan is withheld)."""

    status: str
    reason: str
    diagnostics: Tuple[Diagnostic, ...] = ()
    statistics: Mapping[str, Any] = field(default_factory=dict)
    json: Mapping[str, Any] = field(default_factory=dict, repr=False)

    actions: Tuple[Action, ...] = ()

    def __bool__(self) -> bool:
        return False


@dataclass(frozen=True)
class Verdict:
    """What ``validate --format json`` says: ``valid``, the verdict line (the
    first failing step and condition, or ``valid, cost N``), the cost, the
    rules that judged and updates of unset fluents VAL's reading allowed."""

    valid: bool
    verdict: str
    cost: Optional[float]
    judged_by: str
    lenient_starts: Tuple[str, ...] = ()
    note: Optional[str] = None
    diagnostics: Tuple[Diagnostic, ...] = ()
    json: Mapping[str, Any] = field(default_factory=dict, repr=False)

    def __bool__(self) -> bool:
        return self.valid


@dataclass(frozen=True)
class Refinement:
    """ADKRA's refinement over a store: the refined texts (span-preserving
    rewrites of the inputs: only edited bytes change), the changes, and the
    report's events, as ``refine --json`` gives them."""

    domain: str
    problem: str
    changes: Tuple[Mapping[str, Any], ...]
    events: Tuple[Mapping[str, Any], ...]
    kb_version: Optional[int]
    skipped: Tuple[Mapping[str, Any], ...] = ()
    json: Mapping[str, Any] = field(default_factory=dict, repr=False)

    def write(self, domain: "os.PathLike[str]", problem: "os.PathLike[str]") -> None:
        """Writes both refined files, each atomically (a temporary file beside
        it, synced, then renamed over it)."""
        _write_atomic(Path(domain), self.domain)
        _write_atomic(Path(problem), self.problem)


def _write_atomic(path: Path, text: str) -> None:
    # Through a symlink to its target, as the binary writes: the link stays.
    path = Path(os.path.realpath(path))
    temporary = path.with_name(f".{path.name}.pddl-refine-{os.getpid()}.tmp")
    try:
        with open(temporary, "w", encoding="utf-8") as out:
            out.write(text)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)
    finally:
        if temporary.exists():
            temporary.unlink()


def _source(value: Source, default_name: str) -> Tuple[str, bytes]:
    if isinstance(value, os.PathLike):
        path = Path(value)
        return (str(path), path.read_bytes())
    if isinstance(value, str):
        return (default_name, value.encode("utf-8"))
    if isinstance(value, (bytes, bytearray)):
        return (default_name, bytes(value))
    raise TypeError(
        f"expected PDDL text (str or bytes) or a pathlib.Path, found {type(value).__name__}"
    )


def _diagnostics(answer: Mapping[str, Any]) -> Tuple[Diagnostic, ...]:
    return tuple(Diagnostic.from_json(it) for it in answer.get("diagnostics") or ())


def _raise_on_input_error(answer: Mapping[str, Any]) -> None:
    if answer.get("status") == "input-error":
        raise PddlError(answer.get("reason", "the input has errors"), _diagnostics(answer))


def parse(text: Source, name: str = "<text>") -> List[Diagnostic]:
    """Parse diagnostics of one file, domain or problem (read from the text)."""
    name, data = _source(text, name)
    return [Diagnostic.from_json(it) for it in json.loads(_native.parse(name, data))]


def check(domain: Source, problem: Optional[Source] = None) -> List[Diagnostic]:
    """Parse and check diagnostics of a domain and optionally a problem:
    exactly what ``pddl-refine check`` reports."""
    pair = _source(problem, "<problem>") if problem is not None else None
    answer = _native.check(_source(domain, "<domain>"), pair)
    return [Diagnostic.from_json(it) for it in json.loads(answer)]


def _float_or_none(value: Optional[float]) -> Optional[float]:
    return None if value is None else float(value)


def _plan_from_json(answer: Mapping[str, Any]) -> Union[Plan, NoPlan]:
    statistics = answer.get("statistics") or {}
    if answer["status"] != "solved":
        return NoPlan(
            status=answer["status"],
            reason=answer.get("reason", ""),
            diagnostics=_diagnostics(answer),
            statistics=statistics,
            json=answer,
        )
    actions = tuple(
        Action(
            name=step["action"],
            arguments=tuple(step.get("args") or ()),
            time=_float_or_none(step.get("time")),
            duration=_float_or_none(step.get("duration")),
        )
        for step in answer["steps"]
    )
    return Plan(
        actions=actions,
        cost=answer["cost"],
        warnings=tuple(answer.get("warnings") or ()),
        diagnostics=_diagnostics(answer),
        statistics=statistics,
        json=answer,
    )


def plan(
    domain: Source,
    problem: Source,
    timeout: Optional[float] = None,
    search: Optional[str] = None,
    heuristic: Optional[str] = None,
    *,
    helpful: Optional[str] = None,
    weight: Optional[float] = None,
    tie_breaking: Optional[str] = None,
    memory_limit: Optional[float] = None,
    epsilon: float = 0.001,
) -> Union[Plan, NoPlan]:
    """Plans as ``pddl-refine plan`` does: ``search`` is ``auto`` (the default
    portfolio), ``gbfs``, ``lazy-gbfs``, ``wastar`` or ``astar``; ``heuristic``
    ``blind``, ``hmax``, ``hadd``, ``hmrp`` or ``hlp`` (alone it means one
    greedy search with it); ``timeout`` in seconds bounds grounding and
    search; ``memory_limit`` in megabytes bounds the search's own data.

    The GIL is released while planning, and Ctrl-C (any signal handler that
    raises) stops the search and raises here. Raises ``PddlError`` when the
    checker finds errors in the input, ``ValueError`` for options the CLI
    would refuse.
    """
    answer = json.loads(
        _native.plan(
            _source(domain, "<domain>"),
            _source(problem, "<problem>"),
            search=search,
            heuristic=heuristic,
            helpful=helpful,
            weight=weight,
            tie_breaking=tie_breaking,
            timeout=timeout,
            memory_limit=memory_limit,
            epsilon=epsilon,
        )
    )
    _raise_on_input_error(answer)
    return _plan_from_json(answer)


PlanSource = Union[Plan, Sequence[Action], str, bytes, "os.PathLike[str]"]


def _plan_text(value: PlanSource) -> Tuple[str, str]:
    if isinstance(value, Plan):
        return ("<plan>", value.to_json())
    if isinstance(value, os.PathLike):
        path = Path(value)
        return (str(path), path.read_text(encoding="utf-8"))
    if isinstance(value, bytes):
        return ("<plan>", value.decode("utf-8"))
    if isinstance(value, str):
        return ("<plan>", value)
    actions = list(value)
    return ("<plan>", Plan(actions=tuple(actions), cost=0).to_json())


def validate(
    domain: Source,
    problem: Source,
    plan: PlanSource,
    *,
    tolerance: Optional[float] = None,
    epsilon: float = 0.001,
    strict: bool = False,
) -> Verdict:
    """Replays a plan (a ``Plan``, a list of ``Action``s, or POPF, ENHSP, IPC,
    Metric-FF, LPG or JSON plan text) as ``pddl-refine validate``: exact
    comparisons unless ``tolerance`` asks for VAL's slack. Raises
    ``PddlError`` for errors in the domain or problem or an unreadable plan;
    an invalid plan is a ``Verdict`` with ``valid`` false."""
    answer = json.loads(
        _native.validate(
            _source(domain, "<domain>"),
            _source(problem, "<problem>"),
            _plan_text(plan),
            tolerance=tolerance,
            epsilon=epsilon,
            strict=strict,
        )
    )
    _raise_on_input_error(answer)
    return Verdict(
        valid=answer["valid"],
        verdict=answer["verdict"],
        cost=answer.get("cost"),
        judged_by=answer["judged_by"],
        lenient_starts=tuple(answer.get("lenient_starts") or ()),
        note=answer.get("note"),
        diagnostics=_diagnostics(answer),
        json=answer,
    )


Execution = Union[Mapping[str, Any], str]


class ExperienceStore:
    """ADKRA's SQLite experience store (created when the file does not
    exist): what a robot loop records after every action, the store
    ``pddl-refine experience`` and ``refine --experience`` read."""

    def __init__(self, path: "Union[str, os.PathLike[str]]"):
        self._native = _native.ExperienceStore(Path(path))

    @property
    def path(self) -> Path:
        return Path(self._native.path)

    def record(self, execution: Execution) -> int:
        """Stores one execution, a JSON Lines record of ``experience import``
        (``{"action": "grip", "args": ["nao"], "outcome": "succeeded",
        "observed": {"(dist nao)": 0.3}}``) as a dict or JSON text; returns
        its id. A malformed record raises ``ValueError``."""
        line = execution if isinstance(execution, str) else json.dumps(execution)
        return self._native.record_json(line)

    def import_jsonl(self, text: str) -> int:
        """Imports JSON Lines in one transaction; returns how many were stored."""
        return self._native.import_jsonl(text)

    def executions(self) -> List[Dict[str, Any]]:
        """Every stored execution, in id order, as ``experience export`` writes it."""
        return [json.loads(line) for line in self._native.export_jsonl().splitlines() if line]


def refine(
    domain: Source,
    problem: Source,
    store: "Union[ExperienceStore, str, os.PathLike[str]]",
    *,
    detector: Optional[str] = None,
    learner: Optional[str] = None,
    config: Optional[Union[str, Mapping[str, Any]]] = None,
) -> Refinement:
    """ADKRA over the stored experience, in stored order, as ``pddl-refine
    refine --json``: ``detector`` ``paper``, ``density`` or ``collective``;
    ``learner`` ``paper``, ``safe``, ``version-space`` or ``estimate``;
    ``config`` the JSON (or a dict) ``refine --config`` reads.

    A dry run: the store is left as it was (the CLI's ``refine`` records the
    KB versions it makes together with the files it writes); write the
    texts with ``Refinement.write``. Raises ``PddlError`` for errors in the
    input, ``RefineError`` when ADKRA cannot run over the store."""
    if isinstance(store, ExperienceStore):
        path = store.path
    else:
        path = Path(store)
        if not path.exists():
            raise RefineError(f"{path}: no experience store there")
    if config is not None and not isinstance(config, str):
        config = json.dumps(config)
    answer = json.loads(
        _native.refine(
            _source(domain, "<domain>"),
            _source(problem, "<problem>"),
            path,
            detector=detector,
            learner=learner,
            config=config,
        )
    )
    _raise_on_input_error(answer)
    if answer["status"] == "error":
        raise RefineError(answer["reason"])
    return Refinement(
        domain=answer["domain"],
        problem=answer["problem"],
        changes=tuple(answer["changes"]),
        events=tuple(answer["events"]),
        kb_version=answer.get("kb_version"),
        skipped=tuple(answer.get("skipped") or ()),
        json=answer,
    )
