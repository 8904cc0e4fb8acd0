"""Fixed-step fourth-order Runge-Kutta steps of a flight model.

:func:`rk4_step` is the step :func:`morphwing.simulate` takes with
``method="rk4"``: partitioned for commands of time alone (the joints' own
RK4 step, the flight's midpoint stages at the joints' cubic-Hermite
midpoint), on the whole state for commands that read it
(:func:`coupled_rk4_step`). After each step the quaternion is renormalized
and the joint limits applied.
"""

from __future__ import annotations

import math
import weakref

import numpy as np
from numpy.typing import NDArray

from ..errors import SolverError
from ..flight.model import FlightModel

Vector = NDArray[np.float64]


def joint_step(flight: FlightModel, t: float, y: Vector, dt: float, rates=None):
    """The joints' own RK4 step on y = [q, qdot] from t over dt, for
    commands of time alone: ``(y_end, j1, commands)`` with ``y_end`` before
    the joint limits are applied, ``j1`` the rates at (t, y) and
    ``commands`` the command at t, t + dt/2 and t + dt (its left limit, so
    that a step command at a grid time acts from the next step on and RK4
    keeps its fourth order across it). ``rates(y, q_c)`` defaults to the
    actuators' (``_core.Actuators.rates``, with their limits)."""
    tm, te = t + dt / 2, t + dt * (1.0 - 1e-9)
    qc0, qcm, qce = flight.command(t, None), flight.command(tm, None), flight.command(te, None)
    rates = rates or flight.actuators.rates
    h2 = dt / 2
    j1 = rates(y, qc0)
    j2 = rates(y + h2 * j1, qcm)
    j3 = rates(y + h2 * j2, qcm)
    j4 = rates(y + dt * j3, qce)
    return y + (dt / 6) * (j1 + j4 + 2.0 * (j2 + j3)), j1, (qc0, qcm, qce)


#: The joints' part of recent partitioned steps and recent rate-limit
#: searches of each flight model, by their key (:func:`_held_key`): a few
#: of each, since the grid's steps t_(k+1) - t_k differ in their last bits.
_HELD: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

#: Entries kept per flight model and kind.
_HELD_ENTRIES = 8


def _recall(flight: FlightModel, kind: str, key: tuple | None):
    """``(True, value)`` of a step taken before with ``key``, else ``(False, None)``."""
    if key is None:
        return False, None
    memo = _HELD.get(flight, {}).get(kind, {})
    return (True, memo[key]) if key in memo else (False, None)


def _remember(flight: FlightModel, kind: str, key: tuple | None, value) -> None:
    if key is None:
        return
    memo = _HELD.setdefault(flight, {}).setdefault(kind, {})
    if len(memo) >= _HELD_ENTRIES:
        memo.clear()
    memo[key] = value


def _held_key(flight: FlightModel, t: float, y: Vector, dt: float) -> tuple | None:
    """The key of the joints' step from ``y`` = [q, qdot] over ``dt`` when
    its outcome is a function of these alone: the command constant over the
    step (:meth:`~morphwing.flight.model.FlightModel.constant_command`) and
    the actuators' own rates. Joints that hold, or that have settled at their
    command to round-off (where RK4 maps the joints' state onto itself), then
    repeat a step already taken, bit for bit, and it is reused; else None."""
    qc = flight.constant_command(t, dt)
    if qc is None:
        return None
    return (y.tobytes(), dt, qc.tobytes())


