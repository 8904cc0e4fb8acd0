"""The unsteady vortex lattice along a prescribed motion: ring vortices on the
lifting surfaces, a wake shed from their trailing edges every step, loads
that include the wake's lag and the unsteady pressure term
(docs/physics.md, section 5, the unsteady lattice).

:func:`fly_prescribed` moves an aircraft's lattice along a given motion of the
body (velocity and rates in body axes, functions of time) and of the joints,
and returns the loads over time (:class:`UnsteadyResult`). The lattice is the
Rust core's (``morphwing._core.UnsteadyLattice``); this module poses it, gives
it the kinematics and reduces its forces.

Example::

    import morphwing as mw
    wing = mw.load_aircraft("examples/simple_wing.toml")
    r = mw.fly_prescribed(wing, mw.PrescribedMotion.steady(30.0, alpha_deg=4.0), t_end=1.0, dt=0.002)
    r.CL[-1]        # approaches the steady lattice's CL as the starting vortex recedes
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._validate import vector3
from ..description.aircraft import Aircraft
from ..description.atmosphere import RHO_SEA_LEVEL
from ..errors import InputError

Vector = NDArray[np.float64]
VectorFn = Callable[[float], Any]

#: Largest shed-row length |V| dt allowed, in chords of the shortest strip:
#: the wake must resolve the chord over which the circulation lags
#: (docs/physics.md, section 5, the unsteady lattice, gives the error
#: measured against the step).
MAX_SHED_CHORDS = 0.5

#: In flight, the largest phase of the aircraft's fastest mode per wake row,
#: rad (a step of at most MAX_ROW_PHASE / |lambda|max): a flight that starts
#: from a steady flight sheds vorticity no faster than its modes and its
#: actuators move it, so its rows need only resolve their wavelength
#: (docs/physics.md, section 5, the unsteady lattice in flight, gives the
#: error measured against the row's phase).
MAX_ROW_PHASE = 0.1

#: In flight, the longest wake row, in shortest strip chords: the shedding
#: lines lie a quarter of a row behind the trailing edges.
MAX_FLIGHT_ROW_CHORDS = 4.0


@dataclass(frozen=True)
class WakeOptions:
    """Options of the shed wake.

    Attributes:
        free: convect the wake with the velocity the lattice and the wake
            induce (a free wake); otherwise it stays where it was shed, in
            the air at rest (a prescribed wake).
        core_radius: core of the wake's filaments, m: the velocity that
            moves a free wake's nodes is smoothed by h^2 / (h^2 + core^2) at
            a distance h from each filament (default: 5 % of the mean strip
            chord for a free wake; a wake that rolls up needs one, two
            filaments meeting without a core induce unbounded velocities).
            On the lattice the wake's velocity is the bare one.
        max_rows: wake rings kept per strip (default 200); older rings
            collapse into the far wake (the last kept ring continues to
            infinity). 0 keeps every ring.
        coarsen: two adjacent wake rings merge into one (circulation
            weighted by area: the same impulse) when the merged ring is no
            longer than ``coarsen`` times its distance from the shedding
            line (default 0.25; 0 never merges): the far wake in fewer,
            longer rings, its cost growing with the logarithm of its
            length.
        step: in a flight (``simulate(aero="unsteady")``), the wake's own
            step, s: a row is shed at each accepted step ending at a whole
            multiple of it, and the wake holds between (default: the flight's
            step; a whole multiple of it). Its rows, |V| step long, set the
            wake's resolution; the flight's step then only sets RK4's.
            :func:`fly_prescribed` sheds every step and refuses it.
    """

    free: bool = False
    core_radius: float | None = None
    max_rows: int = 200
    coarsen: float = 0.25
    step: float | None = None

    def __post_init__(self) -> None:
        if self.core_radius is not None and not (math.isfinite(self.core_radius) and self.core_radius >= 0.0):
            raise InputError(f"core_radius = {self.core_radius!r} is invalid: it must be finite and >= 0 (m)")
        ok = isinstance(self.coarsen, int | float) and not isinstance(self.coarsen, bool)
        if not (ok and 0.0 <= self.coarsen <= 1.0):
            raise InputError(f"coarsen = {self.coarsen!r} is invalid: it must be within [0, 1] (0: never)")
        if self.step is not None and not (
            isinstance(self.step, int | float) and math.isfinite(self.step) and self.step > 0.0
        ):
            raise InputError(f"step = {self.step!r} is invalid: the wake's step must be a time > 0 s")
        if isinstance(self.max_rows, bool) or not isinstance(self.max_rows, int) or self.max_rows < 0:
            raise InputError(
                f"max_rows = {self.max_rows!r} is invalid: it must be an integer >= 0 (0: no limit)"
            )


def _as_fn(name: str, value: Any, size: int | None) -> VectorFn:
    """A function of time from a function or a constant vector."""
    if callable(value):
        return value
    arr = np.array(value, dtype=float)
    if size is not None and arr.shape != (size,):
        raise InputError(f"{name}: expected {size} numbers or a function of time, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} = {arr.tolist()} is invalid: every value must be finite")
    return lambda t: arr


@dataclass(frozen=True)
class PrescribedMotion:
    """A motion of the body and the joints, each a function of time ``t``
    (s) or a constant.

    Attributes:
        velocity: velocity of the body-frame origin O relative to the air, m/s,
            body axes.
        omega: angular velocity, rad/s, body axes.
        q: joint coordinates (rad or m, one per joint; default the
            aircraft's ``q0``).
        qdot: their rates (default: the central difference of ``q``).

    The earth axes are the body axes at t = 0; O starts at their origin.
    """

    velocity: Any
    omega: Any = (0.0, 0.0, 0.0)
    q: Any = None
    qdot: Any = None

    @classmethod
    def steady(
        cls,
        speed: float,
        alpha_deg: float = 0.0,
        beta_deg: float = 0.0,
        rates: Sequence[float] = (0.0, 0.0, 0.0),
        q: Any = None,
    ) -> PrescribedMotion:
        """Flight at constant speed, incidence and rates from t = 0 (an
        impulsive start)."""
        _positive("speed", speed)
        a, b = math.radians(alpha_deg), math.radians(beta_deg)
        v = speed * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
        return cls(velocity=v, omega=vector3("rates", rates), q=q)

    @classmethod
    def plunge(
        cls, speed: float, amplitude: float, frequency: float, alpha_deg: float = 0.0, q: Any = None
    ) -> PrescribedMotion:
        """Harmonic plunge h(t) = amplitude sin(frequency t) (m, upward;
        frequency in rad/s) at constant speed and incidence: the body's
        velocity gains -dh/dt along its z axis (z points down)."""
        _positive("speed", speed)
        for key, v in (("amplitude", amplitude), ("frequency", frequency)):
            if not math.isfinite(v):
                raise InputError(f"{key} = {v!r} is invalid: it must be finite")
        a = math.radians(alpha_deg)
        base = speed * np.array([math.cos(a), 0.0, math.sin(a)])

        def velocity(t: float) -> Vector:
            return base + np.array([0.0, 0.0, -amplitude * frequency * math.cos(frequency * t)])

        return cls(velocity=velocity, q=q)


def _positive(name: str, v: float) -> None:
    if not (math.isfinite(v) and v > 0.0):
        raise InputError(f"{name} = {v!r} is invalid: it must be a finite number > 0")


@dataclass(frozen=True)
class WakeSnapshot:
    """The lattice and its wake at one instant, earth axes (the body axes at
    t = 0; x forward, y right, z down).

    Attributes:
        time: s.
        panel_corners: (n, 4, 3) corners ``[le_a, le_b, te_a, te_b]``, m.
        gamma: (n,) ring circulations, m^2/s.
        wake_nodes: (rows + 1, n_strips, 2, 3) wake nodes, m (row 0 the
            shedding line; ends a and b of each strip).
        wake_gamma: (rows, n_strips) wake ring circulations, m^2/s.
    """

    time: float
    panel_corners: Vector
    gamma: Vector
    wake_nodes: Vector
    wake_gamma: Vector

    def write_vtk(self, path: str | Path) -> Path:
        """Write the lattice and the wake as quadrilaterals with their
        circulations (cell data ``circulation``, m^2/s; ``part`` 0 for the
        lattice, 1 for the wake) to a VTK file ParaView opens (``.vtu``,
        through meshio: ``pip install "morphwing[vtk]"``)."""
        try:
            import meshio
        except ImportError as e:  # pragma: no cover - the extra is installed by the tests
            raise InputError('write_vtk needs meshio: pip install "morphwing[vtk]"') from e
        path = Path(path)
        n = len(self.gamma)
        lattice_pts = self.panel_corners.reshape(-1, 3)
        quads = [np.arange(n)[:, None] * 4 + np.array([0, 1, 3, 2])[None, :]]
        rows = self.wake_gamma.shape[0]
        ns = self.wake_nodes.shape[1] if self.wake_nodes.ndim == 4 else 0
        pts = [lattice_pts]
        circulation = [self.gamma]
        part = [np.zeros(n, dtype=np.int64)]
        if rows:
            nodes = self.wake_nodes.reshape(-1, 3)
            idx = np.arange(len(nodes)).reshape(rows + 1, ns, 2) + len(lattice_pts)
            wake_quads = np.stack([idx[:-1, :, 0], idx[:-1, :, 1], idx[1:, :, 1], idx[1:, :, 0]], axis=-1)
            pts.append(nodes)
            quads.append(wake_quads.reshape(-1, 4))
            circulation.append(self.wake_gamma.reshape(-1))
            part.append(np.ones(rows * ns, dtype=np.int64))
        mesh = meshio.Mesh(
            np.concatenate(pts),
            [("quad", np.concatenate(quads))],
            cell_data={"circulation": [np.concatenate(circulation)], "part": [np.concatenate(part)]},
        )
        mesh.write(path)
        return path


@dataclass(frozen=True)
class UnsteadyResult:
    """Loads of the unsteady lattice over time.

    Attributes:
        time: (m,) s.
        force_body, moment_body: (m, 3) total aerodynamic force, N, and
            moment about the reference point, N m, body axes.
        force_unsteady_body: (m, 3) the part of ``force_body`` from the
            unsteady term rho A n dGamma/dt.
        CL, CD, CY, Cl, Cm, Cn: (m,) coefficients on the instantaneous
            airspeed |V(t)| (lift normal to V in the body's x-z plane, drag
            along it), with the aircraft's reference area, span and chord.
        gamma: (m, n) ring circulations, m^2/s (if kept).
        wake: :class:`WakeSnapshot` of the lattice and its wake at each
            requested time (the step nearest it), by that time.
        wake_rows: wake rings per strip at the end; ``far_wake``: whether
            older rings had collapsed into the far wake.
        factorizations: shapes factored (1 for a rigid aircraft);
            ``refits``: systems solved with the factors of the shape before
            (the shape held, the trailing-edge rings moved with the speed).
        wall_time: s.
    """

    time: Vector
    force_body: Vector
    moment_body: Vector
    force_unsteady_body: Vector
    CL: Vector
    CD: Vector
    CY: Vector
    Cl: Vector
    Cm: Vector
    Cn: Vector
    gamma: Vector | None
    wake: dict[float, WakeSnapshot] = field(repr=False)
    wake_rows: int = 0
    far_wake: bool = False
    factorizations: int = 0
    refits: int = 0
    wall_time: float = 0.0


def strip_chords(aircraft: Aircraft, q: Vector | None = None) -> Vector:
    """(n_strips,) chord of each strip (leading edge of its first panel to
    the trailing edge of its last, mid-strip), m."""
    c = aircraft.panel_corners(q)
    strips = aircraft.strip_of_panel()
    first = np.r_[0, np.nonzero(np.diff(strips))[0] + 1]
    last = np.r_[first[1:] - 1, len(strips) - 1]
    le = 0.5 * (c[first, 0] + c[first, 1])
    te = 0.5 * (c[last, 2] + c[last, 3])
    return np.linalg.norm(te - le, axis=1)


def check_unsteady_surfaces(aircraft: Aircraft) -> None:
    """Refuse surfaces the unsteady lattice does not model: ``wake = false``,
    AVL's placements of the vortices, several components."""
    closed = [s.name for s in aircraft.surfaces if not s.wake]
    if closed:
        raise InputError(
            f"surfaces {', '.join(closed)}: wake = false (no wake shed) is a model of the steady and flight "
            "lattices; the unsteady lattice sheds a wake from every surface: give them wake = true"
        )
    if aircraft.panel_placement() is not None or aircraft.panel_components() is not None:
        raise InputError(
            "the unsteady lattice places its rings on each panel's quarter chord and sees every surface "
            "bare: give the surfaces named spacing laws (not AVL's numbers) and one component"
        )


def wake_core_radius(aircraft: Aircraft, wake: WakeOptions, q: Vector | None = None) -> float:
    """The core radius of ``wake``'s filaments, m: the one given, else 5 % of
    the mean strip chord for a free wake and none for a prescribed one."""
    if wake.core_radius is not None:
        return float(wake.core_radius)
    return 0.05 * float(strip_chords(aircraft, q).mean()) if wake.free else 0.0


def largest_wake_step(speed: float, chords: Vector, most_chords: float = MAX_SHED_CHORDS) -> float:
    """The largest step (s) at which a flight at ``speed`` (m/s) sheds rows no
    longer than ``most_chords`` (default :data:`MAX_SHED_CHORDS`) of the
    shortest of ``chords`` (m), rounded down to three digits."""
    return _three_digits(most_chords * float(np.min(chords)) / speed)


def _three_digits(most: float) -> float:
    """``most`` rounded down to three significant digits (its last bits'
    round-off forgiven: 0.1 / 10.000000000000004 is 0.01)."""
    most *= 1.0 + 1e-9
    e = 10.0 ** (math.floor(math.log10(most)) - 2)
    return math.floor(most / e) * e


def check_wake_step(
    dt: float, speed: float, chords: Vector, name: str = "dt", most_chords: float = MAX_SHED_CHORDS
) -> None:
    """Refuse a step ``dt`` (s; the key ``name``) whose wake rows at
    ``speed`` (m/s) are longer than ``most_chords`` (default
    :data:`MAX_SHED_CHORDS`) of the shortest strip chord (``chords``, m),
    naming the step to use."""
    shed = speed * dt
    if shed > most_chords * float(np.min(chords)) * (1.0 + 1e-9):
        raise InputError(
            f"{name} = {dt:g} s is too large for the wake: each step sheds a row |V| {name} = {shed:.4g} m "
            f"long, more than {most_chords:g} times the shortest strip chord ({float(np.min(chords)):.4g} "
            f"m); use {name} <= {largest_wake_step(speed, chords, most_chords):.4g} s"
        )


def largest_flight_wake_step(speed: float, chords: Vector, fastest: float | None) -> float:
    """The largest wake step (s) of a flight at ``speed`` (m/s) whose
    fastest mode is ``fastest`` (|lambda|, 1/s): :data:`MAX_ROW_PHASE` of
    it per row and rows no longer than :data:`MAX_FLIGHT_ROW_CHORDS` of the
    shortest of ``chords`` (m); without a mode (``None`` or 0), the
    impulsive start's rule, :func:`largest_wake_step`. Rounded down to three
    digits."""
    if not fastest:
        return largest_wake_step(speed, chords)
    most = MAX_ROW_PHASE / fastest
    if speed > 0.0:
        most = min(most, MAX_FLIGHT_ROW_CHORDS * float(np.min(chords)) / speed)
    return _three_digits(most)


def check_flight_wake_step(
    dt: float, speed: float, chords: Vector, fastest: tuple[float, str] | None, name: str = "dt"
) -> None:
    """Refuse a flight's wake step ``dt`` (s; the key ``name``) at ``speed``
    (m/s) longer than :func:`largest_flight_wake_step` allows, ``fastest``
    the fastest mode (|lambda| in 1/s, its name) or ``None`` (then
    :func:`check_wake_step`), naming the rule and the step to use."""
    if not fastest or not fastest[0]:
        check_wake_step(dt, speed, chords, name)
        return
    lam, mode = fastest
    if lam * dt > MAX_ROW_PHASE * (1.0 + 1e-9):
        raise InputError(
            f"{name} = {dt:g} s is too large for the wake: each row spans {lam * dt:.3g} rad of the "
            f"aircraft's fastest mode ({mode}, |lambda| = {lam:.4g} 1/s), more than {MAX_ROW_PHASE:g}; use "
            f"{name} <= {largest_flight_wake_step(speed, chords, lam):.4g} s"
        )
    check_wake_step(dt, speed, chords, name, MAX_FLIGHT_ROW_CHORDS)


def fly_prescribed(
    aircraft: Aircraft,
    motion: PrescribedMotion,
    *,
    t_end: float,
    dt: float,
    density: float = RHO_SEA_LEVEL,
    wake: WakeOptions | None = None,
    snapshots: Sequence[float] = (),
    keep_gamma: bool = False,
    progress: bool = False,
) -> UnsteadyResult:
    """Move the aircraft's unsteady lattice along ``motion`` from t = 0 to
    ``t_end`` in steps of ``dt`` (s), shedding a row of wake rings per step.

    Args:
        aircraft: the aircraft.
        motion: the body's and the joints' motion.
        t_end: duration, s.
        dt: time step, s. It is refused when the wake row it sheds, |V| dt,
            is longer than ``MAX_SHED_CHORDS`` of the shortest strip chord
            (the error says which step to use).
        density: air density, kg/m^3.
        wake: :class:`WakeOptions`.
        snapshots: times at which to keep the wake (the step nearest each).
        keep_gamma: keep the ring circulations of every step.
        progress: show a progress bar.
    """
    started = _time.perf_counter()
    _positive("t_end", t_end)
    _positive("dt", dt)
    _positive("density", density)
    check_unsteady_surfaces(aircraft)
    wake = wake or WakeOptions()
    if wake.step is not None:
        raise InputError(
            f"wake.step = {wake.step!r} is invalid here: fly_prescribed sheds a row every step dt "
            "(the wake's step is an option of a flight, simulate(aero='unsteady'))"
        )
    steps = round(t_end / dt) + 1
    times = np.arange(steps) * dt
    nj = len(aircraft.joint_names)
    vel_fn = _as_fn("velocity", motion.velocity, 3)
    om_fn = _as_fn("omega", motion.omega, 3)
    q_fn = _as_fn("q", aircraft.q0 if motion.q is None else motion.q, nj)
    qdot_fn = None if motion.qdot is None else _as_fn("qdot", motion.qdot, nj)

    def joints(t: float) -> tuple[Vector, Vector]:
        q = np.asarray(q_fn(t), dtype=float)
        if q.shape != (nj,) or not np.all(np.isfinite(q)):
            raise InputError(f"q({t:g}) = {q.tolist()} is invalid: expected {nj} finite joint coordinates")
        if qdot_fn is not None:
            qd = np.asarray(qdot_fn(t), dtype=float)
            if qd.shape != (nj,) or not np.all(np.isfinite(qd)):
                raise InputError(f"qdot({t:g}) = {qd.tolist()} is invalid: expected {nj} finite joint rates")
        else:
            h = 1e-6
            qd = (np.asarray(q_fn(t + h), dtype=float) - np.asarray(q_fn(t - h), dtype=float)) / (2 * h)
        return q, qd

    vec = _finite3

    q0, _ = joints(0.0)
    chords = strip_chords(aircraft, q0)
    samples = np.linspace(0.0, t_end, 101)
    velocities = np.array([vec(vel_fn, "velocity", t) for t in samples])
    speeds = np.linalg.norm(velocities, axis=1)
    in_plane = np.linalg.norm(velocities[:, [0, 2]], axis=1)
    if in_plane.min() == 0.0:
        k = int(np.argmin(in_plane))
        raise InputError(
            f"velocity({samples[k]:g}) = {velocities[k].tolist()} is invalid: the body must move through "
            "the air in its x-z plane (the wake and the coefficients need a flight direction)"
        )
    check_wake_step(dt, float(speeds.max()), chords)
    core = wake_core_radius(aircraft, wake, q0)
    lattice = _core.UnsteadyLattice(
        aircraft.strip_of_panel(),
        free=wake.free,
        core_radius=core,
        max_rows=wake.max_rows,
        steps=steps,
        coarsen=float(wake.coarsen),
        incidence=aircraft.panel_incidence(),
    )
    n = lattice.n_panels
    ref = aircraft.reference
    ref_point = np.asarray(ref.point, dtype=float)
    force = np.zeros((steps, 3))
    moment = np.zeros((steps, 3))
    force_u = np.zeros((steps, 3))
    vel_hist = np.zeros((steps, 3))
    gammas = np.zeros((steps, n)) if keep_gamma else None
    for t in snapshots:
        if not (math.isfinite(t) and t >= 0.0 and round(t / dt) <= steps - 1):
            raise InputError(
                f"snapshots: {t!r} is invalid: a snapshot time must lie within the run, [0, "
                f"{(steps - 1) * dt:g}] s"
            )
    snap_steps = {round(t / dt): float(t) for t in snapshots}
    kept: dict[float, WakeSnapshot] = {}
    rot = np.eye(3)
    pos = np.zeros(3)
    bar = _progress(steps, progress)
    posed_q: Vector | None = None
    still = np.zeros((n, 4, 3))
    for k, t in enumerate(times):
        q, qd = joints(float(t))
        if posed_q is None or not np.array_equal(q, posed_q):  # a held shape is posed once
            corners = np.ascontiguousarray(aircraft.panel_corners(q), dtype=float)
            arm_f = corners[:, :2].mean(axis=1) * 0.75 + corners[:, 2:].mean(axis=1) * 0.25 - ref_point
            posed_q = q.copy()
        if nj and np.any(qd != 0.0):
            h = 1e-6 / max(float(np.abs(qd).max()), 1e-300)
            rates = (aircraft.panel_corners(q + h * qd) - aircraft.panel_corners(q - h * qd)) / (2 * h)
            rates = np.ascontiguousarray(rates, dtype=float)
        else:
            rates = still
        v = vec(vel_fn, "velocity", float(t))
        w = vec(om_fn, "omega", float(t))
        lattice.solve(float(t), corners, rates, v, w, rot, pos, density, dt)
        f = lattice.forces
        fu = lattice.unsteady_forces
        arm_u = lattice.centroids - ref_point
        force[k] = f.sum(axis=0) + fu.sum(axis=0)
        force_u[k] = fu.sum(axis=0)
        moment[k] = np.cross(arm_f, f).sum(axis=0) + np.cross(arm_u, fu).sum(axis=0)
        vel_hist[k] = v
        if gammas is not None:
            gammas[k] = lattice.gamma
        if k in snap_steps:
            kept[snap_steps[k]] = WakeSnapshot(
                time=float(t),
                panel_corners=corners @ rot.T + pos,
                gamma=lattice.gamma,
                wake_nodes=lattice.wake_nodes,
                wake_gamma=lattice.wake_gamma,
            )
        if k + 1 < steps:
            lattice.shed(dt, rot, pos)
            rot, pos = _advance_pose(rot, pos, vel_fn, om_fn, float(t), dt)
        bar.update(1)
    bar.close()
    speed = np.linalg.norm(vel_hist, axis=1)
    qs = 0.5 * density * speed**2 * ref.area
    xz = np.linalg.norm(vel_hist[:, [0, 2]], axis=1)
    lift_dir = np.stack([vel_hist[:, 2] / xz, np.zeros(steps), -vel_hist[:, 0] / xz], axis=1)
    drag_dir = vel_hist / speed[:, None]
    return UnsteadyResult(
        time=times,
        force_body=force,
        moment_body=moment,
        force_unsteady_body=force_u,
        CL=np.einsum("ij,ij->i", force, lift_dir) / qs,
        CD=-np.einsum("ij,ij->i", force, drag_dir) / qs,
        CY=force[:, 1] / qs,
        Cl=moment[:, 0] / (qs * ref.span),
        Cm=moment[:, 1] / (qs * ref.chord),
        Cn=moment[:, 2] / (qs * ref.span),
        gamma=gammas,
        wake=kept,
        wake_rows=int(lattice.wake_rows),
        far_wake=bool(lattice.has_far_wake),
        factorizations=int(lattice.factorizations),
        refits=int(lattice.refits),
        wall_time=_time.perf_counter() - started,
    )


def _advance_pose(
    rot: Vector, pos: Vector, vel_fn: VectorFn, om_fn: VectorFn, t: float, dt: float
) -> tuple[Vector, Vector]:
    """The body's attitude (body to earth) and position after one step of the
    prescribed rates and velocity: the rotation by the midpoint rate's
    rotation vector (exact for constant rates), the position by Simpson's
    rule of the earth-axes velocity."""
    from scipy.spatial.transform import Rotation

    w_mid = _finite3(om_fn, "omega", t + dt / 2)
    half = rot @ Rotation.from_rotvec(w_mid * dt / 2).as_matrix()
    end = rot @ Rotation.from_rotvec(w_mid * dt).as_matrix()
    v = [_finite3(vel_fn, "velocity", tt) for tt in (t, t + dt / 2, t + dt)]
    pos = pos + dt / 6 * (rot @ v[0] + 4 * half @ v[1] + end @ v[2])
    u, _, vt = np.linalg.svd(end)  # the nearest rotation: no drift over long runs
    return u @ vt, pos


def _finite3(fn: VectorFn, name: str, t: float) -> Vector:
    v = np.asarray(fn(t), dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InputError(f"{name}({t:g}) = {v.tolist()} is invalid: expected 3 finite numbers")
    return v


def _progress(total: int, show: bool):
    from tqdm.auto import tqdm

    return tqdm(total=total, unit="step", desc="unsteady lattice", disable=not show, leave=False)
