"""Where a joint reaches its rate limit: the RK4 step split at that instant,
recorded on both sides of the drop of its acceleration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import morphwing as mw
from morphwing.io.maneuver import Command, Maneuver

SCALE = 1.4  # the winglets' step response then exceeds their 300 deg/s limit
T_CMD = 0.1


def winglets() -> Maneuver:
    """The winglets stepped flat at T_CMD, their actuators SCALE times faster."""
    return Maneuver(
        "winglets",
        0.3,
        (Command(("left_winglet", "right_winglet"), "step", T_CMD, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
        omega_scale=SCALE,
    )


@pytest.fixture(scope="module")
def runs():
    ac = mw.gull_wing()
    man = winglets()
    out = {dt: mw.simulate(ac, man, dt=dt, output_dt=0.01, progress=False) for dt in (0.01, 0.005, 0.0025)}
    return ac, out


def _engagement(r):
    """The repeated time of a record and its two rows."""
    k = np.nonzero(np.diff(r.time) == 0.0)[0]
    assert k.size == 1 and r.attrs["rate_limit_engagements"] == 1
    return float(r.time[k[0]]), int(k[0])


def test_the_instant_is_that_of_the_step_response(runs):
    """From rest at q0 a step command of size d gives the second-order
    actuator (docs/physics.md section 4) the rate qdot(t) = d w^2 / w_d
    exp(-zeta w t) sin(w_d t), w_d = w sqrt(1 - zeta^2) (the underdamped step
    response, an analytic result): the recorded instant is its first
    crossing of the 300 deg/s rate limit, to RK4's error on the joints'
    path; there the winglet's rate is the limit and its acceleration drops
    from the law's value -2 zeta w r - w^2 (q - q_c) to zero."""
    ac, rs = runs
    names = ac.joint_names
    j = names.index("left_winglet")
    act = {a.joint: a for a in ac.actuators}["left_winglet"]
    w, zeta = act.omega * SCALE, act.zeta
    wd = w * math.sqrt(1.0 - zeta * zeta)
    r = rs[0.01]
    d = 0.0 - r.q[0, j]
    limit = ac.joint_rate_limits()[j]

    def rate(t):
        return abs(d) * w * w / wd * math.exp(-zeta * w * t) * math.sin(wd * t) - limit

    t_peak = math.atan(wd / (zeta * w)) / wd  # the rate's maximum
    t_exact = T_CMD + brentq(rate, 0.0, t_peak, xtol=1e-15)
    t_e, k = _engagement(r)
    assert t_e == pytest.approx(t_exact, abs=2e-6)
    before, after = k, k + 1
    assert abs(r.qdot[before, j]) == pytest.approx(limit, rel=1e-12)
    law = -2.0 * zeta * w * r.qdot[before, j] - w * w * (r.q[before, j] - 0.0)
    assert r.qddot[before, j] == pytest.approx(law, rel=1e-12)
    assert abs(law) > 10.0 and r.qddot[after, j] == 0.0
    # The other joints' loads jump with the winglet's acceleration.
    wing = names.index("left_wing")
    assert abs(r.joint_moment[after, wing] - r.joint_moment[before, wing]) > 1.0


def test_the_split_step_keeps_the_peaks_converged(runs):
    """With the step split where the limit engages, RK4 keeps its fourth
    order on both sides (no step straddles the drop): the engagement instant
    and every joint's peak |P| and |Q| agree between 10, 5 and 2.5-ms steps
    to 1e-4 of the peaks, and the energies to 1e-5."""
    _, rs = runs
    ref = rs[0.0025]
    t_ref, _ = _engagement(ref)
    for dt in (0.01, 0.005):
        r = rs[dt]
        t_e, _ = _engagement(r)
        assert t_e == pytest.approx(t_ref, abs=1e-7)
        for name in ("joint_power", "joint_moment"):
            a, b = np.abs(r.data[name]).max(axis=0), np.abs(ref.data[name]).max(axis=0)
            assert np.abs(a - b).max() < 1e-4 * b.max(), (dt, name)
        e, e_ref = r.joint_energy_drawn[-1], ref.joint_energy_drawn[-1]
        assert np.abs(e - e_ref).max() < 1e-5 * np.abs(e_ref).max(), dt


def test_the_nominal_flattening_has_no_engagement():
    """At the nominal bandwidth the shipped flattening stays below the rate
    limits (winglets 257 deg/s of 300): no step is split, the record keeps
    its grid."""
    r = mw.simulate(mw.gull_wing(), "flatten", t_end=16.0, progress=False)
    assert r.attrs["rate_limit_engagements"] == 0
    np.testing.assert_allclose(np.diff(r.time), 0.01, atol=1e-9)


def test_a_held_joint_step_is_reused_bit_for_bit(runs, monkeypatch):
    """The joints' part of a partitioned step and the rate-limit search
    depend only on the joints' state, the step and a command constant over
    it, so a step from a state met before (joints holding, or settled at
    their command to round-off) is taken from memory. Reference: the same
    flight with the memory disabled (every step computed), recorded
    identically bit for bit, while the memory served steps of the held
    flight before the command."""
    import importlib

    rk4 = importlib.import_module("morphwing.integrate.rk4")
    ac, out = runs
    man = winglets()
    recall = rk4._recall
    served = []

    def counted(flight, kind, key):
        found = recall(flight, kind, key)
        served.append(found[0])
        return found

    monkeypatch.setattr(rk4, "_recall", counted)
    remembered = mw.simulate(ac, man, dt=0.01, output_dt=0.01, progress=False)
    assert sum(served) >= 4, served
    monkeypatch.setattr(rk4, "_recall", lambda flight, kind, key: (False, None))
    fresh = mw.simulate(ac, man, dt=0.01, output_dt=0.01, progress=False)
    for name in ("time", "q", "qdot", "qddot", "velocity_body", "joint_moment"):
        np.testing.assert_array_equal(getattr(fresh, name), getattr(remembered, name), err_msg=name)
    np.testing.assert_array_equal(out[0.01].joint_moment, remembered.joint_moment)
