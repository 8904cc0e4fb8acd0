"""Aerodynamics of an aircraft's lattice outside the flight kernel: the
steady lattice at one shape (:class:`AeroModel`, its operating points and
results) and the unsteady lattice with its shed wake along a prescribed
motion (:func:`fly_prescribed`). (The lattice in flight is a stage of the
Rust flight kernel: ``rust/core/src/aero/``.)"""

from ..description.atmosphere import RHO_SEA_LEVEL
from .steady import AeroModel, OperatingPoint, SpanwiseLoading, SteadyResult, analyze, avl_operating_point
from .unsteady import PrescribedMotion, UnsteadyResult, WakeOptions, WakeSnapshot, fly_prescribed

__all__ = [
    "RHO_SEA_LEVEL",
    "AeroModel",
    "OperatingPoint",
    "PrescribedMotion",
    "SpanwiseLoading",
    "SteadyResult",
    "UnsteadyResult",
    "WakeOptions",
    "WakeSnapshot",
    "analyze",
    "avl_operating_point",
    "fly_prescribed",
]
