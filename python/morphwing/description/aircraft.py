"""The validated description of an aircraft: reference values, lifting surfaces,
and the tree of rigid bodies, joints and actuators that makes it morph.

Geometry convention (docs/physics.md sections 1-2): every coordinate is in the body
frame F (x forward, y right, z down) with all joints at zero. Each body's frame
coincides with F at q = 0, so a joint's axis and origin, a body's CM, inertia
axes and point masses, and a surface's sections are all given in F at q = 0.
The reference configuration ``q0`` (for example the gull-wing's raised wings)
is a joint value, not a different geometry.

Inertia tensors are about the body's CM, in body axes, with off-diagonal
entries minus the products of inertia:
``[[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]``, ``Ixz = sum m x z``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from ..errors import ConfigError, InputError, MorphwingError
from .geometry import Surface, SurfaceMesh

Vec3 = tuple[float, float, float]
JOINT_TYPES = ("revolute", "prismatic")

#: The aerodynamic models of one instant (the flight kernel's without a state
#: of their own: trim, linear models, loads at an instant).
AERO_MODES = ("quasi-steady", "quasi-unsteady", "none")
#: The aerodynamic models a flight can be simulated with: those of one
#: instant, and the unsteady lattice, whose shed wake is a state of the flight.
FLIGHT_AERO_MODES = ("quasi-steady", "quasi-unsteady", "unsteady", "none")


def check_instant_aero(aero: object) -> None:
    """Refuse an ``aero`` that is not a model of one instant
    (:data:`AERO_MODES`), saying why the unsteady lattice is not one."""
    if aero not in AERO_MODES:
        why = (
            " (the unsteady lattice's loads depend on its wake, a state of a flight: "
            "simulate(aero='unsteady') records them)"
            if aero == "unsteady"
            else ""
        )
        raise InputError(f"aero = {aero!r} is invalid: choose one of {', '.join(AERO_MODES)}{why}")


def _finite3(v: object) -> bool:
    try:
        t = tuple(float(x) for x in v)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        return False
    return len(t) == 3 and all(math.isfinite(x) for x in t)


@dataclass(frozen=True)
class Joint:
    """The actuated joint that attaches a body to its parent.

    Attributes:
        type: ``"revolute"`` (rotation by q, rad, right-hand rule about the
            axis) or ``"prismatic"`` (translation by q, m, along the axis).
        axis: direction of the axis, F at q = 0 (normalized when compiled).
        origin: a point on the axis, m, F at q = 0.
        q0: joint coordinate of the reference configuration, rad or m.
    """

    type: str
    axis: Vec3
    origin: Vec3 = (0.0, 0.0, 0.0)
    q0: float = 0.0


@dataclass(frozen=True)
class Body:
    """A rigid body of the aircraft tree.

    Mass is given either as ``mass`` (kg), ``cm`` (m, F at q = 0) and
    ``inertia`` (3x3 kg m^2 about the CM, see the module docstring), or as
    ``point_masses`` rows ``(m, x, y, z)``; a body with neither is massless.

    Attributes:
        name: unique name; also the name of its joint.
        parent: name of the parent body (None for the one root body).
        joint: the joint to the parent (None for the root).
    """

    name: str
    parent: str | None = None
    joint: Joint | None = None
    mass: float | None = None
    cm: Vec3 | None = None
    inertia: tuple[Vec3, Vec3, Vec3] | None = None
    point_masses: tuple[tuple[float, float, float, float], ...] | None = None

    def mass_elements(self) -> NDArray[np.float64]:
        """(k, 4) rows ``(m, x, y, z)`` that reproduce the body's mass
        properties exactly (six per (mass, cm, inertia) body)."""
        if self.point_masses is not None:
            return np.asarray(self.point_masses, dtype=float).reshape(-1, 4)
        if self.mass is None:
            return np.zeros((0, 4))
        cm = self.cm if self.cm is not None else (0.0, 0.0, 0.0)
        inertia = self.inertia if self.inertia is not None else ((0.0,) * 3,) * 3
        return _core.point_masses_from_inertia(
            float(self.mass), [float(x) for x in cm], [[float(x) for x in r] for r in inertia]
        )


#: The drives of a joint (``Actuator.kind``): ``ideal`` prescribes its motion
#: (the second-order law, whatever the loads); ``servo``, ``spring`` and
#: ``free`` are load-driven (docs/physics.md section 8).
DRIVE_KINDS = ("ideal", "servo", "spring", "free")


@dataclass(frozen=True)
class Actuator:
    """The drive of a joint: the second-order actuator of docs/physics.md
    section 4 (``kind = "ideal"``), or a load-driven joint whose motion comes
    out of the equations of motion (docs/physics.md section 8): a servo
    (``"servo"``: a position loop on the command, tau = kp (q_c - q) - kd
    qdot, within its torque limit and torque-speed line), a spring
    (``"spring"``: tau = -stiffness (q - rest) - damping qdot, a structural
    mode or a passive hinge) or a hinge with no moment (``"free"``).

    Attributes:
        joint: name of the joint (its body's name).
        omega: natural frequency, rad/s (> 0): the ideal actuator's, or a
            servo's loop bandwidth (its gains then kp = omega^2 I, kd = 2
            zeta omega I, with I the joint's own inertia at q0, the base
            held, plus its rotor's).
        zeta: damping ratio (> 0): the ideal actuator's, or a servo's loop.
        kp, kd: a servo's gains, N m/rad and N m s/rad (N/m, N s/m), in
            place of ``omega`` and ``zeta``.
        torque_max: a servo's torque limit at the joint, N m (N), > 0.
        speed_max: a servo's no-load speed at the joint, rad/s (m/s): the
            torque it can drive with falls linearly from ``torque_max`` at
            rest to 0 there (its torque-speed line; braking keeps the full
            limit). None: no speed limit.
        gear_ratio: motor turns per joint turn (> 0, default 1).
        torque_constant: a servo motor's torque constant, N m/A (motor
            side, > 0): with it the result carries the motor's current and
            electrical power (docs/physics.md section 8). None: no motor model.
        resistance: the motor's winding resistance, ohm (>= 0, default 0).
        efficiency: the gear's efficiency, (0, 1] (default 1): the motor
            delivers tau / (N efficiency) when it drives the joint, receives
            tau efficiency / N when the joint drives it.
        regeneration: whether the drive can return power to its supply
            (default False: the electrical power is never below 0).
        kind: one of :data:`DRIVE_KINDS` (default ``"ideal"``).
        stiffness: a spring's stiffness, N m/rad (N/m for a prismatic
            joint), > 0.
        damping: a spring's damping, N m s/rad (N s/m), >= 0 (default 0).
        rest: a spring's rest position, rad (m); default the joint's q0.
        rest_deg: the same in deg (revolute joints only); give it or ``rest``.
        rotor_inertia: the inertia of a load-driven joint's rotor, motor
            side, kg m^2 (kg), >= 0 (default 0); it adds gear_ratio^2 times
            that to the joint.
        limits_deg: (min, max) joint angle, deg (revolute joints only), or None.
        rate_limit_deg: maximum joint rate, deg/s (revolute joints only), or None.
        limits: (min, max) joint coordinate in SI units: rad for a revolute
            joint, m for a prismatic one; or None. Give it or ``limits_deg``.
        rate_limit: maximum joint rate, rad/s or m/s; or None. Give it or
            ``rate_limit_deg``.
    """

    joint: str
    omega: float | None = None
    zeta: float | None = None
    limits_deg: tuple[float, float] | None = None
    rate_limit_deg: float | None = None
    limits: tuple[float, float] | None = None
    rate_limit: float | None = None
    kind: str = "ideal"
    stiffness: float | None = None
    damping: float = 0.0
    rest: float | None = None
    rotor_inertia: float = 0.0
    rest_deg: float | None = None
    kp: float | None = None
    kd: float | None = None
    torque_max: float | None = None
    speed_max: float | None = None
    gear_ratio: float = 1.0
    torque_constant: float | None = None
    resistance: float = 0.0
    efficiency: float = 1.0
    regeneration: bool = False

    def rest_si(self) -> float | None:
        """A spring's rest position in rad or m, from whichever key was given."""
        return math.radians(self.rest_deg) if self.rest_deg is not None else self.rest

    @property
    def driven(self) -> bool:
        """Whether the joint is load-driven (its motion solved, not prescribed)."""
        return self.kind != "ideal"

    def limits_si(self) -> tuple[float, float] | None:
        """(min, max) in rad or m, from whichever key was given."""
        if self.limits_deg is not None:
            return (math.radians(self.limits_deg[0]), math.radians(self.limits_deg[1]))
        return None if self.limits is None else (float(self.limits[0]), float(self.limits[1]))

    def rate_limit_si(self) -> float | None:
        """The rate limit in rad/s or m/s, from whichever key was given."""
        if self.rate_limit_deg is not None:
            return math.radians(self.rate_limit_deg)
        return None if self.rate_limit is None else float(self.rate_limit)


