"""A section's twist applied to the panels' normals (``twist_model =
"normal"``, AVL's incidence; docs/physics.md section 5) instead of to the
sections themselves."""

from __future__ import annotations

import dataclasses
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import morphwing as mw
from morphwing.aero import RHO_SEA_LEVEL
from morphwing.errors import ConfigError
from morphwing.flight.model import FlightModel
from morphwing.io.aircraft_file import parse_aircraft


def wing_and_tail(twist_model: str, twist_deg: float = 2.0):
    return parse_aircraft(
        {
            "name": "wing and tail",
            "reference": {"area": 10.0, "span": 10.0, "chord": 1.0, "point": [-0.25, 0.0, 0.0]},
            "surface": [
                {
                    "name": "wing",
                    "sections": [
                        {"le": [0, 0, 0], "chord": 1.0, "twist_deg": twist_deg},
                        {"le": [0, 5, 0], "chord": 1.0, "twist_deg": twist_deg},
                    ],
                    "chordwise": 4,
                    "spanwise": 10,
                    "mirror": True,
                    "twist_model": twist_model,
                },
                {
                    "name": "tail",
                    "sections": [{"le": [-4, 0, -0.1], "chord": 0.6}, {"le": [-4, 1.5, -0.1], "chord": 0.6}],
                    "chordwise": 3,
                    "spanwise": 4,
                    "mirror": True,
                },
            ],
        }
    )


def twisted_gull(extra_deg: float, avl: bool = False):
    """The gull-wing with every section twisted ``extra_deg`` more, in the
    normals; with ``avl``, also cambered (NACA 4412, in the normals), its
    spacing laws AVL's (its vortex and collocation points) and its wings,
    winglets and tail in components of their own (AVL's finite cores)."""
    gull = mw.gull_wing()
    laws = {"uniform": 0.0, "cosine": 1.0, "neg-sine": 2.0, "sine": -2.0}
    parts = {}

    def twisted(s):
        secs = tuple(dataclasses.replace(sec, twist_deg=sec.twist_deg + extra_deg) for sec in s.sections)
        if not avl:
            return dataclasses.replace(s, twist_model="normal", sections=secs)
        secs = tuple(dataclasses.replace(sec, camber="NACA4412") for sec in secs)
        part = s.name.split("_")[-1]  # wing, winglet, ruddervon, section
        return dataclasses.replace(
            s,
            twist_model="normal",
            sections=secs,
            spacing=tuple(laws[x] - 0.3 * (laws[x] > 0) for x in s.spacing),
            chordwise_spacing=laws[s.chordwise_spacing] + 0.7,
            component=parts.setdefault(part, len(parts)),
        )

    surfaces = tuple(twisted(s) for s in gull.surfaces)
    return dataclasses.replace(gull, surfaces=surfaces)


def test_incidence_in_the_normals_is_the_angle_of_attack_of_the_flat_wing():
    """The normal model's wing with twist theta at alpha = 0 has the
    boundary condition of its untwisted wing at alpha = theta: the
    circulations of that wing divided by cos(theta) (a flat lattice induces
    velocity normal to itself only), to round-off; the panels themselves
    are untwisted (flat, in the chord plane), the normals tilted back by
    theta."""
    wing = parse_aircraft(
        {
            "name": "flat",
            "reference": {"area": 10.0, "span": 10.0, "chord": 1.0},
            "surface": [
                {
                    "name": "wing",
                    "sections": [
                        {"le": [0, 0, 0], "chord": 1.0, "twist_deg": 3.0},
                        {"le": [0, 5, 0], "chord": 1.0, "twist_deg": 3.0},
                    ],
                    "chordwise": 4,
                    "spanwise": 8,
                    "mirror": True,
                    "twist_model": "normal",
                }
            ],
        }
    )
    theta = math.radians(3.0)
    assert np.all(wing.panel_corners()[..., 2] == 0.0)
    np.testing.assert_allclose(wing.panel_incidence(), theta, rtol=1e-15)
    turned = mw.AeroModel(wing)
    np.testing.assert_allclose(
        turned.normals, np.tile([-math.sin(theta), 0.0, -math.cos(theta)], (64, 1)), atol=1e-15
    )
    flat = mw.AeroModel(
        dataclasses.replace(
            wing,
            surfaces=(
                dataclasses.replace(
                    wing.surfaces[0],
                    twist_model="geometric",
                    sections=tuple(dataclasses.replace(s, twist_deg=0.0) for s in wing.surfaces[0].sections),
                ),
            ),
        )
    )
    g_turned = turned.analyze(mw.OperatingPoint(30.0, alpha_deg=0.0)).gamma
    g_flat = flat.analyze(mw.OperatingPoint(30.0, alpha_deg=3.0)).gamma
    np.testing.assert_allclose(g_turned * math.cos(theta), g_flat, rtol=1e-12)


def test_the_two_models_differ_where_the_wake_meets_a_tail():
    """Both models give the same lift to first order in the twist; the
    tail's contribution to the pitching moment differs because the turned
    wing (geometric) moves its trailing legs relative to the tail: measured
    here, and both shrink to the same values as the twist goes to zero."""
    op = mw.OperatingPoint(30.0, alpha_deg=5.0)
    r = {m: mw.AeroModel(wing_and_tail(m)).analyze(op) for m in ("geometric", "normal")}
    assert r["normal"].CL == pytest.approx(r["geometric"].CL, rel=1e-3)
    assert r["normal"].Cm != pytest.approx(r["geometric"].Cm, rel=1e-4)
    small = {m: mw.AeroModel(wing_and_tail(m, 0.01)).analyze(op) for m in ("geometric", "normal")}
    assert small["normal"].Cm == pytest.approx(small["geometric"].Cm, rel=1e-5)


