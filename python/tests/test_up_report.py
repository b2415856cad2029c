"""UP's own report (``up_test_cases/report.py``) for our engine, oneshot and
validation, over UP's examples and every builtin case module that loads
(``harness.py`` says why the others do not). It exits 1 on any error."""

import os
import subprocess
import sys

import pytest

pytest.importorskip("up_test_cases")

import harness  # noqa: E402
import up_test_cases  # noqa: E402

REPORT = os.path.join(os.path.dirname(up_test_cases.__file__), "report.py")

# report.py imports its `utils` from its own folder, and knows our engine
# only once `up_pddl_refine` has registered it.
RUNNER = """
import runpy, sys
sys.path.insert(0, sys.argv.pop(1))
import up_pddl_refine
sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name="__main__")
"""


def test_ups_report_finds_no_error_in_our_engine():
    modules = sorted({it.name.split(":")[0] for it in harness.builtin_cases()})
    assert modules, "no builtin case module loaded"
    command = [
        sys.executable, "-c", RUNNER, os.path.dirname(REPORT), REPORT, "pddl-refine",
        "-p", "unified_planning.test", *modules, "-m", "oneshot", "validation", "-t", "20",
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    assert "Err(" not in done.stdout
    # Every case inside our kind planned (52 on unified-planning 1.3.0), and
    # the known plans of each validated (194 verdicts).
    answered = done.stdout.count("SOLVED_SATISFICING") + done.stdout.count("UNSOLVABLE_PROVEN")
    assert answered >= 50, done.stdout[-4000:]
    assert done.stdout.count("OK(Valid)") + done.stdout.count("OK(Invalid)") >= 150