@dataclass(frozen=True)
class MassProperties:
    """Mass properties of the aircraft at a configuration, F axes.

    Attributes:
        mass: total mass m, kg.
        cm_body: dr_cm, the CM relative to O, m.
        inertia_body: inertia tensor about O, kg m^2.
        inertia_cm: inertia tensor about the CM, kg m^2.
        cm_jacobian: (3, n_joints) d(dr_cm)/dq, m/rad (m/m for prismatic joints).
    """

    mass: float
    cm_body: NDArray[np.float64]
    inertia_body: NDArray[np.float64]
    inertia_cm: NDArray[np.float64]
    cm_jacobian: NDArray[np.float64]


@dataclass(frozen=True)
class Reference:
    """Reference values of the aerodynamic coefficients.

    Attributes:
        area: reference area S, m^2.
        span: reference span b (for Cl, Cn), m.
        chord: reference chord c (for Cm), m.
        point: moment reference point, m, body frame.
    """

    area: float
    span: float
    chord: float
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for key in ("area", "span", "chord"):
            v = getattr(self, key)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0.0):
                raise ConfigError(f"reference.{key} = {v!r} is invalid: it must be a finite number > 0")
        pt = tuple(float(v) for v in self.point)
        if len(pt) != 3 or not all(math.isfinite(v) for v in pt):
            raise ConfigError(f"reference.point = {self.point!r} is invalid: it must be 3 finite numbers")
        object.__setattr__(self, "point", pt)


@dataclass(frozen=True)
class Drag:
    """Non-lifting drag, acting at the moment reference point against the
    air-relative velocity of O (docs/physics.md section 5):
    D = 1/2 rho |u|^2 (cd0 S_ref + fuselage_area).

    Attributes:
        cd0: zero-lift drag coefficient on ``reference.area`` (>= 0).
        fuselage_area: drag area CD S of the fuselage (and anything else not
            meshed), m^2 (>= 0).
    """

    cd0: float = 0.0
    fuselage_area: float = 0.0

    def __post_init__(self) -> None:
        for key in ("cd0", "fuselage_area"):
            v = getattr(self, key)
            if isinstance(v, bool) or not (isinstance(v, int | float) and math.isfinite(v) and v >= 0.0):
                raise ConfigError(f"drag.{key} = {v!r} is invalid: it must be a finite number >= 0")
            object.__setattr__(self, key, float(v))


