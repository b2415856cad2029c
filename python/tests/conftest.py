from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

COUNTER_DOMAIN = """(define (domain counter) (:requirements :numeric-fluents)
  (:functions (x))
  (:action inc :parameters () :effect (increase (x) 1)))
"""


def counter_problem(goal: str) -> str:
    return f"(define (problem p) (:domain counter) (:init (= (x) 0)) (:goal {goal}))\n"


@pytest.fixture
def corpus() -> Path:
    return REPO / "corpus"
