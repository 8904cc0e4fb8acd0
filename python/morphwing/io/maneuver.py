"""Maneuvers as data (docs/maneuver-format.md): joint commands over time,
the trimmed flight they start from, the actuator bandwidth, declared phases.

A maneuver file (TOML)::

    name = "flatten"
    t_end = 60.0

    [trim]                      # start from steady level flight
    speed = 70.0                # m/s
    altitude = 1000.0           # m (ISA)

    [[command]]                 # at t = 15 s, step both wings to flat
    joints = ["left_wing", "right_wing"]
    t = 15.0
    q_deg = 0.0

    [[command]]                 # at t = 20 s, return to where they started
    joints = ["left_wing", "right_wing"]
    t = 20.0
    q_deg = "start"

    [[phase]]
    name = "morphing"
    t0 = 15.0
    t1 = 25.0

Each joint's commands apply in time order from the joint's starting value
(its trimmed or initial q): a ``step`` jumps to the target at ``t``; a
``ramp`` or ``smooth`` (quintic) goes from the value before it to the target
between ``t`` and ``t1``; a ``table`` follows ``times`` and ``q_deg`` (lists)
piecewise-linearly (or ``q``). A target is ``q_deg`` (deg; revolute joints
only) or ``q`` (SI units: rad for a revolute joint, m for a prismatic one):
a number, ``"start"`` (the joint's starting value) or ``"q0"`` (its
reference value).
"""

from __future__ import annotations

import bisect
import math
import numbers
import tomllib
import warnings
from dataclasses import dataclass, field
from importlib import resources
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..description.aircraft import FLIGHT_AERO_MODES, Aircraft
from ..description.commands import SmoothStep
from ..errors import ConfigError, InputError, MorphwingWarning
from .aircraft_file import Node

COMMAND_TYPES = ("step", "ramp", "smooth", "table")


@dataclass(frozen=True)
class Command:
    """One command entry for one or more joints.

    Attributes:
        joints: joint names.
        type: ``step``, ``ramp``, ``smooth`` or ``table``.
        t: start time, s (first table time for ``table``).
        target: a number in ``unit``, or ``"start"`` / ``"q0"``; for
            ``table``, the values.
        t1: end time of a ramp or smooth step, s.
        times: table times, s.
        unit: ``"deg"`` (the file's ``q_deg``; revolute joints only) or
            ``"si"`` (``q``: rad, or m for a prismatic joint).
    """

    joints: tuple[str, ...]
    type: str = "step"
    t: float = 0.0
    target: float | str | tuple[float, ...] = "start"
    t1: float | None = None
    times: tuple[float, ...] = ()
    unit: str = "deg"

    @property
    def key(self) -> str:
        """The file key its target was given with."""
        return "q_deg" if self.unit == "deg" else "q"


@dataclass(frozen=True)
class Phase:
    """A named interval of the maneuver, s (energy is reported per phase)."""

    name: str
    t0: float
    t1: float


@dataclass(frozen=True)
class TrimSpec:
    """Steady level flight to start from: airspeed m/s, altitude m."""

    speed: float
    altitude: float = 0.0