@dataclass(frozen=True)
class Thrust:
    """A body-fixed propulsive force: magnitude T (set by trim and held, or
    given) along ``direction`` through ``point``.

    Attributes:
        point: point of application, m, body frame F.
        direction: unit direction (normalized on construction), body frame.
        max: largest thrust the propulsion can give, N, or None (no limit).
    """

    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)
    max: float | None = None

    def __post_init__(self) -> None:
        pt = tuple(float(v) for v in self.point)
        if len(pt) != 3 or not all(math.isfinite(v) for v in pt):
            raise ConfigError(f"thrust.point = {self.point!r} is invalid: it must be 3 finite numbers")
        d = tuple(float(v) for v in self.direction)
        norm = math.sqrt(sum(v * v for v in d)) if len(d) == 3 and all(math.isfinite(v) for v in d) else 0.0
        if norm < 1e-12:
            raise ConfigError(
                f"thrust.direction = {self.direction!r} is invalid: it must be 3 finite numbers, not zero"
            )
        object.__setattr__(self, "point", pt)
        object.__setattr__(self, "direction", tuple(v / norm for v in d))
        if self.max is not None and not (math.isfinite(self.max) and self.max > 0.0):
            raise ConfigError(f"thrust.max = {self.max!r} is invalid: it must be a finite number > 0")


