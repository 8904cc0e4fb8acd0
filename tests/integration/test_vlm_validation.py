"""The steady vortex lattice against published and analytic references."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
import pytest

import morphwing as mw
from conftest import lift_slope, rectangular_wing
from morphwing.description.geometry import naca4_mean_line


def test_lift_slope_tends_to_two_pi_as_aspect_ratio_grows():
    """2D limit: CL_alpha -> 2 pi as AR -> infinity (thin-airfoil theory,
    Anderson, Fundamentals of Aerodynamics, 6th ed., Eq. 4.32), approached
    from below and monotonically, as lifting-line theory's 2 pi AR / (AR + 2)
    is (Anderson Eq. 5.69)."""
    slopes = [
        lift_slope(mw.AeroModel(rectangular_wing(ar, spanwise=max(8, ar)))) for ar in (10, 50, 200, 1000)
    ]
    assert all(a < b for a, b in pairwise(slopes))
    assert slopes[-1] < 2 * math.pi
    assert slopes[-1] == pytest.approx(2 * math.pi, rel=0.01)


def test_avl_simple_wing(simple_wing):
    """AVL's 'simple wing' (semispan 7.5, chord 2.2 -> 1.8, tip LE 0.4 aft,
    2 deg incidence, Sref 30, cref 2, bref 15, xref 0.5, alpha 1 deg, 12x1
    uniform panels per side) as published with VortexLattice.jl's tests:
    CL 0.24324, CDi 0.00243, Cm -0.02252. AVL evaluates the force on each
    bound leg the same way; the small differences are AVL's finite vortex
    core and its Trefftz-plane drag."""
    r = mw.analyze(simple_wing, mw.OperatingPoint(speed=30.0, alpha_deg=1.0))
    assert r.CL == pytest.approx(0.24324, rel=2e-3)
    assert r.CD_i == pytest.approx(0.00243, rel=1e-2)
    assert r.CD_i_trefftz == pytest.approx(0.00243, rel=1e-2)
    assert r.Cm == pytest.approx(-0.02252, rel=5e-3)


def test_avl_simple_wing_roll_damping(simple_wing):
    """Roll damping of the simple wing at 12x1: AVL gives Cl_p = -0.5187 per
    unit of p b / (2V) (VortexLattice.jl's published comparison). A positive
    roll rate must give a negative (restoring) rolling moment."""
    model = mw.AeroModel(simple_wing)
    speed, p = 30.0, 0.05
    cl_plus = model.analyze(mw.OperatingPoint(speed, 1.0, rates=(p, 0.0, 0.0))).Cl
    cl_minus = model.analyze(mw.OperatingPoint(speed, 1.0, rates=(-p, 0.0, 0.0))).Cl
    phat = p * simple_wing.reference.span / (2 * speed)
    cl_p = (cl_plus - cl_minus) / (2 * phat)
    assert cl_p == pytest.approx(-0.5187, rel=1e-2)


def test_bertin_smith_swept_wing():
    """Bertin and Smith (Aerodynamics for Engineers, Example 7.2): a 45 deg
    swept wing of aspect ratio 5 and taper 1, four horseshoes per semispan,
    gives CL_alpha = 3.443 per rad."""
    b, c = 5.0, 1.0
    root = mw.Section((0.0, 0.0, 0.0), c)
    tip = mw.Section((-b / 2 * math.tan(math.radians(45.0)), b / 2, 0.0), c)
    surf = mw.Surface("wing", (root, tip), chordwise=1, spanwise=4, mirror=True)
    model = mw.AeroModel(mw.Aircraft("swept", mw.Reference(b * c, b, c), (surf,)))
    assert lift_slope(model) == pytest.approx(3.443, rel=2e-3)


def _elliptic(n: int, b: float = 8.0, c0: float = 1.0) -> mw.AeroModel:
    """Elliptic planform, straight quarter-chord line, n sections per semispan
    at y = (b/2) sin(theta), theta uniform (clustered at the tip)."""
    secs = []
    for eta in np.sin(np.linspace(0.0, math.pi / 2, n + 1)):
        chord = max(c0 * math.sqrt(max(1.0 - eta * eta, 0.0)), 1e-3 * c0)
        secs.append(mw.Section((chord / 4, eta * b / 2, 0.0), chord))
    surf = mw.Surface("wing", tuple(secs), chordwise=1, spanwise=1, mirror=True)
    return mw.AeroModel(mw.Aircraft("elliptic", mw.Reference(math.pi * b * c0 / 4, b, c0), (surf,)))


def test_elliptic_wing_span_efficiency_tends_to_one():
    """An untwisted elliptic planform carries an elliptic load, for which
    CD_i = CL^2 / (pi AR), span efficiency e = 1 (Prandtl's lifting-line
    theory; Anderson Eq. 5.43). Both drag estimates converge to it."""
    errors_trefftz, errors_near = [], []
    for n in (8, 16, 32, 64):
        model = _elliptic(n)
        r = model.analyze(mw.OperatingPoint(30.0, 4.0))
        ar = model.aircraft.reference.span**2 / model.aircraft.reference.area
        errors_trefftz.append(abs(r.CL**2 / (math.pi * ar * r.CD_i_trefftz) - 1.0))
        errors_near.append(abs(r.CL**2 / (math.pi * ar * r.CD_i) - 1.0))
    for errors in (errors_trefftz, errors_near):
        assert all(a > b for a, b in pairwise(errors))
        assert errors[-1] < 0.015


def test_symmetric_flight_has_no_lateral_coefficients(simple_wing):
    """Mirror symmetry: a wing symmetric about the x-z plane at zero sideslip
    and zero roll and yaw rates has CY = Cl = Cn = 0 to round-off."""
    r = mw.analyze(simple_wing, mw.OperatingPoint(30.0, 5.0, rates=(0.0, 0.2, 0.0)))
    for value in (r.CY, r.Cl, r.Cn):
        assert abs(value) < 1e-13


def test_sideslip_gives_antisymmetric_response(simple_wing):
    """Mirror symmetry: +beta and -beta give opposite CY, Cl, Cn and equal CL."""
    model = mw.AeroModel(simple_wing)
    plus = model.analyze(mw.OperatingPoint(30.0, 4.0, beta_deg=5.0))
    minus = model.analyze(mw.OperatingPoint(30.0, 4.0, beta_deg=-5.0))
    assert plus.CL == pytest.approx(minus.CL, rel=1e-12)
    for a, b in ((plus.CY, minus.CY), (plus.Cl, minus.Cl), (plus.Cn, minus.Cn)):
        assert a == pytest.approx(-b, rel=1e-10, abs=1e-15)


def test_mesh_refinement_converges(simple_wing):
    """Refining the lattice (spanwise and chordwise together) converges: the
    successive changes of CL and Cm shrink (Cauchy sequence of the
    discretization)."""
    cls, cms = [], []
    for nc, ns in ((1, 6), (2, 12), (4, 24), (8, 48)):
        base = simple_wing.surfaces[0]
        surf = mw.Surface(base.name, base.sections, chordwise=nc, spanwise=ns, spacing="cosine", mirror=True)
        ac = mw.Aircraft("refined", simple_wing.reference, (surf,))
        r = mw.analyze(ac, mw.OperatingPoint(30.0, 1.0))
        cls.append(r.CL)
        cms.append(r.Cm)
    for values in (cls, cms):
        steps = np.abs(np.diff(values))
        assert steps[-1] < steps[0] / 3
        assert steps[-1] < 1e-3 * abs(values[-1]) or steps[-1] < steps[-2]


def test_camber_zero_lift_angle_tends_to_thin_airfoil_theory():
    """An untwisted NACA 2412 wing has zero lift at the section's zero-lift
    angle, which thin-airfoil theory gives as
    alpha_L0 = -(1/pi) int_0^pi dz/dx (cos theta - 1) dtheta
    (Anderson Eq. 4.61; -2.08 deg for NACA 2412, Abbott and von Doenhoff
    1959). Meshing on the mean line with more chordwise panels converges
    to it."""
    theta = np.linspace(0.0, math.pi, 200_001)
    x, h = 0.5 * (1.0 - np.cos(theta)), 1e-7
    slope = (
        naca4_mean_line("NACA2412", np.clip(x + h, 0, 1)) - naca4_mean_line("NACA2412", np.clip(x - h, 0, 1))
    ) / (2 * h)
    reference = math.degrees(-np.trapezoid(slope * (np.cos(theta) - 1.0), theta) / math.pi)
    assert reference == pytest.approx(-2.077, abs=2e-3)
    errors = []
    for nc in (4, 8, 16, 32):
        model = mw.AeroModel(
            rectangular_wing(8.0, chordwise=nc, spanwise=6, chordwise_spacing="cosine", camber="NACA2412")
        )
        cl0 = model.analyze(mw.OperatingPoint(30.0, 0.0)).CL
        alpha_l0 = -cl0 / lift_slope(model) * 180.0 / math.pi
        errors.append(abs(alpha_l0 - reference))
    assert all(a > b for a, b in pairwise(errors))
    assert errors[-1] < 0.02


def test_lift_acts_up_and_pitch_rate_adds_lift():
    """Signs of docs/physics.md section 1: positive alpha lifts (force along -z); a
    positive pitch rate q on a wing aft of O raises its local angle of attack
    (the air meets it from below), so it adds lift."""
    ac = rectangular_wing(8.0)
    surf = ac.surfaces[0]
    aft = mw.Surface(
        "wing",
        tuple(mw.Section((s.le[0] - 2.0, s.le[1], s.le[2]), s.chord) for s in surf.sections),
        chordwise=1,
        spanwise=8,
        mirror=True,
    )
    model = mw.AeroModel(mw.Aircraft("aft", ac.reference, (aft,)))
    r0 = model.analyze(mw.OperatingPoint(30.0, 3.0))
    rq = model.analyze(mw.OperatingPoint(30.0, 3.0, rates=(0.0, 0.5, 0.0)))
    assert r0.force_body[2] < 0.0 and r0.CL > 0.0
    assert rq.CL > r0.CL


def test_a_symmetric_lattice_solved_as_two_halves_is_the_whole():
    """A lattice that is its own mirror image in y is factored as its two
    half systems (symmetric and antisymmetric circulations, docs/physics.md
    section 5): the circulations and forces of the whole system, to
    round-off, for an onset with sideslip and all three rates."""
    from morphwing import _core

    wing = mw.load_aircraft("examples/simple_wing.toml")
    model = mw.AeroModel(wing)
    whole = _core.VortexLattice(model.corners, model.strip_of_panel, mirror=False)
    op = mw.OperatingPoint(30.0, alpha_deg=4.0, beta_deg=5.0, rates=(0.2, 0.1, -0.1))
    halves = model.analyze(op)
    gamma, force, _ = whole.solve_rigid(op.velocity_body, np.asarray(op.rates), op.density)
    np.testing.assert_allclose(halves.gamma, gamma, rtol=0, atol=1e-13 * np.abs(gamma).max())
    np.testing.assert_allclose(halves.panel_force_body, force, rtol=0, atol=1e-12 * np.abs(force).max())
    assert halves.Cl != 0.0 and halves.CY != 0.0


def test_prandtl_glauert_lattice_is_the_stretched_incompressible_one():
    """The Prandtl-Glauert-Goethert rule (e.g. Katz and Plotkin, Low-Speed
    Aerodynamics, 2nd ed., Sec. 4.8; Drela, Flight Vehicle Aerodynamics,
    Sec. 8.4): a thin wing at Mach M carries the circulations of the
    incompressible wing stretched by 1/beta along x, beta = sqrt(1 - M^2).
    The compressible lattice of a swept, tapered wing equals the
    incompressible lattice of its stretched image (circulations to
    round-off), and a wing of large aspect ratio has the 2D lift slope
    2 pi / beta in the limit (Prandtl-Glauert): its slope grows by 1/beta
    less its 3D correction."""
    import dataclasses

    mach, beta = 0.6, math.sqrt(1.0 - 0.36)
    secs = (mw.Section((0.0, 0.0, 0.0), 1.2), mw.Section((-0.6, 3.0, 0.0), 0.6))
    wing = mw.Surface("w", secs, chordwise=4, spanwise=10, mirror=True)
    ac = mw.Aircraft("swept", mw.Reference(5.4, 6.0, 0.9), (wing,))
    stretched = dataclasses.replace(
        ac,
        surfaces=(
            dataclasses.replace(
                wing,
                sections=tuple(
                    dataclasses.replace(s, le=(s.le[0] / beta, *s.le[1:]), chord=s.chord / beta) for s in secs
                ),
            ),
        ),
    )
    op = mw.OperatingPoint(30.0, 4.0, mach=mach)
    g_m = mw.AeroModel(ac).analyze(op).gamma
    g_s = mw.AeroModel(stretched).analyze(dataclasses.replace(op, mach=0.0)).gamma
    np.testing.assert_allclose(g_m, g_s, rtol=1e-12, atol=1e-14 * np.abs(g_s).max())
    long = mw.AeroModel(rectangular_wing(400.0, spanwise=200))
    slope = [
        (
            long.analyze(mw.OperatingPoint(30.0, 1.0, mach=m)).CL
            - long.analyze(mw.OperatingPoint(30.0, -1.0, mach=m)).CL
        )
        / math.radians(2.0)
        for m in (0.0, mach)
    ]
    # lifting line: the stretched wing's aspect ratio is AR beta, its 3D factor
    # AR beta / (AR beta + 2) against AR / (AR + 2): 0.12 % less at AR 400
    assert slope[1] / slope[0] == pytest.approx(1.0 / beta, rel=3e-3)
    assert slope[1] / slope[0] < 1.0 / beta
    with pytest.raises(mw.InputError, match=r"mach = 1.0 is invalid.*0 <= M < 1"):
        mw.OperatingPoint(30.0, mach=1.0)
