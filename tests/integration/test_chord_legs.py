"""Trailing legs along the chord (``trailing_legs = "chord"``): the
horseshoes of a panel turned about an axis normal to it, as a variable-sweep
wing's outer panel, leave along their strip's side edges to the trailing
edge (docs/physics.md section 5)."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

import morphwing as mw
from morphwing import _core
from morphwing.flight.model import FlightModel
from morphwing.io.aircraft_file import parse_aircraft

RHO, U = 1.2, 30.0


def swing_wing(legs: str = "chord", chordwise: int = 4, spanwise: int = 6, components: bool = False):
    """A 3-m wing of 0.35-m chord: a 1-m centre panel and two 1-m outer
    panels on pivots about z at their roots' trailing-edge corners (so that
    sweeping opens a gap at the leading edge instead of overlapping the
    centre panel)."""
    surfaces = []
    for k, (name, y0, y1) in enumerate((("left", -1.5, -0.5), ("center", -0.5, 0.5), ("right", 0.5, 1.5))):
        surfaces.append(
            {
                "name": name,
                "body": name,
                "sections": [{"le": [0.1, y0, 0.0], "chord": 0.35}, {"le": [0.1, y1, 0.0], "chord": 0.35}],
                "chordwise": chordwise,
                "spanwise": spanwise,
                "trailing_legs": legs,
                **({"component": k} if components else {}),
            }
        )
    inertia = [[0.05, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.05]]
    bodies = [
        {"name": "center", "mass": 5.0, "cm": [0.0, 0.0, 0.0], "inertia": inertia},
        *(
            {
                "name": side,
                "parent": "center",
                "joint": {"type": "revolute", "axis": [0.0, 0.0, 1.0], "origin": [-0.25, 0.5 * sign, 0.0]},
                "mass": 0.5,
                "cm": [-0.1, sign, 0.0],
                "inertia": inertia,
            }
            for side, sign in (("left", -1.0), ("right", 1.0))
        ),
    ]
    data = {
        "name": "swing",
        "reference": {"area": 1.05, "span": 3.0, "chord": 0.35},
        "body": bodies,
        "surface": surfaces,
        "actuator": [{"joint": j, "omega": 10.0, "zeta": 0.8} for j in ("left", "right")],
    }
    return parse_aircraft(tomllib.loads(_toml(data)))


def _toml(data) -> str:
    """``data`` as TOML (inline tables; enough for the aircraft above)."""

    def value(v):
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + " }"
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        if isinstance(v, str):
            return f'"{v}"'
        return repr(v)

    lines = []
    for key, v in data.items():
        if isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                lines.append(f"[[{key}]]")
                lines += [f"{k} = {value(x)}" for k, x in item.items()]
        elif isinstance(v, dict):
            lines.append(f"[{key}]")
            lines += [f"{k} = {value(x)}" for k, x in v.items()]
        else:
            lines.insert(0, f"{key} = {value(v)}")
    return "\n".join(lines)


def _swept(deg: float) -> np.ndarray:
    """(left, right) joint angles sweeping both outer panels back by ``deg``
    (about +z, down: the right tip moves aft for q > 0)."""
    return np.radians([-deg, deg])


def test_chord_legs_are_the_straight_legs_where_the_chords_lie_along_x():
    """Where every chord lies along the trailing direction the legs along
    the side edges and the legs along -x are the same lines: the same
    circulations and forces to round-off."""
    op = mw.OperatingPoint(U, alpha_deg=3.0, density=RHO)
    a = mw.AeroModel(swing_wing("chord")).analyze(op)
    b = mw.AeroModel(swing_wing("straight")).analyze(op)
    np.testing.assert_allclose(a.gamma, b.gamma, rtol=0, atol=1e-12 * np.abs(b.gamma).max())
    np.testing.assert_allclose(
        a.panel_force_body, b.panel_force_body, rtol=0, atol=1e-12 * np.abs(b.panel_force_body).max()
    )
    assert a.CD_i_trefftz == pytest.approx(b.CD_i_trefftz, rel=1e-12)


def _ring_lift(ac, q, dt: float, alpha: float) -> float:
    """CL of the unsteady ring lattice's steady flight (its wake laid along
    the path; rings whose side segments follow the panels' side edges)."""
    v = U * np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    flight = FlightModel(ac, aero="unsteady", dt=dt, steps=2, gravity=False, density=RHO)
    fields = dict(flight.record_fields())
    _, rec, _ = flight.record_at(0.0, flight.initial_state(velocity_body=v, q=q), np.zeros(2), np.zeros(6))
    f = rec[fields["aero_force_body"]]
    return -(f[2] * math.cos(alpha) - f[0] * math.sin(alpha)) / (0.5 * RHO * U**2 * ac.reference.area)


