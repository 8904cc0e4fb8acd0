"""Sections, spacing laws, camber and meshing."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import morphwing as mw
from morphwing.description.geometry import naca4_mean_line, spacing


@pytest.mark.parametrize("kind", ["uniform", "cosine", "sine", "neg-sine"])
def test_spacing_laws_span_the_interval(kind):
    t = spacing(kind, 7)
    assert t[0] == 0.0 and t[-1] == 1.0 and np.all(np.diff(t) > 0)


def test_spacing_clustering():
    """cosine clusters at both ends, sine at the end, neg-sine at the start."""
    n = 10
    cos, sin, neg = spacing("cosine", n), spacing("sine", n), spacing("neg-sine", n)
    assert np.diff(cos)[0] < 1 / n and np.diff(cos)[-1] < 1 / n
    assert np.diff(sin)[-1] < np.diff(sin)[0]
    assert np.diff(neg)[0] < np.diff(neg)[-1]


def test_naca_mean_line_peaks_at_declared_camber():
    """NACA 2412: maximum camber 2% of chord at 40% chord (Abbott and von
    Doenhoff 1959, Sec. 6.4), zero at both ends."""
    x = np.linspace(0.0, 1.0, 100_001)
    z = naca4_mean_line("NACA2412", x)
    assert z.max() == pytest.approx(0.02, rel=1e-9)
    assert x[np.argmax(z)] == pytest.approx(0.4, abs=1e-4)
    assert z[0] == 0.0 and abs(z[-1]) < 1e-15


def _single(**kw):
    secs = (
        mw.Section((0.0, 0.0, 0.0), 1.0, kw.pop("twist", 0.0), kw.pop("camber", None)),
        mw.Section((0.0, 2.0, 0.0), 1.0, 0.0),
    )
    return mw.Surface("s", secs, chordwise=kw.pop("chordwise", 2), spanwise=kw.pop("spanwise", 3), **kw)


def test_mesh_shapes_and_chord_direction():
    (mesh,) = _single().mesh()
    assert mesh.points.shape == (3, 4, 3)
    assert mesh.n_panels == 6
    # Leading edge at x = 0, trailing edge at x = -1 (chord along -x).
    assert np.allclose(mesh.points[0, :, 0], 0.0) and np.allclose(mesh.points[-1, :, 0], -1.0)


def test_positive_twist_raises_the_leading_edge():
    """Positive twist_deg is nose-up incidence: the trailing edge lies below
    (+z) the leading edge, by chord * sin(twist)."""
    (mesh,) = _single(twist=5.0).mesh()
    root_te = mesh.points[-1, 0]
    assert root_te[2] == pytest.approx(math.sin(math.radians(5.0)), rel=1e-12)
    assert root_te[0] == pytest.approx(-math.cos(math.radians(5.0)), rel=1e-12)


def test_camber_is_upwards():
    (mesh,) = _single(camber="NACA4412", chordwise=10).mesh()
    assert mesh.points[5, 0, 2] < 0.0  # mid-chord point above the chord line (-z)


def test_mirror_image_keeps_normals_up():
    """The mirror image reverses the spanwise order so that both halves'
    panel normals point up (-z) and a positive circulation lifts on both."""
    ac = mw.Aircraft("m", mw.Reference(4.0, 4.0, 1.0), (_single(mirror=True),))
    model = mw.AeroModel(ac)
    assert np.all(model.normals[:, 2] < -0.999)
    assert np.all(model.bound_vectors[:, 1] > 0.0)
    left = model.force_points[:, 1] < 0
    assert left.sum() == (~left).sum()


def test_per_interval_panel_counts_and_spacing():
    """spanwise and spacing apply to each interval between sections (AVL
    style), so a kinked wing gets its own clustering on each panel."""
    secs = (
        mw.Section((0, 0, 0), 1.0),
        mw.Section((0, 1, 0), 1.0),
        mw.Section((-0.5, 3, -0.3), 0.5),
    )
    surf = mw.Surface("k", secs, chordwise=1, spanwise=(2, 5), spacing=("uniform", "cosine"))
    (mesh,) = surf.mesh()
    y = mesh.points[0, :, 1]
    assert mesh.n_spanwise == 7
    assert np.allclose(y[:3], [0.0, 0.5, 1.0])
    assert np.isclose(y[3] - y[2], 2.0 * 0.5 * (1 - math.cos(math.pi / 5)))


def test_surface_rejects_bad_descriptions():
    with pytest.raises(mw.ConfigError, match="at least 2"):
        mw.Surface("s", (mw.Section((0, 0, 0), 1.0),), chordwise=1, spanwise=1)
    with pytest.raises(mw.ConfigError, match="chord"):
        mw.Section((0, 0, 0), 0.0)
    with pytest.raises(mw.ConfigError, match="spanwise"):
        _single(spanwise=0)
    with pytest.raises(mw.ConfigError, match="chordwise"):
        _single(chordwise=0)
    with pytest.raises(mw.ConfigError, match="spacing"):
        _single(spacing="log")
    with pytest.raises(mw.ConfigError, match="NACA"):
        _single(camber="NACA23012")
    with pytest.raises(mw.ConfigError, match="same y and z"):
        mw.Surface("s", (mw.Section((0, 0, 0), 1.0), mw.Section((1, 0, 0), 1.0)), chordwise=1, spanwise=1)


def test_import_avl_keywords():
    """Every keyword of tests/data/keywords.avl lands where the AVL manual
    puts it, converted to morphwing's axes ((x, y, z) = (-X, Y, -Z))."""
    from conftest import REPO

    with pytest.warns(mw.MorphwingWarning, match=r"read but not imported: NOALBE .*\(line 43\)"):
        ac = mw.import_avl(REPO / "tests" / "data" / "keywords.avl")
    assert ac.name == "Keyword test aircraft"
    assert ac.drag.cd0 == 0.010  # CDp
    assert (ac.reference.area, ac.reference.chord, ac.reference.span) == (30.0, 2.0, 15.0)
    assert ac.reference.point == (-0.5, 0.0, -0.0)
    wing, tail = ac.surfaces
    assert wing.mirror and tail.mirror
    # spacing parameters kept as AVL's numbers (AVL's own laws and points)
    assert wing.chordwise == 1 and wing.spanwise == (12,) and wing.spacing == (3.0,)
    assert wing.chordwise_spacing == 3.0
    assert [s.twist_deg for s in wing.sections] == [2.0, 2.0]  # ANGLE adds to Ainc
    assert wing.sections[1].le == (-0.4, 7.5, -0.0) and wing.sections[1].chord == 1.8
    # Tail: SCALE 0.5 then TRANSLATE (10, 0, 1) in AVL axes, then (-X, Y, -Z).
    assert tail.sections[1].le == (-(0.5 + 10.0), 1.5, -(0.5 + 1.0))
    assert tail.sections[1].chord == 0.7
    assert tail.sections[1].twist_deg == pytest.approx(-1.0)
    assert tail.sections[0].camber == "NACA0012" and tail.sections[1].camber == "NACA2412"
    assert tail.chordwise == 4 and tail.chordwise_spacing == 1.0
    # the surface's Nspanwise -2.0 over the whole surface, the inner section on a strip edge
    assert tail.spanwise_layout == "surface" and sum(tail.spanwise) == 6 and tail.spacing == (-2.0, -2.0)


