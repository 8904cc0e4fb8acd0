"""What a run writes and records: the output interval, the files, the
figures and their zoom windows."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from morphwing import plotting
from morphwing.io.maneuver import Command, Maneuver


@pytest.fixture(scope="module")
def gull():
    return mw.gull_wing()


def _short(t_end=0.4):
    return Maneuver(
        "short",
        t_end,
        (Command(("left_wing", "right_wing"), "step", 0.1, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
    )


def test_the_default_output_interval_samples_the_same_integration(gull):
    """By default a 5-ms RK4 run is recorded every 10 ms; the recorded values
    are those of the record of every step at the same times (recording does
    not change the integration), to round-off."""
    man = _short()
    sparse = mw.simulate(gull, man, dt=0.005, progress=False)
    full = mw.simulate(gull, man, dt=0.005, output_dt=0.005, progress=False)
    np.testing.assert_allclose(np.diff(sparse.time), 0.01, atol=1e-12)
    assert sparse.attrs["output_dt"] == pytest.approx(0.01) and len(full) == 2 * len(sparse) - 1
    np.testing.assert_array_equal(full.time[::2], sparse.time)
    for name in ("q", "omega_body", "joint_moment", "aero_force_body", "morphing_moment_m4"):
        a, b = sparse.data[name], full.data[name][::2]
        assert np.abs(a - b).max() <= 1e-12 * max(np.abs(b).max(), 1.0), name


@pytest.mark.parametrize("value", [0.0, -0.01, float("nan"), "abc", 10.0])
def test_an_invalid_output_interval_is_refused_by_name(gull, value):
    with pytest.raises(mw.InputError, match="output_dt"):
        mw.simulate(gull, _short(), output_dt=value, progress=False)


def test_the_shipped_step_is_converged():
    """RK4's error falls as dt^4: the shipped maneuvers' 5-ms step gives the
    joint moments of a 2.5-ms run over the flattening and its settling to
    below 1e-7 of their peak (7e-9 measured over the whole 60 s) and the body
    rates to 1e-6 of theirs (9e-8 measured)."""
    ac = mw.gull_wing()
    man = mw.load_maneuver("flatten")
    assert man.dt == pytest.approx(0.005)
    coarse = mw.simulate(ac, man, t_end=16.5, progress=False)
    fine = mw.simulate(ac, man, t_end=16.5, dt=0.0025, progress=False)
    np.testing.assert_allclose(coarse.time, fine.time, atol=1e-12)
    peak = np.abs(fine.joint_moment).max()
    assert np.abs(coarse.joint_moment - fine.joint_moment).max() < 1e-7 * peak
    assert np.abs(coarse.omega_body - fine.omega_body).max() < 1e-6 * np.abs(fine.omega_body).max()


def test_netcdf_is_compressed_and_reloads_as_saved(gull, tmp_path):
    """The NetCDF is compressed losslessly (every output variable through
    the shuffle and zlib filters, every value back bit for bit), its
    attributes come back as Python values (so a loaded result saves again),
    and xarray reads the same file."""
    import netCDF4

    r = mw.simulate(gull, _short(), progress=False)
    path = r.save(tmp_path / "r.nc")
    with netCDF4.Dataset(path) as nc:
        for name in r.data:
            f = nc[name].filters()
            assert f["zlib"] and f["shuffle"], name
    back = mw.load_result(path)
    for key, arr in r.data.items():
        np.testing.assert_array_equal(back.data[key], arr, err_msg=key)
    assert back.attrs == r.attrs and all(not isinstance(v, np.generic) for v in back.attrs.values())
    back.save(tmp_path / "again.nc")
    import xarray as xr

    with xr.open_dataset(path) as ds:
        assert list(ds["joint"].values) == list(r.joint_names)
        np.testing.assert_array_equal(ds["joint_moment"].values, r.joint_moment)
        assert ds["joint_moment"].attrs["units"] == "N m"


def test_uncompressed_netcdf3_files_still_load(gull, tmp_path):
    """Results written as NetCDF-3 (xarray's scipy engine, character-array
    joint names) load with the same values."""
    r = mw.simulate(gull, _short(0.2), progress=False)
    path = tmp_path / "old.nc"
    r.to_dataset().to_netcdf(path, engine="scipy")
    back = mw.load_result(path)
    assert back.joint_names == r.joint_names
    np.testing.assert_array_equal(back.joint_moment, r.joint_moment)


def test_command_events_and_zoom_windows_come_from_the_commands(gull):
    """A step at 0.1 s and a ramp from 0.5 s are two events; each zoom
    window starts 0.2 s ahead of its event and ends before the next one."""
    man = Maneuver(
        "two",
        1.5,
        (
            Command(("left_wing", "right_wing"), "step", 0.1, 0.0),
            Command(("left_winglet",), "ramp", 0.5, 0.0, 0.8),
        ),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, progress=False)
    events = plotting.command_events(r)
    assert events == pytest.approx([0.1, 0.51])
    windows = plotting.zoom_windows(r)
    assert len(windows) == 2
    assert windows[0][0] == pytest.approx(0.0) and windows[0][1] <= 0.51
    assert windows[1][0] == pytest.approx(0.31) and windows[1][1] <= 1.5


def test_joint_styles_keep_identical_left_and_right_curves_visible():
    names = ("left_wing", "left_tip", "right_wing", "right_tip", "fin")
    st = plotting.joint_styles(names)
    assert st[0]["color"] == st[2]["color"] and st[1]["color"] == st[3]["color"]
    assert st[0]["color"] != st[1]["color"] != st[4]["color"]
    assert st[0]["ls"] == "-" and st[2]["ls"] != "-" and st[0]["lw"] > st[2]["lw"]


def test_figures_of_a_symmetric_run(gull, tmp_path):
    """A symmetric run draws identical left and right joints once (titled for
    both), no empty axes, a sideslip scale of at least 0.2 deg although the
    sideslip is round-off, and one zoom per command event; the figure
    processes write the same files as one process does."""
    man = Maneuver(
        "sym",
        1.2,
        (
            Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.1, 0.0),
            Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.6, "start"),
        ),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, progress=False)
    assert np.abs(np.degrees(r.beta)).max() < 1e-6
    fig = plotting.plot_joint_moments(r)
    titles = [ax.get_title() for ax in fig.axes if ax.get_visible()]
    assert "left_wing = right_wing (identical)" in titles and "right_wing" not in titles
    assert "left_ruddervon" in titles and "right_ruddervon" in titles  # mirror images, not equal
    state = plotting.plot_state(r)
    lo, hi = state.axes[5].get_ylim()
    assert hi - lo >= 0.2
    (tmp_path / "one").mkdir()
    serial = plotting.write_result_figures(r, tmp_path / "one")
    names = sorted(p.name for p in serial)
    assert "joint_moments_zoom.png" in names and "joint_moments_zoom2.png" in names
    (tmp_path / "two").mkdir()
    with plotting.FigureWorkers(2) as workers:
        parallel = workers.write(r, tmp_path / "two")
    assert sorted(p.name for p in parallel) == names