@dataclass(frozen=True)
class Aircraft:
    """An aircraft: reference values, lifting surfaces, and (optionally) the
    tree of bodies, joints and actuators. Build one in code or read it with
    :func:`morphwing.load_aircraft`; every rule is checked on construction.
    """

    name: str
    reference: Reference
    surfaces: tuple[Surface, ...]
    bodies: tuple[Body, ...] = ()
    actuators: tuple[Actuator, ...] = ()
    drag: Drag = Drag()
    thrust: Thrust | None = None
    #: Joints that trim moves together, with their gains: q_j = q0_j + gain_j * delta.
    trim_joints: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "actuators", tuple(self.actuators))
        object.__setattr__(
            self, "trim_joints", tuple((str(n), float(g)) for n, g in dict(self.trim_joints).items())
        )
        if not self.surfaces:
            raise ConfigError("surface: an aircraft needs at least one [[surface]]")
        order = _validate_tree(self.bodies)
        object.__setattr__(self, "_order", order)
        _validate_attachments(self)

    @property
    def n_panels(self) -> int:
        """Number of vortex-lattice panels (mirror images included)."""
        return sum(s.n_panels for s in self.surfaces)

    def meshes(self) -> list[SurfaceMesh]:
        """Panel grids of every surface (mirror images after their surface),
        in each surface's body frame; made once per aircraft."""
        meshes = self.__dict__.get("_meshes")
        if meshes is None:
            meshes = [m for s in self.surfaces for m in s.mesh()]
            object.__setattr__(self, "_meshes", meshes)
        return list(meshes)

    def panel_grids(self) -> list[tuple[str, int, int]]:
        """(name, chordwise, spanwise) panel counts of each grid, in panel
        order: one per surface, its mirror image (``name:mirror``) after it."""
        grids: list[tuple[str, int, int]] = []
        for srf in self.surfaces:
            size = (srf.chordwise, sum(srf.spanwise))  # type: ignore[arg-type]
            grids.append((srf.name, *size))
            if srf.mirror:
                grids.append((f"{srf.name}:mirror", *size))
        return grids

    def panel_incidence(self) -> NDArray[np.float64] | None:
        """(n_panels,) incidence of each panel's normal, rad, from the
        surfaces whose twist is applied to the normals (``twist_model =
        "normal"``; 0 on the others); None when no surface is."""
        if all(s.twist_model == "geometric" for s in self.surfaces):
            return None
        return np.ascontiguousarray(np.concatenate([m.panel_incidence() for m in self.meshes()]), dtype=float)

    def panel_placement(self) -> NDArray[np.float64] | None:
        """(n_panels, 3) each horseshoe's place in its panel, ``[f_b, f_c,
        f_s]`` (:class:`~morphwing.description.geometry.SurfaceMesh`), from
        the surfaces laid out by AVL's spacing laws; None when every panel
        follows the quarter-chord rule."""
        meshes = self.meshes()
        if all(m.placement is None for m in meshes):
            return None
        return np.ascontiguousarray(np.concatenate([m.panel_placement() for m in meshes]), dtype=float)

    def panel_components(self) -> NDArray[np.int64] | None:
        """(n_panels,) the component of each panel's surface
        (:attr:`~morphwing.description.geometry.Surface.component`, None
        counted as 0); None when every surface is in one component."""
        ids = [s.component or 0 for s in self.surfaces]
        if len(set(ids)) == 1:
            return None
        return np.ascontiguousarray(
            np.concatenate(
                [np.full(s.n_panels, c, dtype=np.int64) for s, c in zip(self.surfaces, ids, strict=True)]
            )
        )

    def panel_no_wake(self) -> NDArray[np.bool_] | None:
        """(n_panels,) whether each panel's surface sheds no wake
        (:attr:`~morphwing.description.geometry.Surface.wake` false); None
        when every surface sheds one."""
        if all(s.wake for s in self.surfaces):
            return None
        return np.ascontiguousarray(np.concatenate([np.full(s.n_panels, not s.wake) for s in self.surfaces]))

    def panel_chord_legs(self) -> NDArray[np.bool_] | None:
        """(n_panels,) whether each panel's trailing legs follow its strip's
        side edges to the trailing edge (the surface's ``trailing_legs =
        "chord"``); None when every surface's legs are straight."""
        if all(s.trailing_legs == "straight" for s in self.surfaces):
            return None
        return np.ascontiguousarray(
            np.concatenate([np.full(s.n_panels, s.trailing_legs == "chord") for s in self.surfaces])
        )

    def strip_of_panel(self) -> NDArray[np.int64]:
        """(n_panels,) the chordwise strip of each panel (strips numbered
        grid after grid), from the descriptions alone."""
        strips, offset = [], 0
        for _, nc, ns in self.panel_grids():
            strips.append(offset + np.repeat(np.arange(ns), nc))
            offset += ns
        return np.ascontiguousarray(np.concatenate(strips), dtype=np.int64)

    def body_of_panel(self) -> NDArray[np.int64]:
        """(n_panels,) the index in ``body_order`` of the body carrying each
        panel (0 for an aircraft without bodies)."""
        order = self.body_order if self.bodies else ()
        return np.concatenate(
            [
                np.full(s.n_panels, order.index(s.body) if s.body is not None else 0, dtype=np.int64)
                for s in self.surfaces
            ]
        )

    def panel_corners(self, q: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
        """(n_panels, 4, 3) panel corners ``[le_a, le_b, te_a, te_b]``, m, body
        frame, with each surface moved with its body to the joint coordinates
        ``q`` (default: the reference configuration ``q0``; an aircraft
        without bodies is rigid)."""
        local = self.__dict__.get("_local_corners")  # each mesh's corners in its body's frame, made once
        if local is None:
            bodies = [s.body for s in self.surfaces for _ in range(2 if s.mirror else 1)]
            local = [(b, m.panel_corners()) for b, m in zip(bodies, self.meshes(), strict=True)]
            object.__setattr__(self, "_local_corners", local)
        if not self.bodies:
            return np.concatenate([c for _, c in local], axis=0)
        q = self.q0 if q is None else np.ascontiguousarray(q, dtype=float)
        model = self.compile()
        if q.shape != (model.n_joints,):
            raise InputError(f"q: expected {model.n_joints} joint coordinates, got shape {q.shape}")
        rot, trans = model.body_poses(q)
        index = {name: k for k, name in enumerate(self.body_order)}
        out = []
        for body, c in local:
            k = index[body] if body is not None else 0
            out.append(c @ rot[k].T + trans[k])
        return np.ascontiguousarray(np.concatenate(out, axis=0))

    def to_avl(self, q: NDArray[np.float64] | None = None) -> str:
        """The lifting surfaces at joint coordinates ``q`` (default ``q0``)
        as an AVL input file: :func:`morphwing.io.avl.aircraft_to_avl`,
        which AVL reads back to the same lattice and numbers."""
        from ..io.avl import aircraft_to_avl  # the file formats sit above the descriptions

        return aircraft_to_avl(self, q=q)

    def with_servos(
        self, torque_max: float | Mapping[str, float], joints: Sequence[str] | None = None, **servo: Any
    ) -> Aircraft:
        """This aircraft with the ideal actuators of ``joints`` (default:
        every one but the trim joints') replaced by servos (docs/physics.md
        section 8) whose loops have the ideal actuator's bandwidth and
        damping (``omega``, ``zeta``), torque limit ``torque_max`` (N m, N
        for a prismatic joint; one number, or one per joint), and the other
        servo keys of :class:`Actuator` given in ``servo`` (``speed_max``,
        ``gear_ratio``, ``rotor_inertia``, ``torque_constant``,
        ``resistance``, ``efficiency``, ``regeneration``). A servo has no
        angle or rate limits of its own (its torque limit and torque-speed
        line bound it): the ideal actuators' limits are not carried over."""
        act = {a.joint: a for a in self.actuators}
        trim = {n for n, _ in self.trim_joints}
        names = (
            list(joints)
            if joints is not None
            else [a.joint for a in self.actuators if a.kind == "ideal" and a.joint not in trim]
        )
        takes = [k for k in DRIVE_KEYS["servo"] if k not in ("omega", "zeta", "kp", "kd", "torque_max")]
        bad = sorted(set(servo) - set(takes))
        if bad:
            raise InputError(
                f"with_servos: {', '.join(bad)} is not a key it takes (the loop keeps the ideal actuator's "
                f"omega and zeta; the others: {', '.join(takes)})"
            )
        if isinstance(torque_max, Mapping):
            extra = [j for j in torque_max if j not in names]
            if extra:
                raise InputError(
                    f"torque_max: {', '.join(map(repr, extra))} is not a joint that gets a servo here "
                    f"(they are: {', '.join(names)}; the trim joints stay ideal)"
                )
        new = []
        for a in self.actuators:
            if a.joint not in names:
                new.append(a)
                continue
            if a.kind != "ideal":
                raise InputError(f"joints: {a.joint!r} is not on an ideal actuator (its drive: {a.kind})")
            limit = torque_max.get(a.joint) if isinstance(torque_max, Mapping) else torque_max
            if limit is None:
                raise InputError(f"torque_max: no limit given for joint {a.joint!r}")
            if not (isinstance(limit, int | float) and math.isfinite(limit) and limit > 0):
                raise InputError(
                    f"torque_max = {limit!r} for joint {a.joint!r} is invalid: it must be a number > 0 "
                    "N m (N)"
                )
            new.append(
                Actuator(joint=a.joint, kind="servo", omega=a.omega, zeta=a.zeta, torque_max=limit, **servo)
            )
        missing = [n for n in names if n not in act]
        if missing:
            raise InputError(f"joints: {missing} have no actuator (joints: {', '.join(self.joint_names)})")
        return replace(self, actuators=tuple(new))

    def to_dict(self) -> dict:
        """The aircraft as the table the file format describes (round-trips
        through :func:`morphwing.parse_aircraft`)."""
        ref = self.reference
        out: dict = {
            "name": self.name,
            "reference": {"area": ref.area, "span": ref.span, "chord": ref.chord, "point": list(ref.point)},
        }
        if self.bodies:
            out["body"] = [_body_dict(b) for b in self.bodies]
        out["surface"] = [_surface_dict(s) for s in self.surfaces]
        if self.actuators:
            out["actuator"] = [_actuator_dict(a) for a in self.actuators]
        if self.drag != Drag():
            out["drag"] = {"cd0": self.drag.cd0, "fuselage_area": self.drag.fuselage_area}
        if self.thrust is not None:
            t = self.thrust
            out["thrust"] = {"point": list(t.point), "direction": list(t.direction)}
            if t.max is not None:
                out["thrust"]["max"] = float(t.max)
        if self.trim_joints:
            out["trim"] = {"joints": dict(self.trim_joints)}
        return out

    # -- the tree ---------------------------------------------------------

    @property
    def body_order(self) -> tuple[str, ...]:
        """Body names in topological order (root first, parents before children)."""
        return tuple(self.bodies[i].name for i in self._order)  # type: ignore[attr-defined]

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the joints (their bodies' names), in the order of every
        per-joint array morphwing returns."""
        return self.body_order[1:]

    @property
    def q0(self) -> NDArray[np.float64]:
        """Joint coordinates of the reference configuration, rad (m for prismatic)."""
        by_name = {b.name: b for b in self.bodies}
        return np.array([by_name[n].joint.q0 for n in self.joint_names], dtype=float)  # type: ignore[union-attr]

    @property
    def joint_types(self) -> dict[str, str]:
        """Each joint's type (``"revolute"`` or ``"prismatic"``), by name."""
        return {b.name: b.joint.type for b in self.bodies if b.joint is not None}

    def joint_units(self) -> NDArray[np.float64]:
        """Per joint, the SI value of one unit of its display unit: pi/180
        (rad per deg) for a revolute joint, 1 (m per m) for a prismatic one."""
        types = self.joint_types
        return np.array([math.radians(1.0) if types[n] == "revolute" else 1.0 for n in self.joint_names])

    def joint_limits(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(q_min, q_max): each joint's angle limits from its actuator, rad (m
        for prismatic joints), ``joint_names`` order; -inf and inf where none
        are declared."""
        act = {a.joint: a for a in self.actuators}
        lo, hi = [], []
        for n in self.joint_names:
            lim = act[n].limits_si() if n in act else None
            lo.append(lim[0] if lim else -math.inf)
            hi.append(lim[1] if lim else math.inf)
        return np.array(lo), np.array(hi)

    def joint_rate_limits(self) -> NDArray[np.float64]:
        """Each joint's rate limit from its actuator, rad/s (m/s for prismatic
        joints), ``joint_names`` order; inf where none is declared."""
        act = {a.joint: a for a in self.actuators}
        rates = [act[n].rate_limit_si() if n in act else None for n in self.joint_names]
        return np.array([math.inf if r is None else r for r in rates])

    def __getstate__(self) -> dict:
        """Pickled without its caches (the compiled Rust model, the meshes and
        their corners, rebuilt on use)."""
        state = dict(self.__dict__)
        for cache in ("_model", "_meshes", "_local_corners"):
            state.pop(cache, None)
        return state

    def compile(self) -> _core.MultibodyModel:
        """The frozen Rust model of the tree (cached)."""
        cached = self.__dict__.get("_model")
        if cached is not None:
            return cached
        if not self.bodies:
            raise ConfigError("body: this aircraft declares no [[body]], so it has no mass model")
        order = self._order  # type: ignore[attr-defined]
        index = {self.bodies[i].name: k for k, i in enumerate(order)}
        parents = np.zeros(len(order), dtype=np.int64)
        joint_types = [""] * (len(order) - 1)
        axes = np.zeros((len(order) - 1, 3))
        origins = np.zeros((len(order) - 1, 3))
        elements = []
        element_body = []
        for k, i in enumerate(order):
            b = self.bodies[i]
            if k > 0:
                assert b.parent is not None and b.joint is not None
                parents[k] = index[b.parent]
                joint_types[k - 1] = b.joint.type
                axes[k - 1] = b.joint.axis
                origins[k - 1] = b.joint.origin
            try:
                e = b.mass_elements()
            except MorphwingError as err:
                raise ConfigError(f"body[{i}] ({b.name!r}): {err}") from None
            elements.append(e)
            element_body.extend([k] * len(e))
        el = np.concatenate(elements) if elements else np.zeros((0, 4))
        model = _core.MultibodyModel(
            parents,
            joint_types,
            axes,
            origins,
            np.asarray(element_body, dtype=np.int64),
            np.ascontiguousarray(el[:, 0]),
            np.ascontiguousarray(el[:, 1:]),
        )
        object.__setattr__(self, "_model", model)
        return model

    def mass_properties(self, q: NDArray[np.float64] | None = None) -> MassProperties:
        """Mass, CM, inertia about O and about the CM, and the CM Jacobian at
        joint coordinates ``q`` (default: the reference configuration ``q0``)."""
        model = self.compile()
        q = self.q0 if q is None else np.ascontiguousarray(q, dtype=float)
        if q.shape != (model.n_joints,):
            raise InputError(
                f"q: expected {model.n_joints} joint coordinates (one per joint of "
                f"{list(self.joint_names)}), got shape {q.shape}"
            )
        zero = np.zeros(model.n_joints)
        s = model.mass_sums(q, zero, zero)
        m = float(s["mass"])
        if m <= 0.0:
            raise ConfigError("body: the aircraft has no mass (declare mass or point_masses)")
        c = s["first_moment"] / m
        inertia_o = s["inertia"]
        inertia_cm = inertia_o - m * (float(c @ c) * np.eye(3) - np.outer(c, c))
        return MassProperties(m, c, inertia_o, inertia_cm, s["cm_jacobian"])


def _body_dict(b: Body) -> dict:
    d: dict = {"name": b.name}
    if b.parent is not None:
        d["parent"] = b.parent
    if b.joint is not None:
        d["joint"] = {
            "type": b.joint.type,
            "axis": [float(x) for x in b.joint.axis],
            "origin": [float(x) for x in b.joint.origin],
            "q0": float(b.joint.q0),
        }
    if b.point_masses is not None:
        d["point_masses"] = [[float(x) for x in r] for r in b.point_masses]
    if b.mass is not None:
        d["mass"] = float(b.mass)
    if b.cm is not None:
        d["cm"] = [float(x) for x in b.cm]
    if b.inertia is not None:
        d["inertia"] = [[float(x) for x in r] for r in b.inertia]
    return d


def _surface_dict(s: Surface) -> dict:
    d: dict = {"name": s.name}
    if s.body is not None:
        d["body"] = s.body
    secs = []
    for sec in s.sections:
        e: dict = {"le": list(sec.le), "chord": float(sec.chord), "twist_deg": float(sec.twist_deg)}
        if sec.camber is not None:
            e["camber"] = sec.camber
        if sec.claf != 1.0:
            e["claf"] = float(sec.claf)
        secs.append(e)
    d["sections"] = secs
    d["chordwise"] = s.chordwise
    if s.spanwise_layout == "surface":
        d["spanwise_layout"] = "surface"
        d["spanwise"] = sum(s.spanwise)  # type: ignore[arg-type]
        d["spacing"] = s.spacing[0]  # type: ignore[index]
        if s.layout_scale != (1.0, 1.0):
            d["layout_scale"] = list(s.layout_scale)
    else:
        d["spanwise"] = list(s.spanwise)  # type: ignore[arg-type]
        d["spacing"] = list(s.spacing)
    d["chordwise_spacing"] = s.chordwise_spacing
    d["mirror"] = s.mirror
    if s.twist_model != "geometric":
        d["twist_model"] = s.twist_model
    if s.component is not None:
        d["component"] = s.component
    if not s.wake:
        d["wake"] = False
    if s.trailing_legs != "straight":
        d["trailing_legs"] = s.trailing_legs
    return d


def _actuator_dict(a: Actuator) -> dict:
    d: dict = {"joint": a.joint}
    if a.kind == "ideal":
        d.update(omega=float(a.omega), zeta=float(a.zeta))  # type: ignore[arg-type]
    else:
        d["kind"] = a.kind
        for key in ("omega", "zeta", "kp", "kd", "torque_max", "speed_max", "torque_constant"):
            if getattr(a, key) is not None:
                d[key] = float(getattr(a, key))
        for key, default in (("resistance", 0.0), ("efficiency", 1.0)):
            if getattr(a, key) != default:
                d[key] = float(getattr(a, key))
        if a.regeneration:
            d["regeneration"] = True
        if a.gear_ratio != 1.0:
            d["gear_ratio"] = float(a.gear_ratio)
        if a.stiffness is not None:
            d["stiffness"] = float(a.stiffness)
        if a.damping:
            d["damping"] = float(a.damping)
        for key in ("rest", "rest_deg"):
            if getattr(a, key) is not None:
                d[key] = float(getattr(a, key))
        if a.rotor_inertia:
            d["rotor_inertia"] = float(a.rotor_inertia)
    for key in ("limits_deg", "limits"):
        if getattr(a, key) is not None:
            d[key] = [float(x) for x in getattr(a, key)]
    for key in ("rate_limit_deg", "rate_limit"):
        if getattr(a, key) is not None:
            d[key] = float(getattr(a, key))
    return d


#: The keys of each drive kind beyond ``joint`` and ``kind`` (the others are refused).
DRIVE_KEYS = {
    "ideal": ("omega", "zeta", "limits_deg", "limits", "rate_limit_deg", "rate_limit"),
    "servo": (
        "omega",
        "zeta",
        "kp",
        "kd",
        "torque_max",
        "speed_max",
        "gear_ratio",
        "rotor_inertia",
        "torque_constant",
        "resistance",
        "efficiency",
        "regeneration",
    ),
    "spring": ("stiffness", "damping", "rest", "rest_deg", "gear_ratio", "rotor_inertia"),
    "free": ("gear_ratio", "rotor_inertia"),
}
_DRIVE_DEFAULTS = {
    "damping": 0.0,
    "rotor_inertia": 0.0,
    "gear_ratio": 1.0,
    "resistance": 0.0,
    "efficiency": 1.0,
    "regeneration": False,
}


def _check_drive(i: int, a: Actuator) -> None:
    """The keys of a joint's drive (:data:`DRIVE_KEYS`): the ideal actuator's
    law and limits, a servo's loop, limits and gear, a spring's stiffness,
    damping and rest position, a load-driven joint's rotor."""
    finite = lambda v: isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)  # noqa: E731
    if a.kind not in DRIVE_KINDS:
        raise ConfigError(
            f"actuator[{i}].kind = {a.kind!r} is invalid: it must be one of {', '.join(DRIVE_KINDS)}"
        )
    allowed = DRIVE_KEYS[a.kind]
    for key in sorted({k for keys in DRIVE_KEYS.values() for k in keys} | {"rest"}):
        value = getattr(a, key)
        if key not in allowed and value is not None and value != _DRIVE_DEFAULTS.get(key):
            owners = [k for k, keys in DRIVE_KEYS.items() if key in keys]
            raise ConfigError(
                f"actuator[{i}].{key} = {_listed(value)} is invalid here: it is a key of "
                + " or ".join(f'kind = "{k}"' for k in owners)
                + f', not of kind = "{a.kind}"'
            )

    def positive(key: str, allow_zero: bool = False) -> None:
        v = getattr(a, key)
        if not (finite(v) and (v >= 0 if allow_zero else v > 0)):
            rule = ">= 0" if allow_zero else "> 0"
            raise ConfigError(f"actuator[{i}].{key} = {v!r} is invalid: it must be a finite number {rule}")

    if a.kind == "ideal":
        positive("omega")
        positive("zeta")
        return
    positive("gear_ratio")
    positive("rotor_inertia", allow_zero=True)
    if a.kind == "spring":
        if not (finite(a.stiffness) and a.stiffness > 0):  # type: ignore[operator]
            raise ConfigError(
                f"actuator[{i}].stiffness = {a.stiffness!r} is invalid: a spring needs a finite "
                "stiffness > 0 (N m/rad, or N/m for a prismatic joint)"
            )
        positive("damping", allow_zero=True)
        for key in ("rest", "rest_deg"):
            if getattr(a, key) is not None and not finite(getattr(a, key)):
                raise ConfigError(
                    f"actuator[{i}].{key} = {getattr(a, key)!r} is invalid: it must be a finite number"
                )
        if a.rest is not None and a.rest_deg is not None:
            raise ConfigError(f"actuator[{i}]: give rest_deg (deg) or rest (rad or m), not both")
    elif a.kind == "servo":
        gains, band = (a.kp, a.kd), (a.omega, a.zeta)
        if any(v is not None for v in gains) and any(v is not None for v in band):
            raise ConfigError(
                f"actuator[{i}]: give a servo's gains (kp, kd) or its loop's bandwidth (omega, zeta), "
                "not both"
            )
        if any(v is not None for v in gains):
            positive("kp")
            positive("kd", allow_zero=True)
        else:
            positive("omega")
            positive("zeta")
        positive("torque_max")
        if a.speed_max is not None:
            positive("speed_max")
        if a.torque_constant is not None:
            positive("torque_constant")
        positive("resistance", allow_zero=True)
        if not (finite(a.efficiency) and 0.0 < a.efficiency <= 1.0):
            raise ConfigError(f"actuator[{i}].efficiency = {a.efficiency!r} is invalid: it must be in (0, 1]")
        if not isinstance(a.regeneration, bool):
            raise ConfigError(f"actuator[{i}].regeneration = {a.regeneration!r} is invalid: true or false")
        if a.torque_constant is None and (a.resistance or a.efficiency != 1.0 or a.regeneration):
            raise ConfigError(
                f"actuator[{i}]: resistance, efficiency and regeneration belong to a motor model; "
                "give its torque_constant too"
            )


