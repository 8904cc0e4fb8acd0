"""The description of an aircraft: the validated, frozen tree of bodies with
their joints, mass and lifting surfaces, the actuators, the atmosphere and
the joint command schedules. No files, no solvers, no plots: everything
above reads it, nothing here reads anything above."""

from .aircraft import (
    AERO_MODES,
    FLIGHT_AERO_MODES,
    JOINT_TYPES,
    Actuator,
    Aircraft,
    Body,
    Drag,
    Joint,
    MassProperties,
    Reference,
    Thrust,
)
from .atmosphere import G0, RHO_SEA_LEVEL, Atmosphere, isa, isa_density
from .commands import JointCommands, Ramp, SmoothStep, Step, Table
from .geometry import Section, Surface, SurfaceMesh

__all__ = [
    "AERO_MODES",
    "FLIGHT_AERO_MODES",
    "G0",
    "JOINT_TYPES",
    "RHO_SEA_LEVEL",
    "Actuator",
    "Aircraft",
    "Atmosphere",
    "Body",
    "Drag",
    "Joint",
    "JointCommands",
    "MassProperties",
    "Ramp",
    "Reference",
    "Section",
    "SmoothStep",
    "Step",
    "Surface",
    "SurfaceMesh",
    "Table",
    "Thrust",
    "isa",
    "isa_density",
]
