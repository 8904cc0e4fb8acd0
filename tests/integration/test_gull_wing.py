"""The shipped gull-wing aircraft against the paper's Tables 2 and 3."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest

import morphwing as mw

# The paper's Table 3 (dr_cm/dq, m/rad, reference configuration), columns in this order.
JOINTS = ("left_wing", "left_winglet", "right_wing", "right_winglet", "left_ruddervon", "right_ruddervon")
TABLE3 = np.array(
    [
        [-0.0056, -0.0014, -0.0056, -0.0014, 0.0034, -0.0034],
        [0.0202, -0.0101, -0.0202, 0.0101, -0.0011, -0.0011],
        [-0.0709, -0.0177, -0.0709, -0.0177, 0.0011, -0.0011],
    ]
)


@pytest.fixture(scope="module")
def aircraft() -> mw.Aircraft:
    return mw.gull_wing()


def test_structure(aircraft):
    """Fuselage, two wings, two winglets, two ruddervons, six actuators."""
    assert set(aircraft.joint_names) == set(JOINTS)
    assert {a.joint for a in aircraft.actuators} == set(JOINTS)
    assert aircraft.reference.area == 0.87 and aircraft.reference.span == 2.0


def test_table3_cm_jacobian(aircraft):
    """Table 3 of the paper (Sec. IV): the CM Jacobian at the reference
    configuration has every sign of the paper and every one of its 18
    entries, ruddervon columns included, within 10 %."""
    order = [aircraft.joint_names.index(j) for j in JOINTS]
    jac = aircraft.mass_properties().cm_jacobian[:, order]
    assert np.all(np.sign(jac) == np.sign(TABLE3))
    rel = np.abs(jac - TABLE3) / np.abs(TABLE3)
    assert rel.max() < 0.10


def test_table2_mass_and_inertia(aircraft):
    """Table 2 of the paper, with Iyy and Izz read transposed (Ixx 10, Iyy 11,
    Izz 17 kg m^2: docs/gull-wing.md says why): about the CM, within 5 %;
    m = 50 kg; Ixz = -1.8 kg m^2 (product sum m x z; tensor entry +1.8,
    docs/physics.md section 2) within 10 %; O is the CM of the reference
    configuration; the identity Ixx + Izz - Iyy = 2 sum m y^2 holds exactly."""
    mp = aircraft.mass_properties()
    assert mp.mass == pytest.approx(50.0, rel=1e-12)
    i = mp.inertia_cm
    for k, target in enumerate((10.0, 11.0, 17.0)):
        assert i[k, k] == pytest.approx(target, rel=0.05)
    assert i[0, 2] == pytest.approx(1.8, rel=0.10)
    assert np.allclose(mp.cm_body, 0.0, atol=1e-9)
    pos, _, _, _, _ = aircraft.compile().element_kinematics(aircraft.q0, np.zeros(6), np.zeros(6))
    # Elements follow body_order, which for this file is the file's order.
    assert aircraft.body_order == tuple(b.name for b in aircraft.bodies)
    masses = np.concatenate([b.mass_elements()[:, 0] for b in aircraft.bodies])
    assert i[0, 0] + i[2, 2] - i[1, 1] == pytest.approx(2 * np.sum(masses * pos[:, 1] ** 2), rel=1e-12)


def test_laterally_and_longitudinally_stable_at_the_trim_point(aircraft):
    """Stability of the trimmed gull-wing (70 m/s, 1000 m), from the exact
    lattice derivatives and the linear model: Cl_beta < 0, Cn_beta > 0,
    Dutch roll damping ratio >= 0.05, roll subsidence stable, spiral stable
    or doubling in 20 s or more, short period and phugoid stable, a positive
    static margin."""
    tr = mw.trim(aircraft, 70.0, 1000.0)
    sd = mw.stability_derivatives(
        aircraft, mw.OperatingPoint(70.0, tr.alpha_deg, density=tr.density), q=tr.q, controls=False
    )
    assert sd["Cl_beta"] < 0 and sd["Cn_beta"] > 0 and sd.static_margin > 0
    lm = mw.linearize(aircraft, tr, commands="frozen")
    assert lm.mode("Dutch roll").damping_ratio >= 0.05
    assert lm.mode("roll subsidence").eigenvalue.real < 0
    spiral = lm.mode("spiral")
    assert spiral.stable or spiral.time_to_double >= 20.0
    for name in ("short period", "phugoid"):
        assert lm.mode(name).stable


def test_positive_angles_raise_the_tips(aircraft):
    """docs/physics.md section 1: a positive joint angle raises the outboard tip; in
    the reference gull configuration the wings are raised (q > 0) and the
    winglets lowered relative to them (q < 0)."""
    q0 = dict(zip(aircraft.joint_names, aircraft.q0, strict=True))
    assert q0["left_wing"] > 0 and q0["right_wing"] > 0
    assert q0["left_winglet"] < 0 and q0["right_winglet"] < 0
    jac = aircraft.mass_properties(np.zeros(6)).cm_jacobian
    for side in ("left_wing", "right_wing", "left_winglet", "right_winglet"):
        assert jac[2, aircraft.joint_names.index(side)] < 0  # raising moves mass up (-z)


def test_most_wing_mass_lies_behind_o(aircraft):
    """docs/physics.md section 7: most of the wings' mass lies behind O (x < 0), which
    makes the first M4 after the flattening command nose-down."""
    pos, _, _, _, _ = aircraft.compile().element_kinematics(aircraft.q0, np.zeros(6), np.zeros(6))
    masses = np.concatenate([b.mass_elements()[:, 0] for b in aircraft.bodies])
    counts = [len(b.mass_elements()) for b in aircraft.bodies]
    body_of = np.repeat([b.name for b in aircraft.bodies], counts)
    wing = np.array(["wing" in n for n in body_of])
    assert np.sum(masses[wing] * pos[wing, 0]) < 0


def test_round_trip(aircraft):
    """io.aircraft_to_toml(aircraft) reads back to an equal aircraft."""
    import tomllib

    assert mw.parse_aircraft(tomllib.loads(mw.io.aircraft_to_toml(aircraft))) == aircraft


def test_surfaces_move_with_their_bodies(aircraft):
    """Panel corners at q are the q = 0 mesh moved rigidly by each body's
    pose: at q = 0 they are the described mesh; at q0 a wing panel keeps its
    distance to its hinge axis and the raised wing's tip is above (-z) its root."""
    flat = aircraft.panel_corners(np.zeros(6))
    meshes = np.concatenate([m.panel_corners() for m in aircraft.meshes()])
    assert np.array_equal(flat, meshes)
    gull = aircraft.panel_corners()
    body = {b.name: b for b in aircraft.bodies}["right_wing"]
    axis = np.asarray(body.joint.axis) / np.linalg.norm(body.joint.axis)
    origin = np.asarray(body.joint.origin)
    n_before = sum(
        s.n_panels for s in aircraft.surfaces[: [s.name for s in aircraft.surfaces].index("right_wing")]
    )
    sl = slice(
        n_before,
        n_before + aircraft.surfaces[[s.name for s in aircraft.surfaces].index("right_wing")].n_panels,
    )

    def dist(p):
        d = p - origin
        return np.linalg.norm(d - (d @ axis)[..., None] * axis, axis=-1)

    assert np.allclose(dist(gull[sl]), dist(flat[sl]), rtol=0, atol=1e-12)
    pts = gull[sl].reshape(-1, 3)
    tip, root = pts[pts[:, 1].argmax()], pts[pts[:, 1].argmin()]
    assert tip[2] < root[2] - 0.1  # raised by 26 deg over 0.32 m: 0.14 m higher


