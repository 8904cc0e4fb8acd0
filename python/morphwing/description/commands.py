"""Joint command schedules q_c(t) for the actuators (docs/physics.md section 4).

Each schedule is a frozen, validated callable of time (s) returning one joint
coordinate (rad for revolute joints, m for prismatic ones); :class:`JointCommands`
gathers one per joint, in ``aircraft.joint_names`` order, holding the reference
configuration for joints it is not given. Any Python callable ``t -> q_c`` can
stand in for a schedule, so a feedback controller can close the loop.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from .aircraft import Aircraft


def _finite(name: str, v: float) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise InputError(f"{name} = {v!r} is invalid: it must be a finite number")
    return float(v)


@dataclass(frozen=True)
class Step:
    """``before`` until ``t``, then ``after`` (the paper's maneuvers, shaped only
    by the second-order actuators)."""

    t: float
    before: float
    after: float

    def __post_init__(self) -> None:
        for k in ("t", "before", "after"):
            _finite(f"Step.{k}", getattr(self, k))

    def __call__(self, t: float) -> float:
        return self.after if t >= self.t else self.before


@dataclass(frozen=True)
class Ramp:
    """Linear from ``before`` at ``t0`` to ``after`` at ``t1``, constant outside."""

    t0: float
    t1: float
    before: float
    after: float

    def __post_init__(self) -> None:
        for k in ("t0", "t1", "before", "after"):
            _finite(f"{type(self).__name__}.{k}", getattr(self, k))
        if not self.t1 > self.t0:
            raise InputError(f"{type(self).__name__}: t1 = {self.t1} must be later than t0 = {self.t0}")

    def _fraction(self, t: float) -> float:
        return min(max((t - self.t0) / (self.t1 - self.t0), 0.0), 1.0)

    def __call__(self, t: float) -> float:
        return self.before + (self.after - self.before) * self._fraction(t)


@dataclass(frozen=True)
class SmoothStep(Ramp):
    """From ``before`` at ``t0`` to ``after`` at ``t1`` along the quintic
    10 s^3 - 15 s^4 + 6 s^5, whose first and second derivatives vanish at both
    ends (a command with continuous rate and acceleration)."""

    def __call__(self, t: float) -> float:
        s = self._fraction(t)
        return self.before + (self.after - self.before) * s**3 * (10.0 - 15.0 * s + 6.0 * s * s)


@dataclass(frozen=True)
class Table:
    """Piecewise-linear through ``(times[k], values[k])``, constant outside."""

    times: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        t = tuple(_finite("Table.times[]", x) for x in self.times)
        v = tuple(_finite("Table.values[]", x) for x in self.values)
        if len(t) != len(v) or len(t) < 1:
            raise InputError(
                f"Table: {len(t)} times and {len(v)} values; give one value per time, at least one"
            )
        if any(b <= a for a, b in pairwise(t)):
            raise InputError(f"Table.times = {list(t)} is invalid: times must increase strictly")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "values", v)

    def __call__(self, t: float) -> float:
        return float(np.interp(t, self.times, self.values))


Schedule = Callable[[float], float]


class JointCommands:
    """The command vector q_c(t) of an aircraft: one schedule (or constant) per
    named joint; joints not named hold their reference value ``q0``.

    Args:
        aircraft: the aircraft (its ``joint_names`` fix the vector's order).
        schedules: joint name -> schedule, any callable of t, or a constant.
    """

    def __init__(self, aircraft: Aircraft, schedules: Mapping[str, Schedule | float]) -> None:
        names = aircraft.joint_names
        unknown = sorted(set(schedules) - set(names))
        if unknown:
            raise InputError(
                f"commands: {unknown} are not joints of this aircraft (joints: {', '.join(names)})"
            )
        self.joint_names = names
        q0 = aircraft.q0
        self._schedules: list[Schedule] = []
        for k, name in enumerate(names):
            s = schedules.get(name, float(q0[k]))
            if callable(s):
                self._schedules.append(s)
            else:
                value = _finite(f"commands[{name!r}]", s)  # type: ignore[arg-type]
                self._schedules.append(lambda t, value=value: value)

    def __call__(self, t: float) -> NDArray[np.float64]:
        """q_c(t), one entry per joint (rad or m)."""
        return np.array([s(t) for s in self._schedules], dtype=float)