def rk4_step(
    flight: FlightModel,
    t: float,
    x: Vector,
    dt: float,
    k1: Vector | None = None,
    rates=None,
    stats: dict | None = None,
) -> Vector:
    """One classical fourth-order Runge-Kutta step; the quaternion is
    renormalized and the joint limits applied after it.

    With commands of time alone the actuators do not depend on the
    flight, so the step is partitioned: the joints take their own RK4
    step first (:func:`joint_step`), and the flight's stages at t + dt/2
    both see the joints' cubic-Hermite midpoint, which is fourth-order
    accurate like the stages themselves. The shape then changes twice per
    step (at t + dt/2 and t + dt) instead of four times, and each shape
    serves two evaluations of the lattice. ``k1``, if given, must be the
    derivative at (t, x); ``rates`` replaces the actuators' rates in the
    joints' step (as in :func:`joint_step`); ``stats`` counts the substeps
    of :func:`coupled_rk4_step`.
    """
    if flight.commands_take_state or flight.has_driven:
        return coupled_rk4_step(flight, t, x, dt, k1, stats)
    nj = flight.layout.n_joints
    joints = slice(13, 13 + 2 * nj)  # [q, qdot] (StateLayout.q, .qdot)
    tm, te = t + dt / 2, t + dt * (1.0 - 1e-9)
    key = _held_key(flight, t, x[joints], dt) if rates is None else None
    rates = rates or flight.actuators.rates
    h2 = dt / 2
    y = x[joints]
    held, memo = _recall(flight, "joints", key)
    if held:
        yn, j1, jn, ym, am = memo
    else:
        yn, j1, (_, qcm, qce) = joint_step(flight, t, y, dt, rates)
        if flight.limited:
            yn = flight.actuators.limit_joints(yn)
        jn = rates(yn, qce)
        # Cubic-Hermite midpoint: (y0 + y1)/2 + dt/8 (y0' - y1').
        ym = 0.5 * (y + yn) + (dt / 8) * (j1 - jn)
        if flight.limited:
            ym = flight.actuators.limit_joints(ym)
        am = rates(ym, qcm)[nj:]
        _remember(flight, "joints", key, (yn, j1, jn, ym, am))
    if k1 is None:
        k1 = flight.derivative_at(t, x, j1[nj:])
    xs = x + h2 * k1
    xs[joints] = ym
    k2 = flight.derivative_at(tm, xs, am)
    xs = x + h2 * k2
    xs[joints] = ym
    k3 = flight.derivative_at(tm, xs, am)
    xs = x + dt * k3
    xs[joints] = yn
    k4 = flight.derivative_at(te, xs, jn[nj:])
    xn = x + (dt / 6) * (k1 + k4 + 2.0 * (k2 + k3))
    xn[joints] = yn
    att = xn[3:7]  # StateLayout.attitude
    att /= math.sqrt(float(att @ att))
    return xn


#: A joint within this fraction of its rate limit rides it (no new engagement).
RIDING = 1e-9


def free_rates(flight: FlightModel, free: Vector):
    """The actuators' rates (``_core.Actuators.rates``) with the joints of
    mask ``free`` following the law without its limits: their rates before
    they reach a rate limit, which RK4's stages may overshoot."""
    nj = flight.layout.n_joints
    w, zeta = flight.omega_n[free], flight.zeta[free]
    limited = flight.actuators.rates

    def rates(y: Vector, qc: Vector) -> Vector:
        out = limited(y, qc)
        q, qd = y[:nj][free], y[nj:][free]
        out[nj:][free] = -2.0 * zeta * w * qd - w * w * (q - qc[free])
        return out

    return rates


def _first(crossed, dt: float) -> float | None:
    """The first h in (0, dt] at which ``crossed(h)`` holds (it holds at dt
    and not at 0), by bisection to 1e-12 of dt; None if within 1e-9 of
    either end."""
    lo, hi = 0.0, dt
    while hi - lo > 1e-12 * dt:
        mid = 0.5 * (lo + hi)
        if crossed(mid):
            hi = mid
        else:
            lo = mid
    return hi if 1e-9 * dt < hi < dt * (1.0 - 1e-9) else None


