"""The outputs of a simulation, each declared once: its name, unit, shape
and meaning.

Three sources, in the order a result lists them:

- ``state``: read from the state vector and the actuators at each output
  time (position, attitude, velocities, joints, commands, air density);
- ``kernel``: written by the Rust flight kernel's evaluation record, whose
  declaration (``rust/core/src/record.rs``, read here through
  ``_core.FlightKernel.record_schema()``) is the only list of them;
- ``derived``: computed from the others for all output times at once
  (airspeed, angles, coefficients, the paper's sum, power and energy).

:data:`OUTPUTS` maps each name to its :class:`Output`; the recorder
(:mod:`morphwing.simulation.recorder`), the result's variables and file attributes
(:mod:`morphwing.simulation.result`) and the table of outputs in ``docs/outputs.md``
(:func:`markdown_table`) all come from it. A new kernel output is one entry
in ``record.rs`` and its computation; a new derived output is one entry
here and its computation in ``simulation.recorder.Recorder.result``.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

from .. import _core

AXES = ("x", "y", "z")

Components = tuple[str, ...] | Literal["joints"] | None


@dataclass(frozen=True)
class Output:
    """One output of a simulation.

    Attributes:
        name: its name in the result (``result.<name>``, file variables).
        unit: SI unit; a per-joint entry's is the revolute joint's (rad,
            N m), a prismatic joint's follows from it (:func:`joint_unit`: m, N).
        components: component labels, ``"joints"`` (one per joint) or None
            (a scalar).
        description: what it is.
        source: ``"state"``, ``"kernel"`` or ``"derived"``.
    """

    name: str
    unit: str
    components: Components
    description: str
    source: str


def _state(name: str, unit: str, components: Components, description: str) -> Output:
    return Output(name, unit, components, description, "state")


def _derived(name: str, unit: str, components: Components, description: str) -> Output:
    return Output(name, unit, components, description, "derived")


_STATE = (
    _state("position_ned", "m", ("north", "east", "down"), "position of O in NED axes"),
    _state("attitude", "1", ("w", "x", "y", "z"), "attitude quaternion (scalar first), body to NED"),
    _state("velocity_body", "m/s", AXES, "V_f, the velocity of O in body axes"),
    _state("omega_body", "rad/s", AXES, "omega, the angular velocity in body axes"),
    _state("q", "rad", "joints", "joint coordinates"),
    _state("qdot", "rad/s", "joints", "joint rates"),
    _state("qddot", "rad/s^2", "joints", "joint accelerations (the actuators')"),
    _state("q_command", "rad", "joints", "joint commands, clipped to the angle limits"),
    _state("density", "kg/m^3", None, "air density"),
)

_KERNEL = tuple(
    Output(name, unit, AXES if size == "axes" else "joints", description, "kernel")
    for name, unit, size, description in _core.FlightKernel.record_schema()
)

_DERIVED = (
    _derived("airspeed", "m/s", None, "|V_f| (no wind)"),
    _derived("alpha", "rad", None, "angle of attack atan2(w, u)"),
    _derived("beta", "rad", None, "sideslip asin(v / |V_f|)"),
    _derived("euler_angles", "rad", ("roll", "pitch", "yaw"), "Euler 3-2-1 angles of the attitude"),
    _derived("altitude", "m", None, "-down"),
    _derived(
        "joint_moment_paper",
        "N m",
        "joints",
        "the paper's sum Q_CM + Q_Panel + Q_Panel-Rate + Q_Mixed + aero + gravity",
    ),
    _derived(
        "joint_power",
        "W",
        "joints",
        "Q_j qdot_j: > 0 the actuator drives the joint (draws power), < 0 the joint drives it",
    ),
    _derived("joint_energy", "J", "joints", "running integral of the power (trapezoid): drawn - returned"),
    _derived("joint_energy_drawn", "J", "joints", "running integral of max(P, 0), >= 0"),
    _derived("joint_energy_returned", "J", "joints", "running integral of max(-P, 0), >= 0"),
    _derived(
        "joint_current",
        "A",
        "joints",
        "a servo motor's current tau_m / K_t (NaN where a joint has no motor model)",
    ),
    _derived(
        "joint_electrical_power",
        "W",
        "joints",
        "a servo motor's I^2 R + tau_m omega_m, >= 0 without regeneration (NaN without a motor model)",
    ),
    _derived(
        "joint_electrical_energy", "J", "joints", "running integral of the electrical power (trapezoid)"
    ),
    _derived(
        "joint_drive_torque",
        "N m",
        "joints",
        "a load-driven joint's drive force tau_j: a servo's torque at the joint, a spring's moment (the "
        "structural load), 0 on a free hinge (NaN on a prescribed joint; Q_j = tau_j - N^2 J_r qddot_j)",
    ),
    _derived(
        "joint_saturated",
        "1",
        "joints",
        "1 where a servo's loop asks for more than its torque limit or torque-speed line gives, else 0",
    ),
    _derived("CL", "1", None, "lift coefficient (lattice and drag, wind axes)"),
    _derived("CD", "1", None, "drag coefficient"),
    _derived("CY", "1", None, "side-force coefficient (body y)"),
    _derived("Cl", "1", None, "rolling-moment coefficient about the reference point"),
    _derived("Cm", "1", None, "pitching-moment coefficient about the reference point"),
    _derived("Cn", "1", None, "yawing-moment coefficient about the reference point"),
)

#: Every output, by name, in the order a result lists them.
OUTPUTS: MappingProxyType[str, Output] = MappingProxyType({o.name: o for o in (*_STATE, *_KERNEL, *_DERIVED)})

#: name -> (unit, components) of every output.
VARIABLES: MappingProxyType[str, tuple[str, Components]] = MappingProxyType(
    {name: (o.unit, o.components) for name, o in OUTPUTS.items()}
)


#: A revolute joint's unit -> the same quantity's unit for a prismatic joint.
PRISMATIC_UNITS: MappingProxyType[str, str] = MappingProxyType(
    {"rad": "m", "rad/s": "m/s", "rad/s^2": "m/s^2", "N m": "N", "N m s": "N s"}
)


def joint_unit(unit: str, joint_type: str) -> str:
    """The unit of a per-joint quantity for a joint of ``joint_type``:
    ``unit`` (declared for a revolute joint) itself, or for a prismatic
    joint its translational counterpart (rad -> m, N m -> N; W and J stay)."""
    return PRISMATIC_UNITS.get(unit, unit) if joint_type == "prismatic" else unit


def markdown_table() -> str:
    """The table of outputs, as ``docs/outputs.md`` holds it."""
    shape = {None: "scalar", "joints": "per joint"}
    rows = ["| name | unit | components | source | meaning |", "|---|---|---|---|---|"]
    for o in OUTPUTS.values():
        c = o.components
        comps = ", ".join(c) if isinstance(c, tuple) else shape[c]
        rows.append(f"| `{o.name}` | {o.unit} | {comps} | {o.source} | {o.description} |")
    return "\n".join(rows) + "\n"


__all__ = ["OUTPUTS", "PRISMATIC_UNITS", "VARIABLES", "Output", "joint_unit", "markdown_table"]
