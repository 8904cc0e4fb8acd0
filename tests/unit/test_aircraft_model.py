"""Bodies, joints and mass: the file format's rules and the compiled model."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

import morphwing as mw

BASE = """
name = "hinged"
[reference]
area = 1.0
span = 2.0
chord = 0.5

[[body]]
name = "fuselage"
mass = 10.0
cm = [0.0, 0.0, 0.0]
inertia = [[1.0, 0.0, 0.1], [0.0, 2.0, 0.0], [0.1, 0.0, 2.5]]

[[body]]
name = "right_wing"
parent = "fuselage"
joint = { type = "revolute", axis = [-1.0, 0.0, 0.0], origin = [0.0, 0.1, 0.0], q0_deg = 10.0 }
point_masses = [[2.0, -0.1, 0.5, 0.0], [1.0, -0.2, 0.9, 0.0]]

[[body]]
name = "slider"
parent = "right_wing"
joint = { type = "prismatic", axis = [0.0, 1.0, 0.0], origin = [0.0, 0.0, 0.0] }
mass = 0.5
cm = [-0.1, 1.0, 0.0]
inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]

[[surface]]
name = "wing"
body = "right_wing"
sections = [{ le = [0.0, 0.1, 0.0], chord = 0.5 }, { le = [0.0, 1.0, 0.0], chord = 0.4 }]
chordwise = 2
spanwise = 4

