"""Maneuver files: parsing, errors that name the key, command semantics."""

from __future__ import annotations

import math

import numpy as np
import pytest

import morphwing as mw


def _m(**extra):
    data = {"name": "m", "t_end": 10.0, "command": [{"joints": ["left_wing"], "t": 1.0, "q_deg": 0.0}]}
    data.update(extra)
    return data


def test_shipped_maneuvers_load_and_fit_the_gull_wing():
    ac = mw.gull_wing()
    assert set(mw.shipped_maneuvers()) >= {"flatten", "flatten-slow", "turn"}
    for name in mw.shipped_maneuvers():
        m = mw.load_maneuver(name)
        m.check(ac)
        assert m.trim is not None and m.t_end == 60.0
    assert mw.load_maneuver("flatten-slow").omega_scale == 0.5


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"t_end": -1.0}, r"t_end = -1.0 is invalid: it must be > 0 s"),
        ({"command": [{"joints": [], "t": 1.0, "q_deg": 0.0}]}, r"command\[0\]\.joints = \[\] is invalid"),
        (
            {"command": [{"joint": "a", "t": 1.0, "q_deg": "flat"}]},
            r"command\[0\]\.q_deg = 'flat' is invalid",
        ),
        (
            {"command": [{"joint": "a", "type": "ramp", "t": 2.0, "t1": 1.0, "q_deg": 0}]},
            r"command\[0\]\.t1 = 1\.0",
        ),
        ({"command": [{"joint": "a", "type": "jump", "t": 2.0, "q_deg": 0}]}, r"command\[0\]\.type = 'jump'"),
        ({"trim": {"speed": 0.0}}, r"trim\.speed = 0\.0 is invalid"),
        ({"phase": [{"name": "p", "t0": 3.0, "t1": 2.0}]}, r"phase\[0\]\.t1 = 2\.0 is invalid"),
        ({"wind": 3.0}, r"wind is not a known key"),
    ],
)
def test_maneuver_errors_name_the_key_value_and_rule(change, message):
    with pytest.raises(mw.ConfigError, match=message):
        mw.parse_maneuver(_m(**change))


def test_unknown_joint_is_named_against_the_aircraft():
    m = mw.parse_maneuver(_m(command=[{"joint": "nose_flap", "t": 1.0, "q_deg": 0.0}]))
    with pytest.raises(mw.ConfigError, match=r"'nose_flap' is not a joint of aircraft 'gull-wing'"):
        m.check(mw.gull_wing())


def test_commands_apply_in_time_order_from_the_starting_value():
    """step, ramp, smooth and table from the joint's starting value; "start"
    returns to it and "q0" goes to the reference configuration."""
    ac = mw.gull_wing()
    k = ac.joint_names.index("left_wing")
    m = mw.parse_maneuver(
        _m(
            command=[
                {"joint": "left_wing", "t": 1.0, "q_deg": 0.0},
                {"joint": "left_wing", "type": "ramp", "t": 2.0, "t1": 4.0, "q_deg": 10.0},
                {"joint": "left_wing", "type": "smooth", "t": 5.0, "t1": 6.0, "q_deg": "start"},
                {"joint": "left_wing", "t": 7.0, "q_deg": "q0"},
                {"joint": "left_wing", "type": "table", "times": [8.0, 9.0], "q_deg": [0.0, 20.0]},
            ]
        )
    )
    start = ac.q0.copy()
    start[k] = math.radians(5.0)
    qc = m.schedule(ac, start)
    deg = lambda t: math.degrees(qc(t)[k])  # noqa: E731
    assert deg(0.5) == pytest.approx(5.0)
    assert deg(1.5) == pytest.approx(0.0)
    assert deg(3.0) == pytest.approx(5.0)  # halfway up the ramp 0 -> 10
    assert deg(4.5) == pytest.approx(10.0)
    assert deg(5.5) == pytest.approx(7.5)  # the quintic's midpoint, 10 -> 5
    assert deg(6.5) == pytest.approx(5.0)
    assert deg(7.5) == pytest.approx(math.degrees(ac.q0[k]))
    assert deg(8.5) == pytest.approx(10.0)
    others = [i for i in range(len(ac.joint_names)) if i != k]
    assert np.array_equal(qc(3.0)[others], start[others])


def test_constant_intervals_hold_the_command_exactly():
    """Where a maneuver says its command is constant (between the times at
    which a command starts or a ramp, smooth step or table ends), it is: the
    value equals the one at the interval's start, bit for bit, on a dense
    grid; inside a ramp, smooth step or table it says nothing."""
    ac = mw.gull_wing()
    m = mw.parse_maneuver(
        _m(
            command=[
                {"joint": "left_wing", "t": 1.0, "q_deg": 0.0},
                {"joint": "left_wing", "type": "ramp", "t": 2.0, "t1": 4.0, "q_deg": 10.0},
                {"joint": "right_wing", "type": "smooth", "t": 5.0, "t1": 6.0, "q_deg": 3.0},
                {"joint": "left_winglet", "type": "table", "times": [8.0, 9.0], "q_deg": [0.0, 20.0]},
            ]
        )
    )
    qc = m.schedule(ac, ac.q0)
    assert qc.constant_interval(0.5) == (-math.inf, 1.0)
    assert qc.constant_interval(1.0) == (1.0, 2.0)
    assert qc.constant_interval(4.0) == (4.0, 5.0)
    assert qc.constant_interval(9.5) == (9.0, math.inf)
    for t in (2.0, 3.0, 5.5, 8.2):
        assert qc.constant_interval(t) is None
    for t in np.linspace(0.0, 10.0, 2001):
        span = qc.constant_interval(float(t))
        if span is not None:
            lo = span[0] if math.isfinite(span[0]) else float(t)
            assert np.array_equal(qc(float(t)), qc(lo)), t


