"""The worked examples in examples/ run as a user runs them (a script and
its command line, short settings) and do what their docstrings say."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run(name: str, out: Path) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / f"{name}.py"), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr and "Warning" not in done.stderr, done.stderr[-3000:]
    return done.stdout


def test_own_aircraft(tmp_path):
    """Built in code, written to TOML (which reads back equal), analysed,
    trimmed and flown through a fold; the fold's hinge loads printed."""
    out = run("own_aircraft", tmp_path)
    assert "folding-tip UAV: 150 panels" in out and "short period" in out and "right hinge: peak |Q|" in out
    for f in ("folding_uav.toml", "fold.nc", "fold_joint_moments.png"):
        assert (tmp_path / f).stat().st_size > 0


def test_sliding_wing(tmp_path):
    """A prismatic aircraft: trims at each wing position (the elevator needed
    falls as the wing slides forward), the slide's rail force in N and rate
    in m/s."""
    out = run("sliding_wing", tmp_path)
    elevators = [float(v) for v in re.findall(r"elevator\s+([-+]\d+\.\d+) deg", out)]
    assert len(elevators) == 3 and elevators[0] < elevators[1] < elevators[2]
    assert re.search(
        r"right rail: trim load [-+]\d+\.\d+ N, peak \|Q\| \d+\.\d+ N, peak rate \d+\.\d+ m/s", out
    )
    assert (tmp_path / "slide_aft_loads.png").stat().st_size > 0


def test_variable_sweep(tmp_path):
    """The same loss of lift by sweeping or folding the outer panels: the
    sweep angle found matches the fold's dCL, both flights hold level within
    a few metres, and the sweep's pivot needs a small fraction of the fold
    hinge's moment and power (it carries no lift about its axis)."""
    out = run("variable_sweep", tmp_path)
    m = re.search(r"dCL = ([-+]\d\.\d+) at the trim alpha: fold 45\.0 deg, or sweep (\d+\.\d) deg", out)
    assert m and float(m.group(1)) < -0.03 and 15.0 < float(m.group(2)) < 40.0
    q, p = (
        float(v)
        for v in re.search(r"sweep / fold: peak \|Q\| x (\d\.\d+), peak \|P\| x (\d\.\d+)", out).groups()
    )
    assert q < 0.25 and p < 0.1
    for low in re.findall(r"height ([-+]\d+\.\d+) to", out):
        assert float(low) > -10.0
    assert (tmp_path / "sweep_vs_fold.png").stat().st_size > 0


def test_flexible_gull(tmp_path):
    """The gull-wing with a bending spring in series with each flattening
    actuator: its stiffness from the stated 4-Hz frequency, the symmetric
    bending mode of the linear model near it, the lift bending the wings up
    in trim, and the flexible actuator carrying the structural moment (the
    drive body between them is light)."""
    out = run("flexible_gull", tmp_path)
    assert "4 Hz, stiffness" in out
    sym = [
        float(f) for f in re.findall(r"spring left_wing_bending, right_wing_bending \d: (\d+\.\d+) Hz", out)
    ]
    assert len(sym) == 2 and 3.5 < min(sym) < 5.0
    assert 0.5 < float(re.search(r"bends each wing up (\d+\.\d+) deg", out).group(1)) < 3.0
    s_lo, s_hi, _, _, a_lo, a_hi = (
        float(v)
        for v in re.search(
            r"structural moment [-+\d.]+ N m in trim, ([-+\d.]+) to ([-+\d.]+) N m; the rigid aircraft's "
            r"actuator ([-+\d.]+) to ([-+\d.]+) N m; the flexible one's actuator ([-+\d.]+) to ([-+\d.]+)",
            out,
        ).groups()
    )
    assert abs(s_lo - a_lo) < 1.0 and abs(s_hi - a_hi) < 1.0
    assert (tmp_path / "flexible_wing_root.png").stat().st_size > 0


def test_bank_hold(tmp_path):
    """The autopilot on the command function holds the commanded 30 deg of
    bank within a few degrees once it has rolled in."""
    out = run("bank_hold", tmp_path)
    lo, hi = (float(v) for v in re.search(r"bank while held: ([-\d.]+) to ([-\d.]+) deg", out).groups())
    assert 24.0 < lo <= hi < 34.0
    assert (tmp_path / "bank_hold_power.png").stat().st_size > 0


def test_plunging_wing(tmp_path):
    """The unsteady lattice on a plunging wing: the wake shrinks the lift's
    oscillation below the quasi-steady lattice's (Theodorsen: an airfoil
    keeps 0.73 of it at k = 0.2; a finite wing keeps more), the figures and
    the VTK file written."""
    out = run("plunging_wing", tmp_path)
    ratio = float(re.search(r"\(x (\d\.\d+)\)", out).group(1))
    assert 0.73 < ratio < 0.98
    assert "plunge k = 0.20" in out
    for f in ("plunge_lift.png", "plunge_wake.png", "plunge_wake.vtu"):
        assert (tmp_path / f).stat().st_size > 0


def test_dask_sweep(tmp_path):
    pytest.importorskip("distributed")
    out = run("dask_sweep", tmp_path)
    assert "Dask cluster: 2 workers" in out
    assert (tmp_path / "sweep.csv").stat().st_size > 0
    assert len(list((tmp_path / "cases").glob("*.json"))) == 3
