"""The module's API: what each call answers, in the CLI's shapes."""

import json
import sqlite3
import os
import signal
import threading
from pathlib import Path

import pytest

import pddl_refine
from conftest import COUNTER_DOMAIN, counter_problem

# A task no search finishes soon: blind A* over a counter that must reach a
# billion, one state per value.
ENDLESS = counter_problem("(>= (x) 1000000000)")


def test_plan_from_text_has_the_steps_and_cost():
    result = pddl_refine.plan(COUNTER_DOMAIN, counter_problem("(>= (x) 3)"))
    assert isinstance(result, pddl_refine.Plan)
    assert [str(it) for it in result.actions] == ["(inc)"] * 3
    assert result.cost == 3
    assert result.json["status"] == "solved"
    assert result.statistics["ground_actions"] == 1


def test_plan_from_paths_names_the_objects(corpus):
    domain = corpus / "nao-kitchen" / "domain.pddl"
    result = pddl_refine.plan(domain, corpus / "nao-kitchen" / "p01.pddl", timeout=30)
    assert result, result
    assert [it.name for it in result.actions] == ["goto", "grip"]
    assert result.actions[0].arguments == ("nao", "wp0", "wp2")
    assert all(it.time is None and it.duration is None for it in result.actions)


def test_temporal_plan_has_times_and_durations(corpus):
    domain, problem = corpus / "couriers" / "domain.pddl", corpus / "couriers" / "p01.pddl"
    result = pddl_refine.plan(domain, problem, timeout=30)
    assert result, result
    times = [it.time for it in result.actions]
    assert all(isinstance(it, float) for it in times)
    assert times == sorted(times)
    assert all(it.duration and it.duration > 0 for it in result.actions)
    assert pddl_refine.validate(domain, problem, result).valid


def test_unsolvable_is_a_no_plan_with_its_reason():
    result = pddl_refine.plan(COUNTER_DOMAIN, counter_problem("(< (x) 0)"))
    assert isinstance(result, pddl_refine.NoPlan)
    assert not result
    assert (result.status, result.reason) == ("unsolvable", "proved unsolvable")


def test_timeout_stops_the_search():
    result = pddl_refine.plan(COUNTER_DOMAIN, ENDLESS, timeout=0.5, search="astar", heuristic="blind")
    assert isinstance(result, pddl_refine.NoPlan)
    assert result.status == "timeout"


def test_ctrl_c_cancels_the_search_and_raises():
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            pddl_refine.plan(COUNTER_DOMAIN, ENDLESS, search="astar", heuristic="blind")
    finally:
        timer.cancel()


def test_the_gil_is_released_while_planning():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.01)

    thread = threading.Thread(target=tick)
    thread.start()
    try:
        before = len(ticks)
        pddl_refine.plan(COUNTER_DOMAIN, ENDLESS, timeout=1, search="astar", heuristic="blind")
        during = len(ticks) - before
    finally:
        stop.set()
        thread.join()
    # Holding the GIL for the whole second would leave the thread at most
    # the one tick it took before the call.
    assert during > 10


def test_input_errors_raise_with_located_diagnostics():
    problem = counter_problem("(>= (y) 3)")
    with pytest.raises(pddl_refine.PddlError) as raised:
        pddl_refine.plan(COUNTER_DOMAIN, problem)
    errors = raised.value.errors
    assert errors, raised.value.diagnostics
    error = errors[0]
    assert error.file == "<problem>"
    assert error.line == 1
    # The name itself, 1-based.
    assert error.column == problem.index("(y)") + 2
    assert "y" in error.message
    assert "<problem>:1:" in str(raised.value)