@pytest.mark.parametrize(
    ("section", "value", "message"),
    [
        ("drag", {"cd0": -0.01}, r"drag\.cd0 = -0\.01 is invalid: it must be >= 0"),
        ("drag", {"cd0": 0.02, "area": 1.0}, r"drag\.area is not a known key"),
        (
            "thrust",
            {"point": [0, 0, 0], "direction": [0, 0, 0]},
            r"thrust\.direction = \[0\.0, 0\.0, 0\.0\] is invalid: it must not be the zero vector",
        ),
        ("thrust", {"point": [0, 0, 0], "max": -5.0}, r"thrust\.max = -5\.0 is invalid"),
        ("trim", {"joints": {"left_ruddervon": 0.0}}, r"trim\.joints\.left_ruddervon = 0\.0 is invalid"),
        ("trim", {"joints": {"canard": 1.0}}, r"trim\.joints\.canard is invalid: no joint has this name"),
    ],
)
def test_drag_thrust_and_trim_keys_are_validated(section, value, message):
    data = mw.gull_wing().to_dict()
    data[section] = value
    with pytest.raises(mw.ConfigError, match=message):
        mw.parse_aircraft(data)


def test_drag_thrust_and_trim_round_trip_through_toml():
    import tomllib

    ac = mw.gull_wing()
    back = mw.parse_aircraft(tomllib.loads(mw.io.aircraft_to_toml(ac)))
    assert back == ac and back.drag.cd0 == 0.02 and back.thrust.max == 400.0
    assert dict(back.trim_joints) == {"left_ruddervon": 1.0, "right_ruddervon": -1.0}


@pytest.mark.parametrize(
    "command, message",
    [
        (
            mw.Command(("left_wing",), "smooth", 0.3, 0.05, 0.3),
            r"command\[0\]\.t1 = 0\.3 is invalid: a smooth",
        ),
        (mw.Command(("left_wing",), "ramp", 1.0, 5.0), r"command\[0\]\.t1 = None is invalid: a ramp"),
        (mw.Command(("left_wing",), "hop", 1.0, 5.0), r"command\[0\]\.type = 'hop' is invalid"),
        (mw.Command(("left_wing",), "step", -1.0, 5.0), r"command\[0\]\.t = -1\.0 is invalid"),
        (mw.Command(("left_wing",), "step", 1.0, "end"), r"command\[0\]\.q_deg = 'end' is invalid"),
        (mw.Command(("left_wing",), "step", 1.0, 5.0, unit="rad"), r"command\[0\]\.unit = 'rad' is invalid"),
        (mw.Command((), "step", 1.0, 5.0), r"command\[0\]\.joints = \(\) is invalid"),
        (
            mw.Command(("left_wing",), "table", 0.0, (1.0, 2.0), times=(0.0, 0.0)),
            r"command\[0\]\.times = \(0\.0, 0\.0\) is invalid: times must increase",
        ),
        (
            mw.Command(("left_wing",), "table", 0.0, (1.0,), times=(0.0, 1.0)),
            r"command\[0\]\.times = \(0\.0, 1\.0\) is invalid: times and q_deg must be sequences",
        ),
        (
            mw.Command(("left_wing",), "table", 0.0, [1.0, math.nan], times=(0.0, 1.0)),
            r"command\[0\]\.q_deg = \(1\.0, nan\) is invalid: every entry must be a finite number",
        ),
    ],
)
def test_commands_built_in_python_are_checked_as_the_file_is(command, message):
    """A maneuver built in Python meets the file loader's rules before it is
    flown (a smooth step ending where it starts once divided by zero)."""
    man = mw.Maneuver("m", 1.0, (command,))
    with pytest.raises(mw.ConfigError, match=message):
        mw.simulate(mw.gull_wing(), man, progress=False)


def test_commands_built_in_python_take_numpy_numbers_and_lists():
    """numpy scalars and a list of table values pass the checks, and the
    schedule is the one the same command from a file gives."""
    made = mw.Maneuver(
        "m", 2.0,
        (mw.Command(("left_wing",), "table", np.float64(0.0), [0.0, 10.0], times=(np.int64(0), 1.0)),
         mw.Command(("right_wing",), "ramp", np.int64(0), np.float32(10.0), t1=np.float64(1.0))),
    )  # fmt: skip
    ac = mw.gull_wing()
    made.check(ac)
    q = made.schedule(ac, ac.q0)(0.5)
    k, j = ac.joint_names.index("left_wing"), ac.joint_names.index("right_wing")
    assert q[k] == pytest.approx(math.radians(5.0)) and q[j] == pytest.approx(
        0.5 * (ac.q0[j] + math.radians(10.0))
    )
