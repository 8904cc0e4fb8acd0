"""The aircraft file: every error names the file, the key path, the value and the rule."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

import morphwing as mw

GOOD = """
name = "test"
[reference]
area = 2.0
span = 4.0
chord = 0.5
point = [0.1, 0.0, 0.0]

[[surface]]
name = "wing"
sections = [
  { le = [0.0, 0.0, 0.0], chord = 0.5, twist_deg = 1.0, camber = "NACA2412" },
  { le = [-0.1, 2.0, -0.1], chord = 0.4 },
]
chordwise = 2
spanwise = 6
spacing = "cosine"
mirror = true
"""


def write(tmp_path, text):
    p = tmp_path / "aircraft.toml"
    p.write_text(textwrap.dedent(text))
    return p


def test_good_file_loads(tmp_path):
    ac = mw.load_aircraft(write(tmp_path, GOOD))
    assert ac.name == "test"
    assert ac.reference.point == (0.1, 0.0, 0.0)
    (wing,) = ac.surfaces
    assert wing.sections[0].camber == "NACA2412" and wing.mirror
    assert ac.n_panels == 2 * 2 * 6


@pytest.mark.parametrize(
    ("old", "new", "key", "rule"),
    [
        ("chord = 0.4 }", "chord = -0.4 }", "surface[0].sections[1].chord", "> 0"),
        ("spanwise = 6", "spanwise = 0", "surface[0].spanwise", ">= 1"),
        ("chordwise = 2", "chordwise = 1.5", "surface[0].chordwise", "integer"),
        ('spacing = "cosine"', 'spacing = "log"', "surface[0].spacing", "one of"),
        ("area = 2.0", "area = 0.0", "reference.area", "> 0"),
        ("point = [0.1, 0.0, 0.0]", "point = [0.1, 0.0]", "reference.point", "3 finite numbers"),
        (
            'camber = "NACA2412"',
            'camber = "NACA24"',
            "surface[0].sections[0].camber",
            "NACA 4-digit",
        ),
        ("mirror = true", 'mirror = "yes"', "surface[0].mirror", "true or false"),
        (
            "mirror = true",
            "mirror = true\nspanwise_count = 3",
            "surface[0].spanwise_count",
            "not a known key",
        ),
        ("area = 2.0", "area = 2.0\nspan_ref = 3", "reference.span_ref", "not a known key"),
        ("spanwise = 6", "spanwise = [6, 7]", "surface[0].spanwise", "one entry per interval"),
        ('spacing = "cosine"', "spacing = 4.0", "surface[0].spacing", "AVL's spacing parameter"),
        (
            "mirror = true",
            "mirror = true\nchordwise_spacing = -3.5",
            "surface[0].chordwise_spacing",
            "[-3, 3]",
        ),
        ("mirror = true", 'mirror = true\nspanwise_layout = "whole"', "surface[0].spanwise_layout", "one of"),
        ("mirror = true", "mirror = true\ncomponent = -1", "surface[0].component", ">= 0"),
        (
            "spanwise = 6",
            'spanwise = [6]\nspanwise_layout = "surface"',
            "surface[0].spanwise",
            "one integer >= 1, the strips of the whole surface",
        ),
        (
            "mirror = true",
            'mirror = true\nspanwise_layout = "surface"\nlayout_scale = [0.0, 1.0]',
            "layout_scale",
            "> 0",
        ),
        (
            "mirror = true",
            "mirror = true\nlayout_scale = [1.0, 2.0]",
            "layout_scale",
            "laid out per interval",
        ),
    ],
)
def test_errors_name_file_key_and_rule(tmp_path, old, new, key, rule):
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(mw.ConfigError) as err:
        mw.load_aircraft(path)
    msg = str(err.value)
    assert str(path) in msg and key in msg and rule in msg, msg


def test_avl_laws_layouts_and_components_load(tmp_path):
    """AVL's spacing parameters, the whole-surface layout and components
    are read, and written back by aircraft_to_toml to the same lattice."""
    import tomllib

    text = GOOD.replace('spacing = "cosine"', "spacing = -1.4\nchordwise_spacing = 1.0\ncomponent = 2")
    ac = mw.load_aircraft(write(tmp_path, text))
    (wing,) = ac.surfaces
    assert wing.spacing == (-1.4,) and wing.chordwise_spacing == 1.0 and wing.component == 2
    assert ac.panel_placement() is not None and ac.panel_components() is None  # one component in all
    back = mw.parse_aircraft(tomllib.loads(mw.aircraft_to_toml(ac)))
    np.testing.assert_array_equal(back.panel_corners(), ac.panel_corners())
    np.testing.assert_array_equal(back.panel_placement(), ac.panel_placement())


def test_a_section_that_leaves_an_interval_without_strips_is_refused():
    """spanwise_layout = "surface" moves each inner section onto the nearest
    strip edge; a section nearer the surface's end (or its neighbour's edge)
    than to any other edge leaves an interval empty: refused, as AVL does."""
    secs = (
        mw.Section((0.0, 0.0, 0.0), 1.0),
        mw.Section((0.0, 0.1, 0.0), 1.0),
        mw.Section((0.0, 5.0, 0.0), 1.0),
    )
    with pytest.raises(mw.ConfigError, match=r"section 1 \(at 0.02 of the span\) falls on strip edge 0"):
        mw.Surface("w", secs, chordwise=1, spanwise=10, spanwise_layout="surface")
    surf = mw.Surface("w", secs, chordwise=1, spanwise=60, spanwise_layout="surface")
    assert surf.spanwise == (1, 59)


def test_missing_keys(tmp_path):
    with pytest.raises(mw.ConfigError, match=r"reference is missing"):
        mw.load_aircraft(write(tmp_path, GOOD.split("[reference]")[0] + "[[surface]]\nname='x'\n"))
    with pytest.raises(mw.ConfigError, match=r"surface\[0\]\.chordwise is missing"):
        mw.load_aircraft(write(tmp_path, GOOD.replace("chordwise = 2\n", "")))
    with pytest.raises(mw.ConfigError, match=r"surface is missing"):
        mw.load_aircraft(write(tmp_path, GOOD.split("[[surface]]")[0]))


def test_duplicate_surface_names(tmp_path):
    text = GOOD + GOOD[GOOD.index("[[surface]]") :]
    with pytest.raises(mw.ConfigError, match=r"surface\[1\]\.name = 'wing'.*same name"):
        mw.load_aircraft(write(tmp_path, text))


def test_malformed_toml_and_missing_file(tmp_path):
    with pytest.raises(mw.ConfigError, match="not valid TOML"):
        mw.load_aircraft(write(tmp_path, "name = [unclosed"))
    with pytest.raises(mw.ConfigError, match="cannot read"):
        mw.load_aircraft(tmp_path / "nope.toml")


def test_example_files_load():
    from conftest import REPO

    for path in sorted((REPO / "examples").glob("*.toml")):
        assert mw.load_aircraft(path).n_panels > 0
    for path in sorted((REPO / "examples" / "maneuvers").glob("*.toml")):
        assert mw.load_maneuver(path).t_end > 0


def test_claf_moves_the_collocation_points(tmp_path):
    """A section's claf (AVL's CLAF) puts each collocation point claf times
    its usual distance behind its bound leg: with uniform spacing, at
    1/4 + claf/2 of the panel; read, written back and checked."""
    import tomllib

    text = GOOD.replace(
        "{ le = [0.0, 0.0, 0.0], chord = 0.5", "{ le = [0.0, 0.0, 0.0], chord = 0.5, claf = 1.2", 1
    )
    text = text.replace('spacing = "cosine"', 'spacing = "cosine"\nchordwise_spacing = "uniform"')
    ac = mw.load_aircraft(write(tmp_path, text))
    assert ac.surfaces[0].sections[0].claf == 1.2
    fc = ac.panel_placement()[:, 1]
    assert fc.min() > 0.75 and fc.max() <= 0.25 + 0.5 * 1.2 + 1e-12
    back = mw.parse_aircraft(tomllib.loads(mw.aircraft_to_toml(ac)))
    np.testing.assert_array_equal(back.panel_placement(), ac.panel_placement())
    with pytest.raises(mw.ConfigError, match=r"claf.*\(0, 1.5\]"):
        mw.load_aircraft(
            write(tmp_path, GOOD.replace("chord = 0.5, twist", "chord = 0.5, claf = 2.0, twist", 1))
        )
