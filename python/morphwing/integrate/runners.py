"""The integrators of :func:`morphwing.simulate`: fixed-step RK4
(:func:`run_rk4`) and any :func:`scipy.integrate.solve_ivp` method
(:func:`run_ivp`), one registry (:data:`INTEGRATORS`). Each asks the flight
model for derivatives, a record per output time (into the recorder it is
given) and tells it of each accepted step; a run that fails (NaN,
divergence, leaving the lattice's range of angle of attack, an error from
the core) stops there with its time and reason.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError, MorphwingError
from ..flight.model import FlightModel
from .rk4 import rate_limit_event, rk4_step

Vector = NDArray[np.float64]

#: ``solve_ivp`` methods, beside ``"rk4"``.
IVP_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def check_state(x: Vector, flight: FlightModel, alpha_limit: float, v0: float) -> str | None:
    """Why the state is outside the model's range, or None."""
    values = x.tolist()
    if not all(map(math.isfinite, values)):
        return "the state is not finite (NaN or infinity)"
    u, v, w, p, q, r = values[7:13]  # V_f, omega (StateLayout.velocity_body, omega_body)
    speed = math.sqrt(u * u + v * v + w * w)
    alpha = math.degrees(math.atan2(w, u))
    if abs(alpha) > alpha_limit:
        return (
            f"the angle of attack reached {alpha:.3g} deg, beyond the vortex lattice's range "
            f"(|alpha| <= {alpha_limit:g} deg)"
        )
    w_max = max(abs(p), abs(q), abs(r))
    if speed > 10.0 * max(v0, 1.0) or w_max > 100.0:
        return f"the motion diverged (airspeed {speed:.4g} m/s, |omega| {w_max:.4g} rad/s)"
    return None


def progress_bar(total: float, enabled: bool | None, desc: str):
    from tqdm.auto import tqdm

    return tqdm(
        total=total,
        disable=None if enabled is None else not enabled,
        unit="s",
        desc=desc,
        leave=False,
        bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]",
    )


def wake_snapshot(flight: FlightModel, t: float, x: Vector):
    """The lattice and the shed wake of ``flight``'s unsteady lattice at its
    last evaluation, state ``x`` (earth = NED axes)."""
    from ..aero.unsteady import WakeSnapshot
    from ..flight.model import quaternion_to_matrix

    lay = flight.layout
    ac = flight.aircraft
    rot = quaternion_to_matrix(x[lay.attitude])
    corners = ac.panel_corners(x[lay.q]) @ rot.T + x[lay.position_ned]
    bound = np.asarray(flight.kernel.circulation(), dtype=float)
    strips = ac.strip_of_panel()
    gamma = np.empty_like(bound)
    for s in np.unique(strips):  # the rings' circulations: the bound legs' summed from the leading edge
        idx = np.nonzero(strips == s)[0]
        gamma[idx] = np.cumsum(bound[idx])
    nodes, wake_gamma = flight.kernel.wake()
    return WakeSnapshot(
        time=float(t), panel_corners=corners, gamma=gamma, wake_nodes=nodes, wake_gamma=wake_gamma
    )