def _listed(v) -> str:
    return repr(list(v)) if isinstance(v, tuple | list) else repr(v)


def _validate_tree(bodies: tuple[Body, ...]) -> list[int]:
    """Check the body tree; return the indices of the bodies in topological
    order (root first, then file order among the bodies whose parents are placed)."""
    if not bodies:
        return []
    names: dict[str, int] = {}
    for i, b in enumerate(bodies):
        if not isinstance(b.name, str) or not b.name:
            raise ConfigError(f"body[{i}].name = {b.name!r} is invalid: it must be a non-empty string")
        if b.name in names:
            raise ConfigError(
                f"body[{i}].name = {b.name!r} is invalid: body[{names[b.name]}] has the same name"
            )
        names[b.name] = i
    roots = [i for i, b in enumerate(bodies) if b.parent is None]
    if not roots:
        raise ConfigError("body: no root body: exactly one [[body]] must have no parent (the fuselage)")
    if len(roots) > 1:
        raise ConfigError(
            f"body[{roots[1]}] ({bodies[roots[1]].name!r}) has no parent, like body[{roots[0]}] "
            f"({bodies[roots[0]].name!r}): exactly one body may be the root"
        )
    for i, b in enumerate(bodies):
        if b.parent is not None and b.parent not in names:
            raise ConfigError(
                f"body[{i}].parent = {b.parent!r} is invalid: no body has this name "
                f"(bodies: {', '.join(names)})"
            )
        if b.parent is None and b.joint is not None:
            raise ConfigError(
                f"body[{i}].joint is invalid: the root body ({b.name!r}) has no parent to be jointed to"
            )
        if b.parent is not None and b.joint is None:
            raise ConfigError(
                f"body[{i}].joint is missing: body {b.name!r} has a parent, so it needs a joint"
            )
        if b.joint is not None:
            j = b.joint
            if j.type not in JOINT_TYPES:
                raise ConfigError(
                    f"body[{i}].joint.type = {j.type!r} is invalid: it must be 'revolute' or 'prismatic'"
                )
            if not _finite3(j.axis):
                raise ConfigError(f"body[{i}].joint.axis = {j.axis!r} is invalid: it must be 3 numbers")
            if math.hypot(*j.axis) < 1e-12:
                raise ConfigError(
                    f"body[{i}].joint.axis = {list(j.axis)} is invalid: a joint axis must be non-zero"
                )
            if not _finite3(j.origin):
                raise ConfigError(f"body[{i}].joint.origin = {j.origin!r} is invalid: it must be 3 numbers")
            if not math.isfinite(j.q0):
                raise ConfigError(f"body[{i}].joint.q0 = {j.q0!r} is invalid: it must be finite")
        _validate_mass(i, b)
    # Cycles: every parent chain must reach the root.
    for i, b in enumerate(bodies):
        seen = {i}
        p = b.parent
        while p is not None:
            k = names[p]
            if k in seen:
                chain = " -> ".join(bodies[s].name for s in [*seen, k])
                raise ConfigError(
                    f"body[{i}].parent: the bodies form a cycle ({chain}); the tree must have no loops"
                )
            seen.add(k)
            p = bodies[k].parent
    order = [roots[0]]
    placed = {bodies[roots[0]].name}
    while len(order) < len(bodies):
        for i, b in enumerate(bodies):
            if i not in order and b.parent in placed:
                order.append(i)
                placed.add(b.name)
    return order