def test_imported_avl_wing_equals_the_toml_wing(simple_wing):
    """The AVL file's wing and examples/simple_wing.toml describe the same
    wing: imported with turned sections, identical panels and coefficients;
    imported as AVL applies its incidence (the default), the coefficients
    of the TOML wing with ``twist_model = "normal"``."""
    import dataclasses

    from conftest import REPO

    for model in ("geometric", "normal"):
        with pytest.warns(mw.MorphwingWarning, match="NOALBE"):
            avl = mw.import_avl(REPO / "tests" / "data" / "keywords.avl", twist_model=model)
        wing_only = mw.Aircraft("w", avl.reference, avl.surfaces[:1])
        toml = dataclasses.replace(
            simple_wing, surfaces=(dataclasses.replace(simple_wing.surfaces[0], twist_model=model),)
        )
        assert np.array_equal(wing_only.panel_corners(), toml.panel_corners())
        a = mw.analyze(wing_only, mw.OperatingPoint(30.0, 1.0))
        b = mw.analyze(toml, mw.OperatingPoint(30.0, 1.0))
        assert a.CL == b.CL and a.Cm == b.Cm
    assert a.CL != mw.analyze(simple_wing, mw.OperatingPoint(30.0, 1.0)).CL


def test_import_avl_errors(tmp_path):
    bad = tmp_path / "bad.avl"
    text = (REPO_AVL := __import__("conftest").REPO / "tests" / "data" / "keywords.avl").read_text()
    bad.write_text(text.replace("YDUPLICATE\n0.0\nSCALE\n1.0", "YDUPLICATE\n1.0\nSCALE\n1.0", 1))
    with pytest.raises(mw.ConfigError, match=r"YDUPLICATE 1.0 is invalid"):
        mw.import_avl(bad)
    bad.write_text(
        text.replace(
            "0.0     0.0    0.0     2.2     0.0   12     3.0", "0.0     0.0    0.0     2.2     0.0", 1
        )
    )
    with pytest.raises(mw.ConfigError, match=r"no Nspan Sspace"):
        mw.import_avl(bad)
    bad.write_text(text.replace("NOALBE", "FROBNICATE", 1))
    with pytest.raises(mw.ConfigError, match=r"bad.avl:\d+: 'FROBNICATE': not an AVL keyword"):
        mw.import_avl(bad)
    assert REPO_AVL.exists()