@dataclass(frozen=True)
class Maneuver:
    """A maneuver: commands, duration, start, bandwidth, phases."""

    name: str
    t_end: float
    commands: tuple[Command, ...] = ()
    trim: TrimSpec | None = None
    phases: tuple[Phase, ...] = ()
    omega_scale: float = 1.0
    dt: float | None = None
    aero: str | None = None
    description: str = ""
    source: str = field(default="<maneuver>", compare=False)

    def check(self, aircraft: Aircraft, *, warn: bool = True) -> None:
        """Raise ConfigError if a command names a joint the aircraft lacks or
        gives a prismatic joint's target in degrees; warn
        (:class:`~morphwing.errors.MorphwingWarning`) of a numeric target
        beyond the joint's limits, which the actuator will clip, and of a
        command to a load-driven joint, which is not used."""
        names = aircraft.joint_names
        types = aircraft.joint_types
        lo, hi = aircraft.joint_limits()
        # (a servo follows its command; a spring or a free hinge has none)
        driven = {a.joint for a in aircraft.actuators if a.kind in ("spring", "free")}
        if not (isinstance(self.t_end, int | float) and math.isfinite(self.t_end) and self.t_end > 0.0):
            raise ConfigError(f"{self.source}: t_end = {self.t_end!r} is invalid: it must be a number > 0 s")
        for i, c in enumerate(self.commands):
            _check_command(f"{self.source}: command[{i}]", c)
            for j in c.joints:
                if j not in names:
                    raise ConfigError(
                        f"{self.source}: command[{i}].joints: {j!r} is not a joint of aircraft "
                        f"{aircraft.name!r} (joints: {', '.join(names)})"
                    )
                if warn and j in driven:
                    warnings.warn(
                        f"{self.source}: command[{i}] commands joint {j!r}, which is load-driven "
                        "(a spring or a free hinge): its motion comes from its loads, the command is "
                        "not used",
                        MorphwingWarning,
                        stacklevel=3,
                    )
                    continue
                if c.unit == "deg" and types[j] == "prismatic":
                    raise ConfigError(
                        f"{self.source}: command[{i}].q_deg = {_shown(c.target)} is invalid: joint {j!r} "
                        "is prismatic, its coordinate a length: give q in m"
                    )
                values = c.target if isinstance(c.target, tuple | list) else (c.target,)
                nums = [float(v) for v in values if not isinstance(v, str)]
                if not (warn and nums):
                    continue
                k = names.index(j)
                scale = math.radians(1.0) if c.unit == "deg" else 1.0
                outside = [v for v in nums if not lo[k] <= v * scale <= hi[k]]
                if outside:
                    unit = "deg" if c.unit == "deg" else ("m" if types[j] == "prismatic" else "rad")
                    bounds = [x / scale for x in (lo[k], hi[k])]
                    warnings.warn(
                        f"{self.source}: command[{i}].{c.key} = {_shown(c.target)} lies outside the "
                        f"limits of joint {j!r} ([{bounds[0]:g}, {bounds[1]:g}] {unit}): "
                        "the actuator is commanded to the nearest limit",
                        MorphwingWarning,
                        stacklevel=3,
                    )

    def schedule(self, aircraft: Aircraft, q_start: NDArray[np.float64]) -> ManeuverCommands:
        """The command function q_c(t) for ``aircraft`` starting at ``q_start``."""
        self.check(aircraft, warn=False)
        return ManeuverCommands(self, aircraft, np.asarray(q_start, dtype=float))


class ManeuverCommands:
    """q_c(t) of a maneuver: per joint, its commands applied in time order."""

    def __init__(self, maneuver: Maneuver, aircraft: Aircraft, q_start: NDArray[np.float64]) -> None:
        names = aircraft.joint_names
        q0 = aircraft.q0
        self.q_start = q_start
        self._per_joint: list[list[tuple[Command, Any]]] = [[] for _ in names]
        for c in sorted(maneuver.commands, key=lambda c: c.t):
            for j in c.joints:
                k = names.index(j)
                unit = math.radians(1.0) if c.unit == "deg" else 1.0

                def resolve(v, k=k, unit=unit):
                    if v == "start":
                        return float(q_start[k])
                    if v == "q0":
                        return float(q0[k])
                    return float(v) * unit

                if c.type == "table":
                    self._per_joint[k].append((c, np.array([resolve(v) for v in c.target])))  # type: ignore[union-attr]
                else:
                    self._per_joint[k].append((c, resolve(c.target)))
        # Times at which some command starts or stops changing, and the
        # intervals over which a ramp, smooth step or table changes it.
        changing: list[tuple[float, float]] = []
        for c in maneuver.commands:
            if c.type in ("ramp", "smooth"):
                assert c.t1 is not None
                changing.append((c.t, c.t1))
            elif c.type == "table":
                changing.append((c.times[0], c.times[-1]))
        self._breaks = sorted({c.t for c in maneuver.commands} | {b for _, b in changing})
        self._changing = changing

    def constant_interval(self, t: float) -> tuple[float, float] | None:
        """``(t0, t1)`` with q_c constant for ``t0 <= t < t1`` (the value at
        t), or None while a ramp, smooth step or table is changing it."""
        i = bisect.bisect_right(self._breaks, t)
        lo = self._breaks[i - 1] if i > 0 else -math.inf
        hi = self._breaks[i] if i < len(self._breaks) else math.inf
        if any(a <= lo and hi <= b for a, b in self._changing):
            return None
        return lo, hi

    def __call__(self, t: float) -> NDArray[np.float64]:
        out = self.q_start.copy()
        for k, entries in enumerate(self._per_joint):
            value = out[k]
            for c, target in entries:
                if t < c.t:
                    break
                if c.type == "step":
                    value = target
                elif c.type == "table":
                    value = float(np.interp(t, c.times, target))
                else:
                    assert c.t1 is not None
                    s = min((t - c.t) / (c.t1 - c.t), 1.0)
                    if c.type == "smooth":
                        s = SmoothStep(0.0, 1.0, 0.0, 1.0)(s)
                    value = value + (target - value) * s
            out[k] = value
        return out


