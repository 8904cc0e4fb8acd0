"""Bad input reaches a specific exception of the package tree, never a panic."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from morphwing import _core


def square_panel(x=0.0):
    return np.array([[[x, 0, 0], [x, 1, 0], [x - 1, 0, 0], [x - 1, 1, 0]]], dtype=float)


def test_exception_tree():
    for cls in (mw.ConfigError, mw.InputError, mw.GeometryError, mw.SolverError):
        assert issubclass(cls, mw.MorphwingError)
    assert issubclass(mw.MorphwingError, Exception)


def test_wrong_dtype_and_shape_name_the_argument():
    with pytest.raises(mw.InputError, match=r"corners: expected a float64 .* got int64 array of shape"):
        _core.VortexLattice(square_panel().astype(np.int64), np.zeros(1, dtype=np.int64))
    with pytest.raises(mw.InputError, match=r"corners: expected shape \(n, 4, 3\)"):
        _core.VortexLattice(np.zeros((2, 3, 3)), np.zeros(2, dtype=np.int64))
    with pytest.raises(mw.InputError, match="strips"):
        _core.VortexLattice(square_panel(), np.zeros(2, dtype=np.int64))
    with pytest.raises(mw.InputError, match="C-contiguous"):
        _core.VortexLattice(
            np.asfortranarray(np.repeat(square_panel(), 2, axis=0)), np.arange(2, dtype=np.int64)
        )
    lat = _core.VortexLattice(square_panel(), np.zeros(1, dtype=np.int64))
    with pytest.raises(mw.InputError, match=r"onset_collocation: expected shape \(1, 3\)"):
        lat.solve(np.zeros((2, 3)), np.zeros((1, 3)), 1.2)
    with pytest.raises(mw.InputError, match="density"):
        lat.solve(np.zeros((1, 3)), np.zeros((1, 3)), -1.0)
    with pytest.raises(mw.InputError, match=r"onset_force\[1\] is not finite"):
        lat.solve(np.zeros((1, 3)), np.array([[0.0, np.nan, 0.0]]), 1.2)


def test_placement_and_components_are_checked_at_the_rust_boundary():
    """A horseshoe's place in its panel and the panels' components: the
    rule and the value named, never a panic."""
    one = np.zeros(1, dtype=np.int64)
    with pytest.raises(mw.InputError, match=r"placement: expected shape \(1, 3\)"):
        _core.VortexLattice(square_panel(), one, placement=np.zeros((2, 3)))
    with pytest.raises(mw.InputError, match=r"f_c = 0.2.*behind the bound leg"):
        _core.VortexLattice(square_panel(), one, placement=np.array([[0.25, 0.2, 0.5]]))
    with pytest.raises(mw.InputError, match=r"f_s = 1.*between the panel's sides"):
        _core.VortexLattice(square_panel(), one, placement=np.array([[0.25, 0.75, 1.0]]))
    with pytest.raises(mw.InputError, match=r"components\[0\] = -1 is invalid"):
        _core.VortexLattice(square_panel(), one, components=np.array([-1]))
    with pytest.raises(mw.InputError, match=r"components: expected .* shape \(1,\)"):
        _core.VortexLattice(square_panel(), one, components=np.array([0, 1]))
    two = np.concatenate([square_panel(), square_panel(2.0)])
    lat = _core.VortexLattice(two, np.arange(2, dtype=np.int64), components=np.array([0, 1]))
    with pytest.raises(mw.InputError, match=r"components: expected .* shape \(3,\)"):
        lat.induced_velocity(np.zeros((3, 3)), np.ones(2), components=np.array([0, 1]))


def test_degenerate_panels_are_named():
    bad = square_panel()
    bad[0, 1] = bad[0, 0]  # leading edge of zero length
    with pytest.raises(mw.GeometryError, match="panel 0 is degenerate"):
        _core.VortexLattice(bad, np.zeros(1, dtype=np.int64))
    nan = square_panel()
    nan[0, 2, 1] = np.nan
    with pytest.raises(mw.InputError, match=r"corners\[7\] is not finite"):
        _core.VortexLattice(nan, np.zeros(1, dtype=np.int64))


def test_singular_system():
    """Two coincident panels: the influence matrix is singular."""
    two = np.concatenate([square_panel(), square_panel()])
    with pytest.raises(mw.SolverError, match="singular"):
        _core.VortexLattice(two, np.arange(2, dtype=np.int64))


def test_mirror_image_overlapping_a_centreline_fin_is_singular():
    """A vertical surface on the centreline, mirrored, overlaps itself: the
    user gets a SolverError that says where to look, not a wrong answer."""
    fin = mw.Surface(
        "fin",
        (mw.Section((0, 0, 0), 1.0), mw.Section((0, 0, -1), 1.0)),
        chordwise=1,
        spanwise=2,
        mirror=True,
    )
    with pytest.raises(mw.SolverError, match="coincident panels"):
        mw.AeroModel(mw.Aircraft("f", mw.Reference(1, 1, 1), (fin,)))


def test_operating_point_validation():
    with pytest.raises(mw.InputError, match="speed"):
        mw.OperatingPoint(speed=0.0)
    with pytest.raises(mw.InputError, match="alpha_deg"):
        mw.OperatingPoint(speed=10.0, alpha_deg=float("nan"))
    with pytest.raises(mw.InputError, match="rates"):
        mw.OperatingPoint(speed=10.0, rates=(1.0, 2.0))  # type: ignore[arg-type]


def test_normalwash_matrix_solves_to_the_circulations():
    """The circulations satisfy A gamma = -(u . n) with the lattice's own
    influence matrix (docs/physics.md section 5), checked in numpy."""
    shift = np.array([0.0, 1.0, 0.0])
    corners = np.concatenate([square_panel(0.0) + y * shift for y in (0.0, 1.0, 2.0)])
    lat = _core.VortexLattice(np.ascontiguousarray(corners), np.arange(3, dtype=np.int64))
    u = np.tile([-20.0, 0.0, -1.5], (3, 1))
    gamma, _, _ = lat.solve(u, u, 1.0)
    rhs = -(u * lat.normals).sum(axis=1)
    assert np.allclose(lat.normalwash_matrix() @ gamma, rhs, rtol=1e-13, atol=1e-13)


def test_degenerate_panel_error_names_the_surface():
    """A panel error from an aircraft names the surface and the panel's
    chordwise and spanwise position, not just a global index."""
    good = mw.Surface(
        "wing", (mw.Section((0, 0, 0), 1.0), mw.Section((0, 2, 0), 1.0)), chordwise=2, spanwise=2
    )
    sliver = mw.Surface(
        "sliver", (mw.Section((0, 3, 0), 1e-12), mw.Section((0, 4, 0), 1e-12)), chordwise=1, spanwise=1
    )
    ac = mw.Aircraft("a", mw.Reference(1, 1, 1), (good, sliver))
    with pytest.raises(
        mw.GeometryError, match=r"surface 'sliver', panel \(chordwise 0, spanwise 0\).*zero area"
    ):
        mw.AeroModel(ac)


def test_unreadable_files_and_arguments_are_clear_errors(tmp_path, capsys):
    """Bad files and arguments are MorphwingErrors naming them, never a
    traceback of another library: a non-UTF-8 aircraft or maneuver file, a
    file that is not a result, joint loads given strings or mappings, an
    unknown integrator; and the command line tells its version."""
    from morphwing.cli import main

    binary = tmp_path / "plane.toml"
    binary.write_bytes(b'name = "x"\n\xff\xfe\x00')
    with pytest.raises(mw.ConfigError, match="not a text file in UTF-8"):
        mw.load_aircraft(binary)
    with pytest.raises(mw.ConfigError, match="not a text file in UTF-8"):
        mw.load_maneuver(binary)
    garbage = tmp_path / "result.nc"
    garbage.write_bytes(b"this is not NetCDF")
    with pytest.raises(mw.InputError, match="not a morphwing result file"):
        mw.load_result(garbage)
    ac = mw.gull_wing()
    zero = [0.0] * len(ac.joint_names)
    common = dict(qdot=zero, qddot=zero, omega_body=[0, 0, 0], acceleration_body=[0, 0, 0])
    for bad in ("abc", {"left_wing": 0.1}):
        with pytest.raises(mw.InputError, match="q = "):
            mw.joint_loads(ac, q=bad, velocity_body=[30, 0, 0], angular_acceleration_body=[0, 0, 0], **common)
    with pytest.raises(mw.InputError, match="velocity_body = "):
        mw.joint_loads(ac, q=zero, velocity_body="fast", angular_acceleration_body=[0, 0, 0], **common)
    with pytest.raises(mw.InputError, match="method = 'euler' is invalid"):
        mw.simulate(ac, "flatten", t_end=0.01, method="euler", progress=False)
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.startswith("morphwing ")


SIMPLE = """
name = "w"
[reference]
area = 1.0
span = 2.0
chord = 0.5
[[surface]]
name = "wing"
sections = [{ le = [0.0, 0.0, 0.0], chord = 0.5 }, { le = [0.0, 1.0, 0.0], chord = 0.5 }]
spanwise = 4
mirror = true
"""  # chordwise is missing too: the misspelling is reported first


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "chord = 0.5 }, {",
            "chrod = 0.5 }, {",
            r"sections\[0\]\.chrod is not a known key \(did you mean 'chord'\?\)",
        ),
        ("[reference]", "[refrence]", r"refrence is not a known key \(did you mean 'reference'\?\)"),
        ("span = 2.0", "spna = 2.0", r"reference\.spna is not a known key \(did you mean 'span'\?\)"),
        (
            "mirror = true",
            "mirorr = true",
            r"surface\[0\]\.mirorr is not a known key \(did you mean 'mirror'\?\)",
        ),
        (
            "chord = 0.5\n",
            "chord = 0.5\nomgea = 1.0\n",
            r"reference\.omgea is not a known key; the keys of this table",
        ),
    ],
)
def test_a_misspelt_key_is_named_with_the_nearest_valid_one(tmp_path, old, new, message):
    """A misspelt key is reported as unknown, with the key it resembles,
    before any 'missing' error for the key it was meant to be."""
    assert old in SIMPLE
    path = tmp_path / "a.toml"
    path.write_text(SIMPLE.replace(old, new, 1))
    with pytest.raises(mw.ConfigError, match=message) as e:
        mw.load_aircraft(path)
    assert str(path) in str(e.value) and "is missing" not in str(e.value)


def test_a_misspelt_maneuver_key_points_at_the_maneuver_format():
    with pytest.raises(mw.ConfigError, match=r"t_ned is not a known key \(did you mean 't_end'\?\)"):
        mw.parse_maneuver({"t_ned": 10.0}, "m.toml")
    with pytest.raises(mw.ConfigError, match=r"docs/maneuver-format\.md"):
        mw.parse_maneuver({"t_end": 10.0, "colour": "red"}, "m.toml")


def _maneuver(**extra):
    data = {"name": "m", "t_end": 2.0, "command": [{"joints": ["left_wing"], "t": 0.5, "q_deg": 0.0}]}
    data.update(extra)
    return mw.parse_maneuver(data, "m.toml")


def test_input_followed_not_to_the_letter_is_warned_of():
    """Where the run can go on, a warning names what will not happen as
    written: a command beyond the joint's limits (clipped), a phase past
    the end of the run, a command that starts after it."""
    ac = mw.gull_wing()
    assert ac.actuators[0].limits_deg == (-80.0, 80.0)
    man = _maneuver(command=[{"joints": ["left_wing"], "t": 0.5, "q_deg": 120.0}])
    with pytest.warns(
        mw.MorphwingWarning,
        match=r"command\[0\]\.q_deg = 120\.0 lies outside the limits of joint 'left_wing'",
    ):
        man.check(ac)
    with pytest.warns(mw.MorphwingWarning, match=r"phase\[0\] 'late' \(1-3 s\) ends after t_end = 2 s"):
        _maneuver(phase=[{"name": "late", "t0": 1.0, "t1": 3.0}])
    with pytest.warns(mw.MorphwingWarning, match=r"command\[0\] starts at t = 5 s, at or after t_end = 2 s"):
        _maneuver(command=[{"joints": ["left_wing"], "t": 5.0, "q_deg": 0.0}])
    model = mw.AeroModel(ac)
    with pytest.warns(mw.MorphwingWarning, match=r"alpha = 45 deg.*outside the vortex lattice's range"):
        model.analyze(mw.OperatingPoint(speed=30.0, alpha_deg=45.0))


def test_a_step_too_large_is_named_as_such():
    """RK4 on the actuator qddot = w^2 (q_c - q) - 2 z w qdot is stable for
    w dt below the edge of its stability region (2.79 at zeta = 0.8, the
    classical RK4 amplification |1 + z + z^2/2 + z^3/6 + z^4/24| = 1): a
    larger step is refused before the run, naming the actuator; a coarse one
    warned of."""
    from morphwing.integrate.rk4 import rk4_stable_step

    h = rk4_stable_step(10.0, 0.8)
    z = 10.0 * h * complex(-0.8, 0.6)
    amplification = abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    assert 2.7 < 10.0 * h < 2.9 and amplification == pytest.approx(1.0, abs=1e-3)
    ac = mw.gull_wing()
    with pytest.raises(
        mw.InputError,
        match=r"dt = 0\.5 s is too large: RK4 is unstable for the actuator of joint 'left_wing'",
    ):
        mw.simulate(ac, "flatten", dt=0.5, t_end=1.0, progress=False)
    with pytest.warns(mw.MorphwingWarning, match=r"dt = 0\.1 s resolves the actuator"):
        mw.simulate(ac, "flatten", dt=0.1, t_end=0.2, progress=False)
