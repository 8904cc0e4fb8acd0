"""Steady vortex-lattice analysis of an aircraft, the way AVL users work.

:class:`AeroModel` compiles the surfaces of an :class:`~morphwing.description.Aircraft`
into a factored vortex lattice (Rust core); :meth:`AeroModel.analyze` evaluates
an :class:`OperatingPoint` and returns a frozen :class:`SteadyResult`.

Axes and signs (docs/physics.md section 1): body frame x forward, y right, z down.
Angle of attack and sideslip define the velocity of the aircraft relative to
the air, ``V_f = V (cos a cos b, sin b, sin a cos b)``; body rates (p, q, r)
are in rad/s about x, y, z. Lift is the force along ``(sin a, 0, -cos a)``
(normal to the velocity, in the stability x-z plane), induced drag the force
opposing ``V_f``; CY, Cl, Cm, Cn are body-axis force and moment coefficients
about the reference point (Cl, Cn on the span, Cm on the chord).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._validate import vector3
from ..description.aircraft import Aircraft
from ..description.atmosphere import RHO_SEA_LEVEL
from ..errors import GeometryError, InputError, MorphwingWarning

#: Default largest |alpha| (and |beta|) for which the linear vortex lattice
#: is trusted, deg: it has no stall, its lift grows with alpha without bound.
ALPHA_LIMIT_DEG = 20.0


@dataclass(frozen=True)
class OperatingPoint:
    """A steady flight condition.

    Attributes:
        speed: airspeed V, m/s (> 0).
        alpha_deg: angle of attack, deg.
        beta_deg: sideslip angle, deg.
        rates: body rates (p, q, r), rad/s.
        density: air density, kg/m^3.
        about: the point (body frame, m) whose velocity relative to the air
            ``speed``, ``alpha_deg`` and ``beta_deg`` give, the air at any
            other point x seeing ``V + omega x (x - about)``; None: the
            origin O of the body frame. AVL's run cases turn the aircraft
            about its moment reference point (``aircraft.reference.point``).
        mach: the free stream's Mach number for the steady lattice's
            Prandtl-Glauert rule (0, the default: incompressible; 0 <= M <
            1; docs/physics.md section 5). The flight kernel flies
            incompressible.
    """

    speed: float
    alpha_deg: float = 0.0
    beta_deg: float = 0.0
    rates: tuple[float, float, float] = (0.0, 0.0, 0.0)
    density: float = RHO_SEA_LEVEL
    about: tuple[float, float, float] | None = None
    mach: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.speed) and self.speed > 0.0):
            raise InputError(f"speed = {self.speed!r} is invalid: it must be a finite number > 0 (m/s)")
        for key in ("alpha_deg", "beta_deg"):
            v = getattr(self, key)
            if not (math.isfinite(v) and -90.0 < v < 90.0):
                raise InputError(f"{key} = {v!r} is invalid: it must be finite and within (-90, 90) deg")
        if not (math.isfinite(self.density) and self.density > 0.0):
            raise InputError(f"density = {self.density!r} is invalid: it must be > 0 (kg/m^3)")
        object.__setattr__(self, "rates", tuple(float(x) for x in vector3("rates", self.rates)))
        if self.about is not None:
            object.__setattr__(self, "about", tuple(float(x) for x in vector3("about", self.about)))
        if not (isinstance(self.mach, int | float) and math.isfinite(self.mach) and 0.0 <= self.mach < 1.0):
            raise InputError(
                f"mach = {self.mach!r} is invalid: the Prandtl-Glauert lattice needs 0 <= M < 1 (subsonic)"
            )
        object.__setattr__(self, "mach", float(self.mach))

    @property
    def velocity_body(self) -> NDArray[np.float64]:
        """Velocity of the point ``about`` (default O) relative to the air,
        m/s, body axes."""
        a, b = math.radians(self.alpha_deg), math.radians(self.beta_deg)
        return self.speed * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])

    @property
    def velocity_origin(self) -> NDArray[np.float64]:
        """Velocity of the body-frame origin O relative to the air, m/s,
        body axes: ``velocity_body - omega x about``."""
        v = self.velocity_body
        if self.about is None:
            return v
        return v - np.cross(np.asarray(self.rates, dtype=float), np.asarray(self.about, dtype=float))

    @property
    def dynamic_pressure(self) -> float:
        """0.5 rho V^2, Pa."""
        return 0.5 * self.density * self.speed**2


def avl_operating_point(
    aircraft: Aircraft,
    alpha_deg: float,
    beta_deg: float = 0.0,
    pb_2v: float = 0.0,
    qc_2v: float = 0.0,
    rb_2v: float = 0.0,
    *,
    speed: float = 1.0,
    density: float | None = None,
    axes: str = "stability",
    mach: float = 0.0,
):
    """AVL's run case as an :class:`~morphwing.aero.OperatingPoint`.

    AVL's rates are nondimensional, ``p b / (2V)``, ``q c / (2V)``, ``r b /
    (2V)`` with the reference span and chord, and by default in stability
    axes (x along the velocity's projection on the body's x-z plane: the
    body axes turned by ``-alpha`` about y; ``axes="body"`` for AVL's body
    axis rates); the aircraft turns about its moment reference point. The
    result has the body rates in rad/s at ``speed`` and ``about`` at the
    reference point, so that :meth:`~morphwing.aero.AeroModel.analyze` sees
    AVL's flow. AVL's drag coefficient is the force along the stability x
    axis, ``-(F_x cos(alpha) + F_z sin(alpha)) / (q S)`` in body axes,
    which equals morphwing's ``CD_i`` (along the velocity) without sideslip.
    ``mach``: AVL's Mach number (its file's header; the Prandtl-Glauert
    lattice).
    """
    if axes not in ("stability", "body"):
        raise InputError(f"axes = {axes!r} is invalid: it must be 'stability' or 'body'")
    for key, v in (("pb_2v", pb_2v), ("qc_2v", qc_2v), ("rb_2v", rb_2v), ("speed", speed)):
        if not (isinstance(v, int | float) and math.isfinite(v)):
            raise InputError(f"{key} = {v!r} is invalid: it must be a finite number")
    ref = aircraft.reference
    p, q, r = 2.0 * speed / ref.span * pb_2v, 2.0 * speed / ref.chord * qc_2v, 2.0 * speed / ref.span * rb_2v
    if axes == "stability":
        a = math.radians(alpha_deg)
        p, r = p * math.cos(a) - r * math.sin(a), p * math.sin(a) + r * math.cos(a)
    return OperatingPoint(
        speed=speed,
        alpha_deg=alpha_deg,
        beta_deg=beta_deg,
        rates=(p, q, r),
        density=RHO_SEA_LEVEL if density is None else density,
        about=tuple(float(x) for x in ref.point),  # type: ignore[arg-type]
        mach=mach,
    )


@dataclass(frozen=True)
class SpanwiseLoading:
    """Loading per strip (one spanwise station of one surface), as section
    data and strip-theory outputs define it: per unit span in the y-z plane,
    on the streamwise chord. The strips' ``chord * width`` then add up to
    the surface's area seen along x (its planform area for a flat wing, the
    area in its own plane for a dihedral one), whatever the sweep.

    Attributes:
        surface: name of the surface (mesh) of each strip.
        point: (n_strips, 3) mean force point of the strip, m, body frame.
        width: the strip's span: the length of its bound leg projected on
            the y-z plane, m.
        chord: the strip's streamwise chord (leading to trailing edge along
            its section lines), m.
        circulation: summed circulation of the strip's panels, m^2/s.
        lift_per_span: lift of the strip (along the lift direction of the
            operating point) per unit ``width``, N/m.
        cl: local lift coefficient, lift_per_span / (q chord).
        width_along_bound: the strip's width along its bound leg (the
            strip-normal definition: ``width / cos(sweep)`` on a swept strip), m.
        chord_normal: the chord normal to the bound leg, in the strip's
            plane (``chord * cos(sweep)``), m.
    """

    surface: tuple[str, ...]
    point: NDArray[np.float64] = field(repr=False)
    width: NDArray[np.float64] = field(repr=False)
    chord: NDArray[np.float64] = field(repr=False)
    circulation: NDArray[np.float64] = field(repr=False)
    lift_per_span: NDArray[np.float64] = field(repr=False)
    cl: NDArray[np.float64] = field(repr=False)
    width_along_bound: NDArray[np.float64] = field(repr=False)
    chord_normal: NDArray[np.float64] = field(repr=False)


@dataclass(frozen=True)
class SteadyResult:
    """The result of a steady vortex-lattice analysis.

    Coefficients (dimensionless) use the aircraft's reference area, span,
    chord and point; ``force_body`` (N) and ``moment_body`` (N m, about the
    reference point) are body-axis vectors. ``CD_i`` is the near-field
    (Kutta-Joukowski) induced drag, ``CD_i_trefftz`` the Trefftz-plane estimate.
    ``gamma`` (n_panels,) holds the horseshoe circulations, m^2/s (positive by
    the right-hand rule about each bound leg); ``panel_force_body``
    (n_panels, 3) the force on each bound leg, N, body axes; ``spanwise`` the
    loading per strip. ``CD_i_trefftz`` and ``spanwise`` are computed when
    first asked for, so that a re-solve costs only the solve.
    """

    operating_point: OperatingPoint
    CL: float
    CD_i: float
    CY: float
    Cl: float
    Cm: float
    Cn: float
    force_body: NDArray[np.float64] = field(repr=False)
    moment_body: NDArray[np.float64] = field(repr=False)
    gamma: NDArray[np.float64] = field(repr=False)
    panel_force_body: NDArray[np.float64] = field(repr=False)
    #: How to compute ``CD_i_trefftz`` and ``spanwise`` (on first access).
    deferred: dict[str, Callable[[], Any]] = field(default_factory=dict, repr=False, compare=False)

    def _deferred(self, name: str) -> Any:
        values = self.__dict__.setdefault("_values", {})
        if name not in values:
            values[name] = self.deferred[name]()
        return values[name]

    def __getstate__(self) -> dict:
        """Pickled with the deferred values computed (not the functions)."""
        state = dict(self.__dict__)
        state["_values"] = {name: self._deferred(name) for name in self.deferred}
        state["deferred"] = {}
        return state

    @property
    def CD_i_trefftz(self) -> float:
        """The Trefftz-plane induced drag coefficient (computed when first asked for)."""
        return self._deferred("CD_i_trefftz")

    @property
    def spanwise(self) -> SpanwiseLoading:
        """The loading per strip (computed when first asked for)."""
        return self._deferred("spanwise")

    def to_dict(self) -> dict[str, Any]:
        """The printed quantities as plain Python values (the CLI's ``--json``)."""
        return {
            "CL": self.CL,
            "CD_i": self.CD_i,
            "CY": self.CY,
            "Cl": self.Cl,
            "Cm": self.Cm,
            "Cn": self.Cn,
            "force_body": [float(x) for x in self.force_body],
            "moment_body": [float(x) for x in self.moment_body],
        }


class AeroModel:
    """The lifting surfaces of an aircraft as a factored vortex lattice.

    Args:
        aircraft: the aircraft.
        q: joint coordinates at which its surfaces are posed (rad or m;
            default: the reference configuration ``aircraft.q0``).
        trailing: direction of the trailing legs, body axes (default -x).
    """

    def __init__(
        self,
        aircraft: Aircraft,
        q: NDArray[np.float64] | None = None,
        trailing: tuple[float, float, float] = (-1.0, 0.0, 0.0),
    ):
        self.aircraft = aircraft
        # Strip structure from the descriptions (one grid per surface, and one
        # per mirror image); the meshing itself happens once, in panel_corners.
        grids = aircraft.panel_grids()
        self.mesh_names = tuple(name for name, _, _ in grids)
        self._grid_sizes = [(nc, ns) for _, nc, ns in grids]
        strip_mesh = [k for k, (_, _, ns) in enumerate(grids) for _ in range(ns)]
        self.corners = np.ascontiguousarray(aircraft.panel_corners(q), dtype=float)
        self.strip_of_panel = aircraft.strip_of_panel()
        self.mesh_of_strip = np.asarray(strip_mesh, dtype=np.int64)
        self._trailing = vector3("trailing", trailing)
        self.lattice = self._build(0.0)
        self._lattices = {0.0: self.lattice}  # one per Mach number analysed
        self.collocation_points = self.lattice.collocation_points
        self.force_points = self.lattice.force_points
        self.normals = self.lattice.normals
        self.bound_vectors = self.lattice.bound_vectors

    def _build(self, mach: float) -> Any:
        ac = self.aircraft
        try:
            return _core.VortexLattice(
                self.corners,
                self.strip_of_panel,
                self._trailing,
                ac.panel_incidence(),
                placement=ac.panel_placement(),
                components=ac.panel_components(),
                no_wake=ac.panel_no_wake(),
                mach=mach,
                chord_legs=ac.panel_chord_legs(),
            )
        except GeometryError as e:
            panel = getattr(e, "panel", None)
            raise GeometryError(self._locate(str(e), panel)) from None

    def lattice_at(self, mach: float) -> Any:
        """The factored lattice at Mach number ``mach`` (the Prandtl-Glauert
        lattice, docs/physics.md section 5; 0: :attr:`lattice`), built on
        first use."""
        lat = self._lattices.get(mach)
        if lat is None:
            if len(self._lattices) > 4:  # a Mach sweep keeps the incompressible one and the last few
                del self._lattices[next(m for m in self._lattices if m != 0.0)]
            lat = self._lattices[mach] = self._build(mach)
        return lat

    def _locate(self, message: str, panel: int | None) -> str:
        """The surface and (chordwise, spanwise) indices of a refused panel
        (the ``panel`` field of the core's error), before its message."""
        if panel is None:
            return message
        sizes = [nc * ns for nc, ns in self._grid_sizes]
        k = int(np.searchsorted(np.cumsum(sizes), panel, side="right"))
        j, c = divmod(panel - sum(sizes[:k]), self._grid_sizes[k][0])
        return f"surface {self.mesh_names[k]!r}, panel (chordwise {c}, spanwise {j}) [{message}]"

    @property
    def n_panels(self) -> int:
        return int(self.lattice.n_panels)

    def analyze(self, op: OperatingPoint) -> SteadyResult:
        """Solve the lattice at ``op`` and reduce the panel forces. Warns
        (:class:`~morphwing.errors.MorphwingWarning`) outside |alpha|,
        |beta| <= :data:`ALPHA_LIMIT_DEG`, where a linear lattice without
        stall is no longer a model of the wing."""
        if abs(op.alpha_deg) > ALPHA_LIMIT_DEG or abs(op.beta_deg) > ALPHA_LIMIT_DEG:
            warnings.warn(
                f"alpha = {op.alpha_deg:g} deg, beta = {op.beta_deg:g} deg: outside the vortex lattice's "
                f"range (|alpha|, |beta| <= {ALPHA_LIMIT_DEG:g} deg; it has no stall): the coefficients "
                "are the linear model's, not the wing's",
                MorphwingWarning,
                stacklevel=2,
            )
        v = op.velocity_body
        w = np.asarray(op.rates, dtype=float)
        lattice = self.lattice_at(op.mach)
        gamma, panel_force, _ = lattice.solve_rigid(op.velocity_origin, w, op.density)
        ref = self.aircraft.reference
        force = panel_force.sum(axis=0)
        # sum_i r_i x f_i from the 3 x 3 sums sum_i r_i f_i^T (one product, not n cross products)
        rf = (self.force_points - np.asarray(ref.point)[None, :]).T @ panel_force
        moment = np.array([rf[1, 2] - rf[2, 1], rf[2, 0] - rf[0, 2], rf[0, 1] - rf[1, 0]])
        a = math.radians(op.alpha_deg)
        lift_dir = np.array([math.sin(a), 0.0, -math.cos(a)])
        qs = op.dynamic_pressure * ref.area
        deferred = {
            "CD_i_trefftz": lambda: float(lattice.trefftz_drag(gamma, op.density) / qs),
            "spanwise": lambda: self._spanwise(gamma, panel_force, lift_dir, op.dynamic_pressure),
        }
        return SteadyResult(
            operating_point=op,
            CL=float(force @ lift_dir / qs),
            CD_i=float(-force @ (v / op.speed) / qs),
            CY=float(force[1] / qs),
            Cl=float(moment[0] / (qs * ref.span)),
            Cm=float(moment[1] / (qs * ref.chord)),
            Cn=float(moment[2] / (qs * ref.span)),
            force_body=force,
            moment_body=moment,
            gamma=gamma,
            panel_force_body=panel_force,
            deferred=deferred,
        )

    def _spanwise(
        self,
        gamma: NDArray[np.float64],
        panel_force: NDArray[np.float64],
        lift_dir: NDArray[np.float64],
        q: float,
    ) -> SpanwiseLoading:
        s = self.strip_of_panel
        n_strips = int(self.mesh_of_strip.size)

        def strip_sum(x: NDArray[np.float64]) -> NDArray[np.float64]:
            return np.bincount(s, weights=x, minlength=n_strips)

        point, width, width_along, chord, chord_normal = self._strip_geometry(strip_sum)
        lift = strip_sum(panel_force @ lift_dir)
        with np.errstate(divide="ignore", invalid="ignore"):
            # a strip with no span in the y-z plane (a horizontal chordwise
            # strip) carries no lift per span: NaN, not an error
            lift_per_span = lift / width
        return SpanwiseLoading(
            surface=tuple(self.mesh_names[k] for k in self.mesh_of_strip),
            point=point,
            width=width,
            chord=chord,
            circulation=strip_sum(gamma),
            lift_per_span=lift_per_span,
            cl=lift_per_span / (q * chord),
            width_along_bound=width_along,
            chord_normal=chord_normal,
        )

    def _strip_geometry(self, strip_sum):
        """Per strip (made once per model): the mean force point, the width
        in the y-z plane and along the bound leg, the chord along the
        section lines and normal to the bound leg."""
        cached = self.__dict__.get("_strips")
        if cached is not None:
            return cached
        s = self.strip_of_panel
        n_strips = int(self.mesh_of_strip.size)
        count = np.bincount(s, minlength=n_strips).astype(float)
        point = np.stack([strip_sum(self.force_points[:, k]) for k in range(3)], axis=1) / count[:, None]
        lead = self.lattice.chord_indices == 0
        bound = np.asarray(self.bound_vectors)
        width = np.zeros(n_strips)  # the bound leg projected on the y-z plane
        width[s[lead]] = np.linalg.norm(bound[lead][:, 1:], axis=1)
        width_along = np.zeros(n_strips)
        width_along[s[lead]] = np.linalg.norm(bound[lead], axis=1)
        le = 0.5 * (self.corners[:, 0] + self.corners[:, 1])
        te = 0.5 * (self.corners[:, 2] + self.corners[:, 3])
        c = te - le  # each panel's chord along its section lines
        chord = strip_sum(np.linalg.norm(c, axis=1))
        # the strip's bound-leg direction (its leading panel's) for all its panels
        e_strip = np.zeros((n_strips, 3))
        e_strip[s[lead]] = bound[lead] / np.linalg.norm(bound[lead], axis=1)[:, None]
        e = e_strip[s]
        normal = c - np.einsum("pi,pi->p", c, e)[:, None] * e
        chord_normal = strip_sum(np.linalg.norm(normal, axis=1))
        self._strips = (point, width, width_along, chord, chord_normal)
        return self._strips


def analyze(aircraft: Aircraft, op: OperatingPoint) -> SteadyResult:
    """Steady vortex-lattice analysis of ``aircraft`` at ``op`` (builds an
    :class:`AeroModel`; keep one to analyze many points on one geometry)."""
    return AeroModel(aircraft).analyze(op)
