"""The typed result of a simulation (:class:`SimulationResult`): time and
every state, the accelerations, the morphing forces F1..F4 and moments
M1..M4, the aerodynamic, drag and thrust loads, the aerodynamic coefficients
and the derived flight variables, each with its unit.

``save(path)`` writes NetCDF-4 (``.nc``, with netCDF4, in the layout of
:meth:`SimulationResult.to_dataset`, which xarray reads back: the
variables, their units and the run's attributes, compressed losslessly) or
CSV (``.csv``, one column per component, ``name[unit]`` headers);
:func:`load_result` reads either back (and the uncompressed NetCDF-3 files
of earlier versions).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from .schema import OUTPUTS, VARIABLES, joint_unit

Array = NDArray[np.float64]


@dataclass
class SimulationResult:
    """Time histories of one simulation (every vector in body axes F unless
    named ``_ned``; moments about O; angles in rad).

    ``data[name]`` holds each output of :data:`morphwing.simulation.schema.OUTPUTS`
    (``docs/outputs.md``) as an array whose
    first axis is time; they are also attributes (``result.alpha``).
    ``status`` is ``"completed"`` or ``"failed"`` (then ``failure_time`` and
    ``failure_reason`` say when and why).

    Per-joint outputs follow each joint's type (``joint_types``): rad, rad/s
    and N m for a revolute joint, m, m/s and N for a prismatic one
    (:meth:`unit` with ``joint=``; the CSV headers and the NetCDF
    ``joint_units`` attributes say the same).

    Joint loads (docs/physics.md section 6): ``joint_moment`` is the
    exact Q_j, ``joint_moment_<term>`` its terms (cm, rotation, coriolis,
    morph_accel, morph_hessian, aero, gravity; they sum to it),
    ``joint_moment_paper`` the paper's Eqs. 27-30 sum (Q_Mixed read with
    dr_e/dq_j) and ``joint_moment_paper_<term>`` its panel, panel-rate and
    mixed terms (``paper_mixed_literal``: Eq. 30 read with dr_cm/dq_j).
    ``joint_power`` = Q_j qdot_j (Eq. 35; positive when the actuator drives
    the joint and draws power, negative when the joint drives the actuator,
    which must absorb or return it), ``joint_energy`` its running integral
    (trapezoid over the recorded times), ``joint_energy_drawn`` and
    ``joint_energy_returned`` the running integrals of max(P, 0) and
    max(-P, 0): both positive, ``joint_energy = drawn - returned``.
    """

    time: Array
    data: dict[str, Array]
    joint_names: tuple[str, ...]
    attrs: dict[str, Any] = field(default_factory=dict)
    status: str = "completed"
    failure_time: float | None = None
    failure_reason: str | None = None
    #: With ``aero="unsteady"``: the lattice and its wake at each time asked
    #: for (``simulate(wake_at=...)``, the step nearest it), by that time
    #: (:class:`~morphwing.aero.unsteady.WakeSnapshot`, earth axes = NED).
    wakes: dict[float, Any] = field(default_factory=dict)

    def __getattr__(self, name: str) -> Array:
        data = self.__dict__.get("data")
        if data is not None and name in data:
            return data[name]
        raise AttributeError(name)

    def __repr__(self) -> str:
        t = self.time
        span = f"{t[0]:g}-{t[-1]:g} s" if t.size else "empty"
        state = self.status if self.status != "failed" else f"failed at {self.failure_time:g} s"
        return (
            f"SimulationResult({self.attrs.get('aircraft', '')!r}, {self.attrs.get('maneuver', '')!r}, "
            f"{span}, {t.size} times, {len(self.data)} outputs, joints {list(self.joint_names)}, {state})"
        )

    @property
    def joint_types(self) -> tuple[str, ...]:
        """Each joint's type, ``joint_names`` order (``"revolute"`` for a
        result written before types were recorded)."""
        types = self.attrs.get("joint_types") or ["revolute"] * len(self.joint_names)
        return tuple(str(t) for t in types)

    def unit(self, name: str, joint: str | None = None) -> str:
        """The SI unit of output ``name``. A per-joint output's unit follows
        the joint: give ``joint`` (a name) for one joint's; without it, the
        joints' common unit, or ``"rad | m"``-style alternatives in joint
        order of appearance when revolute and prismatic joints differ."""
        base = VARIABLES[name][0] if name in VARIABLES else self.attrs.get("units", {}).get(name, "")
        if self._components(name) != self.joint_names:
            if joint is not None:
                raise InputError(f"joint = {joint!r} is invalid: {name!r} is not a per-joint output")
            return base
        units = [joint_unit(base, t) for t in self.joint_types]
        if joint is not None:
            if joint not in self.joint_names:
                raise InputError(
                    f"joint = {joint!r} is invalid: the joints are {', '.join(self.joint_names)}"
                )
            return units[self.joint_names.index(joint)]
        return " | ".join(dict.fromkeys(units)) if units else base

    def __len__(self) -> int:
        return int(self.time.size)

    def _components(self, name: str) -> tuple[str, ...] | None:
        spec = VARIABLES.get(name, (None, None))[1]
        if spec == "joints":
            return self.joint_names
        if spec is None:
            arr = self.data[name]
            if arr.ndim == 2:  # per-joint extras (issue-5 style) without a declared spec
                return self.joint_names if arr.shape[1] == len(self.joint_names) else None
            return None
        return tuple(spec)

    def to_dataframe(self):
        """A pandas DataFrame indexed by time (s), one column per component,
        named ``variable[component]``; units in ``df.attrs['units']``."""
        import pandas as pd

        cols: dict[str, Array] = {}
        units: dict[str, str] = {}
        for name, arr in self.data.items():
            comps = self._components(name)
            if arr.ndim == 1:
                cols[name] = arr
                units[name] = self.unit(name)
            else:
                labels = comps or tuple(str(i) for i in range(arr.shape[1]))
                per_joint = comps == self.joint_names
                for i, c in enumerate(labels):
                    key = f"{name}[{c}]"
                    cols[key] = arr[:, i]
                    units[key] = self.unit(name, c) if per_joint else self.unit(name)
        df = pd.DataFrame(cols, index=pd.Index(self.time, name="time"))
        df.attrs["units"] = units
        return df

    def _layout(self):
        """The file layout shared by :meth:`to_dataset` and the NetCDF
        writer: the component labels per dimension (``joint`` and one
        ``<name>_component`` per vector output), each output's (dimensions,
        values, attributes), and the run's attributes as NetCDF values."""
        labels: dict[str, tuple[str, ...]] = {"joint": tuple(self.joint_names)}
        variables = {}
        for name, arr in self.data.items():
            comps = self._components(name)
            attrs = {"units": self.unit(name)}
            if comps is not None and comps == self.joint_names and "|" in attrs["units"]:
                attrs["joint_units"] = ", ".join(self.unit(name, j) for j in self.joint_names)
            if name in OUTPUTS:
                attrs["long_name"] = OUTPUTS[name].description
            if arr.ndim == 1:
                dims: tuple[str, ...] = ("time",)
            elif comps is not None and comps == self.joint_names:
                dims = ("time", "joint")
            else:
                dims = ("time", f"{name}_component")
                labels[dims[1]] = comps or tuple(str(i) for i in range(arr.shape[1]))
            variables[name] = (dims, arr, attrs)
        run = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in self.attrs.items()}
        run = {k: (v if isinstance(v, str | int | float) else json.dumps(v)) for k, v in run.items()}
        run.update(
            status=self.status,
            failure_time=float("nan") if self.failure_time is None else self.failure_time,
            failure_reason=self.failure_reason or "",
        )
        return labels, variables, run

    def to_dataset(self):
        """An xarray Dataset (dimension ``time`` and one per component set)."""
        import xarray as xr

        labels, variables, run = self._layout()
        coords: dict[str, Any] = {"time": ("time", self.time, {"units": "s"})}
        coords.update({dim: (dim, list(names)) for dim, names in labels.items()})
        return xr.Dataset(variables, coords=coords, attrs=run)

    def _write_netcdf(self, path: Path) -> None:
        """NetCDF-4 with the layout of :meth:`to_dataset` (xarray reads it
        back as that Dataset), written with netCDF4 directly: losslessly
        compressed (zlib after the byte shuffle, which groups the float64s'
        exponent bytes; level 1 compresses nearly as well as 9, faster)."""
        import netCDF4

        labels, variables, run = self._layout()
        packed = {"zlib": True, "complevel": 1, "shuffle": True}
        with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
            nc.createDimension("time", len(self.time))
            tv = nc.createVariable("time", "f8", ("time",), **packed)
            tv[:] = self.time
            tv.units = "s"
            for dim, names in labels.items():
                nc.createDimension(dim, len(names))
                lv = nc.createVariable(dim, str, (dim,))
                for i, label in enumerate(names):
                    lv[i] = label
            for name, (dims, arr, attrs) in variables.items():
                v = nc.createVariable(name, "f8", dims, **packed)
                v[:] = arr
                v.setncatts(attrs)
            nc.setncatts(run)

    def save(self, path: str | Path) -> Path:
        """Write the result to ``path``: ``.nc`` (NetCDF) or ``.csv``."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.suffix == ".nc":
            self._write_netcdf(path)
        elif path.suffix == ".csv":
            df = self.to_dataframe()
            units = df.attrs["units"]
            df.columns = [f"{c}[{units[c]}]" for c in df.columns]
            meta = {
                "joint_names": list(self.joint_names),
                "status": self.status,
                "failure_time": self.failure_time,
                "failure_reason": self.failure_reason,
                **self.attrs,
            }
            with path.open("w", encoding="utf-8") as fh:
                fh.write("# morphwing " + json.dumps(meta) + "\n")
                df.to_csv(fh, index_label="time[s]")
        else:
            raise InputError(f"path = {str(path)!r} is invalid: the suffix must be .nc or .csv")
        return path

    def energy_by_phase(self):
        """A pandas DataFrame indexed by (phase, joint): for the whole run
        (phase ``"all"``) and each declared phase, its ``t0`` and ``t1`` (s),
        the energy drawn and returned (``energy_drawn_J``,
        ``energy_returned_J``: both >= 0), the peak power drawn and returned
        (``peak_power_drawn_W``, ``peak_power_returned_W``: both >= 0) and the
        peak |power| (``peak_abs_power_W``, what an actuator is sized for),
        and a servo motor's electrical energy (``electrical_energy_J``; NaN
        on joints without a motor model). A phase that runs past the end of
        the run ends with it. ``df.xs("left_wing", level="joint")`` is one
        joint's phases,
        ``df.groupby(level="phase").sum()`` the energies of all joints."""
        import pandas as pd

        rows = [
            {"phase": rec["phase"], "joint": joint, "t0": rec["t0"], "t1": rec["t1"]}
            | {key: rec[key][joint] for key in _PHASE_KEYS}
            | {"electrical_energy_J": rec.get("electrical_energy_J", {}).get(joint, math.nan)}
            for rec in self.phase_records()
            for joint in self.joint_names
        ]
        columns = ["phase", "joint", "t0", "t1", *_PHASE_KEYS, "electrical_energy_J"]
        return pd.DataFrame(rows, columns=columns).set_index(["phase", "joint"])

    def phase_records(self) -> list[dict[str, Any]]:
        """:meth:`energy_by_phase` as JSON-ready records: one dict per
        phase with ``phase``, ``t0``, ``t1`` and, per quantity, a dict joint ->
        value (as ``summary.json`` holds them)."""
        phases = [("all", float(self.time[0]), float(self.time[-1]))]
        phases += [(str(p[0]), float(p[1]), float(p[2])) for p in self.attrs.get("phases", []) or []]
        out = []
        p = self.data["joint_power"]
        for name, t0, t1 in phases:
            k = (self.time >= t0 - 1e-12) & (self.time <= t1 + 1e-12)
            if k.sum() < 2:
                continue
            t = self.time[k]
            dt = np.diff(t)[:, None]
            up, down = np.maximum(p[k], 0.0), np.maximum(-p[k], 0.0)
            pos = np.sum(0.5 * (up[1:] + up[:-1]) * dt, axis=0)  # trapezoid rule
            neg = np.sum(0.5 * (down[1:] + down[:-1]) * dt, axis=0)

            def per_joint(values):
                return dict(zip(self.joint_names, map(float, values), strict=True))

            record = {
                "phase": name,
                "t0": t0,
                "t1": min(t1, float(self.time[-1])),
                "energy_drawn_J": per_joint(pos),
                "energy_returned_J": per_joint(neg),
                "peak_power_drawn_W": per_joint(up.max(axis=0)),
                "peak_power_returned_W": per_joint(down.max(axis=0)),
                "peak_abs_power_W": per_joint(np.abs(p[k]).max(axis=0)),
            }
            electrical = self.data.get("joint_electrical_power")
            if electrical is not None and np.isfinite(electrical[k]).any(axis=0).any():
                e = electrical[k]
                joules = np.sum(0.5 * (e[1:] + e[:-1]) * dt, axis=0)  # NaN without a motor model
                record["electrical_energy_J"] = {
                    j: float(v) for j, v in zip(self.joint_names, joules, strict=True) if np.isfinite(v)
                }
            out.append(record)
        return out

    def saturation_intervals(self, joint: str) -> list[tuple[float, float]]:
        """The intervals (t0, t1), s, over which servo ``joint``'s loop asked
        for more than its torque limit or torque-speed line gave
        (``joint_saturated``), from the records: each runs from the first
        record of a run of saturated ones to the record after its last (to
        the last record at the end), so that their lengths add up to the
        output intervals spent saturated. Empty for a joint that never
        saturated or is no servo."""
        if joint not in self.joint_names:
            raise InputError(f"joint = {joint!r} is invalid: the joints are {', '.join(self.joint_names)}")
        if "joint_saturated" not in self.data:
            return []
        flags = np.asarray(self.data["joint_saturated"][:, self.joint_names.index(joint)]) > 0.5
        edges = np.diff(np.concatenate([[0], flags.astype(np.int8), [0]]))
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        t, last = self.time, len(self.time) - 1
        return [(float(t[a]), float(t[min(b, last)])) for a, b in zip(starts, ends, strict=True)]

    def at(self, t: float) -> dict[str, Array]:
        """Every variable at the recorded time closest to ``t``."""
        k = int(np.argmin(np.abs(self.time - t)))
        return {name: arr[k] for name, arr in self.data.items()}


_PHASE_KEYS = (
    "energy_drawn_J",
    "energy_returned_J",
    "peak_power_drawn_W",
    "peak_power_returned_W",
    "peak_abs_power_W",
)


def _csv_result(path: Path) -> SimulationResult:
    import pandas as pd

    with path.open(encoding="utf-8") as fh:
        first = fh.readline()
        if not first.startswith("# morphwing "):
            raise InputError(f"{path}: not a morphwing result CSV (no '# morphwing' header line)")
        meta = json.loads(first[len("# morphwing ") :])
        df = pd.read_csv(fh)
    time = df.iloc[:, 0].to_numpy()
    groups: dict[str, list[tuple[str, Array]]] = {}
    for col in df.columns[1:]:
        head = col.rsplit("[", 1)[0]  # drop [unit]
        if head.endswith("]"):
            name, comp = head[:-1].split("[", 1)
        else:
            name, comp = head, None
        groups.setdefault(name, []).append((comp or "", df[col].to_numpy()))
    data = {}
    for name, cols in groups.items():
        data[name] = (
            cols[0][1] if len(cols) == 1 and cols[0][0] == "" else np.column_stack([c for _, c in cols])
        )
    joints = tuple(meta.pop("joint_names"))
    status = meta.pop("status")
    ft = meta.pop("failure_time")
    fr = meta.pop("failure_reason")
    return SimulationResult(time, data, joints, meta, status, ft, fr)


def load_result(path: str | Path) -> SimulationResult:
    """Read a result written by :meth:`SimulationResult.save` (.nc or .csv)."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such result file")
    if path.suffix == ".csv":
        return _csv_result(path)
    if path.suffix != ".nc":
        raise InputError(f"path = {str(path)!r} is invalid: the suffix must be .nc or .csv")
    import netCDF4

    def labels(var) -> tuple[str, ...]:
        values = var[:]
        if getattr(values, "ndim", 1) == 2:  # a NetCDF-3 character array
            values = netCDF4.chartostring(values)
        return tuple(str(v) for v in values)

    try:
        with netCDF4.Dataset(path, "r") as nc:
            nc.set_auto_mask(False)
            time = np.asarray(nc["time"][:], dtype=float)
            joints = labels(nc["joint"])
            data = {
                name: np.asarray(var[:], dtype=float)
                for name, var in nc.variables.items()
                if name not in nc.dimensions  # the coordinates: time, joint, *_component
            }
            attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
    except (OSError, ValueError, TypeError, KeyError, IndexError) as e:
        raise InputError(
            f"{path}: not a morphwing result file (NetCDF with time, joint and the outputs): {e}"
        ) from None
    status = str(attrs.pop("status", "completed"))
    ft = float(attrs.pop("failure_time", math.nan))
    fr = str(attrs.pop("failure_reason", "")) or None
    for k, v in list(attrs.items()):
        if isinstance(v, np.generic):  # the file's scalars as Python numbers
            attrs[k] = v = v.item()
        if isinstance(v, str) and v[:1] in "[{":
            try:
                attrs[k] = json.loads(v)
            except ValueError:
                pass
    return SimulationResult(time, data, joints, attrs, status, None if math.isnan(ft) else ft, fr)
