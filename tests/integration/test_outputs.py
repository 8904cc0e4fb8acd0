"""What a run writes and records: the output interval, the files, the
figures and their zoom windows."""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest

import morphwing as mw
from morphwing import plotting
from morphwing.figure_workers import FIGURES, FigureWorkers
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
    """RK4's error falls as dt^4: the shipped maneuvers' 10-ms step gives the
    joint moments of a 2.5-ms run over the trim and the first 1.5 s of the
    flattening to below 3e-7 of their peak (1.3e-7 measured) and the body
    rates to 3e-6 of theirs (1.2e-6 measured); halving the step divides the
    error by about 2^4 (17 measured against the 2.5-ms run)."""
    ac = mw.gull_wing()
    man = mw.load_maneuver("flatten")
    assert man.dt == pytest.approx(0.01)
    runs = {
        dt: mw.simulate(ac, man, t_end=16.5, dt=dt, output_dt=0.01, progress=False)
        for dt in (None, 0.005, 0.0025)
    }
    fine = runs[0.0025]
    np.testing.assert_allclose(runs[None].time, fine.time, atol=1e-12)
    peak = np.abs(fine.joint_moment).max()
    err = {dt: np.abs(runs[dt].joint_moment - fine.joint_moment).max() / peak for dt in (None, 0.005)}
    assert err[None] < 3e-7
    assert 11.0 < err[None] / err[0.005] < 22.0
    assert np.abs(runs[None].omega_body - fine.omega_body).max() < 3e-6 * np.abs(fine.omega_body).max()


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
    assert back.joint_names == r.joint_names and back.attrs["maneuver"] == "short"
    for key, arr in r.data.items():
        np.testing.assert_array_equal(back.data[key], arr, err_msg=key)


def test_command_events_and_zoom_windows_come_from_the_commands(gull):
    """A step at 0.1 s and a ramp from 2.0 s are two events (the ramp seen at
    the first record with a new command, 2.01 s); the first window runs from
    the run's start to 1.6 s (1.5 s after its event, the joints settled
    before), the second from 0.2 s ahead of its event to 0.5 s after the
    joints settle, rounded up to 0.1 s. Events closer than 1.5 s share one
    window."""
    man = Maneuver(
        "two",
        4.0,
        (
            Command(("left_wing", "right_wing"), "step", 0.1, 0.0),
            Command(("left_winglet",), "ramp", 2.0, 0.0, 2.3),
        ),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, progress=False)
    assert plotting.command_events(r) == pytest.approx([0.1, 2.01])
    (a0, a1), (b0, b1) = plotting.zoom_windows(r)
    assert (a0, a1) == pytest.approx((0.0, 1.6))
    k = r.time >= 2.01
    qd = np.abs(r.qdot[k])
    moving = np.any(qd > 0.01 * np.where(qd.max(axis=0) > 0, qd.max(axis=0), np.inf), axis=1)
    settled = r.time[k][np.flatnonzero(moving)[-1]]
    assert b0 == pytest.approx(1.81) and b1 == pytest.approx(np.ceil(10 * max(settled + 0.5, 3.51)) / 10)
    near = Maneuver("near", 2.0, (*man.commands[:1], Command(("left_winglet",), "step", 0.6, 0.0)), man.trim)
    assert len(plotting.zoom_windows(mw.simulate(gull, near, progress=False))) == 1


def test_joint_styles_keep_identical_left_and_right_curves_visible():
    names = ("left_wing", "left_tip", "right_wing", "right_tip", "fin")
    st = plotting.joint_styles(names)
    assert st[0]["color"] == st[2]["color"] and st[1]["color"] == st[3]["color"]
    assert len({st[0]["color"], st[1]["color"], st[4]["color"]}) == 3
    assert st[0]["ls"] == "-" and st[2]["ls"] != "-" and st[0]["lw"] > st[2]["lw"]


