"""Reading aircraft files: TOML in, a validated :class:`~morphwing.description.Aircraft` out.

Every error is a :class:`~morphwing.errors.ConfigError` whose message names the
file, the key path (``surface[1].sections[0].chord``), the value found and the
rule it breaks. Unknown keys are errors too: a misspelt key never passes
silently. The format is documented in ``docs/aircraft-format.md``.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..description.aircraft import (
    DRIVE_KEYS,
    DRIVE_KINDS,
    JOINT_TYPES,
    Actuator,
    Aircraft,
    Body,
    Drag,
    Joint,
    Reference,
    Thrust,
)
from ..description.geometry import (
    SPACINGS,
    SPANWISE_LAYOUTS,
    TRAILING_LEGS,
    TWIST_MODELS,
    Section,
    Surface,
    naca4_camber,
)
from ..errors import ConfigError


class Node:
    """A table of the file being read, with its key path, for precise errors."""

    def __init__(
        self, data: dict[str, Any], path: str, source: str, doc: str = "docs/aircraft-format.md"
    ) -> None:
        self.data = data
        self.path = path
        self.source = source
        self.doc = doc
        self.used: set[str] = set()  # keys read
        self.asked: set[str] = set()  # keys the parser looked for (read or not)

    def _unknown(self, key: str, known: Iterable[str]) -> ConfigError:
        """``key`` is not a key of this table: the error names the nearest
        key the table has (from ``known``), if one is close."""
        near = difflib.get_close_matches(key, sorted(known), n=1, cutoff=0.6)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        return ConfigError(f"{self.source}: {self.key(key)} is not a known key{hint}")

    def keys(self, *names: str) -> None:
        """Declare this table's keys: a key it does not know is reported now,
        before any missing one, with the declared key it resembles."""
        self.asked.update(names)
        self._refuse(sorted(set(self.data) - set(names)))

    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def fail(self, name: str, value: Any, rule: str) -> ConfigError:
        return ConfigError(f"{self.source}: {self.key(name)} = {value!r} is invalid: {rule}")

    def missing(self, name: str, what: str) -> ConfigError:
        # A key the table does not know, spelt like the one missing, is a
        # misspelling of it: name the misspelt key, not the missing one.
        for key in sorted(set(self.data) - self.used - self.asked - {name}):
            if difflib.get_close_matches(name, [key], n=1, cutoff=0.6):
                return ConfigError(
                    f"{self.source}: {self.key(key)} is not a known key (did you mean {name!r}?)"
                )
        where = f"[{self.path}]" if self.path else "the top level"
        return ConfigError(f"{self.source}: {self.key(name)} is missing: {where} needs {what}")

    def get(self, name: str, default: Any = ..., *, what: str = "it") -> Any:
        self.used.add(name)
        self.asked.add(name)
        if name in self.data:
            return self.data[name]
        if default is ...:
            raise self.missing(name, what)
        return default

    def has(self, name: str) -> bool:
        self.asked.add(name)
        return name in self.data

    def number(
        self,
        name: str,
        default: Any = ...,
        *,
        rule: Callable[[float], bool] | None = None,
        rule_text: str = "",
        what: str = "a number",
    ) -> float:
        v = self.get(name, default, what=what)
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise self.fail(name, v, "it must be a finite number")
        if rule is not None and not rule(float(v)):
            raise self.fail(name, v, rule_text)
        return float(v)

    def integer(self, name: str, default: Any = ..., *, minimum: int = 1) -> int:
        v = self.get(name, default, what="an integer")
        if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
            raise self.fail(name, v, f"it must be an integer >= {minimum}")
        return int(v)

    def vector(self, name: str, default: Any = ..., *, n: int = 3) -> tuple[float, ...]:
        v = self.get(name, default, what=f"a list of {n} numbers")
        ok = (
            isinstance(v, list)
            and len(v) == n
            and all(isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in v)
        )
        if not ok:
            raise self.fail(name, v, f"it must be a list of {n} finite numbers")
        return tuple(float(x) for x in v)

    def string(self, name: str, default: Any = ..., *, choices: tuple[str, ...] | None = None) -> str:
        v = self.get(name, default, what="a string")
        if not isinstance(v, str):
            raise self.fail(name, v, "it must be a string")
        if choices is not None and v not in choices:
            raise self.fail(name, v, f"it must be one of {', '.join(repr(c) for c in choices)}")
        return v

    def boolean(self, name: str, default: Any = ...) -> bool:
        v = self.get(name, default, what="true or false")
        if not isinstance(v, bool):
            raise self.fail(name, v, "it must be true or false")
        return v

    def table(self, name: str, default: Any = ...) -> Node:
        v = self.get(name, default, what="a table")
        if not isinstance(v, dict):
            raise self.fail(name, v, "it must be a table")
        return Node(v, self.key(name), self.source, self.doc)

    def tables(self, name: str, *, required: bool = False) -> Iterator[Node]:
        v = self.get(name, ... if required else [], what="one or more entries")
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            raise self.fail(name, v, f"it must be an array of tables ([[{name}]])")
        for i, t in enumerate(v):
            yield Node(t, f"{self.key(name)}[{i}]", self.source, self.doc)

    def done(self) -> None:
        """Reject keys that were never read."""
        self._refuse(sorted(set(self.data) - self.used))

    def _refuse(self, unknown: list[str]) -> None:
        if unknown:
            e = self._unknown(unknown[0], self.asked)
            raise ConfigError(
                str(e)
                + (f"; also unknown: {', '.join(unknown[1:])}" if len(unknown) > 1 else "")
                + f"; the keys of this table: {', '.join(sorted(self.asked))} (see {self.doc})"
            )


@contextmanager
def _located(node: Node) -> Iterator[None]:
    """Prefix errors raised by the geometry classes with the file and key path."""
    try:
        yield
    except ConfigError as e:
        msg = str(e)
        if msg.startswith(node.source):
            raise
        raise ConfigError(f"{node.source}: {node.path}: {msg}") from None


def _reference(node: Node) -> Reference:
    node.keys("area", "span", "chord", "point")
    positive = {"rule": lambda v: v > 0.0, "rule_text": "it must be > 0"}
    ref = Reference(
        area=node.number("area", **positive),
        span=node.number("span", **positive),
        chord=node.number("chord", **positive),
        point=node.vector("point", [0.0, 0.0, 0.0]),  # type: ignore[arg-type]
    )
    node.done()
    return ref


def _section(node: Node) -> Section:
    node.keys("le", "chord", "twist_deg", "camber", "claf")
    camber = node.get("camber", None)
    if camber is not None:
        if not isinstance(camber, str):
            raise node.fail("camber", camber, "it must be a string like 'NACA2412'")
        try:
            naca4_camber(camber)
        except ConfigError as e:
            raise node.fail("camber", camber, str(e).split("is invalid: ", 1)[-1]) from None
    sec = Section(
        le=node.vector("le"),  # type: ignore[arg-type]
        chord=node.number("chord", rule=lambda v: v > 0.0, rule_text="a chord must be > 0 (m)"),
        twist_deg=node.number("twist_deg", 0.0),
        camber=camber,
        claf=node.number(
            "claf", 1.0, rule=lambda v: 0.0 < v <= 1.5, rule_text="a lift-slope factor in (0, 1.5]"
        ),
    )
    node.done()
    return sec


def _is_law(x: Any) -> bool:
    """A spacing law's name, or AVL's spacing parameter."""
    if isinstance(x, str):
        return x in SPACINGS
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and abs(x) <= 3.0


def _per_interval(
    node: Node, name: str, n_int: int, default: Any, check: Callable[[Any], bool], rule: str
) -> tuple[Any, ...]:
    v = node.get(name, default)
    if isinstance(v, list):
        if len(v) != n_int:
            raise node.fail(name, v, f"a list needs one entry per interval between sections ({n_int})")
        items = v
    else:
        items = [v] * n_int
    for k, item in enumerate(items):
        if not check(item):
            raise node.fail(name if not isinstance(v, list) else f"{name}[{k}]", item, rule)
    return tuple(items)


def _surface(node: Node, bodies: set[str] | None) -> Surface:
    node.keys(
        "name",
        "sections",
        "chordwise",
        "chordwise_spacing",
        "spanwise",
        "spacing",
        "mirror",
        "body",
        "twist_model",
        "spanwise_layout",
        "component",
        "layout_scale",
        "wake",
        "trailing_legs",
    )
    name = node.string("name")
    secs = list(node.tables("sections", required=True))
    if len(secs) < 2:
        raise node.fail("sections", node.data["sections"], "a surface needs at least 2 sections")
    sections = tuple(_section(s) for s in secs)
    n_int = len(sections) - 1
    layout = node.string("spanwise_layout", "intervals", choices=SPANWISE_LAYOUTS)
    is_count = lambda x: isinstance(x, int) and not isinstance(x, bool) and x >= 1  # noqa: E731
    if layout == "surface":
        spanwise = node.get("spanwise")
        if not is_count(spanwise):
            raise node.fail(
                "spanwise",
                spanwise,
                'with spanwise_layout = "surface" it is one integer >= 1, the strips of the whole surface',
            )
    else:
        spanwise = _per_interval(
            node, "spanwise", n_int, ..., is_count, "a panel count must be an integer >= 1"
        )
    law_rule = f"it must be one of {', '.join(SPACINGS)} or AVL's spacing parameter (a number in [-3, 3])"
    spacing = _per_interval(node, "spacing", n_int, "uniform", _is_law, law_rule)
    chordwise_spacing = node.get("chordwise_spacing", "uniform")
    if not _is_law(chordwise_spacing):
        raise node.fail("chordwise_spacing", chordwise_spacing, law_rule)
    body = node.get("body", None)
    if body is not None:
        if not isinstance(body, str):
            raise node.fail("body", body, "it must be the name of a [[body]]")
        if bodies is not None and body not in bodies:
            raise node.fail("body", body, f"no [[body]] has this name (bodies: {', '.join(sorted(bodies))})")
    with _located(node):
        surf = Surface(
            name=name,
            sections=sections,
            chordwise=node.integer("chordwise"),
            spanwise=spanwise,
            spacing=spacing,
            chordwise_spacing=chordwise_spacing,
            mirror=node.boolean("mirror", False),
            body=body,
            twist_model=node.string("twist_model", "geometric", choices=TWIST_MODELS),
            spanwise_layout=layout,
            component=node.integer("component", minimum=0) if "component" in node.data else None,
            layout_scale=node.vector("layout_scale", [1.0, 1.0], n=2),  # type: ignore[arg-type]
            wake=node.boolean("wake", True),
            trailing_legs=node.string("trailing_legs", "straight", choices=TRAILING_LEGS),
        )
    node.done()
    return surf


def _matrix3(node: Node, name: str) -> tuple[tuple[float, float, float], ...]:
    v = node.get(name)
    ok = (
        isinstance(v, list)
        and len(v) == 3
        and all(isinstance(r, list) and len(r) == 3 for r in v)
        and all(
            isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for r in v for x in r
        )
    )
    if not ok:
        raise node.fail(
            name,
            v,
            "it must be a 3x3 array of finite numbers, e.g. [[Ixx, 0, 0], [0, Iyy, 0], [0, 0, Izz]]",
        )
    return tuple(tuple(float(x) for x in r) for r in v)  # type: ignore[return-value]


def _joint(node: Node) -> Joint:
    node.keys("type", "axis", "origin", "q0_deg", "q0")
    kind = node.string("type", choices=JOINT_TYPES)
    axis = node.vector("axis")
    origin = node.vector("origin", [0.0, 0.0, 0.0])
    if node.has("q0_deg") and node.has("q0"):
        raise node.fail("q0_deg", node.data["q0_deg"], "give q0_deg or q0, not both")
    if node.has("q0_deg"):
        if kind != "revolute":
            raise node.fail("q0_deg", node.data["q0_deg"], "a prismatic joint's q0 is a length: use q0 (m)")
        q0 = math.radians(node.number("q0_deg"))
    else:
        q0 = node.number("q0", 0.0)
    node.done()
    return Joint(type=kind, axis=axis, origin=origin, q0=q0)  # type: ignore[arg-type]


def _body(node: Node) -> Body:
    node.keys("name", "parent", "joint", "mass", "cm", "inertia", "point_masses")
    name = node.string("name")
    parent = node.string("parent") if node.has("parent") else None
    joint = _joint(node.table("joint")) if node.has("joint") else None
    mass = cm = inertia = point_masses = None
    if node.has("point_masses"):
        v = node.get("point_masses")
        ok = isinstance(v, list) and all(
            isinstance(r, list)
            and len(r) == 4
            and all(isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in r)
            for r in v
        )
        if not ok:
            raise node.fail("point_masses", v, "it must be a list of [m, x, y, z] rows of finite numbers")
        for k, r in enumerate(v):
            if r[0] < 0:
                raise node.fail(f"point_masses[{k}][0]", r[0], "a mass must be >= 0 kg")
        point_masses = tuple(tuple(float(x) for x in r) for r in v)
    if node.has("mass"):
        mass = node.number("mass", rule=lambda m: m > 0.0, rule_text="a mass must be > 0 kg")
    if node.has("cm"):
        cm = node.vector("cm")
    if node.has("inertia"):
        inertia = _matrix3(node, "inertia")
    node.done()
    return Body(
        name=name,
        parent=parent,
        joint=joint,
        mass=mass,
        cm=cm,
        inertia=inertia,  # type: ignore[arg-type]
        point_masses=point_masses,
    )  # type: ignore[arg-type]


def _actuator(node: Node) -> Actuator:
    node.keys(
        "joint",
        "kind",
        "omega",
        "zeta",
        "limits_deg",
        "limits",
        "rate_limit_deg",
        "rate_limit",
        "stiffness",
        "damping",
        "rest",
        "rest_deg",
        "rotor_inertia",
        "kp",
        "kd",
        "torque_max",
        "speed_max",
        "gear_ratio",
        "torque_constant",
        "resistance",
        "efficiency",
        "regeneration",
    )
    positive = {"rule": lambda v: v > 0.0, "rule_text": "it must be > 0"}
    nonneg = {"rule": lambda v: v >= 0.0, "rule_text": "it must be >= 0"}
    joint = node.string("joint")
    kind = node.string("kind", "ideal", choices=DRIVE_KINDS)
    allowed = set(DRIVE_KEYS[kind]) | ({"rest_deg"} if kind == "spring" else set())
    for key in sorted(set(node.data) - allowed - {"joint", "kind"}):
        owners = [k for k, keys in DRIVE_KEYS.items() if key in keys or (key == "rest_deg" and k == "spring")]
        where = " or ".join(f'kind = "{k}"' for k in owners) or "no actuator"
        raise node.fail(key, node.data[key], f'it is a key of {where}, not of kind = "{kind}"')
    if kind != "ideal":
        if node.has("rest") and node.has("rest_deg"):
            rule = "give rest_deg (deg) or rest (rad or m), not both"
            raise node.fail("rest_deg", node.data["rest_deg"], rule)
        number = lambda key, **rule: node.number(key, **rule) if node.has(key) else None  # noqa: E731
        act = Actuator(
            joint=joint,
            kind=kind,
            omega=number("omega", **positive),
            zeta=number("zeta", **positive),
            kp=number("kp", **positive),
            kd=number("kd", **nonneg),
            torque_max=number("torque_max", **positive),
            speed_max=number("speed_max", **positive),
            stiffness=number("stiffness", **positive),
            damping=node.number("damping", 0.0, **nonneg),
            rest=number("rest"),
            rest_deg=number("rest_deg"),
            rotor_inertia=node.number("rotor_inertia", 0.0, **nonneg),
            gear_ratio=node.number("gear_ratio", 1.0, **positive),
            torque_constant=number("torque_constant", **positive),
            resistance=node.number("resistance", 0.0, **nonneg),
            efficiency=node.number(
                "efficiency", 1.0, rule=lambda v: 0.0 < v <= 1.0, rule_text="it must be in (0, 1]"
            ),
            regeneration=node.boolean("regeneration", False),
        )
        node.done()
        return act
    omega = node.number("omega", **positive)
    zeta = node.number("zeta", **positive)
    limits: dict[str, tuple[float, float]] = {}
    for key in ("limits_deg", "limits"):
        if node.has(key):
            lim = node.vector(key, n=2)
            if not lim[0] < lim[1]:
                raise node.fail(key, list(lim), "it must be [min, max] with min < max")
            limits[key] = (lim[0], lim[1])
    rates = {key: node.number(key, **positive) for key in ("rate_limit_deg", "rate_limit") if node.has(key)}
    for a, b in (("limits_deg", "limits"), ("rate_limit_deg", "rate_limit")):
        if node.has(a) and node.has(b):
            raise node.fail(a, node.data[a], f"give {a} (deg) or {b} (rad or m), not both")
    node.done()
    return Actuator(
        joint=joint,
        omega=omega,
        zeta=zeta,
        limits_deg=limits.get("limits_deg"),
        rate_limit_deg=rates.get("rate_limit_deg"),
        limits=limits.get("limits"),
        rate_limit=rates.get("rate_limit"),
    )


def _drag(node: Node) -> Drag:
    node.keys("cd0", "fuselage_area")
    nonneg = {"rule": lambda v: v >= 0.0, "rule_text": "it must be >= 0"}
    d = Drag(cd0=node.number("cd0", 0.0, **nonneg), fuselage_area=node.number("fuselage_area", 0.0, **nonneg))
    node.done()
    return d


def _thrust(node: Node) -> Thrust:
    node.keys("point", "direction", "max")
    point = node.vector("point")
    direction = node.vector("direction", [1.0, 0.0, 0.0])
    if sum(v * v for v in direction) < 1e-24:
        raise node.fail("direction", list(direction), "it must not be the zero vector")
    tmax = (
        node.number("max", rule=lambda v: v > 0.0, rule_text="it must be > 0 N") if node.has("max") else None
    )
    node.done()
    return Thrust(point=point, direction=direction, max=tmax)  # type: ignore[arg-type]


def _trim_joints(node: Node) -> tuple[tuple[str, float], ...]:
    node.keys("joints")
    joints = node.table("joints")
    out = []
    for name in list(joints.data):
        out.append(
            (
                name,
                joints.number(name, rule=lambda v: v != 0.0, rule_text="a trim gain must not be 0"),
            )
        )
    joints.done()
    node.done()
    if not out:
        raise node.fail("joints", {}, "name at least one joint and its gain")
    return tuple(out)


def parse_aircraft(data: dict[str, Any], source: str = "<aircraft>") -> Aircraft:
    """Validate a parsed aircraft table (as from ``tomllib``)."""
    root = Node(data, "", source)
    root.keys("name", "reference", "body", "surface", "actuator", "drag", "thrust", "trim")
    name = root.string("name", "aircraft")
    reference = _reference(root.table("reference"))
    bodies = [_body(b) for b in root.tables("body")]
    surfaces = [_surface(s, None) for s in root.tables("surface", required=True)]
    actuators = [_actuator(a) for a in root.tables("actuator")]
    drag = _drag(root.table("drag")) if root.has("drag") else Drag()
    thrust = _thrust(root.table("thrust")) if root.has("thrust") else None
    trim_joints = _trim_joints(root.table("trim")) if root.has("trim") else ()
    seen: dict[str, int] = {}
    for i, s in enumerate(surfaces):
        if s.name in seen:
            raise ConfigError(
                f"{source}: surface[{i}].name = {s.name!r} is invalid: "
                f"surface[{seen[s.name]}] has the same name; names must be unique"
            )
        seen[s.name] = i
    root.done()
    try:
        return Aircraft(
            name=name,
            reference=reference,
            surfaces=tuple(surfaces),
            bodies=tuple(bodies),
            actuators=tuple(actuators),
            drag=drag,
            thrust=thrust,
            trim_joints=trim_joints,
        )
    except ConfigError as e:
        raise ConfigError(f"{source}: {e}") from None


def load_aircraft(path: str | Path) -> Aircraft:
    """Read and validate an aircraft TOML file (see ``docs/aircraft-format.md``);
    a file ending in ``.avl`` is read as an AVL input file (``import_avl``)."""
    path = Path(path)
    if path.suffix.lower() == ".avl":
        from .avl import import_avl

        return import_avl(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ConfigError(f"{path}: cannot read the aircraft file: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise ConfigError(
            f"{path}: not a text file in UTF-8 (byte {e.start}: {e.reason}); aircraft files are TOML, UTF-8"
        ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}") from None
    return parse_aircraft(data, str(path))


def gull_wing() -> Aircraft:
    """The gull-wing aircraft of the paper (Sec. IV), as designed in
    docs/gull-wing.md: fuselage, left and right wing and winglet, left and
    right ruddervon, six actuators; reference configuration ``q0``."""
    from importlib.resources import files

    return load_aircraft(str(files("morphwing") / "data" / "gull_wing.toml"))


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ConfigError(f"cannot write the non-finite number {v!r} to TOML")
        return repr(float(v))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise ConfigError(f"cannot write {type(v).__name__} value {v!r} to TOML")


def dump_aircraft_toml(data: dict[str, Any]) -> str:
    """Write an aircraft table (the structure :func:`parse_aircraft` reads) as
    TOML: scalars first, then tables, then arrays of tables. Lists of tables
    inside an entry (``sections``) are written one inline table per line."""
    lines: list[str] = []
    scalars = {
        k: v
        for k, v in data.items()
        if not isinstance(v, dict | list) or (isinstance(v, list) and not (v and isinstance(v[0], dict)))
    }
    for k, v in scalars.items():
        lines.append(f"{k} = {_toml_value(v)}")
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append(f"\n[{k}]")
            lines.extend(f"{kk} = {_toml_value(vv)}" for kk, vv in v.items())
    for k, v in data.items():
        if isinstance(v, list) and v and isinstance(v[0], dict):
            for entry in v:
                lines.append(f"\n[[{k}]]")
                for kk, vv in entry.items():
                    if isinstance(vv, list) and vv and isinstance(vv[0], dict):
                        lines.append(f"{kk} = [")
                        lines.extend(f"  {_toml_value(x)}," for x in vv)
                        lines.append("]")
                    else:
                        lines.append(f"{kk} = {_toml_value(vv)}")
    return "\n".join(lines) + "\n"


def aircraft_to_toml(aircraft: Aircraft) -> str:
    """The aircraft file (TOML) of ``aircraft``, which reads back to an equal
    aircraft (:func:`parse_aircraft`)."""
    return dump_aircraft_toml(aircraft.to_dict())
