"""The recorder of a simulation: preallocated time histories of every output
(:data:`morphwing.simulation.schema.OUTPUTS`), filled one output time at a
time from the state and the flight kernel's record, the derived outputs
computed for all times at once into a
:class:`~morphwing.simulation.result.SimulationResult`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..flight.loads import paper_sum
from ..flight.model import FlightModel, quaternion_to_euler
from .result import SimulationResult
from .schema import OUTPUTS

Vector = NDArray[np.float64]


class Recorder:
    """Preallocated time histories, filled one output time at a time from
    the state and the kernel's record (``FlightModel.record``); the derived
    outputs (:data:`morphwing.simulation.schema.OUTPUTS` of source ``derived``) are
    computed for all times at once in :meth:`result`."""

    def __init__(self, flight: FlightModel, n: int) -> None:
        self.flight = flight
        nj = flight.layout.n_joints
        self.n = 0
        self.time = np.empty(n)
        self.data: dict[str, Vector] = {}
        for name, out in OUTPUTS.items():
            comps = out.components
            if comps == "joints":
                self.data[name] = np.empty((n, nj))
            else:
                self.data[name] = np.empty((n, len(comps))) if comps else np.empty(n)
        self.states = np.empty((n, flight.layout.size))
        self._fields = flight.record_fields()
        self.raw = np.empty((n, self._fields[-1][1].stop if self._fields else 0))

    def add(self, t: float, x: Vector, qddot: Vector, record: Vector, density: float) -> None:
        """Record the state and a kernel record (``FlightModel.record``) at t
        (the histories grow if more times come than were allocated)."""
        if self.n == self.time.shape[0]:
            self._grow()
        k, d = self.n, self.data
        self.time[k] = t
        self.states[k] = x
        d["qddot"][k] = qddot
        d["q_command"][k] = self.flight.command(t, x)
        d["density"][k] = density
        self.raw[k] = record
        self.n += 1

    def _grow(self) -> None:
        """Room for a quarter more times (at least 16)."""
        extra = max(16, self.time.shape[0] // 4)

        def more(a: Vector) -> Vector:
            return np.concatenate([a, np.empty((extra, *a.shape[1:]))])

        self.time = more(self.time)
        self.states, self.raw = more(self.states), more(self.raw)
        self.data = {k: more(v) for k, v in self.data.items()}

    def result(self, attrs: dict[str, Any]) -> SimulationResult:
        n, d, lay = self.n, self.data, self.flight.layout
        for name, sl in self._fields:
            d[name][:n] = self.raw[:n, sl]
        xs = self.states[:n]
        for name, part in (
            ("position_ned", lay.position_ned),
            ("attitude", lay.attitude),
            ("velocity_body", lay.velocity_body),
            ("omega_body", lay.omega_body),
            ("q", lay.q),
            ("qdot", lay.qdot),
        ):
            d[name][:n] = xs[:, part]
        v = xs[:, lay.velocity_body]
        speed = np.linalg.norm(v, axis=1)
        alpha = np.arctan2(v[:, 2], v[:, 0])
        with np.errstate(invalid="ignore", divide="ignore"):
            beta = np.where(
                speed > 0, np.arcsin(np.clip(v[:, 1] / np.where(speed > 0, speed, 1.0), -1, 1)), 0.0
            )
        d["airspeed"][:n] = speed
        d["alpha"][:n] = alpha
        d["beta"][:n] = beta
        d["euler_angles"][:n] = quaternion_to_euler(xs[:, lay.attitude])
        d["altitude"][:n] = -xs[:, 2]
        ref = self.flight.aircraft.reference
        qs = 0.5 * d["density"][:n] * speed * speed * ref.area
        force = d["aero_force_body"][:n] + d["drag_force_body"][:n]
        moment = d["aero_moment_body"][:n] + d["drag_moment_body"][:n]
        moment = moment - np.cross(np.asarray(ref.point), force)
        lift_dir = np.column_stack([np.sin(alpha), np.zeros(n), -np.cos(alpha)])
        with np.errstate(invalid="ignore", divide="ignore"):
            inv = np.where(qs > 0.0, 1.0 / np.where(qs > 0.0, qs, 1.0), np.nan)
            unit_v = v / np.where(speed > 0, speed, 1.0)[:, None]
        d["CL"][:n] = np.einsum("ij,ij->i", force, lift_dir) * inv
        d["CD"][:n] = -np.einsum("ij,ij->i", force, unit_v) * inv
        d["CY"][:n] = force[:, 1] * inv
        d["Cl"][:n] = moment[:, 0] * inv / ref.span
        d["Cm"][:n] = moment[:, 1] * inv / ref.chord
        d["Cn"][:n] = moment[:, 2] * inv / ref.span
        d["joint_moment_paper"][:n] = paper_sum(lambda term: d[f"joint_moment_{term}"][:n])
        d["joint_power"][:n] = d["joint_moment"][:n] * d["qdot"][:n]
        t, p = self.time[:n], d["joint_power"][:n]
        current, electrical = self.flight.electrical(d["qdot"][:n], d["qddot"][:n], d["joint_moment"][:n])
        d["joint_current"][:n] = current
        d["joint_electrical_power"][:n] = electrical
        tau, saturated = self.flight.drive_law(d["q"][:n], d["qdot"][:n], d["q_command"][:n])
        d["joint_drive_torque"][:n] = np.where(self.flight.driven, tau, np.nan)
        d["joint_saturated"][:n] = saturated
        for name, part in (
            ("joint_energy", p),
            ("joint_energy_drawn", np.maximum(p, 0.0)),
            ("joint_energy_returned", np.maximum(-p, 0.0)),
            ("joint_electrical_energy", electrical),
        ):
            e = d[name][:n]
            if n:
                e[0] = 0.0
                e[1:] = np.cumsum(0.5 * (part[1:] + part[:-1]) * np.diff(t)[:, None], axis=0)
        return SimulationResult(
            self.time[:n].copy(),
            {k: v[:n].copy() for k, v in d.items()},
            self.flight.aircraft.joint_names,
            attrs,
        )
