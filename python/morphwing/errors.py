"""The exception tree of morphwing (declared once, in the Rust extension).

``MorphwingError`` is the base of everything the package raises:

- ``ConfigError``: an aircraft file or description is invalid; the message names
  the file, the key path (``surface[1].sections[0].chord``), the value and the
  rule it breaks.
- ``InputError``: an argument has the wrong shape, dtype or value.
- ``GeometryError``: a panel is degenerate (zero area, coincident corners, NaN).
- ``SolverError``: a linear system is singular or too badly conditioned.
"""

from ._core import ConfigError, GeometryError, InputError, MorphwingError, SolverError

__all__ = ["ConfigError", "GeometryError", "InputError", "MorphwingError", "SolverError"]