def test_stations_interpolate_twist_angle_like_avl():
    """Between sections the twist angle, chord and leading edge are
    interpolated linearly and each station is built like a section (AVL's
    and AeroSandbox's convention): mid-interval the chord line is inclined
    by the mean twist and has the mean chord length."""
    secs = (mw.Section((0, 0, 0), 1.2, 4.0), mw.Section((-0.2, 2, 0), 0.8, 0.0))
    (mesh,) = mw.Surface("s", secs, chordwise=1, spanwise=2).mesh()
    le, te = mesh.points[0, 1], mesh.points[1, 1]
    chord = te - le
    assert np.linalg.norm(chord) == pytest.approx(1.0, rel=1e-14)
    assert math.degrees(math.atan2(chord[2], -chord[0])) == pytest.approx(2.0, rel=1e-12)


def test_an_avl_file_is_read_wherever_an_aircraft_file_is(capsys):
    """load_aircraft and the command line read a .avl file as AVL input
    (not as TOML): the same aircraft import_avl gives."""
    from conftest import REPO
    from morphwing.cli import main

    path = REPO / "tests" / "data" / "keywords.avl"
    with pytest.warns(mw.MorphwingWarning, match="NOALBE"):
        assert mw.load_aircraft(path).to_dict() == mw.import_avl(path).to_dict()
    with warnings.catch_warnings():
        warnings.simplefilter("always")  # the command line prints them as its own messages
        assert main(["aero", str(path), "--speed", "30", "--alpha-deg", "2", "--json"]) == 0
    printed = capsys.readouterr()
    assert '"CL"' in printed.out
    assert "morphwing aero: warning: " in printed.err and "NOALBE" in printed.err