def test_the_flight_kernel_flies_the_normals_it_is_given():
    """The flight kernel's lattice carries the incidences, on every body
    (they turn with the panels): the gull-wing with its surfaces twisted 2
    deg in the normals gives, in steady level flight at q0, the aerodynamic
    force of the steady lattice of the same aircraft at the same shape (to
    round-off), and a force other than the untwisted aircraft's."""
    gull = mw.gull_wing()
    twisted = twisted_gull(2.0)
    v = np.array([70.0, 0.0, 2.0])
    fm = FlightModel(twisted, aero="quasi-steady", thrust=0.0)
    nj = len(twisted.joint_names)
    x = np.concatenate([[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], v, [0.0, 0.0, 0.0], twisted.q0, np.zeros(nj)])
    _, rec, rho = fm.record(0.0, x, np.zeros(nj))
    force = rec[dict(fm.record_fields())["aero_force_body"]]
    alpha = math.degrees(math.atan2(v[2], v[0]))
    op = mw.OperatingPoint(float(np.linalg.norm(v)), alpha_deg=alpha, density=rho)
    steady = mw.AeroModel(twisted, q=twisted.q0).analyze(op)
    np.testing.assert_allclose(force, steady.force_body, rtol=1e-10, atol=1e-8)
    plain = mw.AeroModel(gull, q=gull.q0).analyze(op)
    assert abs(steady.force_body[2] - plain.force_body[2]) > 0.05 * abs(plain.force_body[2])
    assert rho == pytest.approx(RHO_SEA_LEVEL, rel=1e-6)


def test_the_twist_model_is_read_written_and_checked():
    """``twist_model`` in the aircraft file: written back by
    aircraft_to_toml, refused with the rule when misspelt; AVL files are
    imported with AVL's (normal) model unless asked otherwise."""
    import tomllib

    ac = wing_and_tail("normal")
    text = mw.aircraft_to_toml(ac)
    back = mw.parse_aircraft(tomllib.loads(text))
    assert [s.twist_model for s in back.surfaces] == ["normal", "geometric"]
    np.testing.assert_array_equal(back.panel_incidence(), ac.panel_incidence())
    data = tomllib.loads(text)
    data["surface"][0]["twist_model"] = "normals"
    with pytest.raises(
        ConfigError, match=r"twist_model = 'normals' is invalid: it must be one of 'geometric', 'normal'"
    ):
        mw.parse_aircraft(data)
    assert wing_and_tail("geometric").panel_incidence() is None
    avl = Path(__file__).resolve().parents[1] / "data" / "keywords.avl"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", mw.MorphwingWarning)  # the file's unsupported keywords
        assert {s.twist_model for s in mw.import_avl(avl).surfaces} == {"normal"}
        assert {s.twist_model for s in mw.import_avl(avl, twist_model="geometric").surfaces} == {"geometric"}
    with pytest.raises(ConfigError, match="twist_model = 'x' is invalid"):
        mw.import_avl(avl, twist_model="x")


@pytest.mark.parametrize("avl", [False, True])
def test_quasi_unsteady_kernel_with_turned_normals_equals_the_reference(avl):
    """docs/physics.md section 6 with turned normals: the quasi-unsteady
    kernel's unsteady term needs the rate of each turned normal as the
    joints move; at a random flight state of the gull-wing twisted 3 deg in
    its normals (and, with ``avl``, cambered in them, on AVL's spacing laws,
    its parts in components of their own), its aerodynamic force and joint
    moments equal the reference composition's (tests/reference: the normal
    rate there from the posed normals' central difference, not the kernel's
    corner velocities; the lattice posed, assembled and solved whole)."""
    from reference.composition import Composition

    twisted = twisted_gull(3.0, avl)
    if avl:
        assert twisted.panel_placement() is not None and twisted.panel_components() is not None
    fm = FlightModel(twisted, aero="quasi-unsteady", thrust=50.0)
    rng = np.random.default_rng(11)
    x = fm.initial_state(
        velocity_body=[66.0, 2.0, 4.0],
        omega_body=0.2 * rng.normal(size=3),
        attitude=[1.0, 0.1, 0.05, -0.2],
        position_ned=[10.0, -3.0, -800.0],
    )
    x[fm.layout.q] += 0.2 * rng.normal(size=fm.layout.n_joints)
    x[fm.layout.qdot] = rng.normal(size=fm.layout.n_joints)
    qdd = 4.0 * rng.normal(size=fm.layout.n_joints)
    _, rec, _ = fm.record(0.0, x, qdd)
    fields = {name: rec[sl] for name, sl in fm.record_fields()}
    ref = Composition(fm)
    _, ev = ref.evaluate(0.0, x, qdd)
    np.testing.assert_allclose(fields["aero_force_body"], ev.aero_force, rtol=1e-9, atol=1e-8)
    jl = ref.joint_loads(x, ev)
    assert np.abs(fields["joint_moment"] - jl.total).max() < 1e-9 * np.abs(jl.total).max()
