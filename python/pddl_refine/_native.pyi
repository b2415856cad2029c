"""The compiled core; use the ``pddl_refine`` package's typed wrappers. Every
function answers with the JSON text the ``pddl-refine`` binary prints."""

from os import PathLike
from typing import Optional, Tuple

Source = Tuple[str, bytes]

def parse(name: str, text: bytes) -> str: ...
def check(domain: Source, problem: Optional[Source] = None) -> str: ...
def plan(
    domain: Source,
    problem: Source,
    *,
    search: Optional[str] = None,
    heuristic: Optional[str] = None,
    helpful: Optional[str] = None,
    weight: Optional[float] = None,
    tie_breaking: Optional[str] = None,
    timeout: Optional[float] = None,
    memory_limit: Optional[float] = None,
    epsilon: float = 0.001,
) -> str: ...
def validate(
    domain: Source,
    problem: Source,
    plan: Tuple[str, str],
    *,
    tolerance: Optional[float] = None,
    epsilon: float = 0.001,
    strict: bool = False,
) -> str: ...
def refine(
    domain: Source,
    problem: Source,
    store: "PathLike[str]",
    *,
    detector: Optional[str] = None,
    learner: Optional[str] = None,
    config: Optional[str] = None,
) -> str: ...

class ExperienceStore:
    def __init__(self, path: "PathLike[str]") -> None: ...
    @property
    def path(self) -> "PathLike[str]": ...
    def record_json(self, line: str) -> int: ...
    def export_jsonl(self) -> str: ...
    def import_jsonl(self, text: str) -> int: ...