def _validate_mass(i: int, b: Body) -> None:
    if b.point_masses is not None:
        if b.mass is not None or b.cm is not None or b.inertia is not None:
            raise ConfigError(
                f"body[{i}].point_masses is invalid: give either point_masses or mass/cm/inertia, not both"
            )
        pm = np.asarray(b.point_masses, dtype=float) if len(b.point_masses) else np.zeros((0, 4))
        if pm.ndim != 2 or pm.shape[1] != 4 or not np.all(np.isfinite(pm)):
            raise ConfigError(
                f"body[{i}].point_masses is invalid: it must be rows of 4 finite numbers [m, x, y, z]"
            )
        neg = np.nonzero(pm[:, 0] < 0)[0]
        if neg.size:
            raise ConfigError(
                f"body[{i}].point_masses[{neg[0]}][0] = {pm[neg[0], 0]} is invalid: a mass must be >= 0 kg"
            )
        return
    if b.mass is None:
        if b.cm is not None or b.inertia is not None:
            raise ConfigError(f"body[{i}].mass is missing: cm and inertia need a mass")
        return
    if not (isinstance(b.mass, int | float) and math.isfinite(b.mass)) or b.mass < 0:
        raise ConfigError(f"body[{i}].mass = {b.mass!r} is invalid: a mass must be a finite number >= 0 kg")
    if b.mass == 0:
        raise ConfigError(f"body[{i}].mass = 0 is invalid: omit mass for a massless body")
    if b.cm is not None and not _finite3(b.cm):
        raise ConfigError(f"body[{i}].cm = {b.cm!r} is invalid: it must be 3 finite numbers (m)")
    if b.inertia is not None:
        arr = np.asarray(b.inertia, dtype=float)
        if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
            raise ConfigError(f"body[{i}].inertia is invalid: it must be a 3x3 array of finite numbers")
        if not np.allclose(arr, arr.T, rtol=0, atol=1e-12 * max(np.abs(arr).max(), 1e-300)):
            raise ConfigError(f"body[{i}].inertia = {arr.tolist()} is invalid: it must be symmetric")
        ev = np.linalg.eigvalsh(arr)
        tr = ev.sum()
        s = 0.5 * tr - ev
        if np.any(ev < -1e-12 * abs(tr)) or np.any(s < -1e-12 * abs(tr)):
            raise ConfigError(
                f"body[{i}].inertia = {arr.tolist()} is invalid: it is not physically realizable "
                f"(principal moments {np.round(ev, 6).tolist()} must be >= 0 and satisfy "
                "I_i + I_j >= I_k)"
            )