def test_cli_analyses_a_configuration(capsys):
    """`morphwing aero FILE --q-deg ...` poses the surfaces; flat wings lift
    more than the gull configuration at the same angle of attack."""
    import json

    from morphwing.cli import main

    path = str(resources.files("morphwing") / "data" / "gull_wing.toml")
    assert main(["aero", path, "--speed", "70", "--alpha-deg", "3", "--json"]) == 0
    gull = json.loads(capsys.readouterr().out)
    assert main(["aero", path, "--speed", "70", "--alpha-deg", "3", "--json", "--q-deg", *["0"] * 6]) == 0
    flat = json.loads(capsys.readouterr().out)
    assert flat["CL"] > gull["CL"] > 0
    assert main(["aero", path, "--speed", "70", "--q-deg", "0", "0"]) == 2


def test_panel_point_kinematics_match_finite_differences(aircraft):
    """Panel points move with their bodies: the velocity x_dot = sum_j
    x_{i,j} qdot_j (docs/physics.md section 5) and the Jacobian x_{i,j} agree with
    central differences of the posed panel corners."""
    model = aircraft.compile()
    order = aircraft.body_order
    corners = np.concatenate([m.panel_corners() for m in aircraft.meshes()])
    body = np.concatenate([[order.index(s.body or order[0])] * s.n_panels for s in aircraft.surfaces])
    pts0 = np.ascontiguousarray(corners[:, 0, :])
    q = aircraft.q0 + 0.1
    qdot = np.array([0.5, -1.0, 0.2, 0.4, 0.8, -0.3])
    pos, vel, jac = model.point_kinematics(body.astype(np.int64), pts0, q, qdot)
    assert np.allclose(pos, aircraft.panel_corners(q)[:, 0, :], rtol=0, atol=1e-14)
    h = 1e-6
    fd = (aircraft.panel_corners(q + h * qdot)[:, 0, :] - aircraft.panel_corners(q - h * qdot)[:, 0, :]) / (
        2 * h
    )
    assert np.allclose(vel, fd, rtol=0, atol=1e-7 * np.abs(vel).max())
    assert np.allclose(np.einsum("pjk,j->pk", jac, qdot), vel, rtol=0, atol=1e-14)


def test_plot_aircraft(tmp_path):
    """`morphwing plot-aircraft` draws the gull-wing and writes the picture."""
    from morphwing.cli import main

    path = str(resources.files("morphwing") / "data" / "gull_wing.toml")
    out = tmp_path / "gull.png"
    assert main(["plot-aircraft", path, "-o", str(out)]) == 0
    assert out.stat().st_size > 20_000
    assert main(["plot-aircraft", path, "--q-deg", "0", "-o", str(out)]) == 2