[[actuator]]
joint = "right_wing"
omega = 10.0
zeta = 0.7
limits_deg = [-5.0, 40.0]
rate_limit_deg = 90.0
"""


def write(tmp_path, text):
    p = tmp_path / "aircraft.toml"
    p.write_text(textwrap.dedent(text))
    return p


def test_tree_loads_with_names_and_reference_configuration(tmp_path):
    ac = mw.load_aircraft(write(tmp_path, BASE))
    assert ac.joint_names == ("right_wing", "slider")
    assert np.allclose(ac.q0, [math.radians(10.0), 0.0])
    assert ac.actuators[0].limits_deg == (-5.0, 40.0)
    mp = ac.mass_properties()
    assert mp.mass == pytest.approx(13.5, rel=1e-15)
    assert mp.cm_jacobian.shape == (3, 2)


@pytest.mark.parametrize(
    ("old", "new", "key", "rule"),
    [
        ("zeta = 0.7", "zeta = 0.7\nbandwidth = 3", "actuator[0].bandwidth", "not a known key"),
        ('name = "fuselage"\n', 'name = "fuselage"\nparent = "slider"\n', "body", "no root body"),
        ('parent = "right_wing"', 'parent = "nobody"', "body[2].parent", "no body has this name"),
        ("axis = [-1.0, 0.0, 0.0]", "axis = [0.0, 0.0, 0.0]", "body[1].joint.axis", "non-zero"),
        ("mass = 0.5", "mass = -0.5", "body[2].mass", "> 0 kg"),
        (
            "[2.0, -0.1, 0.5, 0.0]",
            "[-2.0, -0.1, 0.5, 0.0]",
            "body[1].point_masses[0][0]",
            ">= 0 kg",
        ),
        ("[0.1, 0.0, 2.5]]", "[0.1, 0.0, 3.5]]", "body[0].inertia", "not physically realizable"),
        (
            'body = "right_wing"',
            'body = "left_wing"',
            "surface[0].body",
            "no [[body]] has this name",
        ),
        ("chordwise = 2", "chordwise = 0", "surface[0].chordwise", ">= 1"),
        ('type = "revolute"', 'type = "hinge"', "body[1].joint.type", "one of"),
        (
            'joint = "right_wing"',
            'joint = "left_wing"',
            "actuator[0].joint",
            "no joint has this name",
        ),
        ("omega = 10.0", "omega = 0.0", "actuator[0].omega", "> 0"),
        (
            "limits_deg = [-5.0, 40.0]",
            "limits_deg = [15.0, 40.0]",
            "actuator[0].limits_deg",
            "outside",
        ),
        (
            "inertia = [[1.0, 0.0, 0.1]",
            "point_masses = [[1.0, 0, 0, 0]]\ninertia = [[1.0, 0.0, 0.1]",
            "body[0].point_masses",
            "not both",
        ),
    ],
)
def test_each_rule_names_file_key_and_rule(tmp_path, old, new, key, rule):
    assert old in BASE
    path = write(tmp_path, BASE.replace(old, new, 1))
    with pytest.raises(mw.ConfigError) as err:
        mw.load_aircraft(path)
    msg = str(err.value)
    assert str(path) in msg and key in msg and rule in msg, msg


def test_two_roots_cycle_and_joint_on_root(tmp_path):
    two_roots = BASE.replace('parent = "right_wing"\n', "", 1)
    with pytest.raises(mw.ConfigError, match=r"body\[2\] \('slider'\) has no parent.*exactly one body"):
        mw.load_aircraft(write(tmp_path, two_roots))
    joint_on_root = BASE.replace(
        'name = "fuselage"\n',
        'name = "fuselage"\njoint = { type = "revolute", axis = [1, 0, 0] }\n',
        1,
    )
    with pytest.raises(mw.ConfigError, match=r"body\[0\]\.joint is invalid: the root body"):
        mw.load_aircraft(write(tmp_path, joint_on_root))
    cycle = BASE.replace('parent = "fuselage"', 'parent = "slider"', 1)
    cycle = cycle.replace('name = "fuselage"\n', 'name = "fuselage"\n', 1) + textwrap.dedent(
        """
        [[body]]
        name = "extra"
        parent = "fuselage"
        joint = { type = "revolute", axis = [1, 0, 0] }
        """
    )
    with pytest.raises(mw.ConfigError, match="cycle"):
        mw.load_aircraft(write(tmp_path, cycle))
    no_joint = BASE.replace(
        'joint = { type = "prismatic", axis = [0.0, 1.0, 0.0], origin = [0.0, 0.0, 0.0] }\n', "", 1
    )
    with pytest.raises(mw.ConfigError, match=r"body\[2\]\.joint is missing"):
        mw.load_aircraft(write(tmp_path, no_joint))


def test_inertia_and_point_masses_give_identical_bodies():
    """A body given by (mass, CM, inertia) and by the six point masses that
    represent it is the same body (docs/physics.md section 2)."""
    inertia = ((1.2, -0.05, 0.2), (-0.05, 2.1, 0.01), (0.2, 0.01, 2.9))
    body = mw.Body("b", mass=4.0, cm=(0.1, -0.2, 0.05), inertia=inertia)
    as_points = mw.Body("b", point_masses=tuple(tuple(r) for r in body.mass_elements().tolist()))
    ref = mw.Reference(1.0, 1.0, 1.0)
    surf = mw.Surface("s", (mw.Section((0, 0, 0), 1.0), mw.Section((0, 1, 0), 1.0)), chordwise=1, spanwise=1)
    a = mw.Aircraft("a", ref, (surf,), bodies=(body,)).mass_properties(np.zeros(0))
    b = mw.Aircraft("b", ref, (surf,), bodies=(as_points,)).mass_properties(np.zeros(0))
    assert a.mass == pytest.approx(b.mass, rel=1e-15)
    assert np.allclose(a.cm_body, b.cm_body, rtol=0, atol=1e-15)
    assert np.allclose(a.inertia_body, b.inertia_body, rtol=0, atol=1e-14)
    assert np.allclose(a.inertia_cm, inertia, rtol=0, atol=1e-13)


def test_cm_jacobian_matches_finite_differences(tmp_path):
    """cm_jacobian = d(dr_cm)/dq exactly: central differences of cm_body
    agree to 1e-7 relative (docs/physics.md section 2)."""
    ac = mw.load_aircraft(write(tmp_path, BASE))
    q = ac.q0 + np.array([0.2, 0.05])
    jac = ac.mass_properties(q).cm_jacobian
    h = 1e-6
    for j in range(2):
        dq = np.zeros(2)
        dq[j] = h
        fd = (ac.mass_properties(q + dq).cm_body - ac.mass_properties(q - dq).cm_body) / (2 * h)
        assert np.allclose(jac[:, j], fd, rtol=1e-7, atol=1e-7 * np.abs(jac).max())


def test_hinge_moves_the_wing_mass_in_the_y_z_plane_only(tmp_path):
    """A hinge along x: raising the wing (positive angle about -x for a right
    wing) lifts its mass (dz < 0) and pulls it inboard (dy < 0), with no x
    motion (docs/physics.md section 1 sign convention)."""
    ac = mw.load_aircraft(write(tmp_path, BASE))
    jac = ac.mass_properties(np.zeros(2)).cm_jacobian
    assert abs(jac[0, 0]) < 1e-15
    assert jac[2, 0] < 0.0
    mp_up = ac.mass_properties(np.array([0.3, 0.0]))
    mp_flat = ac.mass_properties(np.zeros(2))
    assert mp_up.cm_body[2] < mp_flat.cm_body[2] and mp_up.cm_body[1] < mp_flat.cm_body[1]


def test_batch_equals_single_evaluations(tmp_path):
    model = mw.load_aircraft(write(tmp_path, BASE)).compile()
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.normal(size=(5, 2)) for _ in range(3))
    batch = model.mass_sums_batch(q, qd, qdd)
    for c in range(5):
        one = model.mass_sums(q[c], qd[c], qdd[c])
        for key, value in one.items():
            assert np.allclose(batch[key][c], value, rtol=1e-15, atol=0), key


def _random_aircraft(seed: int) -> mw.Aircraft:
    """A random tree of six bodies mixing revolute and prismatic joints."""
    rng = np.random.default_rng(seed)
    bodies = [
        mw.Body(
            "b0",
            mass=3.0,
            cm=tuple(rng.normal(size=3)),
            inertia=((1.0, 0.1, 0.0), (0.1, 1.5, 0.0), (0.0, 0.0, 2.0)),
        )
    ]
    for k in range(1, 6):
        parent = f"b{rng.integers(0, k)}"
        kind = "prismatic" if k % 3 == 0 else "revolute"
        joint = mw.Joint(kind, tuple(rng.normal(size=3)), tuple(rng.normal(size=3)), q0=float(rng.normal()))
        pm = tuple((float(rng.uniform(0.5, 2.0)), *map(float, rng.normal(size=3))) for _ in range(3))
        bodies.append(mw.Body(f"b{k}", parent=parent, joint=joint, point_masses=pm))
    surf = mw.Surface("s", (mw.Section((0, 0, 0), 1.0), mw.Section((0, 1, 0), 1.0)), chordwise=1, spanwise=1)
    return mw.Aircraft("random", mw.Reference(1.0, 1.0, 1.0), (surf,), bodies=tuple(bodies))


def _homogeneous(kind: str, axis, origin, q: float) -> np.ndarray:
    """4x4 transform of one joint at q, built independently of the Rust core
    (Rodrigues' formula in matrix form)."""
    s = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    t = np.eye(4)
    if kind == "revolute":
        k = np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
        r = np.eye(3) + np.sin(q) * k + (1 - np.cos(q)) * (k @ k)
        t[:3, :3] = r
        t[:3, 3] = np.asarray(origin) - r @ np.asarray(origin)
    else:
        t[:3, 3] = q * s
    return t


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_mass_properties_against_independent_homogeneous_transforms(seed):
    """Forward kinematics by composing 4x4 homogeneous transforms along each
    body's chain (an independent computation of docs/physics.md section 2's tree)
    gives the same CM, inertia about O and about the CM to 1e-12."""
    ac = _random_aircraft(seed)
    q = np.random.default_rng(seed + 10).normal(size=len(ac.joint_names))
    by = {b.name: b for b in ac.bodies}
    qmap = dict(zip(ac.joint_names, q, strict=True))

    def world(name):
        b = by[name]
        if b.parent is None:
            return np.eye(4)
        return world(b.parent) @ _homogeneous(b.joint.type, b.joint.axis, b.joint.origin, qmap[name])

    m_tot, first, inertia = 0.0, np.zeros(3), np.zeros((3, 3))
    for b in ac.bodies:
        t = world(b.name)
        for m, *x0 in b.mass_elements():
            r = t[:3, :3] @ np.asarray(x0) + t[:3, 3]
            m_tot += m
            first += m * r
            inertia += m * (r @ r * np.eye(3) - np.outer(r, r))
    mp = ac.mass_properties(q)
    assert mp.mass == pytest.approx(m_tot, rel=1e-14)
    assert np.allclose(mp.cm_body, first / m_tot, rtol=0, atol=1e-12 * np.abs(first).max())
    assert np.allclose(mp.inertia_body, inertia, rtol=0, atol=1e-12 * np.abs(inertia).max())
    c = first / m_tot
    assert np.allclose(
        mp.inertia_cm,
        inertia - m_tot * (c @ c * np.eye(3) - np.outer(c, c)),
        rtol=0,
        atol=1e-12 * np.abs(inertia).max(),
    )
