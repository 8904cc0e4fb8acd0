"""Actuator sizing: the smallest servo torque limits with which a maneuver's
joints track within a given error (:func:`size_servos`).

The servos (``[[actuator]] kind = "servo"``, docs/physics.md section 8) keep
their gains; their torque limits are scaled by one factor, found by
bisection on flights of the whole maneuver: the peak tracking error of the
joints sized falls as the limits grow (a saturated servo lags). Measured
against the joints' motion with no torque limit (the default), it is what
the limit costs and falls to zero; measured against the command, it falls to
what the loop leaves with no limit (its static error under load, kp and kd's
own lag), which no torque can remove.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .description.aircraft import Aircraft
from .errors import InputError, MorphwingError
from .simulation import simulate

#: The factor taken as no limit at all.
UNLIMITED = 1e6


@dataclass(frozen=True)
class ServoSizing:
    """The smallest servo torque limits found by :func:`size_servos`.

    Attributes:
        joints: the joints sized.
        torque_max: their torque limits, N m (N for a prismatic joint).
        scale: the factor on the aircraft's own limits.
        error: each joint's peak tracking error with those limits, rad (m):
            against the unlimited flight's motion or the command
            (``reference``).
        max_error: the error asked for, rad (m).
        unlimited_error: each joint's peak error with no torque limit (zero
            against the unlimited flight itself).
        reference: what the error is measured against.
        joint_types: each joint's type (revolute: errors in rad; prismatic: m).
        flights: the flights simulated.
        tries: ``(scale, error)`` of each flight in the order flown (the
            scale on ``base_torque_max``, each joint's peak error in rad or m), the
            error None where the flight (or its trim) failed; the first is
            the unlimited one, at :data:`UNLIMITED`.
        base_torque_max: the aircraft's own limits, N m (N), which
            ``scale`` multiplies.
    """

    joints: tuple[str, ...]
    torque_max: dict[str, float]
    scale: float
    error: dict[str, float]
    max_error: float
    unlimited_error: dict[str, float]
    flights: int
    tries: tuple[tuple[float, dict[str, float] | None], ...] = ()
    base_torque_max: dict[str, float] | None = None
    reference: str = "unlimited"
    joint_types: dict[str, str] | None = None

    def to_dict(self) -> dict:
        """The sizing as plain data (JSON): limits in N m (N), errors in rad (m)."""
        return {
            "joints": list(self.joints),
            "torque_max": self.torque_max,
            "scale": self.scale,
            "error": self.error,
            "max_error": self.max_error,
            "unlimited_error": self.unlimited_error,
            "flights": self.flights,
            "base_torque_max": self.base_torque_max,
            "reference": self.reference,
            "tries": [{"scale": sc, "error": e} for sc, e in self.tries],
        }

    def plot(self, title: str = ""):
        """The peak tracking error of each joint sized against its torque
        limit over the flights tried (log axis; failed flights marked at the
        top), the error asked for and the limits found."""
        from .plotting import plot_servo_sizing

        return plot_servo_sizing(self, title)


def _with_scale(aircraft: Aircraft, joints: Sequence[str], scale: float) -> Aircraft:
    acts = tuple(
        replace(a, torque_max=a.torque_max * scale) if a.joint in joints else a  # type: ignore[operator]
        for a in aircraft.actuators
    )
    return replace(aircraft, actuators=acts)


def size_servos(
    aircraft: Aircraft,
    maneuver: Any,
    max_error: float,
    *,
    joints: Sequence[str] | None = None,
    reference: str = "unlimited",
    rel_tol: float = 0.02,
    progress: bool | None = None,
    **simulate_kw: Any,
) -> ServoSizing:
    """The smallest common scale of the servo torque limits of ``joints``
    (default: every servo) with which their peak tracking error through
    ``maneuver`` stays within ``max_error`` (rad, m for a prismatic joint),
    to ``rel_tol``. The error is measured against ``reference``:
    ``"unlimited"`` (the default), the joints' motion in the same flight
    with no torque limit, so that it is what the limit costs (a step
    command's own error starts at the step, whatever the torque);
    ``"command"``, q_command itself (for smooth commands). Each try is a
    whole flight (``simulate`` with ``simulate_kw``); a flight that fails,
    or whose trim does (a servo too weak to hold the trim's load), counts as
    too weak. With ``reference = "command"``, raises InputError if even
    unlimited torque leaves a larger error (the loop's gains set it then,
    not the torque)."""
    if reference not in ("unlimited", "command"):
        raise InputError(f"reference = {reference!r} is invalid: choose 'unlimited' or 'command'")
    drives = {a.joint: a for a in aircraft.actuators}
    names = tuple(joints) if joints is not None else tuple(j for j, a in drives.items() if a.kind == "servo")
    if not names:
        raise InputError('joints: the aircraft has no servo to size ([[actuator]] kind = "servo")')
    for j in names:
        if j not in drives or drives[j].kind != "servo":
            raise InputError(f"joints: {j!r} is not a servo joint of this aircraft")
    if not (isinstance(max_error, int | float) and math.isfinite(max_error) and max_error > 0):
        raise InputError(f"max_error = {max_error!r} is invalid: it must be a number > 0 (rad, or m)")
    if not (isinstance(rel_tol, int | float) and 0 < rel_tol < 1):
        raise InputError(f"rel_tol = {rel_tol!r} is invalid: it must be in (0, 1)")
    if simulate_kw.pop("raise_on_failure", True) is not True:
        raise InputError("raise_on_failure: size_servos counts a failed flight as too weak; leave it True")
    index = [aircraft.joint_names.index(j) for j in names]
    flights = 0
    tries: list[tuple[float, dict[str, float] | None]] = []

    free_motion: tuple[np.ndarray, np.ndarray] | None = None  # (t, q) of the unlimited flight

    def errors(scale: float) -> dict[str, float] | None:
        nonlocal flights, free_motion
        flights += 1
        try:
            r = simulate(_with_scale(aircraft, names, scale), maneuver, progress=False, **simulate_kw)
        except MorphwingError:  # the flight, or its trim, failed: too weak
            tries.append((float(scale), None))
            return None
        q = r.q[:, index]
        if reference == "command":
            err = np.abs(q - r.q_command[:, index]).max(axis=0)
        elif free_motion is None:  # this is the unlimited flight: the reference itself
            free_motion = (np.asarray(r.time), q)
            err = np.zeros(len(names))
        else:  # on the unlimited flight's times (a time repeated at an event: its later record)
            t_ref, q_ref = free_motion
            keep = np.r_[np.diff(r.time) > 0.0, True]
            on = np.column_stack([np.interp(t_ref, r.time[keep], q[keep, i]) for i in range(len(names))])
            err = np.abs(on - q_ref).max(axis=0)
        found = {j: float(e) for j, e in zip(names, err, strict=True)}
        tries.append((float(scale), found))
        return found

    def fits(e: dict[str, float] | None) -> bool:
        return e is not None and max(e.values()) <= max_error

    from tqdm.auto import tqdm

    bar = tqdm(disable=None if progress is None else not progress, desc="sizing servos", unit="flight")
    try:
        free = errors(UNLIMITED)
        bar.update()
        if free is None:
            raise InputError(
                "with no torque limit the flight fails: the servos' loops, not their torque, cannot fly it"
            )
        if not fits(free):
            types = aircraft.joint_types
            j = max(free, key=free.get)  # type: ignore[arg-type]
            worst = (
                f"{free[j]:.4g} m"
                if types[j] == "prismatic"
                else f"{free[j]:.4g} rad ({math.degrees(free[j]):.3g} deg)"
            )
            raise InputError(
                f"max_error = {max_error:g}: with no torque limit joint {j!r}'s peak tracking error is "
                f"{worst}; the loop's gains (its static error under load, its lag) set it, not the torque"
            )
        hi, e_hi = 1.0, errors(1.0)
        bar.update()
        lo = None  # the largest scale known too weak
        while not fits(e_hi):
            lo, hi = hi, hi * 4.0
            e_hi = errors(hi)
            bar.update()
        if lo is None:  # 1.0 fits: down to a scale that does not
            lo, e_lo = hi, e_hi
            while fits(e_lo) and lo > 1e-6:
                lo /= 4.0
                e_lo = errors(lo)
                bar.update()
        while hi / lo > 1.0 + rel_tol:
            mid = math.sqrt(hi * lo)
            e_mid = errors(mid)
            bar.update()
            if fits(e_mid):
                hi, e_hi = mid, e_mid
            else:
                lo = mid
    finally:
        bar.close()
    assert e_hi is not None
    return ServoSizing(
        joints=names,
        torque_max={j: float(drives[j].torque_max * hi) for j in names},  # type: ignore[operator]
        scale=float(hi),
        error=e_hi,
        max_error=float(max_error),
        unlimited_error=free,  # type: ignore[arg-type]
        flights=flights,
        tries=tuple(tries),
        base_torque_max={j: float(drives[j].torque_max) for j in names},  # type: ignore[arg-type]
        reference=reference,
        joint_types={j: aircraft.joint_types[j] for j in names},
    )


__all__ = ["ServoSizing", "size_servos"]
