"""The validated description of an aircraft: reference values and lifting surfaces."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .errors import ConfigError
from .geometry import Surface, SurfaceMesh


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
                raise ConfigError(
                    f"reference.{key} = {v!r} is invalid: it must be a finite number > 0"
                )
        pt = tuple(float(v) for v in self.point)
        if len(pt) != 3 or not all(math.isfinite(v) for v in pt):
            raise ConfigError(
                f"reference.point = {self.point!r} is invalid: it must be 3 finite numbers"
            )
        object.__setattr__(self, "point", pt)


@dataclass(frozen=True)
class Aircraft:
    """An aircraft: a name, reference values and its lifting surfaces.

    Build one in code or read it with :func:`morphwing.load_aircraft`.
    """

    name: str
    reference: Reference
    surfaces: tuple[Surface, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        if not self.surfaces:
            raise ConfigError("an aircraft needs at least one [[surface]]")

    @property
    def n_panels(self) -> int:
        """Number of vortex-lattice panels (mirror images included)."""
        return sum(s.n_panels for s in self.surfaces)

    def meshes(self) -> list[SurfaceMesh]:
        """Panel grids of every surface (mirror images after their surface)."""
        return [m for s in self.surfaces for m in s.mesh()]

    def panel_corners(self) -> NDArray[np.float64]:
        """(n_panels, 4, 3) panel corners ``[le_a, le_b, te_a, te_b]``, m, body frame."""
        return np.concatenate([m.panel_corners() for m in self.meshes()], axis=0)