def rate_limit_event(flight: FlightModel, t: float, x: Vector, dt: float):
    """The first instant within the step from (t, x) over ``dt`` (commands of
    time alone) where a joint's rate limit engages or releases:
    ``(h, kind, joints, rates)``, its time from t (s), ``"engage"`` or
    ``"release"``, the mask of the joints concerned and the rates of the
    step up to it; or None.

    - Engage: a joint below its limit reaches it on its own RK4 path
      (:func:`joint_step`, with the law unlimited until then:
      :func:`free_rates`). Its acceleration drops there from the law's value
      to zero (docs/physics.md section 4), and every joint's load jumps.
    - Release: a joint riding its limit (its angle advancing at the limit
      rate) finds the law's acceleration turning inward. Its acceleration is
      continuous there, its rate of change is not.

    A step split at these instants keeps RK4's order on both sides."""
    if flight.commands_take_state or flight.has_driven or not flight.rate_limited:
        return None
    nj = flight.layout.n_joints
    y = x[13 : 13 + 2 * nj]  # [q, qdot] (StateLayout.q, .qdot)
    key = _held_key(flight, t, y, dt)
    held, found = _recall(flight, "event", key)
    if not held:
        found = _rate_limit_event(flight, t, y, dt)
        _remember(flight, "event", key, found)
    return found


def _rate_limit_event(flight: FlightModel, t: float, y: Vector, dt: float):
    """:func:`rate_limit_event` from the joints' state ``y`` = [q, qdot]."""
    nj = flight.layout.n_joints
    q, qd, limit = y[:nj], y[nj:], flight.rate_max
    riding = np.isfinite(limit) & (np.abs(qd) >= limit * (1.0 - RIDING))
    found = None
    if riding.any():
        w, zeta, sign = flight.omega_n, flight.zeta, np.sign(qd)

        def outward(h: float) -> Vector:  # the law's acceleration along qdot, on the riding path
            qc = flight.command(t + min(h, dt * (1.0 - 1e-9)), None)
            return (-2.0 * zeta * w * qd - w * w * (q + qd * h - qc)) * sign

        holding = riding & (outward(0.0) > 0.0)  # the others leave their limit already

        def released(h: float) -> bool:
            return bool((holding & (outward(h) <= 0.0)).any())

        if holding.any() and released(dt):
            h = _first(released, dt)
            if h is not None:
                found = (h, "release", holding & (outward(h) <= 1e-9 * w * w * limit), flight.actuators.rates)
                dt = h  # an engagement must come before it
    # A bound on the actuator law first (_core.Actuators.may_engage): a step
    # in which no joint can reach its limit is not searched.
    commands = [flight.command(t + f * dt, None) for f in (0.0, 0.5, 1.0 - 1e-9)]
    if not flight.actuators.may_engage(y, commands, dt, RIDING):
        return found
    # (a joint held at an angle limit is not moving toward its rate limit)
    free = np.isfinite(limit) & ~riding & (q < flight.q_max) & (q > flight.q_min)
    search = free_rates(flight, free)

    def excess(h: float) -> Vector:
        end = joint_step(flight, t, y, h, search)[0][nj:]
        return np.where(free, np.abs(end) - limit, -np.inf)

    if excess(dt).max() < 0.0:
        return found
    h = _first(lambda h: excess(h).max() >= 0.0, dt)
    if h is None:
        return found
    engaging = excess(h) >= -RIDING * limit
    return h, "engage", engaging, free_rates(flight, engaging)


#: The largest lambda h a load-driven flight's RK4 step keeps: RK4's region
#: of absolute stability reaches 2.79 along the negative real axis and about
#: 2.6 off it, for the damping ratios of drives and structural modes.
STIFF_LIMIT = 2.0

#: Stages closer than this (relative) are too close to estimate a rate from.
NOISE = 1e-9

#: The most substeps a step is split into before the flight is refused as too
#: stiff for its step.
MAX_SUBSTEPS = 256


