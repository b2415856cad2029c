"""The module's answers are the binary's JSON: the same members with the same
values, for the same files (the binary `cargo test` builds, or
``PDDL_REFINE_BIN``)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

import pddl_refine
from conftest import REPO

BINARY = Path(os.environ.get("PDDL_REFINE_BIN", REPO / "target" / "debug" / "pddl-refine"))

pytestmark = pytest.mark.skipif(not BINARY.exists(), reason=f"no binary at {BINARY}")


def cli(*args: str) -> dict:
    done = subprocess.run([str(BINARY), *args], capture_output=True, text=True)
    return json.loads(done.stdout)


@pytest.mark.parametrize("folder,problem", [
    ("nao-kitchen", "p01.pddl"), ("couriers", "p01.pddl"), ("costs", "p02.pddl"), ("cond-quant", "p01.pddl"),
])
def test_plan_and_validate_answer_as_the_cli(corpus, tmp_path, folder, problem):
    domain, problem = corpus / folder / "domain.pddl", corpus / folder / problem
    ours = pddl_refine.plan(domain, problem, timeout=30).json
    theirs = cli("plan", str(domain), str(problem), "--format", "json", "--timeout", "30")
    assert {key: ours[key] for key in theirs} == theirs
    plan_file = tmp_path / "plan.json"
    plan_file.write_text(json.dumps(theirs))
    ours = pddl_refine.validate(domain, problem, plan_file).json
    theirs = cli("validate", str(domain), str(problem), str(plan_file), "--format", "json")
    # The file names in diagnostics are the paths each was given.
    assert ours == theirs


def test_check_diagnostics_are_the_clis(tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text("(define (domain d)\n  (:predicates (p ?x)\n  (:action a :parameters () :effect (q)))\n")
    ours = [it for it in pddl_refine.check(domain)]
    theirs = cli("check", str(domain), "--format", "json")
    assert theirs["diagnostics"], theirs
    assert [it.__dict__ | {"notes": list(it.notes)} for it in ours] == theirs["diagnostics"]


def test_refine_reports_as_the_clis(corpus, tmp_path):
    jsonl = REPO / "crates" / "adkra" / "tests" / "data" / "distance.jsonl"
    domain = tmp_path / "domain.pddl"
    problem = tmp_path / "distance.pddl"
    domain.write_bytes((corpus / "nao-kitchen" / "domain.pddl").read_bytes())
    problem.write_bytes((corpus / "nao-kitchen" / "faults" / "distance.pddl").read_bytes())
    store = pddl_refine.ExperienceStore(tmp_path / "ours.db")
    assert store.import_jsonl(jsonl.read_text()) == 60
    ours = pddl_refine.refine(domain, problem, store)
    subprocess.run([str(BINARY), "experience", "import", str(tmp_path / "cli.db"), str(jsonl)], check=True, capture_output=True)
    theirs = cli("refine", str(domain), str(problem), "--experience", str(tmp_path / "cli.db"), "--json")
    for key in ("events", "changes", "kb_version", "skipped"):
        assert ours.json[key] == theirs[key], key
    assert ours.problem == (tmp_path / "distance.refined.pddl").read_text()
    assert ours.domain == (tmp_path / "domain.refined.pddl").read_text()
