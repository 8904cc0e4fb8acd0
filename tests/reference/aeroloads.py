"""The reference composition's vortex-lattice loads on a morphing aircraft in
flight (docs/physics.md section 5), written in Python from the core's parts: an
independent oracle for the flight kernel's aerodynamics (test-only).

:class:`LatticeLoads` poses the panels with their bodies at q, solves the
lattice for the onset of every collocation and force point,

    u_i = -(V_f + omega x x_i + xdot_i),    xdot_i = sum_j x_{i,j} qdot_j,

(the morphing velocity from the exact joint Jacobians), and returns the
Kutta-Joukowski panel forces with the local velocity. Two modes:

- ``quasi-steady`` (the paper's model): the circulation follows the
  instantaneous boundary condition, the wake stays steady.
- ``quasi-unsteady``: adds the unsteady pressure term of Katz and Plotkin's
  lumped-vortex form, F_i = rho A_i n_i d(dphi_i)/dt, with dphi_i the sum of
  the circulations of panel i and of the panels ahead of it in its chordwise
  strip, applied at the panel centroid. dGamma/dt is the derivative of the
  linear system A Gamma = b itself, A dGamma/dt = bdot - Adot Gamma, not a
  lagged difference. bdot holds the body accelerations (Vdot_f, omegadot),
  which are the unknowns of the same instant, so the term is returned as a
  part independent of them plus a 6x6 matrix per unit (Vdot_f, omegadot)
  that the equations of motion move to their left-hand side (the apparent
  mass of the quasi-unsteady lattice); nothing is lagged or iterated.

  Adot Gamma, the rate of the normal wash of the moving horseshoes at fixed
  circulation, and the panel-point accelerations are central differences
  along the instantaneous motion (q +- h qdot, qdot +- h qddot, with
  h max|qdot| = 1e-5 rad), accurate to about 1e-10 relative; everything else
  is analytic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from morphwing import _core
from morphwing._validate import cross
from morphwing.description.aircraft import Aircraft
from morphwing.errors import InputError

Vector = NDArray[np.float64]

AERO_MODES = ("quasi-steady", "quasi-unsteady", "none")


@dataclass(frozen=True)
class AeroEvaluation:
    """Lattice loads at one instant, body axes, about O.

    Attributes:
        gamma: (n,) circulations, m^2/s.
        force_points: (n, 3) points of the Kutta-Joukowski forces, m.
        panel_force: (n, 3) Kutta-Joukowski panel forces, N.
        force, moment: total force (N) and moment about O (N m) of the
            parts that do not depend on the body accelerations.
        load_matrix: (6, 6) d(force, moment)/d(Vdot_f, omegadot), or None
            (quasi-steady).
        centroids: (n, 3) panel centroids (points of the unsteady force), m.
        unsteady_force: (n, 3) unsteady panel forces independent of the body
            accelerations, N, or None.
        unsteady_force_rate: (n, 3, 6) unsteady panel forces per unit
            (Vdot_f, omegadot), or None.
    """

    gamma: Vector
    force_points: Vector
    panel_force: Vector
    force: Vector
    moment: Vector
    load_matrix: Vector | None = None
    centroids: Vector | None = None
    unsteady_force: Vector | None = None
    unsteady_force_rate: Vector | None = None

    def unsteady_panel_force(self, accelerations: Vector) -> Vector | None:
        """(n, 3) unsteady panel forces at the solved (Vdot_f, omegadot)."""
        if self.unsteady_force is None or self.unsteady_force_rate is None:
            return None
        return self.unsteady_force + self.unsteady_force_rate @ np.asarray(accelerations, dtype=float)


def _strip_cumsum_index(strips: NDArray[np.int64], chord: NDArray[np.int64]):
    """Permutation that orders panels by (strip, chord index) and the start
    of each panel's strip in that order, for sums over upstream panels."""
    order = np.lexsort((chord, strips))
    s = strips[order]
    start = np.zeros(s.size, dtype=np.int64)
    new = np.flatnonzero(np.r_[True, s[1:] != s[:-1]])
    lengths = np.diff(np.r_[new, s.size])
    start[:] = np.repeat(new, lengths)
    return order, start


