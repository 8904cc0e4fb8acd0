"""The benchmark scripts of benches/ run and print their comparisons (a
smoke test at tiny sizes, so that a script does not fall behind the API
between the runs benches/README.md quotes). Speed itself is never asserted
here: the scripts measure it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

BENCHES = Path(__file__).resolve().parents[2] / "benches"

#: script -> (arguments that keep it short, a line its output must contain)
RUNS = {
    "drives.py": (["--runs", "1", "--t-end", "0.05"], "servos"),
    "eval_scaling.py": (["--sizes", "100"], "baseline"),
    "flatten.py": (["--t-end", "0.1"], "baseline / morphwing"),
    "linearize.py": (["--repeat", "1"], "linearize + modes"),
    "unsteady.py": (["--t-end", "0.1", "--runs", "1", "--exact"], "interpolated against exact shapes"),
    "unsteady_flight.py": (["--runs", "1", "--t-end", "0.02"], "per evaluation"),
}


@pytest.mark.parametrize("script", sorted(RUNS))
def test_the_benchmark_script_runs(script, tmp_path):
    """Each script runs to its end at a tiny size and prints its
    comparison (exit status 0: the scripts that check agreement fail
    otherwise)."""
    args, expected = RUNS[script]
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run(
        [sys.executable, str(BENCHES / script), *args],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert expected in done.stdout, done.stdout
