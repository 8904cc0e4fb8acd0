"""Strip loads as section data define them (per unit span in the y-z plane,
on the streamwise chord): the strips' chord x width add up to the surface's
area seen along x on swept, tapered, dihedral and gull surfaces, and the
strip lift coefficients integrate back to the wing's CL."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import morphwing as mw


def _wing(sections, spanwise=(8,), chordwise=4, area=None, span=None, chord=1.0):
    surf = mw.Surface("wing", tuple(sections), chordwise=chordwise, spanwise=spanwise, mirror=True)
    return mw.Aircraft("wing", mw.Reference(area or 1.0, span or 1.0, chord), (surf,))


def _trapezoid_area(sections) -> float:
    """Both halves' area seen along x: sum over intervals of the mean chord
    times the interval's length in the y-z plane (exact for straight
    leading and trailing edges between sections)."""
    total = 0.0
    for a, b in itertools.pairwise(sections):
        dy, dz = b.le[1] - a.le[1], b.le[2] - a.le[2]
        total += 0.5 * (a.chord + b.chord) * math.hypot(dy, dz)
    return 2.0 * total


CASES = {
    # 45 deg swept, untapered (the case where bound-leg widths over-count by 1/cos 45)
    "swept": [mw.Section((0.0, 0.0, 0.0), 1.0), mw.Section((2.5, 2.5, 0.0), 1.0)],
    # swept and tapered
    "tapered": [mw.Section((0.0, 0.0, 0.0), 1.5), mw.Section((1.2, 3.0, 0.0), 0.6)],
    # 10 deg dihedral, unswept
    "dihedral": [
        mw.Section((0.0, 0.0, 0.0), 1.0),
        mw.Section((0.0, 2.0, -2.0 * math.tan(math.radians(10))), 1.0),
    ],
    # gull: anhedral inboard, dihedral outboard, swept
    "gull": [
        mw.Section((0.0, 0.0, 0.0), 1.2),
        mw.Section((0.3, 0.8, 0.25), 1.0),
        mw.Section((0.8, 2.0, -0.1), 0.7),
    ],
}


@pytest.mark.parametrize("name", list(CASES))
def test_strip_areas_add_up_to_the_surface_area(name):
    """Sum over strips of chord x width = the surfaces' area in the y-z
    projection of their span (planform area for a flat wing, the area in
    the wing's own planes for dihedral and gull ones), to round-off: the
    geometry's own identity, independent of the lattice's resolution. The
    strip-normal pair (width along the bound leg, chord normal to it) spans
    the same area."""
    secs = CASES[name]
    spanwise = (8,) * (len(secs) - 1)
    ac = _wing(secs, spanwise=spanwise)
    s = mw.AeroModel(ac).analyze(mw.OperatingPoint(30.0, 4.0)).spanwise
    expected = _trapezoid_area(secs)
    assert float(np.sum(s.chord * s.width)) == pytest.approx(expected, rel=1e-12)
    assert float(np.sum(s.chord_normal * s.width_along_bound)) == pytest.approx(expected, rel=1e-12)
    if name == "swept":
        # the bound leg runs along the sweep: 1/cos 45 longer than the span
        np.testing.assert_allclose(s.width_along_bound, s.width * math.sqrt(2.0), rtol=1e-12)
        np.testing.assert_allclose(s.chord_normal, s.chord / math.sqrt(2.0), rtol=1e-12)


@pytest.mark.parametrize("name", ["swept", "tapered"])
def test_strip_lift_coefficients_integrate_to_the_wing_lift(name):
    """On a flat wing the strips' lift is the wing's lift, so the strip cl
    averaged over the strip areas (chord x width) is the wing's CL on its
    planform area: true only if cl is per unit span in the y-z plane on the
    streamwise chord (with the bound-leg width the average comes out
    cos(sweep) low: 0.71 CL at 45 deg)."""
    secs = CASES[name]
    area = _trapezoid_area(secs)
    ac = _wing(secs, area=area, span=2.0 * secs[-1].le[1])
    r = mw.AeroModel(ac).analyze(mw.OperatingPoint(30.0, 4.0))
    s = r.spanwise
    assert float(np.average(s.cl, weights=s.chord * s.width)) == pytest.approx(r.CL, rel=1e-10)
    if name == "swept":
        # mid-semispan, a constant-chord swept wing's section cl is near its CL
        mid = np.argmin(np.abs(s.point[:, 1] - 1.25))
        assert 0.8 * r.CL < s.cl[mid] < 1.2 * r.CL


def test_deferred_strip_loads_and_trefftz_drag_are_those_of_their_solution():
    """The strip loads and the Trefftz drag are computed when first asked for,
    from the solution they belong to: a result read after later solves of
    the same model still gives its own (the lift per strip sums to its CL
    times q S, and a fresh model's result agrees to round-off); a pickled
    result carries them."""
    import pickle

    ac = _wing((mw.Section((0.0, 0.0, 0.0), 1.0), mw.Section((-0.3, 2.0, 0.2), 0.6)), area=3.2, span=4.0)
    model = mw.AeroModel(ac)
    first = model.analyze(mw.OperatingPoint(30.0, 3.0))
    for alpha in (5.0, 7.0, -2.0):
        model.analyze(mw.OperatingPoint(30.0, alpha))
    fresh = mw.AeroModel(ac).analyze(mw.OperatingPoint(30.0, 3.0))
    s = first.spanwise
    q = first.operating_point.dynamic_pressure
    assert np.nansum(s.lift_per_span * s.width) == pytest.approx(first.CL * q * 3.2, rel=1e-12)
    np.testing.assert_allclose(s.cl, fresh.spanwise.cl, rtol=1e-12, atol=1e-14)
    assert first.CD_i_trefftz == pytest.approx(fresh.CD_i_trefftz, rel=1e-12)
    back = pickle.loads(pickle.dumps(first))
    assert back.CD_i_trefftz == first.CD_i_trefftz
    np.testing.assert_array_equal(back.spanwise.cl, s.cl)
