"""Virtual deformations (docs/physics.md section 8): a bending spring in
series with a joint's actuator (morphwing.with_bending)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import morphwing as mw
from morphwing.flight.model import joint_inertias


@pytest.fixture(scope="module")
def bent() -> mw.Aircraft:
    return mw.with_bending(mw.gull_wing(), 4.0, damping_ratio=0.03)


def test_the_bending_springs_have_the_stated_frequency_on_the_joints_own_inertia(bent):
    """k = (2 pi f)^2 I and c = 2 zeta sqrt(k I), I the bending joint's own
    inertia (sum_e m_e |dr_e/dq_j|^2, the base and other joints held): the
    spring alone on that inertia rings at f; the wing-root joints are taken by
    default (the revolute joints on the root body but the trim joints'), and
    the aircraft's mass, CM and inertia at q0 are the rigid one's."""
    rigid = mw.gull_wing()
    assert mw.structure.bending_joints(rigid) == ["left_wing", "right_wing"]
    own = joint_inertias(bent)
    springs = {a.joint: a for a in bent.actuators if a.kind == "spring"}
    assert sorted(springs) == ["left_wing_bending", "right_wing_bending"]
    for name, a in springs.items():
        inertia = own[bent.joint_names.index(name)]
        assert math.sqrt(a.stiffness / inertia) / (2 * math.pi) == pytest.approx(4.0, rel=1e-12)
        assert a.damping == pytest.approx(2 * 0.03 * math.sqrt(a.stiffness * inertia), rel=1e-12)
    p, r = bent.mass_properties(), rigid.mass_properties()
    assert p.mass == pytest.approx(r.mass, rel=1e-14)
    np.testing.assert_allclose(p.cm_body, r.cm_body, atol=1e-14)
    np.testing.assert_allclose(p.inertia_body, r.inertia_body, atol=1e-12)


def test_the_massless_drive_body_carries_the_structural_moment_to_its_actuator(bent):
    """The drive body has no mass and turns about the bending joint's own
    axis through its origin, so the actuator's exact moment Q_j (docs/physics.md
    section 6) is the spring's moment at every instant of the flight, trim and
    flattening alike: both joints move the same elements and aerodynamic
    points with the same Jacobians. The lift bends the wings up in trim."""
    r = mw.simulate(bent, "flatten", t_end=15.5, progress=False)
    for side in ("left", "right"):
        drive, spring = bent.joint_names.index(f"{side}_wing"), bent.joint_names.index(f"{side}_wing_bending")
        structural = r.joint_drive_torque[:, spring]
        assert np.abs(structural).max() > 30.0
        np.testing.assert_allclose(
            r.joint_moment[:, drive], structural, rtol=0, atol=1e-9 * np.abs(structural).max()
        )
        assert np.isnan(r.joint_drive_torque[:, drive]).all()  # a prescribed joint has no drive force
    assert r.q[0, bent.joint_names.index("right_wing_bending")] > 0.0  # bent up (right-hand rule about +x)


@pytest.mark.parametrize(
    "args, match",
    [
        ((0.0,), r"frequency_hz = 0\.0 is invalid"),
        ((4.0, ["nose"]), r"'nose' is not a joint"),
        ((4.0, ["left_wing"], -0.1), r"damping_ratio = -0\.1 is invalid"),
    ],
)
def test_bad_bending_is_refused_by_name(args, match):
    with pytest.raises(mw.InputError, match=match):
        mw.with_bending(mw.gull_wing(), *args)


def test_a_servo_without_a_rotor_cannot_carry_a_bending_spring():
    """A load-driven drive joint with no rotor inertia would turn with the
    bending joint as one (its massless body: a singular mass matrix): refused,
    saying what to give; with a rotor it flies."""
    with pytest.raises(mw.InputError, match="without a rotor_inertia"):
        mw.with_bending(mw.gull_wing().with_servos(150.0), 4.0)
    ac = mw.with_bending(mw.gull_wing().with_servos(150.0, gear_ratio=100.0, rotor_inertia=2e-5), 4.0)
    r = mw.simulate(ac, "flatten", t_end=15.1, progress=False)
    assert r.status == "completed"
