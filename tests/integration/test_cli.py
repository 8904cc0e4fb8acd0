"""The morphwing command line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import morphwing as mw
from conftest import REPO
from morphwing.cli import main

EXAMPLE = REPO / "examples" / "simple_wing.toml"
KEYS = ["CL", "CD_i", "CY", "Cl", "Cm", "Cn", "force_body", "moment_body"]


def test_aero_json_has_exactly_the_documented_keys(capsys):
    assert main(["aero", str(EXAMPLE), "--speed", "30", "--alpha-deg", "1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == KEYS
    r = mw.analyze(mw.load_aircraft(EXAMPLE), mw.OperatingPoint(30.0, 1.0))
    assert data["CL"] == r.CL and data["force_body"] == list(r.force_body)


def test_aero_table_and_outputs(tmp_path, capsys):
    args = [
        "aero",
        str(EXAMPLE),
        "--speed",
        "40",
        "--alpha-deg",
        "3",
        "--beta-deg",
        "2",
        "--rates",
        "0.1",
        "0",
        "0.05",
        "--density",
        "1.0",
        "--out",
        str(tmp_path),
    ]
    assert main(args) == 0
    out = capsys.readouterr().out
    for key in ("CL", "CD_i", "CY", "Cl", "Cm", "Cn", "force_body", "moment_body"):
        assert key in out
    assert json.loads((tmp_path / "aero.json").read_text())["n_panels"] == 24
    assert (tmp_path / "spanwise_loading.png").stat().st_size > 10_000


def test_bad_file_gives_one_line_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace("chordwise = 1", "chordwise = 0"))
    assert main(["aero", str(bad), "--speed", "30"]) == 2
    err = capsys.readouterr().err
    assert "surface[0].chordwise = 0 is invalid" in err and "Traceback" not in err


def test_console_script_help():
    out = subprocess.run(
        [sys.executable, "-m", "morphwing.cli", "aero", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for opt in ("--speed", "--alpha-deg", "--beta-deg", "--rates", "--density", "--json"):
        assert opt in out


@pytest.mark.parametrize("speed", ["0", "-3"])
def test_bad_speed(capsys, speed):
    assert main(["aero", str(EXAMPLE), "--speed", speed]) == 2
    assert "speed" in capsys.readouterr().err


def test_stability_json_and_table(capsys):
    """`morphwing stability` trims the shipped gull-wing and prints the
    derivatives of `stability_derivatives` at the trim."""
    assert main(["stability", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    tr = mw.trim(mw.gull_wing(), 70.0, 1000.0)
    assert data["alpha_deg"] == pytest.approx(tr.alpha_deg, rel=1e-12)
    for key in ("CL_alpha", "Cl_beta", "Cn_beta", "Cm_q", "Cl_p", "Cn_r", "Cm_left_ruddervon"):
        assert key in data["derivatives"]
    assert "Cl_s_beta" in data["stability_axis"] and data["static_margin"] > 0
    assert main(["stability", str(EXAMPLE), "--speed", "30", "--alpha-deg", "4"]) == 0
    out = capsys.readouterr().out
    assert "neutral point" in out and "stability axes" in out
    assert main(["stability", str(EXAMPLE), "--alpha-deg", "4"]) == 2
    assert "--speed" in capsys.readouterr().err


def test_modes_at_trim_and_along_a_path(tmp_path, capsys):
    """`morphwing modes` prints the named modes at the trim, and with --along
    the modes at each shape with a figure."""
    assert main(["modes", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for name in ("short period", "phugoid", "roll subsidence", "Dutch roll", "spiral", "actuator left_wing"):
        assert name in out
    assert (tmp_path / "modes.json").is_file()
    args = ["modes", "gull-wing", "--along", "left_wing=26.6304:0:2", "--along", "right_wing=26.6304:0:2"]
    assert main([*args, "--out", str(tmp_path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert out.count("q_left_wing =") == 2 and (tmp_path / "modes_along.png").stat().st_size > 0
    data = json.loads((tmp_path / "modes_along.json").read_text())
    assert data["coordinate_name"] == "q_left_wing" and len(data["modes"]) == 2
    assert main(["modes", "--along", "left_wing=0:10", "--out", str(tmp_path)]) == 2
    assert "FROM:TO:N" in capsys.readouterr().err
    assert main(["modes", "--along", "nose=0:10:3", "--out", str(tmp_path)]) == 2
    assert "'nose' is not a joint" in capsys.readouterr().err


def test_the_shipped_aircraft_is_named_on_every_command(tmp_path, capsys):
    """`gull-wing` names the shipped aircraft wherever an aircraft file is
    accepted: the same numbers as the file it is built from."""
    assert main(["aero", "gull-wing", "--speed", "70", "--alpha-deg", "2", "--json"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    r = mw.analyze(mw.gull_wing(), mw.OperatingPoint(70.0, 2.0))
    assert by_name["CL"] == r.CL
    assert main(["plot-aircraft", "gull-wing", "-o", str(tmp_path / "g.png"), "--title", "T"]) == 0
    assert (tmp_path / "g.png").stat().st_size > 0
    man = tmp_path / "m.toml"
    man.write_text('name = "m"\nt_end = 0.05\ndt = 0.01\n[trim]\nspeed = 70.0\naltitude = 1000.0\n')
    out = tmp_path / "run"
    assert main(["run", str(man), "--aircraft", "gull-wing", "--out", str(out), "--no-progress"]) == 0
    assert mw.load_result(out / "result.nc").attrs["aircraft"] == "gull-wing"
    assert (
        main(["plot", str(out / "result.nc"), "--aircraft", "gull-wing", "--out", str(tmp_path / "p")]) == 0
    )
    assert main(["aero", "no-such-aircraft", "--speed", "70", "--alpha-deg", "2"]) == 2


def test_run_on_the_unsteady_lattice_writes_its_wake(tmp_path, capsys):
    """morphwing run --aero unsteady --wake-at: the run on the unsteady
    lattice (its step chosen for the wake, in the summary), the wake at each
    time as a VTK file and a figure; a bad time list is one line of error."""
    import re

    text = (Path(mw.__file__).parent / "data" / "gull_wing.toml").read_text()
    coarse = re.sub(
        r"^(chordwise|spanwise) = (\d+)",
        lambda m: f"{m[1]} = {3 if m[1] == 'chordwise' else max(2, int(m[2]) // 3)}",
        text,
        flags=re.M,
    )
    (tmp_path / "coarse.toml").write_text(coarse)
    out = tmp_path / "out"
    args = ["run", "flatten", "--aircraft", str(tmp_path / "coarse.toml"), "--aero", "unsteady"]
    assert main([*args, "--t-end", "0.05", "--wake-at", "0.05", "--out", str(out), "--no-progress"]) == 0
    assert (out / "wake_0.05.vtu").is_file() and (out / "wake_0.05.png").is_file()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["aero"] == "unsteady"
    capsys.readouterr()
    assert main([*args, "--t-end", "0.05", "--wake-at", "soon", "--out", str(out)]) == 2
    assert "--wake-at 'soon' is invalid" in capsys.readouterr().err


def test_run_with_servos_reports_their_lag_and_refuses_a_lone_limit(tmp_path, capsys):
    """morphwing run --actuator-model servo --torque-max --servo: the morphing
    joints on torque-limited geared servos with motors and their actuators'
    bandwidth, the summary giving each servo's static, peak and final
    tracking error, saturation and electrical energy (per phase too), and
    drives.png; --torque-max alone, a bad one, an unknown joint or servo key
    is one line of error."""
    out = tmp_path / "servo"
    args = ["run", "flatten", "--t-end", "15.2", "--no-progress", "--out", str(out)]
    assert main([*args, "--actuator-model", "servo", "--torque-max", "150,left_winglet=40"]) == 2
    capsys.readouterr()
    limits = "left_wing=150,right_wing=150,left_winglet=40,right_winglet=40"
    motor = "gear_ratio=100,rotor_inertia=2e-5,torque_constant=0.05,resistance=0.3,regeneration=false"
    assert main([*args, "--actuator-model", "servo", "--torque-max", limits, "--servo", motor]) == 0
    joints = json.loads((out / "summary.json").read_text())["joints"]
    wing = joints["right_wing"]
    assert wing["drive"] == "servo"
    assert wing["peak_tracking_error_deg"] > wing["final_tracking_error_deg"] > 0.1
    assert wing["electrical_energy_J"] > 0.0
    # the step to flat asks the wing's servo for more than its 150 N m at once
    assert wing["peak_servo_moment_N_m"] == pytest.approx(150.0) and wing["saturated_s"] > 0.0
    assert wing["saturation_intervals_s"][0][0] == pytest.approx(15.0)
    text = (out / "summary.txt").read_text()
    assert "right_wing (servo): |q - q_command| at the start (static, under load)" in text
    assert "saturated" in text and "electrical" in text.split("phase trimmed")[1]
    assert 0.1 < wing["start_tracking_error_deg"] < wing["peak_tracking_error_deg"]
    assert (out / "drives.png").stat().st_size > 0 and (out / "drives_zoom.png").stat().st_size > 0
    capsys.readouterr()
    assert main([*args, "--torque-max", "100"]) == 2
    assert "--torque-max is a servo's" in capsys.readouterr().err
    assert main([*args, "--actuator-model", "servo", "--torque-max", "100", "--servo", "gear=3"]) == 2
    assert "gear is not a key it takes" in capsys.readouterr().err
    assert main([*args, "--actuator-model", "servo", "--torque-max", f"{limits},tail=5"]) == 2
    assert "'tail' is not a joint that gets a servo here" in capsys.readouterr().err
    assert main([*args, "--actuator-model", "servo", "--torque-max", "-150"]) == 2
    assert "--torque-max '-150' is invalid: every limit must be a number > 0" in capsys.readouterr().err


def test_run_with_bending_wings_reports_the_wing_root_structural_moment(tmp_path, capsys):
    """morphwing run --bending-hz: a bending spring in series with each
    wing-root actuator (morphwing.with_bending); the summary gives each
    root's peak structural moment, the spring's (the lift bends the wings up
    in trim: a moment of the trim's sign), and drives.png draws it."""
    out = tmp_path / "flexible"
    args = ["run", "flatten", "--t-end", "15.2", "--no-progress", "--out", str(out), "--bending-hz", "4"]
    assert main(args) == 0
    joints = json.loads((out / "summary.json").read_text())["joints"]
    root = joints["right_wing_bending"]
    assert root["drive"] == "spring" and root["peak_structural_moment_N_m"] > 10.0
    assert "right_wing_bending (spring): peak |structural moment|" in (out / "summary.txt").read_text()
    assert (out / "drives.png").stat().st_size > 0
    capsys.readouterr()
    assert main([*args[:-2], "--bending-joints", "left_wing"]) == 2
    assert "--bending-hz" in capsys.readouterr().err
    assert main([*args, "--bending-joints", "nose"]) == 2
    assert "'nose' is not a joint" in capsys.readouterr().err


def test_size_finds_the_servo_torque_limit_and_draws_the_tries(tmp_path, capsys):
    """morphwing size: an arm on a servo, a smooth 1-rad command in vacuum
    (falling freely: 0.8 s keeps the fall within the divergence check);
    the limit found keeps the peak error against the unlimited motion within
    the 3 deg asked for, and sizing.json, sizing.txt and sizing.png are
    written; a prismatic joint sized in degrees is refused by name."""
    from morphwing.io.aircraft_file import parse_aircraft

    plate = {
        "name": "plate",
        "chordwise": 1,
        "spanwise": 1,
        "sections": [{"le": [0.0, -0.1, 0.0], "chord": 0.1}, {"le": [0.0, 0.1, 0.0], "chord": 0.1}],
    }
    ac = parse_aircraft(
        {
            "name": "arm",
            "reference": {"area": 1.0, "span": 1.0, "chord": 1.0},
            "body": [
                {"name": "base", "mass": 2.0, "cm": [0, 0, 0], "inertia": np.diag([0.5, 0.6, 0.7]).tolist()},
                {
                    "name": "arm", "parent": "base", "mass": 1.0, "cm": [0, 0, 0],
                    "inertia": [[0.1, 0, 0], [0, 0.2, 0], [0, 0, 0.3]],
                    "joint": {"type": "revolute", "axis": [0.0, 0.0, 1.0], "origin": [0.0, 0.0, 0.0]},
                },
            ],
            "surface": [plate],
            "actuator": [{"joint": "arm", "kind": "servo", "kp": 400.0, "kd": 18.0, "torque_max": 8.0}],
        }
    )  # fmt: skip
    (tmp_path / "arm.toml").write_text(mw.aircraft_to_toml(ac))
    (tmp_path / "swing.toml").write_text(
        'name = "swing"\nt_end = 0.8\ndt = 0.002\n\n[[command]]\njoints = ["arm"]\ntype = "smooth"\n'
        "t = 0.0\nt1 = 0.5\nq = 1.0\n"
    )
    out = tmp_path / "size"
    args = ["size", str(tmp_path / "swing.toml"), "--aircraft", str(tmp_path / "arm.toml"), "--aero", "none"]
    assert main([*args, "--max-error-deg", "3", "--out", str(out), "--no-progress"]) == 0
    data = json.loads((out / "sizing.json").read_text())
    assert data["reference"] == "unlimited" and 0.0 < data["torque_max"]["arm"] < 8.0
    assert (
        data["error"]["arm"]
        <= 3.0 * np.pi / 180.0
        < max(t["error"]["arm"] for t in data["tries"] if t["error"] is not None)
    )
    assert (out / "sizing.png").stat().st_size > 0 and "arm" in (out / "sizing.txt").read_text()
    slide = mw.aircraft_to_toml(ac).replace('type = "revolute"', 'type = "prismatic"')
    (tmp_path / "slide.toml").write_text(slide)
    args[3] = str(tmp_path / "slide.toml")
    capsys.readouterr()
    assert main([*args, "--max-error-deg", "3", "--out", str(out), "--no-progress"]) == 2
    assert "--max-error-deg: arm is prismatic; give --max-error" in capsys.readouterr().err
