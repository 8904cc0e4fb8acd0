"""Command schedules (docs/physics.md section 4)."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from morphwing.description.commands import JointCommands, Ramp, SmoothStep, Step, Table


def test_step_ramp_table_values():
    assert Step(15.0, 0.4, 0.0)(14.999) == 0.4 and Step(15.0, 0.4, 0.0)(15.0) == 0.0
    r = Ramp(1.0, 3.0, 0.0, 2.0)
    assert [r(0.0), r(2.0), r(5.0)] == [0.0, 1.0, 2.0]
    tab = Table((0.0, 1.0, 3.0), (0.0, 1.0, -1.0))
    assert [tab(-1.0), tab(0.5), tab(2.0), tab(9.0)] == [0.0, 0.5, 0.0, -1.0]


def test_smooth_step_has_zero_rate_and_acceleration_at_its_ends():
    """The quintic 10 s^3 - 15 s^4 + 6 s^5 starts and ends with zero first
    and second derivatives and passes the midpoint at half the change."""
    s = SmoothStep(1.0, 2.0, 0.0, 1.0)
    h = 1e-4
    for t in (1.0, 2.0):
        rate = (s(t + h) - s(t - h)) / (2 * h)
        accel = (s(t + h) - 2 * s(t) + s(t - h)) / h**2
        assert abs(rate) < 1e-7 and abs(accel) < 1e-3
    assert s(1.5) == pytest.approx(0.5, abs=1e-15)


def test_joint_commands_order_defaults_and_errors():
    ac = mw.gull_wing()
    cmd = JointCommands(
        ac, {"left_wing": Step(1.0, 0.4, 0.0), "right_wing": 0.1, "left_winglet": lambda t: t}
    )
    q = cmd(2.0)
    names = ac.joint_names
    assert q[names.index("left_wing")] == 0.0 and q[names.index("right_wing")] == 0.1
    assert q[names.index("left_winglet")] == 2.0
    assert q[names.index("right_winglet")] == ac.q0[names.index("right_winglet")]
    with pytest.raises(mw.InputError, match="not joints"):
        JointCommands(ac, {"left_flap": 0.0})
    with pytest.raises(mw.InputError, match="later than"):
        Ramp(2.0, 1.0, 0.0, 1.0)
    with pytest.raises(mw.InputError, match="increase strictly"):
        Table((0.0, 0.0), (1.0, 2.0))
    with pytest.raises(mw.InputError, match="finite"):
        Step(float("nan"), 0.0, 1.0)
    assert isinstance(cmd(0.0), np.ndarray)
