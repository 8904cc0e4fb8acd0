"""AVL files against AVL's own numbers.

The reference numbers in tests/data/avl/reference.json are AVL 3.x's
(M. Drela and H. Youngren's Athena Vortex Lattice, as compiled in the
``optvl`` 2.5.0 wheel on PyPI), produced by scripts/avl_reference.py on the
files beside them at their own Mach numbers (0, and 0.6 for the
Prandtl-Glauert lattice of compressible.avl): totals, strip forces and
stability derivatives at three run cases each, with sideslip and
stability-axis rates. The files are the project's
own: written by hand, two to cover AVL's keywords (spacing laws cosine, sine
and blends chordwise and spanwise, per-section and surface-level counts, an
anisotropic SCALE, TRANSLATE, ANGLE, Ainc, NACA camber, YDUPLICATE, a
centreline fin, COMPONENT and INDEX, CONTROL lines, comments, annotations,
abbreviated keywords, a Fortran D exponent, a NOWAKE plate, CLAF), one at
Mach 0.6 and one on a symmetry plane (iYsym = 1); and two written by
``aircraft_to_avl`` from this repository's aircraft.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import morphwing as mw
from conftest import REPO

DATA = REPO / "tests" / "data" / "avl"
REFERENCE = json.loads((DATA / "reference.json").read_text(encoding="utf-8"))
#: AVL's numbers and morphwing's agree to 1e-8 (AVL's own constants are
#: rounded: its influence coefficients are 1 + 5.7e-9 times the exact ones).
TOL = 1e-7
#: Except beside a bound leg's line: AVL drops a bound leg's velocity at
#: points very close to the leg's line beyond its ends. The gull-wing's
#: wings start where its centre section ends, so the first strips of each
#: wing have force points 6e-7 m (and 5e-6 m) off the extension of the
#: centre section's bound legs: at the first, AVL leaves out 0.0177 of
#: -66.649 m/s per unit circulation (a 40-digit evaluation gives morphwing's
#: -66.64914). The first strip's forces differ by up to 5.4e-5, the
#: second's by 7.7e-7, the totals by up to 3.3e-7 (CD).
ROOT_TOL = {"export_gull_wing.avl": (1e-6, 1e-4)}

_LAW = {"uniform": 0.0, "cosine": 1.0, "neg-sine": 2.0, "sine": -2.0}


def _as_avl(s: mw.Surface) -> mw.Surface:
    """The surface with AVL's spacing parameters for morphwing's named laws
    (AVL's laws and points) and its twist in the normals."""
    return dataclasses.replace(
        s,
        twist_model="normal",
        spacing=tuple(_LAW.get(x, x) for x in s.spacing),
        chordwise_spacing=_LAW.get(s.chordwise_spacing, s.chordwise_spacing),
    )


def _exported() -> dict[str, tuple[mw.Aircraft, np.ndarray]]:
    gull = mw.gull_wing()
    gull = dataclasses.replace(gull, surfaces=tuple(_as_avl(s) for s in gull.surfaces))
    slid = mw.load_aircraft(REPO / "examples" / "sliding_wing.toml")
    slid = dataclasses.replace(slid, surfaces=tuple(_as_avl(s) for s in slid.surfaces))
    return {
        "export_gull_wing.avl": (gull, np.zeros(len(gull.joint_names))),
        "export_sliding_wing.avl": (slid, slid.q0),
    }


def _strip_forces(model: mw.AeroModel, result) -> tuple[np.ndarray, np.ndarray]:
    """(strip force (n_strips, 3) N, body axes; each strip's leading-edge
    point at its collocation points' spanwise station, as AVL lists it)."""
    strips = model.strip_of_panel
    force = np.zeros((strips.max() + 1, 3))
    np.add.at(force, strips, result.panel_force_body)
    placement = model.aircraft.panel_placement()
    fs = np.full(strips.size, 0.5) if placement is None else placement[:, 2]
    corners = model.corners
    le = (1.0 - fs)[:, None] * corners[:, 0] + fs[:, None] * corners[:, 1]
    first = np.unique(strips, return_index=True)[1]
    return force, le[first]


#: The files' Mach numbers (their headers'; the others' are 0).
MACH = {"compressible.avl": 0.6}


def _import(name: str) -> mw.Aircraft:
    """The file imported as it is; the warnings it gives are its own:
    CONTROL lines read but not imported, a Mach number to give the run
    cases."""
    expected = {"wing_tail_fin.avl": "CONTROL", "compressible.avl": "Mach 0.6 is a run-case value"}
    if name not in expected:
        return mw.import_avl(DATA / name)  # any warning fails the test (filterwarnings = error)
    with pytest.warns(mw.MorphwingWarning, match=expected[name]):
        return mw.import_avl(DATA / name)


def _check(aircraft: mw.Aircraft, q, cases: list[dict], name: str) -> None:
    tol_total, tol_root = ROOT_TOL.get(name, (TOL, TOL))
    mach = MACH.get(name, 0.0)
    model = mw.AeroModel(aircraft, q=q)
    ref = aircraft.reference
    for case in cases:
        alpha, beta, p, qq, r = case["case"]
        op = mw.avl_operating_point(aircraft, alpha, beta, p, qq, r, mach=mach)
        res = model.analyze(op)
        qs = op.dynamic_pressure * ref.area
        a = math.radians(alpha)
        fx, _, fz = res.force_body / qs
        ours = {
            "CL": res.CL,
            "Cl": res.Cl,
            "Cm": res.Cm,
            "Cn": res.Cn,
            # AVL's: along the stability x axis, its CDp included ([drag] cd0)
            "CD": -(fx * math.cos(a) + fz * math.sin(a)) + aircraft.drag.cd0,
            # AVL's CDp acts along the air's velocity: -CDp sin(beta) sideways
            "CY": res.CY - aircraft.drag.cd0 * math.sin(math.radians(beta)),
        }
        for key, value in case["totals"].items():
            assert ours[key] == pytest.approx(value, abs=tol_total), (case["case"], key)
        force, le = _strip_forces(model, res)
        avl = [s for s in case["strips"].values()]
        avl_le = np.concatenate([np.asarray(s["le"]) for s in avl]) * np.array([-1.0, 1.0, -1.0])
        area = np.concatenate([np.asarray(s["chord"]) * np.asarray(s["width"]) for s in avl])
        cf = np.concatenate([np.asarray(s["CF"]) for s in avl]) * np.array([-1.0, 1.0, -1.0])
        assert len(avl_le) == len(le), "strip count"
        # the same strips: each of AVL's at one of ours
        d = np.linalg.norm(avl_le[:, None, :] - le[None, :, :], axis=2)
        match = d.argmin(axis=1)
        assert d[np.arange(len(match)), match].max() < 1e-8 * max(1.0, ref.span)
        assert len(set(match.tolist())) == len(match)
        ours_cf = force[match] / (op.dynamic_pressure * area[:, None])
        error = np.abs(ours_cf - cf).max(axis=1)
        # the first two strips beside the gull-wing's centre section (|y| = 0.08)
        root = np.abs(np.abs(avl_le[:, 1]) - 0.08) < 0.015 if name in ROOT_TOL else np.zeros(len(cf), bool)
        assert error[~root].max() < TOL, (case["case"], error[~root].max())
        assert error[root].max(initial=0.0) < tol_root, (case["case"], error[root].max())


@pytest.mark.parametrize("name", ["wing_tail_fin.avl", "kinked_one_component.avl", "compressible.avl"])
def test_avl_files_give_avls_numbers(name):
    """Reference: AVL 3.x (optvl 2.5.0, scripts/avl_reference.py). An AVL file
    imported as it is gives AVL's CL, CY, Cl, Cm, Cn, CD and each strip's
    force to 1e-7 (measured: 1e-8): AVL's spacing laws with its vortex and
    collocation points, its incidence and camber in the normals, its
    surface-level spacing with sections on strip edges, its components'
    finite cores, its NOWAKE strips, its stability-axis rates about the
    reference point, its Prandtl-Glauert lattice at Mach 0.6."""
    aircraft = _import(name)
    if name == "wing_tail_fin.avl":  # NOWAKE: the plate's strips carry no net circulation
        assert [s.wake for s in aircraft.surfaces] == [True, True, True, False]
        model = mw.AeroModel(aircraft)
        gamma = model.analyze(mw.avl_operating_point(aircraft, 4.0)).gamma
        plate = np.unique(model.strip_of_panel[-aircraft.surfaces[-1].n_panels :])
        sums = [gamma[model.strip_of_panel == k].sum() for k in plate]
        assert np.abs(sums).max() < 1e-12 * np.abs(gamma).max()
    _check(aircraft, None, REFERENCE["files"][name], name)


@pytest.mark.parametrize("name", ["export_gull_wing.avl", "export_sliding_wing.avl"])
def test_aircraft_written_to_avl_give_avls_numbers(name):
    """Reference: AVL 3.x (optvl 2.5.0) on the files aircraft_to_avl wrote
    (scripts/avl_reference.py export). The export of today is those files,
    and morphwing's analysis of the aircraft itself (not of the file read
    back) gives AVL's numbers to 1e-7: AVL reads the aircraft as morphwing
    has it, all its surfaces in one component."""
    aircraft, q = _exported()[name]
    assert (
        aircraft.to_avl(q) == mw.aircraft_to_avl(aircraft, q=q) == (DATA / name).read_text(encoding="utf-8")
    )
    _check(aircraft, q, REFERENCE["files"][name], name)


#: AVL's stability derivatives (its ``ST`` names) and morphwing's.
_DERIVATIVES = {
    "dCL/dalpha": ("derivatives", "CL_alpha"),
    "dCm/dalpha": ("derivatives", "Cm_alpha"),
    "dCY/dbeta": ("derivatives", "CY_beta"),
    "dCl'/dbeta": ("stability_axis", "Cl_s_beta"),
    "dCn'/dbeta": ("stability_axis", "Cn_s_beta"),
    "dCL/dq'": ("stability_axis", "CL_q"),
    "dCm/dq'": ("stability_axis", "Cm_q"),
    "dCY/dp'": ("stability_axis", "CY_p_s"),
    "dCl'/dp'": ("stability_axis", "Cl_s_p_s"),
    "dCn'/dp'": ("stability_axis", "Cn_s_p_s"),
    "dCY/dr'": ("stability_axis", "CY_r_s"),
    "dCl'/dr'": ("stability_axis", "Cl_s_r_s"),
    "dCn'/dr'": ("stability_axis", "Cn_s_r_s"),
}


@pytest.mark.parametrize(
    "name", ["wing_tail_fin.avl", "kinked_one_component.avl", "compressible.avl", "export_sliding_wing.avl"]
)
def test_stability_derivatives_equal_avls(name):
    """Reference: AVL 3.x's stability derivatives (optvl 2.5.0,
    scripts/avl_reference.py) at alpha 4 deg without sideslip or rates:
    morphwing's exact derivatives of the same lattice give AVL's CLa, Cma,
    CYb, Clb, Cnb, CLq, Cmq and the stability-axis p and r columns to 1e-7
    relative (measured: 6e-9), across components. (At non-zero rates AVL's
    alpha derivatives hold the stability-axis rates, which turn with alpha;
    morphwing's hold the body rates.)"""
    aircraft, q = _exported()[name] if name.startswith("export") else (_import(name), None)
    case = REFERENCE["files"][name][0]
    assert case["case"] == [4.0, 0.0, 0.0, 0.0, 0.0]
    op = mw.avl_operating_point(aircraft, 4.0, mach=MACH.get(name, 0.0))
    sd = mw.stability_derivatives(aircraft, op, q=q, controls=False)
    for avl_name, (table, ours) in _DERIVATIVES.items():
        value = getattr(sd, table)[ours]
        assert value == pytest.approx(case["stability"][avl_name], rel=1e-7, abs=1e-9), avl_name


def test_an_imported_avl_file_round_trips_through_the_aircraft_file(tmp_path):
    """What the import makes of AVL's lattice (spacing parameters, the
    whole-surface layout with its SCALE, components, NOWAKE) is kept by
    aircraft_to_toml: read back, the same panels, placements, incidences,
    components and wake flags, and the same coefficients; written back to
    AVL and read again, the same panels and placements."""
    import tomllib

    for name in ("wing_tail_fin.avl", "kinked_one_component.avl"):
        ac = _import(name)
        back = mw.parse_aircraft(tomllib.loads(mw.aircraft_to_toml(ac)))
        for get in (
            "panel_corners",
            "panel_placement",
            "panel_incidence",
            "panel_components",
            "panel_no_wake",
        ):
            a, b = getattr(ac, get)(), getattr(back, get)()
            assert (a is None and b is None) or np.array_equal(a, b), (name, get)
        op = mw.avl_operating_point(ac, 5.0, -2.0, 0.02, 0.01, -0.01)
        assert mw.AeroModel(back).analyze(op).CL == mw.AeroModel(ac).analyze(op).CL
        # and written back to AVL: its SCALE kept for the whole-surface layout
        path = tmp_path / name
        path.write_text(ac.to_avl(), encoding="utf-8")
        again = mw.import_avl(path)
        np.testing.assert_allclose(again.panel_corners(), ac.panel_corners(), atol=1e-12)
        np.testing.assert_allclose(again.panel_placement(), ac.panel_placement(), atol=1e-12)


def test_what_the_avl_lattice_does_not_reach_is_refused():
    """The Prandtl-Glauert lattice stretches x: trailing legs off the x axis
    are refused with a Mach number; the unsteady lattice has its own ring
    placement and no components: an AVL-laid aircraft is refused there."""
    ac = _import("kinked_one_component.avl")
    model = mw.AeroModel(ac, trailing=(-0.99, 0.0, -0.1))
    with pytest.raises(mw.InputError, match="trailing legs must run along the body's x axis"):
        model.analyze(mw.OperatingPoint(30.0, 2.0, mach=0.5))
    with pytest.raises(mw.InputError, match="named spacing laws"):
        mw.fly_prescribed(ac, mw.PrescribedMotion.steady(30.0, 2.0), t_end=0.1, dt=0.01)


def test_a_symmetry_plane_is_the_mirrored_aircraft():
    """Reference: AVL 3.x (optvl 2.5.0) on tests/data/avl/symmetry_plane.avl,
    half an aircraft on a symmetry plane at y = 0 (iYsym = 1): imported with
    every surface mirrored (and a warning), it gives AVL's totals and
    stability derivatives in symmetric flight (alpha 4 deg, no sideslip or
    rates) to 1e-7; AVL keeps only the symmetric part of an asymmetric flow
    (its CY, Cl, Cn stay 0 in sideslip), morphwing the whole."""
    with pytest.warns(mw.MorphwingWarning, match="iYsym = 1"):
        aircraft = mw.import_avl(DATA / "symmetry_plane.avl")
    assert all(s.mirror for s in aircraft.surfaces)
    case, sideslip = REFERENCE["files"]["symmetry_plane.avl"][:2]
    res = mw.AeroModel(aircraft).analyze(mw.avl_operating_point(aircraft, 4.0))
    for key in ("CL", "Cm", "CY", "Cl", "Cn"):
        assert getattr(res, key) == pytest.approx(case["totals"][key], abs=TOL), key
    assert sideslip["totals"]["CY"] == 0.0 and sideslip["totals"]["Cl"] == 0.0
    sd = mw.stability_derivatives(aircraft, mw.avl_operating_point(aircraft, 4.0), controls=False)
    for avl_name in ("dCL/dalpha", "dCm/dalpha", "dCL/dq'", "dCm/dq'"):
        table, ours = _DERIVATIVES[avl_name]
        assert getattr(sd, table)[ours] == pytest.approx(case["stability"][avl_name], rel=1e-7), avl_name