def _command(node: Node) -> Command:
    node.keys("joint", "joints", "type", "t", "t1", "q_deg", "q", "times")
    if node.has("joints") and node.has("joint"):
        raise node.fail("joint", node.data["joint"], "give either joint or joints, not both")
    if node.has("joint"):
        joints: tuple[str, ...] = (node.string("joint"),)
    else:
        v = node.get("joints", what="a joint name or a list of them (joint = ... or joints = [...])")
        if not (isinstance(v, list) and v and all(isinstance(x, str) for x in v)):
            raise node.fail("joints", v, "it must be a non-empty list of joint names")
        joints = tuple(v)
    kind = node.string("type", "step", choices=COMMAND_TYPES)
    if node.has("q_deg") and node.has("q"):
        raise node.fail(
            "q_deg", node.data["q_deg"], "give q_deg (deg) or q (rad, or m for a prismatic joint), not both"
        )
    key = "q" if node.has("q") else "q_deg"
    unit = "si" if key == "q" else "deg"
    if kind == "table":
        times = node.get("times", what="a list of times, s")
        values = node.get(key, what="a list of values, one per time (q_deg, or q in rad or m)")
        ok = isinstance(times, list) and isinstance(values, list) and len(times) == len(values) >= 1
        if not ok:
            raise node.fail("times", times, f"times and {key} must be lists of the same length, at least one")
        for name, lst in (("times", times), (key, values)):
            for x in lst:
                if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
                    raise node.fail(name, lst, "every entry must be a finite number")
        if any(b <= a for a, b in pairwise(times)):
            raise node.fail("times", times, "times must increase strictly")
        node.done()
        return Command(
            joints, "table", float(times[0]), tuple(float(x) for x in values), None, tuple(times), unit
        )
    t = node.number("t", rule=lambda v: v >= 0.0, rule_text="it must be >= 0 s")
    raw = node.get(
        key, what='a target, q_deg (deg) or q (rad, or m for a prismatic joint): a number, "start" or "q0"'
    )
    if isinstance(raw, str):
        if raw not in ("start", "q0"):
            raise node.fail(key, raw, 'it must be a number, "start" or "q0"')
        target: float | str = raw
    else:
        target = node.number(key)
    t1 = None
    if kind in ("ramp", "smooth"):
        t1 = node.number("t1", rule=lambda v: v > t, rule_text=f"it must be later than t = {t:g} s")
    node.done()
    return Command(joints, kind, t, target, t1, (), unit)


def _check_command(where: str, c: Command) -> None:
    """Raise ConfigError, naming ``where``, the field and its value, if a
    command built in Python breaks a rule the file loader enforces: a known
    type and unit, a finite start time >= 0, a ramp's or smooth step's end
    later than its start, a table's times increasing strictly with one
    finite value each."""

    def finite(v: object) -> bool:
        return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)

    def fail(name: str, value: object, rule: str) -> ConfigError:
        return ConfigError(f"{where}.{name} = {value!r} is invalid: {rule}")

    if not (isinstance(c.joints, tuple | list) and c.joints and all(isinstance(j, str) for j in c.joints)):
        raise fail("joints", c.joints, "it must be a non-empty sequence of joint names")
    if c.type not in COMMAND_TYPES:
        raise fail("type", c.type, f"choose one of {', '.join(COMMAND_TYPES)}")
    if c.unit not in ("deg", "si"):
        raise fail("unit", c.unit, 'it must be "deg" (q_deg) or "si" (q: rad, or m)')
    if c.type == "table":
        times, values = tuple(c.times), c.target
        if not (isinstance(values, tuple | list) and len(values) == len(times) >= 1):
            rule = f"times and {c.key} must be sequences of the same length, at least one"
            raise fail("times", times, rule)
        for name, seq in (("times", times), (c.key, tuple(values))):
            if not all(finite(x) for x in seq):
                raise fail(name, seq, "every entry must be a finite number")
        if any(b <= a for a, b in pairwise(times)):
            raise fail("times", times, "times must increase strictly")
        if c.t != times[0]:
            raise fail("t", c.t, f"a table's t must be its first time, {times[0]:g} s")
        return
    if not (finite(c.t) and c.t >= 0.0):
        raise fail("t", c.t, "it must be a finite number >= 0 s")
    if not (finite(c.target) or c.target in ("start", "q0")):
        raise fail(c.key, c.target, 'it must be a finite number, "start" or "q0"')
    if c.type in ("ramp", "smooth") and not (finite(c.t1) and c.t1 > c.t):  # type: ignore[operator]
        raise fail("t1", c.t1, f"a {c.type} needs an end time t1 later than its start t = {c.t:g} s")


def _shown(target) -> str:
    return repr(list(target)) if isinstance(target, tuple | list) else repr(target)