class LatticeLoads:
    """Vortex-lattice loads of an aircraft whose panels move with its bodies.

    Args:
        aircraft: the aircraft (with bodies; a rigid one needs no joints).
        mode: ``"quasi-steady"`` or ``"quasi-unsteady"``.
        reuse: keep the factored lattice while the shape stays put and
            superpose unit solutions (default); False rebuilds and refactors
            the lattice at every evaluation (the baseline of the benchmarks).
        shape_tolerance: joint motion (rad, or m for prismatic joints) below
            which the shape counts as unchanged. The default 1e-12 moves the
            panels by about 1e-12 m; on the gull-wing (508 panels) the panel
            forces change smoothly, by ~1e-12 of the largest per 1e-12 rad of
            any joint, far below 1e-10; 0 reuses the lattice only for a
            bitwise-equal q.
        interpolate: interpolate shapes from exact solutions of the lattice
            (quasi-steady, with ``reuse``; morphwing_core::shapes). Joints
            moving in proportion (commanded together through identical
            actuators) follow a straight path in joint space: along it, the
            lattice is solved exactly at Chebyshev points of segments whose
            length adapts so that the interpolant's estimated error stays
            below 1e-12 of each quantity. A settling shape off such a path
            gets a quadratic through a stencil of exact shapes about it.
            On the gull wing's flatten, the joint moments then agree with
            exact solutions of every shape to ~1e-14 of their peak while
            morphing. False solves every new shape exactly.
        interpolation_step: step (rad, or m) of the settling stencil: built
            once the joints' estimated remaining travel is below half of it
            (error of order step^3, ~1e-13 relative at the default 1e-4);
            0 for no stencil.
    """

    def __init__(
        self,
        aircraft: Aircraft,
        mode: str = "quasi-steady",
        reuse: bool = True,
        shape_tolerance: float = 1e-12,
        interpolate: bool = True,
        interpolation_step: float = 1e-4,
    ) -> None:
        from morphwing.aero import AeroModel

        if mode not in ("quasi-steady", "quasi-unsteady"):
            raise InputError(
                f"aero = {mode!r} is invalid: a lattice model is 'quasi-steady' or 'quasi-unsteady'"
            )
        self.aircraft = aircraft
        self.mode = mode
        self.reuse = bool(reuse)
        if not (math.isfinite(shape_tolerance) and shape_tolerance >= 0.0):
            raise InputError(
                f"shape_tolerance = {shape_tolerance!r} is invalid: it must be a finite number >= 0"
            )
        self.shape_tolerance = float(shape_tolerance)
        if not (math.isfinite(interpolation_step) and interpolation_step >= 0.0):
            raise InputError(
                f"interpolation_step = {interpolation_step!r} is invalid: it must be a finite number >= 0"
                " (0: no interpolation)"
            )
        self.interpolation_step = float(interpolation_step)
        self.interpolate = bool(interpolate)
        self.model = aircraft.compile()
        nj = len(aircraft.joint_names)
        flat = AeroModel(aircraft, q=np.zeros(nj))  # the panels in F at q = 0
        self._strips = flat.strip_of_panel
        self._incidence = aircraft.panel_incidence()  # None, or the normals' turn of each panel
        self._placement = aircraft.panel_placement()  # None: the quarter-chord rule
        self._components = aircraft.panel_components()  # None: one component
        self._no_wake = aircraft.panel_no_wake()  # None: every strip sheds a wake
        self._corners0 = flat.corners
        order = aircraft.body_order
        self._body = np.concatenate(
            [np.full(s.n_panels, order.index(s.body or order[0]), dtype=np.int64) for s in aircraft.surfaces]
        )
        n = self._body.size
        self.n_panels = n
        self._points0 = np.ascontiguousarray(np.concatenate([flat.collocation_points, flat.force_points]))
        self._body2 = np.concatenate([self._body, self._body])
        self._normals0 = np.asarray(flat.normals)
        self._areas = np.asarray(flat.lattice.areas)
        self._centroids0 = self._corners0.mean(axis=1)
        self._cache: tuple | None = None
        self._order, self._start = _strip_cumsum_index(self._strips, np.asarray(flat.lattice.chord_indices))

    # -- geometry -----------------------------------------------------------

    def _lattice(self, corners):
        """The whole lattice of the posed panels (no mirror halves), with the
        aircraft's incidences, placements, components and wake flags."""
        return _core.VortexLattice(
            corners,
            self._strips,
            incidence=self._incidence,
            placement=self._placement,
            components=self._components,
            no_wake=self._no_wake,
            mirror=False,
        )

    def _pose(self, q: Vector):
        rot, trans = self.model.body_poses(np.ascontiguousarray(q))
        r, t = rot[self._body], trans[self._body]
        corners = np.einsum("pij,pkj->pki", r, self._corners0) + t[:, None, :]
        return r, t, np.ascontiguousarray(corners)

    def upstream_sum(self, values: Vector) -> Vector:
        """Sum of ``values`` (n,) or (n, k) over each panel and the panels
        ahead of it in its chordwise strip."""
        v = values[self._order]
        c = np.cumsum(v, axis=0)
        c0 = np.concatenate([np.zeros_like(c[:1]), c[:-1]])
        out = np.empty_like(values)
        out[self._order] = c - c0[self._start]
        return out

    # -- loads ----------------------------------------------------------------

    def evaluate(
        self,
        velocity_body: Vector,
        omega_body: Vector,
        q: Vector,
        qdot: Vector,
        qddot: Vector | None = None,
        density: float = 1.225,
    ) -> AeroEvaluation:
        """The loads at one instant (``qddot`` is needed in quasi-unsteady mode)."""
        v = np.asarray(velocity_body, dtype=float)
        w = np.asarray(omega_body, dtype=float)
        q = np.ascontiguousarray(q, dtype=float)
        qd = np.ascontiguousarray(qdot, dtype=float)
        still = not np.any(qd) and (qddot is None or not np.any(qddot))
        if self.reuse and (self.mode == "quasi-steady" or still):
            cached = self._shape_cache(q)
            if cached is not None:
                return self._same_shape(cached, v, w, qd, density)
        return self._full(v, w, q, qd, qddot, density)

    def _full(
        self, v: Vector, w: Vector, q: Vector, qd: Vector, qddot: Vector | None, density: float
    ) -> AeroEvaluation:
        """Pose, assemble, factor and solve at this instant."""
        n = self.n_panels
        rot, trans, corners = self._pose(q)
        lattice = self._lattice(corners)
        pos, vel, _ = self.model.point_kinematics(self._body2, self._points0, q, qd)
        onset = -(v[None, :] + cross(w[None, :], pos) + vel)
        gamma, force, _ = lattice.solve(
            np.ascontiguousarray(onset[:n]), np.ascontiguousarray(onset[n:]), density
        )
        xf = pos[n:]
        total_f = force.sum(axis=0)
        total_m = cross(xf, force).sum(axis=0)
        self._cache = {
            "key": q.tobytes(),
            "q": q.copy(),
            "lattice": lattice,
            "force_points": xf,
            "basis": None,
        }
        if self.mode == "quasi-steady":
            return AeroEvaluation(gamma, xf, force, total_f, total_m)
        if qddot is None:
            raise InputError("qddot is needed for the quasi-unsteady lattice (it enters dGamma/dt)")
        qdd = np.ascontiguousarray(qddot, dtype=float)
        xc, uc, vc = pos[:n], onset[:n], vel[:n]
        nrm = np.einsum("pij,pj->pi", rot, self._normals0)
        h = 1e-5 / max(1.0, float(np.abs(qd).max(initial=0.0)))
        # Normal rate: each panel's normal (turned by its incidence or not) is
        # fixed to its body, so it turns with the body's rotation: a central
        # difference of the posed normals along the motion (the kernel takes
        # it from the corner velocities instead).
        r_plus = self._pose(q + h * qd)[0]
        r_minus = self._pose(q - h * qd)[0]
        n_dot = np.einsum("pij,pj->pi", r_plus - r_minus, self._normals0) / (2.0 * h)
        # Collocation-point accelerations along the motion (central difference).
        cp0 = np.ascontiguousarray(self._points0[:n])
        _, v_plus, _ = self.model.point_kinematics(self._body, cp0, q + h * qd, qd + h * qdd)
        _, v_minus, _ = self.model.point_kinematics(self._body, cp0, q - h * qd, qd - h * qdd)
        acc_c = (v_plus - v_minus) / (2.0 * h)
        du0 = -(cross(w[None, :], vc) + acc_c)
        bdot0 = -(np.einsum("pi,pi->p", du0, nrm) + np.einsum("pi,pi->p", uc, n_dot))
        adot_gamma = np.zeros(n)
        if np.any(qd != 0.0):
            wash = []
            for s in (h, -h):
                r_s, t_s, c_s = self._pose(q + s * qd)
                x_s = np.einsum("pij,pj->pi", r_s, cp0) + t_s
                n_s = np.einsum("pij,pj->pi", r_s, self._normals0)
                lat_s = self._lattice(c_s)
                vind = lat_s.induced_velocity(np.ascontiguousarray(x_s), gamma, components=self._components)
                wash.append(np.einsum("pi,pi->p", vind, n_s))
            adot_gamma = (wash[0] - wash[1]) / (2.0 * h)
        rhs = np.empty((n, 7))
        rhs[:, 0] = bdot0 - adot_gamma
        rhs[:, 1:4] = nrm  # d b / d Vdot_f
        rhs[:, 4:7] = cross(xc, nrm)  # d b / d omegadot
        gamma_dot = lattice.solve_system(np.ascontiguousarray(rhs))
        dphi_dot = self.upstream_sum(gamma_dot)
        scale = density * self._areas
        centroids = np.einsum("pij,pj->pi", rot, self._centroids0) + trans
        f_u0 = (scale * dphi_dot[:, 0])[:, None] * nrm
        f_rate = (scale[:, None, None] * nrm[:, :, None]) * dphi_dot[:, None, 1:]
        load = np.empty((6, 6))
        load[:3] = f_rate.sum(axis=0)
        load[3:] = np.cross(centroids[:, :, None], f_rate, axisa=1, axisb=1, axisc=1).sum(axis=0)
        return AeroEvaluation(
            gamma,
            xf,
            force,
            total_f + f_u0.sum(axis=0),
            total_m + cross(centroids, f_u0).sum(axis=0),
            load_matrix=load,
            centroids=centroids,
            unsteady_force=f_u0,
            unsteady_force_rate=f_rate,
        )

    def _shape_cache(self, q: Vector) -> dict | None:
        """The cached lattice of the last shape if ``q`` is within
        ``shape_tolerance`` of it (the panels have not moved in body axes by
        more than that times their distance from the joints), else None."""
        c = self._cache
        if c is None:
            return None
        if c["key"] == q.tobytes():
            return c
        if self.shape_tolerance > 0.0 and float(np.abs(q - c["q"]).max(initial=0.0)) <= self.shape_tolerance:
            return c
        return None

    def _same_shape(self, c: dict, v: Vector, w: Vector, qd: Vector, density: float) -> AeroEvaluation:
        """The shape has not moved since the last evaluation: the factored
        lattice is kept and the onset -(V_f + omega x x + sum_j x_j qdot_j)
        is a superposition of 6 + n_joints unit solutions (made on the first
        repeat, then O(n) per evaluation, no n x n work). In quasi-unsteady
        mode (joints at rest) the unsteady force is the apparent-mass part
        alone, whose matrix depends on the geometry only."""
        lattice = c["lattice"]
        if c["basis"] is None:
            q = c["q"]
            n, nj = self.n_panels, q.size
            pos, _, jac = self.model.point_kinematics(self._body2, self._points0, q, np.zeros(nj))
            units = np.empty((6 + nj, 2 * n, 3))
            for k in range(3):
                e = np.zeros(3)
                e[k] = 1.0
                units[k] = -e
                units[3 + k] = -cross(e[None, :], pos)
            units[6:] = -np.transpose(jac, (1, 0, 2))
            c["basis"] = lattice.superposition(
                np.ascontiguousarray(units[:, :n]), np.ascontiguousarray(units[:, n:])
            )
            if self.mode == "quasi-unsteady":
                zero = np.zeros(nj)
                c["unit"] = self._full(np.array([1.0, 0.0, 0.0]), np.zeros(3), q, zero, zero, 1.0)
                self._cache = c  # _full replaced it; keep this shape's entry
        coefficients = np.concatenate([v, w, qd])
        gamma, force, _ = c["basis"].solve(coefficients, density)
        xf = c["force_points"]
        total_f = force.sum(axis=0)
        total_m = cross(xf, force).sum(axis=0)
        unit = c.get("unit")
        if unit is None:
            return AeroEvaluation(gamma, xf, force, total_f, total_m)
        assert unit.load_matrix is not None and unit.unsteady_force_rate is not None
        return AeroEvaluation(
            gamma,
            xf,
            force,
            total_f,
            total_m,
            load_matrix=unit.load_matrix * density,
            centroids=unit.centroids,
            unsteady_force=np.zeros_like(force),
            unsteady_force_rate=unit.unsteady_force_rate * density,
        )

    def gamma_rate(
        self,
        velocity_body: Vector,
        omega_body: Vector,
        q: Vector,
        qdot: Vector,
        qddot: Vector,
        velocity_dot_body: Vector,
        omega_dot_body: Vector,
    ) -> Vector:
        """dGamma/dt (n,) at one instant, from the time derivative of the
        linear system (quasi-unsteady mode; used to check it)."""
        if self.mode != "quasi-unsteady":
            raise InputError("gamma_rate needs mode = 'quasi-unsteady'")
        ev = self.evaluate(velocity_body, omega_body, q, qdot, qddot, density=1.0)
        assert ev.unsteady_force is not None and ev.unsteady_force_rate is not None
        acc = np.concatenate([velocity_dot_body, omega_dot_body])
        rot, _, _ = self._pose(np.asarray(q, dtype=float))
        nrm = np.einsum("pij,pj->pi", rot, self._normals0)
        dphi = np.einsum("pi,pi->p", ev.unsteady_force + ev.unsteady_force_rate @ acc, nrm) / self._areas
        # invert the upstream sum: dGamma_i = dphi_i - dphi_(i-1 in strip)
        v = dphi[self._order]
        prev = np.concatenate([[0.0], v[:-1]])
        first = np.arange(v.size) == self._start
        prev[first] = 0.0
        out = np.empty_like(dphi)
        out[self._order] = v - prev
        return out