def test_errors_in_a_file_carry_its_path(tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text(COUNTER_DOMAIN.replace("(increase (x) 1)", "(increase (x) 1"))
    with pytest.raises(pddl_refine.PddlError) as raised:
        pddl_refine.plan(domain, counter_problem("(>= (x) 3)"))
    assert {it.file for it in raised.value.errors} == {str(domain)}


def test_parse_reports_syntax_errors_with_places():
    diagnostics = pddl_refine.parse("(define (domain d)\n  (:predicates (p)\n")
    assert diagnostics and all(it.is_error for it in diagnostics)
    assert {it.code for it in diagnostics} == {"unclosed-list"}
    assert (diagnostics[-1].line, diagnostics[-1].column) == (2, 3)
    assert pddl_refine.parse(COUNTER_DOMAIN) == []


def test_check_finds_what_parse_does_not():
    problem = counter_problem("(>= (y) 3)")
    assert not any(it.is_error for it in pddl_refine.parse(problem))
    codes = [it.code for it in pddl_refine.check(COUNTER_DOMAIN, problem) if it.is_error]
    assert codes, "an undeclared function in the goal is an error"


def test_options_the_cli_refuses_are_value_errors():
    problem = counter_problem("(>= (x) 3)")
    with pytest.raises(ValueError, match="weight"):
        pddl_refine.plan(COUNTER_DOMAIN, problem, search="astar", weight=2)
    with pytest.raises(ValueError, match="unknown heuristic"):
        pddl_refine.plan(COUNTER_DOMAIN, problem, heuristic="ff")
    with pytest.raises(ValueError, match="timeout"):
        pddl_refine.plan(COUNTER_DOMAIN, problem, timeout=-1)
    with pytest.raises(TypeError):
        pddl_refine.plan(COUNTER_DOMAIN, 42)


@pytest.mark.parametrize("search,heuristic", [
    ("gbfs", "hadd"), ("lazy-gbfs", "hmrp"), ("wastar", "hmax"), ("astar", "hmax"), ("astar", "blind"),
])
def test_every_engine_plans_the_counter(search, heuristic):
    result = pddl_refine.plan(COUNTER_DOMAIN, counter_problem("(>= (x) 4)"), search=search, heuristic=heuristic)
    assert result and len(result) == 4


def test_validate_judges_plans_in_any_format():
    problem = counter_problem("(>= (x) 2)")
    assert pddl_refine.validate(COUNTER_DOMAIN, problem, "(inc)\n(inc)\n").valid
    short = pddl_refine.validate(COUNTER_DOMAIN, problem, "0.000: (inc)  [0.001]\n")
    assert not short.valid
    assert "goal does not hold" in short.verdict
    assert short.judged_by == "exact comparisons"
    actions = [pddl_refine.Action("inc", ())] * 2
    verdict = pddl_refine.validate(COUNTER_DOMAIN, problem, actions, tolerance=1e-4)
    assert verdict.valid and verdict.cost == 2
    assert verdict.judged_by == "VAL's tolerance 0.0001"


def test_an_unreadable_plan_raises_with_its_line():
    with pytest.raises(pddl_refine.PddlError) as raised:
        pddl_refine.validate(COUNTER_DOMAIN, counter_problem("(>= (x) 2)"), "(inc)\n(inc\n")
    error = raised.value.errors[-1]
    assert (error.code, error.file, error.line) == ("plan-syntax", "<plan>", 2)


def test_the_json_shapes_are_the_clis():
    solved = pddl_refine.plan(COUNTER_DOMAIN, counter_problem("(>= (x) 1)")).json
    assert {"status", "cost", "steps"} <= set(solved)
    assert solved["steps"] == [{"action": "inc", "args": []}]
    verdict = pddl_refine.validate(COUNTER_DOMAIN, counter_problem("(>= (x) 1)"), "(inc)").json
    assert set(verdict) == {"valid", "verdict", "cost", "judged_by", "lenient_starts", "note", "diagnostics", "judged"}
    [diagnostic] = [it for it in pddl_refine.parse("(define (domain d) (:predicates (p))") if it.is_error]
    assert diagnostic.end_line is not None and diagnostic.label


# ADKRA: one action gated by a bound, successes at 1 and 4, a failure at 7
# with the bound at 9 (the crate's own example): the paper's learner moves
# the bound to 6.
GATED_DOMAIN = """(define (domain d) (:functions (x) (b))
  (:action act :parameters () :precondition (< (x) (b)) :effect (and)))"""
GATED_PROBLEM = "(define (problem p) (:domain d) (:init (= (x) 0) (= (b) 9)) (:goal (and)))"


def record_gated(store):
    ids = [
        store.record({"action": "act", "args": [], "outcome": outcome, "observed": {"(x)": value}})
        for value, outcome in [(1, "succeeded"), (4, "succeeded"), (7, "failed")]
    ]
    return ids


def test_store_records_and_reads_back(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    assert record_gated(store) == [1, 2, 3]
    executions = store.executions()
    assert [it["outcome"] for it in executions] == ["succeeded", "succeeded", "failed"]
    assert executions[2]["observed"] == {"(x)": 7.0}
    again = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    assert len(again.executions()) == 3


def test_store_refuses_a_bad_record(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    with pytest.raises(ValueError):
        store.record({"action": "act", "outcome": "maybe"})
    with pytest.raises(ValueError):
        store.record("{not json")
    assert store.executions() == []


def test_a_dry_run_moves_the_bound_and_leaves_the_store_as_it_was(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    record_gated(store)
    config = {"observed": ["x"]}
    refined = pddl_refine.refine(GATED_DOMAIN, GATED_PROBLEM, store, learner="paper", config=config, dry_run=True)
    assert "(= (b) 6)" in refined.problem
    assert refined.domain == GATED_DOMAIN
    [change] = refined.changes
    assert (change["kind"], change["old"], change["new"]) == ("bound", 9, 6)
    assert any("refinement" in json.dumps(it) for it in refined.events)
    # A dry run: the same store refines the same way again.
    again = pddl_refine.refine(
        GATED_DOMAIN, GATED_PROBLEM, tmp_path / "exp.db", learner="paper", config=config, dry_run=True
    )
    assert again.problem == refined.problem and again.kb_version == refined.kb_version
    assert refined.domain_path is None and refined.json["problem"] is None
    assert store_rows(tmp_path / "exp.db", "kb_versions") == []
    refined.write(tmp_path / "d.pddl", tmp_path / "p.pddl")
    assert (tmp_path / "p.pddl").read_text() == refined.problem
    assert sorted(it.name for it in tmp_path.iterdir() if it.name.endswith(".tmp")) == []


def test_refine_without_experience_says_why(tmp_path):
    empty = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    with pytest.raises(pddl_refine.RefineError, match="no executions"):
        pddl_refine.refine(GATED_DOMAIN, GATED_PROBLEM, empty, dry_run=True)
    with pytest.raises(pddl_refine.RefineError, match="no experience store"):
        pddl_refine.refine(GATED_DOMAIN, GATED_PROBLEM, tmp_path / "missing.db", dry_run=True)
    with pytest.raises(pddl_refine.RefineError, match="unknown learner"):
        record_gated(empty)
        pddl_refine.refine(GATED_DOMAIN, GATED_PROBLEM, empty, learner="magic", dry_run=True)


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        pddl_refine.plan(tmp_path / "absent.pddl", counter_problem("(>= (x) 1)"))


def test_bytes_that_are_not_utf8_are_a_located_error():
    problem = counter_problem("(>= (x) 1)").encode().replace(b"(problem p)", b"(problem \xff)")
    with pytest.raises(pddl_refine.PddlError) as raised:
        pddl_refine.plan(COUNTER_DOMAIN, problem)
    [error] = [it for it in raised.value.errors if it.code == "invalid-utf8"]
    assert (error.file, error.line, error.column) == ("<problem>", 1, problem.index(b"\xff") + 1)


def test_refined_files_are_written_through_symlinks(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    record_gated(store)
    refined = pddl_refine.refine(GATED_DOMAIN, GATED_PROBLEM, store, config={"observed": ["x"]}, dry_run=True)
    target = tmp_path / "kept.pddl"
    target.write_text("old")
    link = tmp_path / "link.pddl"
    link.symlink_to(target)
    refined.write(tmp_path / "d.pddl", link)
    assert link.is_symlink() and target.read_text() == refined.problem


def store_rows(path, table):
    """A table of a store as tuples, in rowid order (read with Python's own
    sqlite3, not through the module)."""
    with sqlite3.connect(path) as connection:
        return connection.execute(f"SELECT * FROM {table} ORDER BY rowid").fetchall()


def gated_files(folder):
    folder.mkdir(exist_ok=True)
    domain, problem = folder / "domain.pddl", folder / "p.pddl"
    domain.write_text(GATED_DOMAIN)
    problem.write_text(GATED_PROBLEM)
    return domain, problem


def test_refine_stores_the_kb_version_with_the_files_it_writes(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    record_gated(store)
    domain, problem = gated_files(tmp_path / "kb")
    refined = pddl_refine.refine(domain, problem, store, learner="paper", config={"observed": ["x"]})
    assert refined.problem_path == tmp_path / "kb" / "p.refined.pddl"
    assert refined.problem_path.read_text() == refined.problem and "(= (b) 6)" in refined.problem
    assert refined.domain_path.read_text() == GATED_DOMAIN
    # The input files are untouched; the store holds the refinement.
    assert problem.read_text() == GATED_PROBLEM
    [row] = [it for it in store_rows(tmp_path / "exp.db", "refinements")]
    assert (row[4], row[5], row[6]) == ("(b)", 9.0, 6.0)
    assert refined.kb_version == max(it[0] for it in store_rows(tmp_path / "exp.db", "kb_versions"))
    assert store_rows(tmp_path / "exp.db", "pending_renames") == []
    assert "wrote " + str(refined.problem_path) in refined.report


def refinement_statuses(path):
    return [it[0] for it in sqlite3.connect(path).execute("SELECT status FROM refinements ORDER BY id")]


def test_the_next_refine_judges_what_the_last_one_learned(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    record_gated(store)
    domain, problem = gated_files(tmp_path / "kb")
    config = {"observed": ["x"]}
    first = pddl_refine.refine(domain, problem, store, learner="paper", config=config)
    assert "(= (b) 6)" in first.problem
    assert refinement_statuses(tmp_path / "exp.db") == ["temporary"]
    # A success under the new bound confirms it (Algorithm 4) on the next call.
    store.record({"action": "act", "args": [], "outcome": "succeeded", "observed": {"(x)": 5}})
    second = pddl_refine.refine(domain, problem, store, learner="paper", config=config)
    [confirmed] = [it for it in second.events if it.get("status") == "confirmed"]
    assert "confirmed by the success of execution 4" in confirmed["reason"]
    # The second call replays what the first stored and follows its rows:
    # the refinement is confirmed in its own row, not copied.
    assert refinement_statuses(tmp_path / "exp.db") == ["confirmed"]
    assert second.kb_version == first.kb_version


def test_refine_in_place_refines_its_own_output(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    record_gated(store)
    domain, problem = gated_files(tmp_path / "kb")
    config = {"observed": ["x"]}
    first = pddl_refine.refine(domain, problem, store, learner="paper", config=config, in_place=True)
    assert problem.read_text() == first.problem and "(= (b) 6)" in first.problem
    store.record({"action": "act", "args": [], "outcome": "succeeded", "observed": {"(x)": 5}})
    second = pddl_refine.refine(domain, problem, store, learner="paper", config=config, in_place=True)
    # The bound read from the file already excludes the failure: nothing new.
    assert second.problem == first.problem and second.changes == ()
    # FIXME: the stored refinement behind that bound is judged by no one.
    assert refinement_statuses(tmp_path / "exp.db") == ["temporary"]


def test_refine_writes_only_where_it_may(tmp_path):
    store = pddl_refine.ExperienceStore(tmp_path / "exp.db")
    record_gated(store)
    domain, problem = gated_files(tmp_path / "kb")
    with pytest.raises(ValueError, match="dry_run"):
        pddl_refine.refine(GATED_DOMAIN, GATED_PROBLEM, store)
    # The out_dir is the inputs' own folder: the outputs would be the inputs.
    with pytest.raises(ValueError, match="input"):
        pddl_refine.refine(domain, problem, store, out_dir=tmp_path / "kb")
    with pytest.raises(FileNotFoundError):
        pddl_refine.refine(domain, tmp_path / "kb" / "absent.pddl", store)
    assert store_rows(tmp_path / "exp.db", "kb_versions") == []
    assert sorted(it.name for it in (tmp_path / "kb").iterdir()) == ["domain.pddl", "p.pddl"]