def test_the_ring_lattice_converges_to_the_chord_legs_on_a_swept_panel():
    """A steady ring lattice is a horseshoe lattice whose legs run along the
    panels' side edges (a ring's side segments; the sum of the rings of a
    strip, docs/physics.md section 5): with the outer panels swept 30 deg,
    the unsteady lattice's steady flight converges to the chord-leg lattice
    (trailing direction along the flight path, as its wake) at first order
    in its shedding line's offset behind the trailing edge (a quarter of
    U dt): the difference halves with dt and falls below 1e-3, while the
    straight legs, crossing the neighbouring strips' rear panels, are off by
    more than a tenth."""
    alpha = math.radians(1.0)
    op = mw.OperatingPoint(U, alpha_deg=1.0, density=RHO)
    trailing = (-math.cos(alpha), 0.0, -math.sin(alpha))
    q = _swept(30.0)
    chord = mw.AeroModel(swing_wing("chord"), q=q, trailing=trailing).analyze(op).CL
    straight = mw.AeroModel(swing_wing("straight"), q=q, trailing=trailing).analyze(op).CL
    ac = swing_wing("chord")
    diffs = [abs(_ring_lift(ac, q, dt, alpha) / chord - 1.0) for dt in (0.002, 0.001, 0.0005)]
    assert 1.6 < diffs[0] / diffs[1] < 2.4 and 1.6 < diffs[1] / diffs[2] < 2.4
    assert diffs[-1] < 1e-3
    assert abs(straight / chord - 1.0) > 0.1


def test_lift_falls_smoothly_with_sweep():
    """Sweeping the outer panels back lowers the lift at a fixed angle of
    attack (the swept panels' lift slope falls with the cosine of their
    sweep): with chord legs CL falls monotonically from 4 to 40 deg, by
    steps within a factor of 3 of each other; the straight legs' CL jumps
    (in sign, even) where their legs pass the rear panels' collocation
    points."""
    op = mw.OperatingPoint(U, alpha_deg=4.0, density=RHO)

    def lift(legs):
        ac = swing_wing(legs)
        return np.array([mw.AeroModel(ac, q=_swept(d)).analyze(op).CL for d in range(4, 41, 4)])

    steps = np.diff(lift("chord"))
    assert (steps < 0).all() and np.abs(steps).max() < 3 * np.abs(steps).min()
    assert not (np.diff(lift("straight")) < 0).all()


def test_the_mirrored_half_systems_keep_the_chord_legs():
    """A lattice that is its own mirror image is solved as two half systems
    (docs/physics.md section 5): with chord legs on swept panels, the same
    circulations as the whole system to round-off."""
    ac = swing_wing("chord")
    corners = np.ascontiguousarray(ac.panel_corners(_swept(25.0)), dtype=float)
    args = (corners, ac.strip_of_panel(), [-1.0, 0.0, 0.0])
    legs = ac.panel_chord_legs()
    v = U * np.array([math.cos(0.05), 0.0, math.sin(0.05)])
    whole = _core.VortexLattice(*args, mirror=False, chord_legs=legs).solve_rigid(v, np.zeros(3), RHO)[0]
    halves = _core.VortexLattice(*args, mirror=True, chord_legs=legs)
    assert halves.mirrored
    np.testing.assert_allclose(
        halves.solve_rigid(v, np.zeros(3), RHO)[0], whole, rtol=0, atol=1e-12 * np.abs(whole).max()
    )


def test_the_flight_kernel_sees_the_chord_legs():
    """The flight kernel's lattice is the steady analysis's: at a swept
    shape the aerodynamic force of a state is the steady analysis's at the
    same flow (the onset of the body's velocity alone)."""
    ac = swing_wing("chord")
    q = _swept(30.0)
    alpha = math.radians(3.0)
    v = U * np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    flight = FlightModel(ac, aero="quasi-steady", gravity=False, density=RHO)
    fields = dict(flight.record_fields())
    _, rec, _ = flight.record_at(0.0, flight.initial_state(velocity_body=v, q=q), np.zeros(2), np.zeros(6))
    steady = mw.AeroModel(ac, q=q).analyze(mw.OperatingPoint(U, alpha_deg=3.0, density=RHO))
    f = rec[fields["aero_force_body"]]
    np.testing.assert_allclose(f, steady.force_body, rtol=0, atol=1e-10 * np.abs(steady.force_body).max())


def test_chord_legs_round_trip_through_the_aircraft_file(tmp_path):
    ac = swing_wing("chord")
    path = tmp_path / "swing.toml"
    path.write_text(mw.aircraft_to_toml(ac), encoding="utf-8")
    back = mw.load_aircraft(path)
    assert back.to_dict() == ac.to_dict() and back.panel_chord_legs().all()


def test_bad_trailing_legs_are_refused_by_name():
    with pytest.raises(mw.ConfigError, match="trailing_legs"):
        swing_wing("curved")
    with pytest.raises(mw.MorphwingError, match="chord legs"):
        mw.AeroModel(swing_wing("chord", components=True))