def test_avl_input_rules(tmp_path):
    """AVL's rules for what it reads (its user guide, "SURFACE" and
    "SECTION"): a section's Nspan Sspace are optional and ignored, 0 0
    included, when the SURFACE line gives Nspanwise; a Nspanwise of 0 means
    none is given; the last section's count is unused. What is read but not
    imported is named in one warning with its lines."""
    from conftest import REPO

    text = (REPO / "tests" / "data" / "keywords.avl").read_text()
    path = tmp_path / "rules.avl"
    # The tail (Nspanwise 6 on its SURFACE line) with 0 0 on every section, and a CONTROL line.
    tail = text.replace(
        "0.0     0.0    0.0     2.0     0.0\n", "0.0     0.0    0.0     2.0     0.0   0  0\n", 1
    )
    tail = tail.replace(
        "1.6     5.0    1.0     1.0     0.5",
        "1.6     5.0    1.0     1.0     0.5   0  0\nCONTROL\nelev 1.0 0.7 0 0 0 1",
        1,
    )
    path.write_text(tail)
    dropped = r"NOALBE .*\(line 43\); CONTROL \(no control surfaces.*\(line 54\)"
    with pytest.warns(mw.MorphwingWarning, match=dropped):
        ac = mw.import_avl(path)
    assert sum(ac.surfaces[1].spanwise) == 6
    # The wing: no Nspanwise on its SURFACE line (0 there means none): its first section's 12 apply,
    # and the last section's "0 0" is unused.
    wing = text.replace("1            3.0\nYDUP", "1            3.0     0     0\nYDUP", 1)
    wing = wing.replace(
        "0.4     7.5    0.0     1.8     0.0\n", "0.4     7.5    0.0     1.8     0.0   0  0\n", 1
    )
    path.write_text(wing)
    with pytest.warns(mw.MorphwingWarning, match="NOALBE"):
        assert mw.import_avl(path).surfaces[0].spanwise == (12,)
    path.write_text(wing.replace("2.2     0.0   12     3.0", "2.2     0.0   0     3.0", 1))
    with pytest.raises(
        mw.ConfigError, match=r"rules.avl:\d+: Nspan = 0 is invalid: it must be an integer >= 1 when"
    ):
        mw.import_avl(path)


def _as_avl(s):
    """The surface with AVL's own spacing parameters (its laws and points)
    for morphwing's named laws, and its twist in the normals."""
    import dataclasses

    law = {"uniform": 0.0, "cosine": 1.0, "neg-sine": 2.0, "sine": -2.0}
    return dataclasses.replace(
        s,
        twist_model="normal",
        spacing=tuple(law[x] for x in s.spacing),
        chordwise_spacing=law[s.chordwise_spacing],
    )


def test_aircraft_written_to_avl_reads_back_to_the_same_lattice(tmp_path):
    """aircraft_to_avl writes the surfaces at a shape as AVL sections (AVL's
    axes, Ainc in the normals); import_avl reads them back to the same
    panels, incidences and coefficients (to round-off): the gull-wing at q
    = 0 with its twist in the normals, and the sliding wing with its
    halves slid along their rails. A body rotation that turns the chords
    out of the x-z plane is refused; a geometric twist is written with a
    warning."""
    import dataclasses

    from conftest import REPO
    from morphwing.io.avl import aircraft_to_avl

    gull = mw.gull_wing()
    normal = dataclasses.replace(gull, surfaces=tuple(_as_avl(s) for s in gull.surfaces))
    slid = mw.load_aircraft(REPO / "examples" / "sliding_wing.toml")
    slide = dataclasses.replace(slid, surfaces=tuple(_as_avl(s) for s in slid.surfaces))
    q_slide = slide.q0.copy()
    q_slide[[slide.joint_names.index("left_wing"), slide.joint_names.index("right_wing")]] = [0.04, -0.03]
    op = mw.OperatingPoint(40.0, alpha_deg=3.0, beta_deg=2.0, rates=(0.1, 0.05, -0.02))
    for ac, q in ((normal, np.zeros(len(gull.joint_names))), (slide, q_slide)):
        path = tmp_path / f"{ac.name}.avl"
        path.write_text(aircraft_to_avl(ac, q=q), encoding="utf-8")
        back = mw.import_avl(path)
        np.testing.assert_allclose(back.panel_corners(), ac.panel_corners(q), atol=1e-12)
        incidence = ac.panel_incidence()
        np.testing.assert_allclose(
            back.panel_incidence(), np.zeros(ac.n_panels) if incidence is None else incidence, atol=1e-13
        )
        placement = ac.panel_placement()
        np.testing.assert_allclose(
            back.panel_placement(),
            np.tile([0.25, 0.75, 0.5], (ac.n_panels, 1)) if placement is None else placement,
            atol=1e-12,
        )
        a, b = mw.AeroModel(back).analyze(op), mw.AeroModel(ac, q=q).analyze(op)
        for key in ("CL", "CY", "Cl", "Cm", "Cn"):
            assert getattr(a, key) == pytest.approx(getattr(b, key), rel=1e-10, abs=1e-13), key
        assert back.drag.cd0 == ac.drag.cd0 and back.reference == ac.reference
    with pytest.raises(mw.ConfigError, match="chords turn out of the x-z plane"):
        aircraft_to_avl(normal)  # q0: the wings folded about axes not along x
    with pytest.warns(mw.MorphwingWarning) as seen:
        aircraft_to_avl(gull, q=np.zeros(len(gull.joint_names)))
    text = " ".join(str(w.message) for w in seen)
    assert "twist or camber is geometric" in text and "named laws, written as the nearest AVL spacing" in text


