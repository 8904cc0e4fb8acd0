"""Virtual deformations: a structural mode as a load-driven joint
(docs/physics.md section 8).

:func:`with_bending` puts a bending hinge on a spring in series with a
joint's actuator: the actuator turns a massless drive body that keeps the
joint's name (the maneuvers command it, the result reports its moment), and
the body it moved hangs from that drive body on a revolute joint about the
same axis, ``<joint>_bending``, on a spring (``[[actuator]] kind =
"spring"``). Its stiffness comes from a stated first bending frequency,
k = (2 pi f)^2 I, with I the bending joint's own inertia at q0 (the base and
the other joints held), and its damping from a structural damping ratio,
c = 2 zeta sqrt(k I). The spring's moment is the structural load at the
root of the body (the wing-root bending moment of a wing), reported as
``joint_drive_torque`` of the bending joint.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .description.aircraft import Aircraft
from .errors import InputError
from .flight.model import joint_inertias
from .io.aircraft_file import parse_aircraft


def bending_joints(aircraft: Aircraft) -> list[str]:
    """The joints :func:`with_bending` takes by default: the revolute joints
    on the root body whose actuators are not the trim joints' (a wing's
    root hinges)."""
    root = next(b.name for b in aircraft.bodies if b.parent is None)
    trim = {n for n, _ in aircraft.trim_joints}
    return [
        b.name
        for b in aircraft.bodies
        if b.parent == root and b.joint is not None and b.joint.type == "revolute" and b.name not in trim
    ]


def with_bending(
    aircraft: Aircraft,
    frequency_hz: float,
    joints: Sequence[str] | None = None,
    damping_ratio: float = 0.02,
) -> Aircraft:
    """``aircraft`` with a bending spring of first frequency ``frequency_hz``
    (Hz) and damping ratio ``damping_ratio`` in series with the actuator of
    each of ``joints`` (revolute; default :func:`bending_joints`): the body
    each moved becomes ``<joint>_bending`` on its spring, its children and
    surfaces with it, hung from a massless drive body that keeps the
    joint's name, joint and actuator. The aircraft's mass properties are
    unchanged. A joint whose drive is load-driven (a servo, spring or free
    hinge) needs a ``rotor_inertia`` > 0: without it the massless drive body
    and the bending joint would turn as one."""
    if not (isinstance(frequency_hz, int | float) and math.isfinite(frequency_hz) and frequency_hz > 0):
        raise InputError(f"frequency_hz = {frequency_hz!r} is invalid: it must be a number > 0 Hz")
    if not (isinstance(damping_ratio, int | float) and math.isfinite(damping_ratio) and damping_ratio >= 0):
        raise InputError(f"damping_ratio = {damping_ratio!r} is invalid: it must be a number >= 0")
    names = list(joints) if joints is not None else bending_joints(aircraft)
    if not names:
        raise InputError("joints: none given, and the aircraft has no revolute joint on its root body")
    types = aircraft.joint_types
    for j in names:
        if j not in types:
            raise InputError(f"joints: {j!r} is not a joint (joints: {', '.join(aircraft.joint_names)})")
        if types[j] != "revolute":
            raise InputError(f"joints: {j!r} is {types[j]}; a bending spring goes on a revolute joint")
        if f"{j}_bending" in types or any(b.name == f"{j}_bending" for b in aircraft.bodies):
            raise InputError(f"joints: {j!r} has a body {j}_bending already")
        drive = {a.joint: a for a in aircraft.actuators}.get(j)
        if drive is not None and drive.driven and not drive.rotor_inertia > 0.0:
            raise InputError(
                f"joints: {j!r} is load-driven ({drive.kind}) without a rotor_inertia: its massless drive "
                "body and the bending joint would turn as one (a singular mass matrix); give its drive a "
                "rotor_inertia > 0 (on the command line: --servo rotor_inertia=...), or bend a joint on an "
                "ideal actuator"
            )
    data = aircraft.to_dict()
    bodies = []
    for b in data["body"]:
        if b["name"] not in names:
            bodies.append(b)
            continue
        hinge = b["joint"]
        drive = {"name": b["name"], "parent": b["parent"], "joint": hinge}  # massless
        bent = {k: v for k, v in b.items() if k not in ("name", "parent", "joint")}
        bent |= {"name": f"{b['name']}_bending", "parent": b["name"]}
        bent["joint"] = {
            "type": "revolute",
            "axis": hinge["axis"],
            "origin": hinge.get("origin", [0.0, 0.0, 0.0]),
        }
        bodies += [drive, bent]
    for b in bodies:
        if b.get("parent") in names and not b["name"].endswith("_bending"):
            b["parent"] = f"{b['parent']}_bending"
    data["body"] = bodies
    for s in data["surface"]:
        if s.get("body") in names:
            s["body"] = f"{s['body']}_bending"
    data["actuator"] = list(data.get("actuator", [])) + [
        {"joint": f"{j}_bending", "kind": "spring", "stiffness": 1.0} for j in names
    ]
    probe = parse_aircraft(data, "with_bending")
    own = joint_inertias(probe)
    omega = 2.0 * math.pi * frequency_hz
    for a in data["actuator"]:
        if a["joint"].removesuffix("_bending") in names and a["joint"].endswith("_bending"):
            inertia = float(own[probe.joint_names.index(a["joint"])])
            if inertia <= 0.0:
                raise InputError(f"joints: {a['joint']!r} moves no mass: it has no bending frequency")
            a["stiffness"] = omega * omega * inertia
            a["damping"] = 2.0 * damping_ratio * math.sqrt(a["stiffness"] * inertia)
    return parse_aircraft(data, "with_bending")


__all__ = ["bending_joints", "with_bending"]