def coupled_rk4_step(
    flight: FlightModel, t: float, x: Vector, dt: float, k1: Vector | None = None, stats: dict | None = None
) -> Vector:
    """RK4 on the whole state (commands that read the state, or load-driven
    joints, whose motion depends on the flight's). With load-driven joints
    the step guards its stability: a stiff drive (a servo's loop or a spring
    on a joint of little effective inertia, which varies with the shape)
    can put an eigenvalue lambda of the flight far beyond the actuator
    bandwidth the step was chosen for. Its size is estimated from two stages
    of the step, which see the state at the same time: |lambda| ~ |k3 - k2|
    / |y3 - y2| over the body's velocities and the joint coordinates and
    rates, y3 - y2 = dt/2 (k2 - k1) (the dominant eigenvalue, as the stiffness detection of Hairer and
    Wanner, Solving ODEs II, sec. IV.2, does it). Where |lambda| dt exceeds
    :data:`STIFF_LIMIT` the step is taken as that many equal RK4 substeps
    instead (counted in ``stats["substeps"]``)."""
    if k1 is None:
        k1 = flight.derivative(t, x)
    k2 = flight.derivative(t + dt / 2, x + dt / 2 * k1)
    k3 = flight.derivative(t + dt / 2, x + dt / 2 * k2)
    if flight.has_driven:
        # the body's velocities and the joints' coordinates and rates: where a stiff drive's
        # mode lives (the position and attitude only integrate them)
        joints = slice(flight.layout.velocity_body.start, flight.layout.qdot.stop)
        dy = 0.5 * dt * np.linalg.norm(k2[joints] - k1[joints])
        # (stages a round-off apart, as in steady flight, say nothing of the eigenvalues)
        if dy > NOISE * (1.0 + float(np.linalg.norm(x[joints]))):
            rate = float(np.linalg.norm(k3[joints] - k2[joints])) / dy
            if rate * dt > STIFF_LIMIT:
                n = math.ceil(rate * dt / (0.5 * STIFF_LIMIT))
                if n > MAX_SUBSTEPS:
                    raise SolverError(
                        f"the flight's fastest load-driven motion, |lambda| ~ {rate:.4g} 1/s, needs steps "
                        f"under {STIFF_LIMIT / rate:.3g} s for RK4's stability at t = {t:.6g} s (dt = "
                        f"{dt:g} s): a drive too stiff for its joint's inertia (give the servo a rotor "
                        "inertia, or softer gains)"
                    )
                if stats is not None:
                    stats["substeps"] = stats.get("substeps", 0) + n
                    stats["split_steps"] = stats.get("split_steps", 0) + 1
                h = dt / n
                y = x
                for i in range(n):
                    y = coupled_rk4_step(flight, t + i * h, y, h, k1 if i == 0 else None, stats)
                return y
    k4 = flight.derivative(t + dt * (1.0 - 1e-9), x + dt * k3)
    x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    att = flight.layout.attitude
    x[att] /= np.linalg.norm(x[att])
    return flight.project(x)


def rk4(flight: FlightModel, x0: Vector, t_end: float, dt: float) -> tuple[Vector, Vector]:
    """Fixed-step RK4 of ``flight`` from t = 0 to ``t_end`` (no recording, no
    failure checks). Returns (times, states)."""
    n = round(t_end / dt)
    times = np.arange(n + 1) * dt
    xs = np.empty((n + 1, x0.size))
    xs[0] = x0
    x = x0.copy()
    for k in range(n):
        x = rk4_step(flight, times[k], x, dt)
        xs[k + 1] = x
    return times, xs


def rk4_stable_step(omega: float, zeta: float) -> float:
    """The largest step h (s) at which classical RK4 is stable for the
    second-order actuator qddot = omega^2 (q_c - q) - 2 zeta omega qdot: the
    first h along the poles' ray z = lambda h (lambda = omega (-zeta +-
    sqrt(zeta^2 - 1))) where the amplification |1 + z + z^2/2 + z^3/6 +
    z^4/24| exceeds 1 (omega h = 2.79 at zeta = 0.8 and 1, 2.6-3.0 for zeta
    in 0.1-0.9, less for an overdamped actuator's fast pole)."""
    root = np.sqrt(complex(zeta * zeta - 1.0))
    worst = math.inf
    for lam in (omega * (-zeta + root), omega * (-zeta - root)):
        if abs(lam) == 0.0:
            continue
        h = np.linspace(0.0, 4.0, 40001)[1:] / abs(lam)
        z = lam * h
        amp = np.abs(1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0))))
        over = np.nonzero(amp > 1.0 + 1e-12)[0]
        if over.size:
            worst = min(worst, float(h[over[0] - 1]) if over[0] > 0 else 0.0)
    return worst