def test_figures_of_a_symmetric_run(gull, tmp_path):
    """A symmetric run draws identical left and right joints once (titled for
    both), no empty axes, a sideslip scale of at least 0.2 deg although the
    sideslip is round-off, and one zoom per command event; the figure
    processes write the same files as one process does."""
    man = Maneuver(
        "sym",
        2.5,
        (
            Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.1, 0.0),
            Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 1.7, "start"),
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
    assert all(ax.has_data() for ax in fig.axes if ax.get_visible())
    (tmp_path / "one").mkdir()
    serial = plotting.write_result_figures(r, tmp_path / "one")
    assert len(plotting.command_events(r)) == 2
    zoomed = [s for s, (_, z) in FIGURES.items() if z]
    drawn = [s for s in FIGURES if s != "drives"]  # (drives: a flight with load-driven joints only)
    expected = [[s] + ([f"{s}_zoom", f"{s}_zoom2"] if s in zoomed else []) for s in drawn]
    assert [p.stem for p in serial] == [s for group in expected for s in group]
    (tmp_path / "two").mkdir()
    with FigureWorkers(2) as workers:
        parallel = workers.write(r, tmp_path / "two")
    assert [p.name for p in parallel] == [p.name for p in serial]
    assert multiprocessing.active_children() == []


def test_the_figure_processes_leave_the_programs_other_processes_alone(tmp_path):
    """The figure processes run at the idle priority with Ctrl-C left to
    the caller, and draw into a folder they make; the fork server they are
    forked from forks the program's other processes too, which keep the
    normal priority and Python's Ctrl-C handling (reference: a process's
    scheduling policy and signal handlers, os and signal)."""
    import os
    import signal

    r = mw.simulate(mw.gull_wing(), "flatten", t_end=0.05, progress=False)
    for k in range(2):  # a second pool from the same fork server
        with FigureWorkers(1) as workers:
            paths = workers.write(r, tmp_path / f"new{k}" / "figures")
            assert paths and all(p.exists() for p in paths)
            if hasattr(os, "SCHED_IDLE") and "forkserver" in multiprocessing.get_all_start_methods():
                assert workers._ready().apply(os.sched_getscheduler, (0,)) == os.SCHED_IDLE
                assert workers._ready().apply(signal.getsignal, (signal.SIGINT,)) == signal.SIG_IGN
    if "forkserver" in multiprocessing.get_all_start_methods():
        with multiprocessing.get_context("forkserver").Pool(1) as pool:
            if hasattr(os, "SCHED_OTHER"):
                assert pool.apply(os.sched_getscheduler, (0,)) == os.SCHED_OTHER
            assert pool.apply(os.nice, (0,)) == os.nice(0)
            assert pool.apply(signal.getsignal, (signal.SIGINT,)) is signal.default_int_handler


def test_a_failed_run_keeps_its_last_accepted_state_between_output_times(gull):
    """Recording every second step, a run that fails keeps the state of the
    last step it accepted (one step before the failure time), not only the
    last output time."""
    init = {"velocity_body": [40.0, 0.0, 5.0], "omega_body": [0.0, 3.0, 0.0], "altitude": 500.0}
    r = mw.simulate(
        gull, None, t_end=5.0, dt=0.005, initial=init, thrust=False, progress=False, raise_on_failure=False
    )
    assert r.status == "failed" and r.attrs["output_dt"] == pytest.approx(0.01)
    assert r.time[-1] == pytest.approx(r.failure_time - 0.005)
    assert np.all(np.diff(r.time) > 0)


def test_the_bandwidth_figure_shows_both_twins_and_one_fit_per_pair():
    """Identical left and right peak powers stay visible (discs under
    crosses) and their identical fits are drawn once, named for both; a
    joint that draws no power is left out."""
    x = np.linspace(0.25, 2.0, 8)
    names = ("left_wing", "left_winglet", "left_ruddervon", "right_wing", "right_winglet", "right_ruddervon")
    p = np.column_stack([100 * x, 30 * x + x**2, 0 * x, 100 * x, 30 * x + x**2, 0 * x])
    fit = {n: (*np.polyfit(x, p[:, k], 1), 0.99) for k, n in enumerate(names) if p[:, k].max() > 0}
    fig = plotting.plot_peak_power_vs_bandwidth(x, p, names, fit)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels[:4] == ["left_wing", "left_winglet", "right_wing", "right_winglet"]
    assert [lab.split(",")[0] for lab in labels[4:]] == [
        "fit (left_wing = right_wing)",
        "fit (left_winglet = right_winglet)",
    ]
