"""The module's answers are the binary's JSON: the same members with the same
values, for the same files (the binary `cargo test` builds, or
``PDDL_REFINE_BIN``)."""

import json
import os
import shutil
import sqlite3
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
    # The file names in diagnostics are the paths each was given; `judged`
    # is the module's own member.
    assert {key: ours[key] for key in theirs} == theirs
    assert set(ours) - set(theirs) == {"judged"} and ours["judged"]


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
    ours = pddl_refine.refine(domain, problem, store, dry_run=True)
    subprocess.run([str(BINARY), "experience", "import", str(tmp_path / "cli.db"), str(jsonl)], check=True, capture_output=True)
    theirs = cli("refine", str(domain), str(problem), "--experience", str(tmp_path / "cli.db"), "--json")
    for key in ("events", "changes", "kb_version", "skipped"):
        assert ours.json[key] == theirs[key], key
    assert ours.problem == (tmp_path / "distance.refined.pddl").read_text()
    assert ours.domain == (tmp_path / "domain.refined.pddl").read_text()


# Every table of a store, sorted (some have no rowid), but for the times a row was
# written (`kb_versions.created`), which two runs never share.
STORE_TABLES = {
    "executions": "*", "observations": "*", "kb_bounds": "*", "refinements": "*",
    "relationships": "*", "pending_renames": "*", "deleted_executions": "*",
    "kb_versions": "id, parent, reverts_to, note, status, part_of",
}


# Random per stored execution (a retried write is matched by it), so two
# imports of one file differ there and nowhere else.
UNCOMPARED_COLUMNS = {"idempotency_key"}


def store_contents(path: Path) -> dict:
    with sqlite3.connect(path) as connection:
        def select(table: str, columns: str) -> str:
            if columns == "*":
                names = [row[1] for row in connection.execute(f"PRAGMA table_info({table})")]
                columns = ", ".join(name for name in names if name not in UNCOMPARED_COLUMNS)
            return f"SELECT {columns} FROM {table}"

        return {
            table: sorted(connection.execute(select(table, columns)).fetchall(), key=repr)
            for table, columns in STORE_TABLES.items()
        }


# Two splits of the distance fault's executions, so the second call goes
# on from two different stored histories (under the paper learner the
# first call's refinements end rejected after 10 and temporary after 12).
@pytest.mark.parametrize("split", [10, 12])
@pytest.mark.parametrize("in_place", [True, False], ids=["in-place", "beside"])
def test_successive_refines_store_what_the_clis_store(corpus, tmp_path, split, in_place):
    """Two refines from Python and from the binary, each over its own copy of
    one store, with more experience recorded in between: after each, the
    same JSON, the same files and the same store rows."""
    lines = (REPO / "crates" / "adkra" / "tests" / "data" / "distance.jsonl").read_text().splitlines(keepends=True)
    first, second = "".join(lines[:split]), "".join(lines[split:])
    folders = {side: tmp_path / side for side in ("ours", "cli")}
    for folder in folders.values():
        folder.mkdir()
        shutil.copy(corpus / "nao-kitchen" / "domain.pddl", folder / "domain.pddl")
        shutil.copy(corpus / "nao-kitchen" / "faults" / "distance.pddl", folder / "distance.pddl")
        (folder / "first.jsonl").write_text(first)
        (folder / "second.jsonl").write_text(second)
    store = pddl_refine.ExperienceStore(folders["ours"] / "exp.db")
    store.import_jsonl(first)
    subprocess.run([str(BINARY), "experience", "import", str(folders["cli"] / "exp.db"), str(folders["cli"] / "first.jsonl")], check=True, capture_output=True)
    history = []
    for step in ("first", "second"):
        if step == "second":
            store.import_jsonl(second)
            subprocess.run([str(BINARY), "experience", "import", str(folders["cli"] / "exp.db"), str(folders["cli"] / "second.jsonl")], check=True, capture_output=True)
        ours = pddl_refine.refine(folders["ours"] / "domain.pddl", folders["ours"] / "distance.pddl", store, in_place=in_place)
        cli_folder = folders["cli"]
        flags = ["--in-place"] if in_place else []
        theirs = cli("refine", str(cli_folder / "domain.pddl"), str(cli_folder / "distance.pddl"), "--experience", str(cli_folder / "exp.db"), *flags, "--json")
        # The paths written are each side's own folder.
        theirs = json.loads(json.dumps(theirs).replace(str(folders["cli"]), str(folders["ours"])))
        assert {key: ours.json[key] for key in theirs} == theirs, step
        written = ("domain.pddl", "distance.pddl") if in_place else ("domain.refined.pddl", "distance.refined.pddl")
        for name in written:
            assert (folders["ours"] / name).read_text() == (folders["cli"] / name).read_text(), (step, name)
        contents = store_contents(folders["ours"] / "exp.db")
        assert contents == store_contents(folders["cli"] / "exp.db"), step
        history.append(contents)
    # The second call went on from what the first stored: the first's
    # versions are all still there (their statuses may change), none copied,
    # and the second's new experience changed the store.
    def lineage(contents):
        return [(row[0], row[1], row[3]) for row in contents["kb_versions"]]

    assert lineage(history[0]) and lineage(history[1])[: len(lineage(history[0]))] == lineage(history[0])
    # Beside, the second call replays from the same inputs and follows the
    # first's rows; in place, its inputs are the first's output: new ones.
    n_inputs = sum(1 for row in history[1]["kb_versions"] if row[3].startswith("input knowledge"))
    assert n_inputs == (2 if in_place else 1)
    assert history[1] != history[0]