def _validate_attachments(ac: Aircraft) -> None:
    names = {b.name for b in ac.bodies}
    for i, s in enumerate(ac.surfaces):
        if s.body is not None and s.body not in names:
            known = ", ".join(sorted(names)) if names else "none declared"
            raise ConfigError(
                f"surface[{i}].body = {s.body!r} is invalid: no [[body]] has this name (bodies: {known})"
            )
    joints = {b.name: b for b in ac.bodies if b.joint is not None}
    seen: dict[str, int] = {}
    for i, a in enumerate(ac.actuators):
        if a.joint not in joints:
            raise ConfigError(
                f"actuator[{i}].joint = {a.joint!r} is invalid: no joint has this name "
                f"(joints: {', '.join(joints) or 'none'})"
            )
        if a.joint in seen:
            raise ConfigError(
                f"actuator[{i}].joint = {a.joint!r} is invalid: actuator[{seen[a.joint]}] drives it too"
            )
        seen[a.joint] = i
        _check_drive(i, a)
        jt = joints[a.joint].joint
        assert jt is not None
        length = jt.type == "prismatic"
        for si, deg in (("limits", "limits_deg"), ("rate_limit", "rate_limit_deg"), ("rest", "rest_deg")):
            if getattr(a, si) is not None and getattr(a, deg) is not None:
                raise ConfigError(f"actuator[{i}]: give {deg} (deg) or {si} (SI units), not both")
            if length and getattr(a, deg) is not None:
                raise ConfigError(
                    f"actuator[{i}].{deg} = {_listed(getattr(a, deg))} is invalid: joint {a.joint!r} is "
                    f"prismatic, its coordinate a length: give {si} in "
                    + {"limits": "m", "rate_limit": "m/s", "rest": "m"}[si]
                )
        key = "limits_deg" if a.limits_deg is not None else "limits"
        given = getattr(a, key)
        if given is not None:
            ok = len(given) == 2 and all(isinstance(x, int | float) and math.isfinite(x) for x in given)
            if not (ok and given[0] < given[1]):
                raise ConfigError(
                    f"actuator[{i}].{key} = {_listed(given)} is invalid: it must be [min, max] "
                    "of finite numbers with min < max"
                )
            lo, hi = a.limits_si()  # type: ignore[misc]
            if not lo <= jt.q0 <= hi:
                shown = f"{math.degrees(jt.q0):g} deg" if key == "limits_deg" else f"{jt.q0:g}"
                raise ConfigError(
                    f"actuator[{i}].{key} = {_listed(given)} is invalid: the reference "
                    f"configuration of joint {a.joint!r} ({shown}) lies outside them"
                )
        key = "rate_limit_deg" if a.rate_limit_deg is not None else "rate_limit"
        rate = getattr(a, key)
        if rate is not None and not (isinstance(rate, int | float) and math.isfinite(rate) and rate > 0):
            raise ConfigError(f"actuator[{i}].{key} = {rate!r} is invalid: it must be > 0")
    for name, gain in ac.trim_joints:
        if name not in joints:
            raise ConfigError(
                f"trim.joints.{name} is invalid: no joint has this name "
                f"(joints: {', '.join(joints) or 'none'})"
            )
        if not (math.isfinite(gain) and gain != 0.0):
            raise ConfigError(f"trim.joints.{name} = {gain!r} is invalid: the gain must be finite and not 0")