def parse_maneuver(data: dict[str, Any], source: str = "<maneuver>") -> Maneuver:
    """Validate a parsed maneuver table (as from ``tomllib``)."""
    root = Node(data, "", source, doc="docs/maneuver-format.md")
    root.keys("name", "description", "t_end", "dt", "aero", "trim", "actuators", "command", "phase")
    name = root.string("name", Path(source).stem if source != "<maneuver>" else "maneuver")
    description = root.string("description", "")
    t_end = root.number("t_end", rule=lambda v: v > 0.0, rule_text="it must be > 0 s")
    dt = (
        root.number("dt", rule=lambda v: 0.0 < v <= t_end, rule_text="it must be > 0 and <= t_end")
        if root.has("dt")
        else None
    )
    aero = root.string("aero", choices=FLIGHT_AERO_MODES) if root.has("aero") else None
    trim = None
    if root.has("trim"):
        tn = root.table("trim")
        tn.keys("speed", "altitude")
        trim = TrimSpec(
            speed=tn.number("speed", rule=lambda v: v > 0.0, rule_text="it must be > 0 m/s"),
            altitude=tn.number(
                "altitude",
                0.0,
                rule=lambda v: -5000.0 <= v <= 20000.0,
                rule_text="the ISA covers -5000 to 20000 m",
            ),
        )
        tn.done()
    omega_scale = 1.0
    if root.has("actuators"):
        an = root.table("actuators")
        an.keys("omega_scale")
        omega_scale = an.number("omega_scale", 1.0, rule=lambda v: v > 0.0, rule_text="it must be > 0")
        an.done()
    commands = tuple(_command(c) for c in root.tables("command"))
    phases = []
    for p in root.tables("phase"):
        p.keys("name", "t0", "t1")
        pname = p.string("name")
        t0 = p.number("t0", rule=lambda v: v >= 0.0, rule_text="it must be >= 0 s")
        t1 = p.number("t1", rule=lambda v, t0=t0: v > t0, rule_text=f"it must be later than t0 = {t0:g} s")
        p.done()
        phases.append(Phase(pname, t0, t1))
    root.done()
    for i, p in enumerate(phases):
        if p.t1 > t_end + 1e-12:
            warnings.warn(
                f"{source}: phase[{i}] {p.name!r} ({p.t0:g}-{p.t1:g} s) ends after t_end = {t_end:g} s: "
                + ("it lies outside the run" if p.t0 >= t_end else f"its energy is reported to {t_end:g} s"),
                MorphwingWarning,
                stacklevel=2,
            )
    for i, c in enumerate(commands):
        if c.t >= t_end:
            warnings.warn(
                f"{source}: command[{i}] starts at t = {c.t:g} s, at or after t_end = {t_end:g} s: "
                "it never acts",
                MorphwingWarning,
                stacklevel=2,
            )
    return Maneuver(
        name=name,
        t_end=t_end,
        commands=commands,
        trim=trim,
        phases=tuple(phases),
        omega_scale=omega_scale,
        dt=dt,
        aero=aero,
        description=description,
        source=source,
    )


def shipped_maneuvers() -> tuple[str, ...]:
    """Names of the maneuvers shipped with morphwing."""
    folder = resources.files("morphwing") / "data" / "maneuvers"
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


def load_maneuver(name_or_path: str | Path) -> Maneuver:
    """Read a maneuver: a shipped name (``flatten``, ``flatten-slow``,
    ``turn``) or a path to a TOML file."""
    path = Path(name_or_path)
    if not path.suffix and str(name_or_path) in shipped_maneuvers():
        res = resources.files("morphwing") / "data" / "maneuvers" / f"{name_or_path}.toml"
        text, source = res.read_text(encoding="utf-8"), f"maneuver {name_or_path!r}"
    else:
        try:
            text, source = path.read_text(encoding="utf-8"), str(path)
        except OSError as e:
            shipped = ", ".join(shipped_maneuvers())
            raise ConfigError(
                f"{path}: cannot read the maneuver file: {e.strerror} (shipped maneuvers: {shipped})"
            ) from None
        except UnicodeDecodeError as e:
            raise ConfigError(
                f"{path}: not a text file in UTF-8 (byte {e.start}: {e.reason}); "
                "maneuver files are TOML, UTF-8"
            ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{source}: not valid TOML: {e}") from None
    return parse_maneuver(data, source)


def as_maneuver(m: Any) -> Maneuver:
    if isinstance(m, Maneuver):
        return m
    if isinstance(m, str | Path):
        return load_maneuver(m)
    raise InputError(f"maneuver = {m!r} is invalid: give a Maneuver, a shipped name or a TOML path")