def run_rk4(flight, recorder, x0, t_end, *, dt, output_dt, alpha_limit, v0, progress, attrs, wake_at=(), **_):
    """RK4 at the fixed step ``dt`` from ``x0`` to ``t_end``, recording every
    ``output_dt`` into ``recorder(n)`` (``add`` per output time, ``result``
    at the end), stopping at the first failure with its time and reason;
    with an unsteady lattice, the wake at the steps nearest ``wake_at``.

    With commands of time alone, a step in which a joint's rate limit
    engages or releases is split at that instant
    (:func:`~morphwing.integrate.rk4.rate_limit_event`), so that RK4 keeps
    its order across it; an engagement is recorded twice, with the accelerations
    just before and just after it (the loads jump there: the peaks of a
    rate-limited motion); the unsteady lattice, whose wake is shed at whole
    steps, steps through it."""
    n = round(t_end / dt)
    if abs(n * dt - t_end) > 1e-9 * t_end:
        raise InputError(f"dt = {dt:g} s must divide t_end = {t_end:g} s")
    every = 1 if output_dt is None else round(output_dt / dt)
    if every < 1 or abs(every * dt - (output_dt or dt)) > 1e-9:
        raise InputError(
            f"output_dt = {output_dt!r} is invalid: for RK4 it must be a multiple of dt = {dt:g} s"
        )
    rec = recorder(flight, n // every + 2)
    lay = flight.layout
    split = (
        flight.rate_limited
        and not (flight.commands_take_state or flight.has_driven)
        and flight.aero_mode != "unsteady"
    )
    x = x0.copy()
    reason = None
    t = 0.0
    bar = progress_bar(t_end, progress, f"{attrs['maneuver'] or 'simulation'} ({attrs['aero']})")
    recorded = False  # whether the state at t is in the record
    snap_steps = {round(t_w / dt): float(t_w) for t_w in wake_at}
    wakes = {}
    engagements = 0
    stiff: dict = {}  # the steps a load-driven flight split for stability (rk4.coupled_rk4_step)
    try:
        for k in range(n + 1):
            t = round(k * dt, 12)  # grid times exact to 1e-12 s, so commands at them line up
            recorded = False
            try:
                qdd = flight.joint_accelerations(t, x[lay.q], x[lay.qdot], x)
                if k > 0:
                    flight.advance(t, x, qdd)  # the step to t accepted
                if k % every == 0 or k == n:
                    k1, record, rho = flight.record(t, x, qdd)
                    if flight.has_driven:  # the load-driven joints' accelerations, solved
                        qdd = k1[lay.qdot]
                    rec.add(t, x, qdd, record, rho)
                    recorded = True
                else:
                    k1 = flight.derivative_at(t, x, qdd)
                if k in snap_steps:
                    wakes[snap_steps[k]] = wake_snapshot(flight, t, x)
            except MorphwingError as e:
                reason = f"{type(e).__name__}: {e}"
                break
            if k == n:
                break
            t_next = round((k + 1) * dt, 12)
            t_fail = t_next  # where a failing step ends
            try:
                while split:  # the instants within the step where a rate limit engages or releases
                    found = rate_limit_event(flight, t, x, t_next - t)
                    if found is None:
                        break
                    h, kind, joints, rates = found
                    x_e = rk4_step(flight, t, x, h, k1, rates)
                    reason = check_state(x_e, flight, alpha_limit, v0)
                    if reason is not None:
                        t_fail = t + h
                        break
                    t, x, recorded = t + h, x_e, False
                    qdd = flight.joint_accelerations(t, x[lay.q], x[lay.qdot], x)
                    flight.advance(t, x, qdd)
                    if kind == "release":  # the accelerations are continuous there
                        k1 = flight.derivative_at(t, x, qdd)
                        continue
                    # Both sides of the drop: the loads just before (the
                    # engaging joint's peak) and just after (the other
                    # joints' loads jump with its acceleration).
                    left = np.where(joints, flight.law_accelerations(t, x[lay.q], x[lay.qdot]), qdd)
                    _, record, rho = flight.record(t, x, left)
                    rec.add(t, x, left, record, rho)
                    k1, record, rho = flight.record(t, x, qdd)
                    rec.add(t, x, qdd, record, rho)
                    recorded, engagements = True, engagements + 1
                if reason is None:
                    x_new = rk4_step(flight, t, x, t_next - t, k1, stats=stiff)
            except MorphwingError as e:
                reason = f"{type(e).__name__}: {e}"
            else:
                if reason is None:
                    reason = check_state(x_new, flight, alpha_limit, v0)
            if reason is not None:
                if not recorded:  # keep the last accepted state, between output times
                    try:
                        dx_last, record, rho = flight.record(t, x, qdd)
                        if flight.has_driven:
                            qdd = dx_last[lay.qdot]
                        rec.add(t, x, qdd, record, rho)
                    except MorphwingError:
                        pass
                t = t_fail
                break
            x = x_new
            if k % 20 == 0:
                bar.n = t
                bar.refresh()
    finally:
        bar.close()
    attrs["lattice_stats"] = dict(flight.kernel.stats())
    attrs["rate_limit_engagements"] = engagements
    if flight.has_driven:
        attrs["split_steps"] = stiff.get("split_steps", 0)
        attrs["substeps"] = stiff.get("substeps", 0)
    result = rec.result(attrs)
    result.wakes = wakes
    if reason is not None:
        result.status, result.failure_time, result.failure_reason = "failed", t, reason
    return result


def run_ivp(
    flight, recorder, x0, t_end, *, dt, output_dt, method, rtol, atol, alpha_limit, v0, progress, attrs
):
    """``scipy.integrate.solve_ivp`` with ``method`` (adaptive steps to
    ``rtol``/``atol``, dense output sampled every ``output_dt``), recording into
    ``recorder(n)``; a failure stops it with its time and reason."""
    from scipy.integrate import solve_ivp

    lay = flight.layout
    step = output_dt or dt
    times = np.arange(0.0, t_end + 0.5 * step, step)
    times[-1] = min(times[-1], t_end)
    bar = progress_bar(t_end, progress, f"{attrs['maneuver'] or 'simulation'} ({attrs['aero']}, {method})")
    limit = math.radians(alpha_limit)

    def fun(t, x):
        if t > bar.n + 0.05:
            bar.n = t
            bar.refresh()
        return flight.derivative(t, x)

    def alpha_event(t, x):
        v = x[lay.velocity_body]
        return limit - abs(math.atan2(v[2], v[0]))

    alpha_event.terminal = True  # type: ignore[attr-defined]
    try:
        sol = solve_ivp(
            fun, (0.0, t_end), x0, method=method, rtol=rtol, atol=atol, dense_output=True, events=alpha_event
        )
        reason = None
        t_stop = sol.t[-1]
        if sol.status == 1:
            reason = f"the angle of attack left the vortex lattice's range (|alpha| <= {alpha_limit:g} deg)"
        elif sol.status < 0:
            reason = f"the integrator failed: {sol.message}"
    except MorphwingError as e:
        sol, reason, t_stop = None, f"{type(e).__name__}: {e}", math.nan
    finally:
        bar.close()
    keep = times[times <= (t_stop if sol is not None else -1.0) + 1e-12]
    rec = recorder(flight, keep.size)
    for t in keep:
        x = sol.sol(t)
        x[lay.attitude] /= np.linalg.norm(x[lay.attitude])
        why = check_state(x, flight, alpha_limit + 1e-6, v0)
        if why is not None and reason is None:
            reason, t_stop = why, t
            break
        qdd = flight.joint_accelerations(float(t), x[lay.q], x[lay.qdot], x)
        dx, record, rho = flight.record(float(t), x, qdd)
        if flight.has_driven:
            qdd = dx[lay.qdot]
        rec.add(float(t), x, qdd, record, rho)
    result = rec.result(attrs)
    if reason is not None:
        result.status, result.failure_time, result.failure_reason = "failed", float(t_stop), reason
    return result


#: The integrators by ``method`` name: ``"rk4"`` and each of :data:`IVP_METHODS`
#: (the latter through :func:`run_ivp`).
INTEGRATORS = {"rk4": run_rk4, **{m: run_ivp for m in IVP_METHODS}}
