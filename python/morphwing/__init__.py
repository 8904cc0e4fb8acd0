"""morphwing: flight dynamics and actuator loads of morphing-wing aircraft.

The physics is stated in SPEC.md; the layers are described in
docs/ARCHITECTURE.md. Everything is SI, body frame x forward, y right, z down.
"""

from ._core import __version__
from .aero import AeroModel, OperatingPoint, SpanwiseLoading, SteadyResult, analyze
from .aircraft import Actuator, Aircraft, Body, Joint, MassProperties, Reference
from .avl import import_avl
from .config import gull_wing, load_aircraft, parse_aircraft
from .errors import ConfigError, GeometryError, InputError, MorphwingError, SolverError
from .geometry import Section, Surface, SurfaceMesh

__all__ = [
    "Actuator",
    "AeroModel",
    "Aircraft",
    "Body",
    "ConfigError",
    "GeometryError",
    "InputError",
    "Joint",
    "MassProperties",
    "MorphwingError",
    "OperatingPoint",
    "Reference",
    "Section",
    "SolverError",
    "SpanwiseLoading",
    "SteadyResult",
    "Surface",
    "SurfaceMesh",
    "__version__",
    "analyze",
    "gull_wing",
    "import_avl",
    "load_aircraft",
    "parse_aircraft",
]
