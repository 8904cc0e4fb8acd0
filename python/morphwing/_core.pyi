"""Type stubs of the Rust extension ``morphwing._core``."""

from collections.abc import Sequence
from typing import Any, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "Actuators",
    "ConfigError",
    "FlightKernel",
    "GeometryError",
    "InputError",
    "LatticeBasis",
    "MorphwingError",
    "MultibodyModel",
    "SolverError",
    "UnsteadyLattice",
    "VortexLattice",
    "__version__",
    "induced_velocity",
    "point_masses_from_inertia",
]

__version__: str

class MorphwingError(Exception): ...
class ConfigError(MorphwingError): ...
class InputError(MorphwingError): ...
class GeometryError(MorphwingError): ...
class SolverError(MorphwingError): ...

@final
class LatticeBasis:
    @property
    def n_units(self) -> int: ...
    def solve(
        self, coefficients: NDArray[np.float64], density: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...

_Vec3 = tuple[float, float, float] | list[float] | NDArray[np.float64]
_Mat3 = Sequence[Sequence[float]] | NDArray[np.float64]

@final
class UnsteadyLattice:
    def __new__(
        cls,
        strips: NDArray[np.int64],
        free: bool = False,
        core_radius: float = 0.0,
        max_rows: int = 200,
        steps: int = 0,
        coarsen: float = 0.0,
        incidence: NDArray[np.float64] | None = None,
    ) -> UnsteadyLattice: ...
    def solve(
        self,
        time: float,
        corners: NDArray[np.float64],
        corner_rates: NDArray[np.float64],
        velocity: _Vec3,
        omega: _Vec3,
        rotation: _Mat3,
        position: _Vec3,
        density: float,
        dt: float,
    ) -> None: ...
    def shed(self, dt: float, rotation: _Mat3, position: _Vec3) -> None: ...
    def induced_velocity(
        self, points: NDArray[np.float64], rotation: _Mat3, position: _Vec3
    ) -> NDArray[np.float64]: ...
    @property
    def n_panels(self) -> int: ...
    @property
    def n_strips(self) -> int: ...
    @property
    def wake_rows(self) -> int: ...
    @property
    def has_far_wake(self) -> bool: ...
    @property
    def factorizations(self) -> int: ...
    @property
    def refits(self) -> int: ...
    @property
    def gamma(self) -> NDArray[np.float64]: ...
    @property
    def gamma_rate(self) -> NDArray[np.float64]: ...
    @property
    def forces(self) -> NDArray[np.float64]: ...
    @property
    def unsteady_forces(self) -> NDArray[np.float64]: ...
    @property
    def centroids(self) -> NDArray[np.float64]: ...
    @property
    def wake_nodes(self) -> NDArray[np.float64]: ...
    @property
    def wake_gamma(self) -> NDArray[np.float64]: ...

@final
class VortexLattice:
    def __new__(
        cls,
        corners: NDArray[np.float64],
        strips: NDArray[np.int64],
        trailing: tuple[float, float, float] | list[float] | NDArray[np.float64] = ...,
        incidence: NDArray[np.float64] | None = None,
        mirror: bool = True,
        placement: NDArray[np.float64] | None = None,
        components: NDArray[np.int64] | None = None,
        no_wake: NDArray[np.bool_] | None = None,
        mach: float = 0.0,
        chord_legs: NDArray[np.bool_] | None = None,
    ) -> VortexLattice: ...
    @property
    def n_panels(self) -> int: ...
    @property
    def n_strips(self) -> int: ...
    @property
    def trailing(self) -> list[float]: ...
    @property
    def mirrored(self) -> bool: ...
    @property
    def pivot_ratio(self) -> float: ...
    @property
    def collocation_points(self) -> NDArray[np.float64]: ...
    @property
    def normals(self) -> NDArray[np.float64]: ...
    @property
    def force_points(self) -> NDArray[np.float64]: ...
    @property
    def bound_vectors(self) -> NDArray[np.float64]: ...
    @property
    def bound_legs(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    @property
    def areas(self) -> NDArray[np.float64]: ...
    @property
    def strips(self) -> NDArray[np.int64]: ...
    @property
    def chord_indices(self) -> NDArray[np.int64]: ...
    def solve(
        self,
        onset_collocation: NDArray[np.float64],
        onset_force: NDArray[np.float64],
        density: float,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def solve_rigid(
        self,
        velocity_body: tuple[float, float, float] | list[float] | NDArray[np.float64],
        omega_body: tuple[float, float, float] | list[float] | NDArray[np.float64],
        density: float,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def trefftz_drag(self, gamma: NDArray[np.float64], density: float) -> float: ...
    def induced_velocity(
        self,
        points: NDArray[np.float64],
        gamma: NDArray[np.float64],
        components: NDArray[np.int64] | None = None,
    ) -> NDArray[np.float64]: ...
    def solve_system(self, rhs: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def superposition(
        self, onset_collocation: NDArray[np.float64], onset_force: NDArray[np.float64]
    ) -> LatticeBasis: ...
    def normalwash_matrix(self) -> NDArray[np.float64]: ...

@final
class MultibodyModel:
    def __new__(
        cls,
        parents: NDArray[np.int64],
        joint_types: Sequence[str],
        axes: NDArray[np.float64],
        origins: NDArray[np.float64],
        element_body: NDArray[np.int64],
        element_mass: NDArray[np.float64],
        element_position: NDArray[np.float64],
    ) -> MultibodyModel: ...
    @property
    def n_joints(self) -> int: ...
    @property
    def n_bodies(self) -> int: ...
    @property
    def n_elements(self) -> int: ...
    @property
    def mass(self) -> float: ...
    def mass_sums(
        self,
        q: NDArray[np.float64],
        qdot: NDArray[np.float64],
        qddot: NDArray[np.float64],
        hessian: bool = True,
    ) -> dict[str, Any]: ...
    def point_kinematics(
        self,
        body: NDArray[np.int64],
        points: NDArray[np.float64],
        q: NDArray[np.float64],
        qdot: NDArray[np.float64],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def body_poses(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def mass_sums_batch(
        self, q: NDArray[np.float64], qdot: NDArray[np.float64], qddot: NDArray[np.float64]
    ) -> dict[str, Any]: ...
    def generalized_forces(
        self,
        q: NDArray[np.float64],
        qdot: NDArray[np.float64],
        qddot: NDArray[np.float64],
        velocity_body: Any,
        omega_body: Any,
        velocity_dot_body: Any,
        omega_dot_body: Any,
        gravity_body: Any,
        point_body: NDArray[np.int64],
        points: NDArray[np.float64],
        forces: NDArray[np.float64],
        hessian: bool = True,
    ) -> dict[str, NDArray[np.float64]]: ...
    def element_kinematics(
        self, q: NDArray[np.float64], qdot: NDArray[np.float64], qddot: NDArray[np.float64]
    ) -> tuple[
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.float64],
    ]: ...

def point_masses_from_inertia(
    mass: float, cm: list[float] | tuple[float, float, float], inertia: list[list[float]]
) -> NDArray[np.float64]: ...
def induced_velocity(
    corners: NDArray[np.float64],
    strips: NDArray[np.int64],
    points: NDArray[np.float64],
    gamma: NDArray[np.float64],
    trailing: tuple[float, float, float] | list[float] | NDArray[np.float64] = ...,
) -> NDArray[np.float64]: ...

@final
class FlightKernel:
    def __new__(
        cls,
        model: MultibodyModel,
        corners: NDArray[np.float64] | None = None,
        strips: NDArray[np.int64] | None = None,
        panel_body: NDArray[np.int64] | None = None,
        *,
        aero: str | None = None,
        trailing: Sequence[float] = ...,
        gravity: bool = True,
        hessian: bool = True,
        drag_area: float = 0.0,
        reference_point: Sequence[float] = ...,
        thrust_point: Sequence[float] = ...,
        thrust_direction: Sequence[float] = ...,
        reuse: bool = True,
        shape_tolerance: float = 1e-12,
        interpolate: bool = True,
        interpolation_step: float = 1e-4,
        incidence: NDArray[np.float64] | None = None,
        placement: NDArray[np.float64] | None = None,
        components: NDArray[np.int64] | None = None,
        no_wake: NDArray[np.bool_] | None = None,
        chord_legs: NDArray[np.bool_] | None = None,
        dt: float = 0.0,
        steps: int = 0,
        wake_free: bool = False,
        wake_core_radius: float = 0.0,
        wake_max_rows: int = 200,
        wake_coarsen: float = 0.25,
    ) -> FlightKernel: ...
    @property
    def n_joints(self) -> int: ...
    @property
    def state_len(self) -> int: ...
    @property
    def n_panels(self) -> int: ...
    @property
    def aero(self) -> str: ...
    def derivative(
        self,
        x: NDArray[np.float64],
        qddot: NDArray[np.float64],
        density: float,
        thrust: float = 0.0,
        extra_force: Sequence[float] | NDArray[np.float64] | None = None,
        extra_moment: Sequence[float] | NDArray[np.float64] | None = None,
        driven: NDArray[np.bool_] | None = None,
        drive_force: NDArray[np.float64] | None = None,
        drive_inertia: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]: ...
    def evaluate(
        self,
        x: NDArray[np.float64],
        qddot: NDArray[np.float64],
        density: float,
        thrust: float = 0.0,
        extra_force: Sequence[float] | NDArray[np.float64] | None = None,
        extra_moment: Sequence[float] | NDArray[np.float64] | None = None,
        joint_loads: bool = False,
        driven: NDArray[np.bool_] | None = None,
        drive_force: NDArray[np.float64] | None = None,
        drive_inertia: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def loads_at(
        self,
        x: NDArray[np.float64],
        qddot: NDArray[np.float64],
        accelerations: Sequence[float],
        density: float,
        thrust: float = 0.0,
        extra_force: Sequence[float] | NDArray[np.float64] | None = None,
        extra_moment: Sequence[float] | NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def advance(
        self, t: float, x: NDArray[np.float64], qddot: NDArray[np.float64], density: float
    ) -> None: ...
    def restart(self) -> None: ...
    def wake(self) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None: ...
    def panel_forces(self) -> NDArray[np.float64]: ...
    def circulation(self) -> NDArray[np.float64]: ...
    def stats(self) -> dict[str, int]: ...
    @staticmethod
    def record_fields(n_joints: int, joint_loads: bool = False) -> list[tuple[str, int]]: ...
    @staticmethod
    def record_schema() -> list[tuple[str, str, str, str]]: ...

@final
class Actuators:
    def __new__(
        cls,
        omega: NDArray[np.float64],
        zeta: NDArray[np.float64],
        q_min: NDArray[np.float64],
        q_max: NDArray[np.float64],
        rate_max: NDArray[np.float64],
    ) -> Actuators: ...
    def accelerations(
        self, q: NDArray[np.float64], qdot: NDArray[np.float64], qc: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...
    def limit(
        self, q: NDArray[np.float64], qdot: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def rates(self, y: NDArray[np.float64], qc: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def may_engage(
        self, y: NDArray[np.float64], commands: list[NDArray[np.float64]], dt: float, riding: float
    ) -> bool: ...
    def limit_joints(self, y: NDArray[np.float64]) -> NDArray[np.float64]: ...