def test_a_turned_body_is_written_to_avl_as_an_incidence(tmp_path):
    """AVL keeps every chord along X: a body rotated about y (the sliding
    wing's elevator, 0.1 rad) is written as an incidence of its surface's
    normals, with a warning, in the sense of the surface's own spanwise
    axis: the tailplane listed towards +y or towards -y reads back to the
    same coefficients (to round-off), within 1 % of the original lift and
    6 % of its pitching moment (the elevator's panels flat instead of
    turned). The file's annotations are AVL comments ("!"), and Fortran D
    exponents read as E."""
    import dataclasses

    from conftest import REPO
    from morphwing.io.avl import aircraft_to_avl

    slid = mw.load_aircraft(REPO / "examples" / "sliding_wing.toml")
    ac = dataclasses.replace(slid, surfaces=tuple(_as_avl(s) for s in slid.surfaces))

    def reversed_tail(s):
        if s.name != "tailplane":
            return s
        return dataclasses.replace(
            s,
            sections=tuple(reversed(s.sections)),
            spanwise=tuple(reversed(s.spanwise)),
            spacing=tuple(-x if 1.0 < abs(x) < 3.0 else x for x in reversed(s.spacing)),
        )

    flipped = dataclasses.replace(ac, surfaces=tuple(reversed_tail(s) for s in ac.surfaces))
    q = ac.q0.copy()
    q[ac.joint_names.index("elevator")] = 0.1
    op = mw.OperatingPoint(25.0, alpha_deg=3.0)
    results = []
    for k, aircraft in enumerate((ac, flipped)):
        with pytest.warns(mw.MorphwingWarning, match="tailplane: their bodies turn their chords"):
            text = aircraft_to_avl(aircraft, q=q)
        assert "|" not in text and "! Mach" in text
        path = tmp_path / f"{k}.avl"
        path.write_text(text, encoding="utf-8")
        results.append(mw.AeroModel(mw.import_avl(path)).analyze(op))
    original = mw.AeroModel(ac, q=q).analyze(op)
    assert results[1].CL == pytest.approx(results[0].CL, rel=1e-10)
    assert results[1].Cm == pytest.approx(results[0].Cm, rel=1e-10)
    assert results[0].CL == pytest.approx(original.CL, rel=0.01)
    assert results[0].Cm == pytest.approx(original.Cm, rel=0.06)
    # Fortran exponents; a malformed number is an error, not the line's end
    text = (REPO / "tests" / "data" / "keywords.avl").read_text(encoding="utf-8")
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.split()[:1] == ["30.0"])  # Sref Cref Bref
    lines[k] = "3.0D1 2.0 15.0 ! Sref Cref Bref"
    (tmp_path / "d.avl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.warns(mw.MorphwingWarning):
        assert mw.import_avl(tmp_path / "d.avl").reference.area == 30.0
    lines[k] = "30.0.0 2.0 15.0"
    (tmp_path / "e.avl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(mw.ConfigError, match=r"'30\.0\.0' is not a number"):
        mw.import_avl(tmp_path / "e.avl")
